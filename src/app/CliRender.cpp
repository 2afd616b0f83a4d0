// The commands that draw (render/, VTK): render, demo, sweep, reproduce and
// study; and the frame drawer of `run --render-every` (app/Cli.hpp).
#include "app/Cli.hpp"

#include "app/DemoCommand.hpp"
#include "app/RenderCommand.hpp"
#include "app/ReproduceCommand.hpp"
#include "app/StudyCommand.hpp"
#include "app/SweepCommand.hpp"
#include "core/Error.hpp"

#include <fmt/core.h>

#include <iostream>
#include <memory>

namespace hf {
namespace {

struct RenderCommandLine {
  RenderOptions options;
  std::string size;
};

// "WxH" into the options' width and height.
void read_size(RenderCommandLine& o) {
  if (o.size.empty()) return;
  const auto x = o.size.find('x');
  try {
    if (x == std::string::npos) throw std::invalid_argument("x");
    o.options.width = std::stoi(o.size.substr(0, x));
    o.options.height = std::stoi(o.size.substr(x + 1));
  } catch (const std::exception&) {
    throw InputError("render --size '" + o.size + "': expected WxH, e.g. 1280x720");
  }
}

void add_render_command(Cli& cli) {
  auto o = std::make_shared<RenderCommandLine>();
  RenderOptions& rend = o->options;
  auto* cmd = cli.app.add_subcommand(
      "render", "Draw a run directory without a display: snapshots, space-time diagram, plots, "
                "movie (PNG files in DIR/figures unless --out)");
  cmd->add_option("dir", rend.dir, "Run directory (with run.h5)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--frames", rend.frames, "Snapshots of: all, last (default) or frame N");
  cmd->add_option("--out", rend.out, "Figure directory (default DIR/figures)");
  cmd->add_option("--movie", rend.movie,
                  "Also write a movie of every frame: FILE.mp4 (ffmpeg), or .ogv; "
                  "without ffmpeg an .mp4 request writes .ogv");
  cmd->add_option("--view", rend.view, "side, perspective or both (default)");
  cmd->add_option("--field", rend.field,
                  "Colour by: speed (default), vx, vy, vz, radius, id, state");
  cmd->add_option("--color-map", rend.color_map, "viridis (default), coolwarm, grey, inferno");
  cmd->add_option("--range", rend.range, "Colour range LO:HI (default 0:max of the frame)");
  cmd->add_option("--size", o->size, "Image size WxH (default 1280x720)");
  cmd->add_option("--fps", rend.fps, "Movie frame rate (default 20)")
      ->check(CLI::Range(1.0, 240.0));
  cmd->add_flag("--quiet", rend.quiet, "No progress line");
  cli.handlers.emplace_back(cmd, [o] {
    read_size(*o);
    const auto r = render_run(o->options);
    for (const auto& f : r["files"])
      fmt::print("{}  {} bytes\n", f["path"].get<std::string>(), f["bytes"].get<std::size_t>());
    if (r.contains("movie"))
      fmt::print("movie: {} frames, {}\n", r["movie"]["frames"].get<int>(),
                 r["movie"]["encoder"].get<std::string>());
  });
}

void add_demo_command(Cli& cli) {
  struct Demo {
    DemoOptions options;
    bool no_movie = false;
  };
  auto o = std::make_shared<Demo>();
  auto* cmd = cli.app.add_subcommand(
      "demo", "Run ssh_quick end to end: simulate, analyse, render; write DIR/report.html");
  cmd->add_option("--out", o->options.out, "Output directory (default out)");
  cmd->add_option("--scene", o->options.scene, "Another scene instead of ssh_quick")
      ->check(CLI::ExistingFile);
  cmd->add_option("--threads", o->options.threads,
                  "OpenMP threads (default: the cores other processes leave idle, re-read "
                  "every second)")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("--no-movie", o->no_movie, "Skip the movie");
  cli.handlers.emplace_back(cmd, [&cli, o] {
    o->options.movie = !o->no_movie;
    o->options.command = cli.command_line;
    const auto d = run_demo(o->options);
    for (const auto& f : d["render"]["files"])
      fmt::print("{}  {} bytes\n", f["path"].get<std::string>(), f["bytes"].get<std::size_t>());
    const auto& g = d["analysis"].value("growth", nlohmann::json::object());
    fmt::print("growth fit: tau = {} s, A_inf = {} m^2, R^2 = {}\nreport: {}\n",
               g.value("tau_s", nlohmann::json()).dump(),
               g.value("a_inf_m2", nlohmann::json()).dump(), g.value("r2", nlohmann::json()).dump(),
               d["report"].get<std::string>());
  });
}

void add_sweep_command(Cli& cli) {
  auto sweep = std::make_shared<SweepOptions>();
  auto* cmd = cli.app.add_subcommand(
      "sweep", "Run a grid of scene-key values (docs/analysis.md); under mpirun -n N the runs are "
               "shared by the ranks and rank 0 writes sweep.csv, sweep.json and the figures");
  cmd->add_option("file", sweep->file, "Sweep file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", sweep->out, "Sweep directory (default: the file's sweep.out)");
  cmd->add_option("--threads", sweep->threads,
                  "OpenMP threads per rank (default: the cores other processes leave idle)")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("--quiet", sweep->quiet, "No per-run lines");
  cli.handlers.emplace_back(cmd, [sweep] {
    const auto j = run_sweep(*sweep);
    if (!j.empty()) std::cout << j["fits"].dump(2) << "\n";
    if (!j.empty() && j.value("failed_runs", 0) > 0) // exit 3, after the others finished
      throw RunError(fmt::format("sweep: {} of {} runs failed; their reasons are in {}/sweep.json",
                                 j["failed_runs"].get<int>(), j["runs"].size(),
                                 j["dir"].get<std::string>()));
  });
}

void add_reproduce_command(Cli& cli) {
  auto repro = std::make_shared<ReproduceOptions>();
  auto* cmd = cli.app.add_subcommand(
      "reproduce", "Run the paper's study (points over Q_in and W, each an ensemble of seeds, "
                   "side by side one thread each) and write the verdicts, the table of points, "
                   "Figs. 2b, 4a, 4b and 5 and DIR/report.html (--quick: ssh_quick variants, "
                   "about 20 minutes on 2 cores; full: the paper's channels, hours, across "
                   "sittings: run it again to go on)");
  cmd->add_flag("--quick", repro->quick, "Small, soft channels instead of the paper's");
  cmd->add_option("--out", repro->out, "Run folders and report.html (default reproduce)");
  cmd->add_option("--results", repro->results,
                  "Small results kept per run, figures and verdicts (default OUT/results); "
                  "a run with its analysis.json here is not run again");
  cmd->add_option("--doc", repro->doc, "Also write this Markdown page (docs/reproduction.md)");
  cmd->add_option("--jobs", repro->jobs, "Runs at a time (default: one per core)")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("--report-only", repro->only_report,
                "Run nothing: the verdicts and figures from the results folder");
  cli.handlers.emplace_back(cmd, [&cli, repro] {
    repro->command = cli.command_line;
    const auto j = run_reproduce(*repro);
    if (j.empty()) return;
    for (const auto& c : j["claims"])
      fmt::print("{}: {} ({})\n", c["claim"].get<std::string>(), c["verdict"].get<std::string>(),
                 c["measured"].get<std::string>());
    fmt::print("report: {}/report.html\n", repro->out);
  });
}

void add_study_command(Cli& cli) {
  auto study = std::make_shared<StudyOptions>();
  auto* cmd = cli.app.add_subcommand("study", "Studies that run many scenes");
  cmd->require_subcommand(1);
  auto* accuracy = cmd->add_subcommand(
      "accuracy", "What accuracy costs in time: t_c/dt, k_n softening and skin on the binary "
                  "collision, settle box and ssh_quick; writes docs/accuracy.md and its plot");
  accuracy->add_flag("--quick", study->quick, "Fewer settings and shorter runs (about 15 min)");
  accuracy->add_option("--out", study->out, "Run directory (default study_accuracy)");
  accuracy->add_option("--doc", study->doc, "The page to write (default docs/accuracy.md)");
  accuracy->add_option("--threads", study->threads, "OpenMP threads")->check(CLI::Range(1, 1024));
  cli.handlers.emplace_back(accuracy, [study] {
    study->command_line = "heapflow study accuracy";
    if (study->quick) study->command_line += " --quick";
    run_accuracy_study(*study);
    fmt::print("wrote {} and its plot\n", study->doc);
  });
}

} // namespace

void add_frame_drawer(Cli& cli) {
  cli.frame_drawer = snapshot_writer;
}

void add_render_commands(Cli& cli) {
  add_render_command(cli);
  add_demo_command(cli);
  add_sweep_command(cli);
  add_reproduce_command(cli);
  add_study_command(cli);
}

} // namespace hf
