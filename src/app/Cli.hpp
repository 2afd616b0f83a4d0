#pragma once
// The command line's pieces: each command adds its options to a Cli and
// leaves a handler, which runs if the command was given. main.cpp adds the
// commands this build has (the drawing ones only with render/,
// HEAPFLOW_RENDER) and calls run_cli.
#include "app/RunCommand.hpp"

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace hf {

struct Cli {
  CLI::App app{"heapflow: DEM workbench for granular flows (Super Stable Heap study)"};
  std::vector<std::pair<CLI::App*, std::function<void()>>> handlers;
  std::string command_line; // as typed, for the reports (set by run_cli)
  // `run --render-every N`: makes the frame callback for a run directory and
  // its resolved scene; empty in a build without render/.
  std::function<decltype(RunOptions::on_frame)(const std::string&, const std::string&)>
      frame_drawer;
};

// run, then analyze, info, series and recover (app/Cli.cpp).
void add_run_command(Cli& cli);
void add_inspect_commands(Cli& cli);
// With render/ (app/CliRender.cpp, hf_app_render): the frame drawer, before
// add_run_command; then render, demo, sweep, reproduce and study.
void add_frame_drawer(Cli& cli);
void add_render_commands(Cli& cli);

// Parses, runs the handler of the command given and returns the exit code:
// 0, or 2 for an input error, 3 for a failed run, 4 for anything else
// (README.md, "Exit codes"), after one line "error: ..." on stderr.
int run_cli(Cli& cli, int argc, char** argv);

} // namespace hf
