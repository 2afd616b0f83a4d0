#pragma once
// The window's main loop, interactive or driven by a script.
#include "app/SteerScript.hpp"

#include <optional>
#include <string>
#include <vector>

namespace hf::ui {

struct AppOptions {
  std::string scene;
  std::vector<std::string> sets;
  int width = 1280, height = 800;
  std::int64_t steps_per_frame = 100;
  std::optional<std::int64_t> frames; // --frames N: run N frames, then quit
  std::string screenshot;             // ... and save the window here
  std::vector<steer::ScriptLine> script;
  std::string script_file;       // for messages: "FILE:LINE: ..."
  bool scripted = false;         // --script or --frames: no clock-dependent text
  bool update_baselines = false; // expect_image writes the baseline instead
};

// Returns the exit code: 0, or 1 when an expect_image comparison failed; a
// refused script command throws InputError "FILE:LINE: why" (exit 2).
int run_app(const AppOptions& options);

} // namespace hf::ui
