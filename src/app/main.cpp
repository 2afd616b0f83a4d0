// heapflow: the command line (design.md, "Interfaces others rely on").
#include "app/RunCommand.hpp"
#include "app/SeriesCommand.hpp"
#include "core/Error.hpp"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <cstdio>
#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"heapflow: DEM workbench for granular flows (Super Stable Heap study)"};
  app.require_subcommand(1);

  hf::RunOptions run;
  auto* run_cmd = app.add_subcommand(
      "run", "Run a scene; write DIR/summary.json, series.json, run.h5, run.xdmf, checkpoint.bin");
  run_cmd->add_option("scene", run.scene, "Scene file (TOML); not with --resume")
      ->check(CLI::ExistingFile);
  run_cmd
      ->add_option("--resume", run.resume,
                   "Continue the run in DIR from DIR/checkpoint.bin (same scene and --set; "
                   "--steps gives a new total)")
      ->check(CLI::ExistingDirectory);
  run_cmd->add_option("--out", run.out, "Output directory (default: runs/<scene name>)");
  run_cmd->add_option("--set", run.sets, "Override a scene key, e.g. --set contact.mu=0.3")
      ->type_name("KEY=VALUE");
  run_cmd->add_option("--threads", run.threads, "OpenMP threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  run_cmd->add_option("--steps", run.steps, "Run this many steps instead of time.duration")
      ->check(CLI::PositiveNumber);
  bool quiet = false;
  run_cmd->add_flag("--quiet", quiet, "No progress line");

  std::string info_scene;
  std::vector<std::string> info_sets;
  bool info_json = false;
  auto* info_cmd = app.add_subcommand(
      "info", "Print what a scene resolves to (t_c, dt, damping, masses, passes) without running");
  info_cmd->add_option("scene", info_scene, "Scene file (TOML)")
      ->required()
      ->check(CLI::ExistingFile);
  info_cmd->add_option("--set", info_sets, "Override a scene key")->type_name("KEY=VALUE");
  info_cmd->add_flag("--json", info_json, "Print JSON");

  std::string series_dir;
  std::vector<std::string> series_names;
  int series_every = 1;
  auto* series_cmd = app.add_subcommand(
      "series", "Print recorded series of a run directory as a table (from DIR/series.json)");
  series_cmd->add_option("dir", series_dir, "Run directory")->required();
  series_cmd->add_option("names", series_names, "Series names, e.g. heap_area_m2 phi_deg")
      ->required();
  series_cmd->add_option("--every", series_every, "Print every K-th sample (and the last)")
      ->check(CLI::PositiveNumber);

  CLI11_PARSE(app, argc, argv);
  try {
    if (*run_cmd) {
      run.progress = !quiet;
      if (run.scene.empty() == run.resume.empty())
        throw hf::InputError("run: give a scene file, or --resume DIR (not both)");
      if (!run.resume.empty() && (!run.out.empty() || !run.sets.empty()))
        throw hf::InputError("run --resume: the directory, scene and --set come from the "
                             "checkpoint; --out and --set are not allowed");
      if (run.out.empty() && run.resume.empty()) {
        std::string base = run.scene.substr(run.scene.find_last_of('/') + 1);
        run.out = "runs/" + base.substr(0, base.find('.'));
      }
      const auto summary = hf::run_scene(run);
      fmt::print("{}: {} particles, {} steps in {:.3g} s ({:.3g} particle-steps/s, {} threads); "
                 "summary: {}/summary.json\n",
                 summary["scene"].get<std::string>(), summary["particles"].get<std::size_t>(),
                 summary["steps"].get<std::int64_t>(), summary["wall_seconds"].get<double>(),
                 summary["particle_steps_per_second"].get<double>(), summary["threads"].get<int>(),
                 run.resume.empty() ? run.out : run.resume);
    } else if (*series_cmd) {
      std::cout << hf::series_table(series_dir, series_names, series_every);
    } else if (*info_cmd) {
      const auto info = hf::scene_info(info_scene, info_sets);
      if (info_json)
        std::cout << info.dump(2) << "\n";
      else
        std::cout << hf::format_info(info);
    }
  } catch (const hf::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const hf::RunError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 4;
  }
  return 0;
}
