#pragma once
// `heapflow demo`: the README's main job. Runs a scene (ssh_quick) end to
// end: simulate, analyse, render, and write DIR/report.html.
#include <nlohmann/json.hpp>

#include <string>

namespace hf {

struct DemoOptions {
  std::string out = "out"; // run + figures + report
  std::string scene;       // default: ssh_quick.toml from the scenes directory
  int threads = 0;         // 0: all cores
  bool movie = true;
  std::string command; // the command line, for the report
};

// The scene file of a scene name: ./scenes/NAME.toml, else the source tree's.
std::string find_scene(const std::string& name);

nlohmann::json run_demo(const DemoOptions& options);

// DIR/report.html from DIR/summary.json, DIR/analysis.json and the figures.
void write_report(const std::string& dir, const nlohmann::json& render_report,
                  const std::string& command);

} // namespace hf
