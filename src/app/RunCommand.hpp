#pragma once
#include "scene/Build.hpp"

#include "io/FrameView.hpp"

#include <nlohmann/json.hpp>

#include <functional>

#include <cstdint>
#include <string>
#include <vector>

namespace hf {

struct RunOptions {
  std::string scene;             // scene file
  std::string out;               // output directory; empty: write nothing
  std::vector<std::string> sets; // --set key=value
  int threads = 0;               // 0: OpenMP's default
  std::int64_t steps = 0;        // 0: the scene's duration (total, counting a resumed part)
  std::string resume;            // continue the run in this directory from its checkpoint
  bool progress = true;
  // `--render-every N`: called with every N-th frame run.h5 receives.
  int render_every = 0;
  std::function<void(const FrameView&, std::size_t)> on_frame;
};

// Loads, builds and runs a scene; returns summary.json's content (and writes
// it to out/summary.json when out is set).
nlohmann::json run_scene(const RunOptions& options);

// `heapflow info`: what the scene resolves to, without stepping it.
nlohmann::json scene_info(const std::string& scene, const std::vector<std::string>& sets);
// The same for a scene already built (before it steps), without building it again.
nlohmann::json scene_info(const SceneSpec& spec, const BuiltScene& built);
std::string format_info(const nlohmann::json& info);

} // namespace hf
