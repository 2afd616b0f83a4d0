// heapflow: the command line (README.md lists the commands).
#include "app/DemoCommand.hpp"
#include "app/Ensemble.hpp"
#include "app/RenderCommand.hpp"
#include "app/ReproduceCommand.hpp"
#include "app/RunAnalysis.hpp"
#include "app/RunCommand.hpp"
#include "app/SeriesCommand.hpp"
#include "app/StudyCommand.hpp"
#include "app/Summary.hpp"
#include "app/SweepCommand.hpp"
#include "core/Error.hpp"
#include "io/RunReader.hpp"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <cstdio>
#include <iostream>
#include <string>

namespace {
// The command as typed, for the reports: "heapflow" and the arguments, each
// in single quotes when the shell would split or expand it.
std::string command_line(int argc, char** argv) {
  std::string out = "heapflow";
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    const bool plain =
        !a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMN"
                                          "OPQRSTUVWXYZ0123456789-_=./,:+@%") == std::string::npos;
    std::string quoted = "'";
    for (char c : a)
      quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    out += " " + (plain ? a : quoted + "'");
  }
  return out;
}
} // namespace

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
  run_cmd
      ->add_option(
          "--threads", run.threads,
          "OpenMP threads (default: the cores other processes leave idle, re-read every second)")
      ->check(CLI::Range(1, 1024));
  double max_memory_gb = 0;
  run_cmd
      ->add_option("--max-memory", max_memory_gb,
                   "Refuse a scene whose grains would need more than this many GB (default: the "
                   "machine's memory; 600 bytes a grain)")
      ->check(CLI::PositiveNumber);
  run_cmd->add_option("--steps", run.steps, "Run this many steps instead of time.duration")
      ->check(CLI::PositiveNumber);
  bool quiet = false;
  run_cmd->add_flag("--quiet", quiet, "No progress line");
  int seeds = 0, jobs = 0;
  run_cmd
      ->add_option("--seeds", seeds,
                   "Run an ensemble: N seeds (scene.seed, scene.seed + 1, ...) into "
                   "OUT/seed_<s>/, one thread each, then write OUT/ensemble.json (mean and "
                   "standard error of each quantity over the seeds); finished seeds are kept")
      ->check(CLI::Range(2, 1000));
  run_cmd->add_option("--jobs", jobs, "With --seeds: runs at a time (default: one per core)")
      ->check(CLI::Range(1, 1024));
  run_cmd
      ->add_option("--render-every", run.render_every,
                   "Draw every N-th frame written to run.h5 as DIR/frames/frame_NNNNNN.png "
                   "(side view; needs [output] frames_every_s)")
      ->check(CLI::PositiveNumber);

  hf::RenderOptions rend;
  std::string size;
  auto* render_cmd = app.add_subcommand(
      "render", "Draw a run directory without a display: snapshots, space-time diagram, plots, "
                "movie (PNG files in DIR/figures unless --out)");
  render_cmd->add_option("dir", rend.dir, "Run directory (with run.h5)")
      ->required()
      ->check(CLI::ExistingDirectory);
  render_cmd->add_option("--frames", rend.frames, "Snapshots of: all, last (default) or frame N");
  render_cmd->add_option("--out", rend.out, "Figure directory (default DIR/figures)");
  render_cmd->add_option("--movie", rend.movie,
                         "Also write a movie of every frame: FILE.mp4 (ffmpeg), or .ogv; "
                         "without ffmpeg an .mp4 request writes .ogv");
  render_cmd->add_option("--view", rend.view, "side, perspective or both (default)");
  render_cmd->add_option("--field", rend.field,
                         "Colour by: speed (default), vx, vy, vz, radius, id, state");
  render_cmd->add_option("--color-map", rend.color_map,
                         "viridis (default), coolwarm, grey, inferno");
  render_cmd->add_option("--range", rend.range, "Colour range LO:HI (default 0:max of the frame)");
  render_cmd->add_option("--size", size, "Image size WxH (default 1280x720)");
  render_cmd->add_option("--fps", rend.fps, "Movie frame rate (default 20)")
      ->check(CLI::Range(1.0, 240.0));
  render_cmd->add_flag("--quiet", rend.quiet, "No progress line");

  hf::DemoOptions demo;
  bool demo_no_movie = false;
  auto* demo_cmd = app.add_subcommand(
      "demo", "Run ssh_quick end to end: simulate, analyse, render; write DIR/report.html");
  demo_cmd->add_option("--out", demo.out, "Output directory (default out)");
  demo_cmd->add_option("--scene", demo.scene, "Another scene instead of ssh_quick")
      ->check(CLI::ExistingFile);
  demo_cmd
      ->add_option(
          "--threads", demo.threads,
          "OpenMP threads (default: the cores other processes leave idle, re-read every second)")
      ->check(CLI::Range(1, 1024));
  demo_cmd->add_flag("--no-movie", demo_no_movie, "Skip the movie");

  hf::SweepOptions sweep;
  auto* sweep_cmd = app.add_subcommand(
      "sweep", "Run a grid of scene-key values (docs/analysis.md); under mpirun -n N the runs are "
               "shared by the ranks and rank 0 writes sweep.csv, sweep.json and the figures");
  sweep_cmd->add_option("file", sweep.file, "Sweep file (TOML)")
      ->required()
      ->check(CLI::ExistingFile);
  sweep_cmd->add_option("--out", sweep.out, "Sweep directory (default: the file's sweep.out)");
  sweep_cmd
      ->add_option("--threads", sweep.threads,
                   "OpenMP threads per rank (default: the cores other processes leave idle)")
      ->check(CLI::Range(1, 1024));
  sweep_cmd->add_flag("--quiet", sweep.quiet, "No per-run lines");

  hf::ReproduceOptions repro;
  auto* repro_cmd = app.add_subcommand(
      "reproduce", "Run the paper's study (points over Q_in and W, each an ensemble of seeds, "
                   "side by side one thread each) and write the verdicts, the table of points, "
                   "Figs. 2b, 4a, 4b and 5 and DIR/report.html (--quick: ssh_quick variants, "
                   "about 20 minutes on 2 cores; full: the paper's channels, hours, across "
                   "sittings: run it again to go on)");
  repro_cmd->add_flag("--quick", repro.quick, "Small, soft channels instead of the paper's");
  repro_cmd->add_option("--out", repro.out, "Run folders and report.html (default reproduce)");
  repro_cmd->add_option("--results", repro.results,
                        "Small results kept per run, figures and verdicts (default OUT/results); "
                        "a run with its analysis.json here is not run again");
  repro_cmd->add_option("--doc", repro.doc, "Also write this Markdown page (docs/reproduction.md)");
  repro_cmd->add_option("--jobs", repro.jobs, "Runs at a time (default: one per core)")
      ->check(CLI::Range(1, 1024));
  repro_cmd->add_flag("--report-only", repro.only_report,
                      "Run nothing: the verdicts and figures from the results folder");

  hf::StudyOptions study;
  auto* study_cmd = app.add_subcommand("study", "Studies that run many scenes");
  study_cmd->require_subcommand(1);
  auto* accuracy_cmd = study_cmd->add_subcommand(
      "accuracy", "What accuracy costs in time: t_c/dt, k_n softening and skin on the binary "
                  "collision, settle box and ssh_quick; writes docs/accuracy.md and its plot");
  accuracy_cmd->add_flag("--quick", study.quick, "Fewer settings and shorter runs (about 15 min)");
  accuracy_cmd->add_option("--out", study.out, "Run directory (default study_accuracy)");
  accuracy_cmd->add_option("--doc", study.doc, "The page to write (default docs/accuracy.md)");
  accuracy_cmd->add_option("--threads", study.threads, "OpenMP threads")
      ->check(CLI::Range(1, 1024));

  std::string analyze_dir;
  auto* analyze_cmd = app.add_subcommand(
      "analyze", "Fit the growth curve, average the steady state, read the wave speeds; write "
                 "DIR/analysis.json");
  analyze_cmd
      ->add_option("dir", analyze_dir,
                   "Run directory (with run.h5), or an ensemble's (seed_* folders, from "
                   "run --seeds): then every seed is analysed and DIR/ensemble.json written")
      ->required()
      ->check(CLI::ExistingDirectory);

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

  std::string recover_dir;
  auto* recover_cmd = app.add_subcommand(
      "recover", "After a killed run: undo the flush it left unfinished in DIR/run.h5 and make "
                 "run.xdmf and fields.xdmf again from it, so that any HDF5 or XDMF reader opens "
                 "them as of the last flush (heapflow's own commands undo the flush first)");
  recover_cmd->add_option("dir", recover_dir, "Run directory")
      ->required()
      ->check(CLI::ExistingDirectory);

  CLI11_PARSE(app, argc, argv);
  demo.command = repro.command = command_line(argc, argv);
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
      if (seeds > 0) {
        if (!run.resume.empty() || run.render_every > 0 || run.threads > 0)
          throw hf::InputError("run --seeds: not with --resume (run it again to resume every "
                               "seed), --render-every or --threads (each seed runs on one)");
        hf::EnsembleOptions e{run.scene, run.out, run.sets, seeds, jobs, run.steps};
        const auto j = hf::run_ensemble(e);
        fmt::print("ensemble: {} seeds; {}/ensemble.json\n", j["seeds"].size(), run.out);
        return 0;
      }
      if (jobs > 0) throw hf::InputError("run --jobs: only with --seeds");
      if (max_memory_gb > 0) hf::set_memory_limit(max_memory_gb * 1e9);
      if (run.render_every > 0)
        run.on_frame = hf::snapshot_writer(
            run.resume.empty() ? run.out : run.resume,
            run.resume.empty() ? hf::json_text(hf::scene_info(run.scene, run.sets), -1)
                               : hf::RunReader(run.resume).scene_resolved());
      const auto summary = hf::run_scene(run);
      fmt::print("{}: {} particles, {} steps in {:.3g} s ({:.3g} particle-steps/s, {} threads); "
                 "summary: {}/summary.json\n",
                 summary["scene"].get<std::string>(), summary["particles"].get<std::size_t>(),
                 summary["steps"].get<std::int64_t>(), summary["wall_seconds"].get<double>(),
                 summary["particle_steps_per_second"].get<double>(), hf::threads_used(summary),
                 run.resume.empty() ? run.out : run.resume);
    } else if (*render_cmd) {
      if (!size.empty()) {
        const auto x = size.find('x');
        try {
          if (x == std::string::npos) throw std::invalid_argument("x");
          rend.width = std::stoi(size.substr(0, x));
          rend.height = std::stoi(size.substr(x + 1));
        } catch (const std::exception&) {
          throw hf::InputError("render --size '" + size + "': expected WxH, e.g. 1280x720");
        }
      }
      const auto r = hf::render_run(rend);
      for (const auto& f : r["files"])
        fmt::print("{}  {} bytes\n", f["path"].get<std::string>(), f["bytes"].get<std::size_t>());
      if (r.contains("movie"))
        fmt::print("movie: {} frames, {}\n", r["movie"]["frames"].get<int>(),
                   r["movie"]["encoder"].get<std::string>());
    } else if (*demo_cmd) {
      demo.movie = !demo_no_movie;
      const auto d = hf::run_demo(demo);
      for (const auto& f : d["render"]["files"])
        fmt::print("{}  {} bytes\n", f["path"].get<std::string>(), f["bytes"].get<std::size_t>());
      const auto& g = d["analysis"].value("growth", nlohmann::json::object());
      fmt::print("growth fit: tau = {} s, A_inf = {} m^2, R^2 = {}\nreport: {}\n",
                 g.value("tau_s", nlohmann::json()).dump(),
                 g.value("a_inf_m2", nlohmann::json()).dump(),
                 g.value("r2", nlohmann::json()).dump(), d["report"].get<std::string>());
    } else if (*sweep_cmd) {
      const auto j = hf::run_sweep(sweep);
      if (!j.empty()) std::cout << j["fits"].dump(2) << "\n";
      if (!j.empty() && j.value("failed_runs", 0) > 0) // exit 3, after the others finished
        throw hf::RunError(fmt::format(
            "sweep: {} of {} runs failed; their reasons are in {}/sweep.json",
            j["failed_runs"].get<int>(), j["runs"].size(), j["dir"].get<std::string>()));
    } else if (*repro_cmd) {
      const auto j = hf::run_reproduce(repro);
      if (!j.empty()) {
        for (const auto& c : j["claims"])
          fmt::print("{}: {} ({})\n", c["claim"].get<std::string>(),
                     c["verdict"].get<std::string>(), c["measured"].get<std::string>());
        fmt::print("report: {}/report.html\n", repro.out);
      }
    } else if (*accuracy_cmd) {
      study.command_line = "heapflow study accuracy";
      if (study.quick) study.command_line += " --quick";
      hf::run_accuracy_study(study);
      fmt::print("wrote {} and its plot\n", study.doc);
    } else if (*analyze_cmd) {
      if (hf::is_ensemble_dir(analyze_dir)) {
        std::cout << hf::analyze_ensemble(analyze_dir)["quantities"].dump(2) << "\n";
      } else {
        const auto a = hf::analyze_dir(analyze_dir);
        std::cout << hf::json_text(a.json) << "\n";
      }
    } else if (*series_cmd) {
      std::cout << hf::series_table(series_dir, series_names, series_every);
    } else if (*recover_cmd) {
      fmt::print("{}\n", hf::recover_run_file(recover_dir));
    } else if (*info_cmd) {
      const auto info = hf::scene_info(info_scene, info_sets);
      if (info_json)
        std::cout << hf::json_text(info) << "\n";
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
