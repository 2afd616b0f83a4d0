// The commands that need no drawing: run, analyze, info, series, recover;
// and the parse and dispatch shared by every command (app/Cli.hpp).
#include "app/Cli.hpp"

#include "app/Ensemble.hpp"
#include "app/RunAnalysis.hpp"
#include "app/SeriesCommand.hpp"
#include "app/Summary.hpp"
#include "core/Error.hpp"
#include "io/AtomicFile.hpp"
#include "io/RunReader.hpp"
#include "scene/Build.hpp"
#include "scene/ContactDoc.hpp"

#include <fmt/core.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

namespace hf {
namespace {

struct RunCommandLine {
  RunOptions run;
  double max_memory_gb = 0;
  bool quiet = false;
  int seeds = 0, jobs = 0;
};

void add_run_options(CLI::App* cmd, RunCommandLine& o) {
  cmd->add_option("scene", o.run.scene, "Scene file (TOML); not with --resume")
      ->check(CLI::ExistingFile);
  cmd->add_option("--resume", o.run.resume,
                  "Continue the run in DIR from DIR/checkpoint.bin (same scene and --set; "
                  "--steps gives a new total)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", o.run.out, "Output directory (default: runs/<scene name>)");
  cmd->add_option("--set", o.run.sets, "Override a scene key, e.g. --set contact.mu=0.3")
      ->type_name("KEY=VALUE");
  cmd->add_option("--threads", o.run.threads,
                  "OpenMP threads (default: the cores other processes leave idle, re-read "
                  "every second)")
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--max-memory", o.max_memory_gb,
                  "Refuse a scene whose grains would need more than this many GB (default: the "
                  "machine's memory; 600 bytes a grain)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--steps", o.run.steps, "Run this many steps instead of time.duration")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--quiet", o.quiet, "No progress line");
  cmd->add_option("--seeds", o.seeds,
                  "Run an ensemble: N seeds (scene.seed, scene.seed + 1, ...) into "
                  "OUT/seed_<s>/, one thread each, then write OUT/ensemble.json (mean and "
                  "standard error of each quantity over the seeds); finished seeds are kept")
      ->check(CLI::Range(2, 1000));
  cmd->add_option("--jobs", o.jobs, "With --seeds: runs at a time (default: one per core)")
      ->check(CLI::Range(1, 1024));
}

// The checks the options' own validators cannot make, then the run.
void run_command(const Cli& cli, RunCommandLine& o) {
  RunOptions& run = o.run;
  run.progress = !o.quiet;
  if (run.scene.empty() == run.resume.empty())
    throw InputError("run: give a scene file, or --resume DIR (not both)");
  if (!run.resume.empty() && (!run.out.empty() || !run.sets.empty()))
    throw InputError("run --resume: the directory, scene and --set come from the "
                     "checkpoint; --out and --set are not allowed");
  if (run.out.empty() && run.resume.empty()) {
    std::string base = run.scene.substr(run.scene.find_last_of('/') + 1);
    run.out = "runs/" + base.substr(0, base.find('.'));
  }
  if (o.seeds > 0) {
    if (!run.resume.empty() || run.render_every > 0 || run.threads > 0)
      throw InputError("run --seeds: not with --resume (run it again to resume every "
                       "seed), --render-every or --threads (each seed runs on one)");
    const auto j = run_ensemble({run.scene, run.out, run.sets, o.seeds, o.jobs, run.steps});
    fmt::print("ensemble: {} seeds; {}/ensemble.json\n", j["seeds"].size(), run.out);
    return;
  }
  if (o.jobs > 0) throw InputError("run --jobs: only with --seeds");
  if (o.max_memory_gb > 0) set_memory_limit(o.max_memory_gb * 1e9);
  const std::string dir = run.resume.empty() ? run.out : run.resume;
  if (run.render_every > 0)
    run.on_frame =
        cli.frame_drawer(dir, run.resume.empty() ? json_text(scene_info(run.scene, run.sets), -1)
                                                 : RunReader(run.resume).scene_resolved());
  const auto summary = run_scene(run);
  fmt::print("{}: {} particles, {} steps in {:.3g} s ({:.3g} particle-steps/s, {} threads); "
             "summary: {}/summary.json\n",
             summary["scene"].get<std::string>(), summary["particles"].get<std::size_t>(),
             summary["steps"].get<std::int64_t>(), summary["wall_seconds"].get<double>(),
             summary["particle_steps_per_second"].get<double>(), threads_used(summary), dir);
}

} // namespace

void add_run_command(Cli& cli) {
  auto* cmd = cli.app.add_subcommand(
      "run", "Run a scene; write DIR/summary.json, series.json, run.h5, run.xdmf, checkpoint.bin");
  auto o = std::make_shared<RunCommandLine>();
  add_run_options(cmd, *o);
  // Only where render/ is built: the option is not offered otherwise.
  if (cli.frame_drawer)
    cmd->add_option("--render-every", o->run.render_every,
                    "Draw every N-th frame written to run.h5 as DIR/frames/frame_NNNNNN.png "
                    "(side view; needs [output] frames_every_s)")
        ->check(CLI::PositiveNumber);
  cli.handlers.emplace_back(cmd, [&cli, o] { run_command(cli, *o); });
}

namespace {

// `heapflow models`: the contact models' tables, from their declarations.
void add_models_command(Cli& cli) {
  auto models_update = std::make_shared<std::string>();
  auto* models = cli.app.add_subcommand(
      "models", "Print the contact models and their scene keys (docs/scene-format.md's tables, "
                "from each model's declaration)");
  models
      ->add_option("--update", *models_update,
                   "Rewrite those tables in FILE (between its contact-models markers)")
      ->type_name("FILE")
      ->check(CLI::ExistingFile);
  cli.handlers.emplace_back(models, [models_update] {
    if (models_update->empty()) {
      std::cout << contact_tables_markdown() << "\nmaterial keys:\n" << material_keys_markdown();
      return;
    }
    std::ifstream in(*models_update);
    std::stringstream text;
    text << in.rdbuf();
    const std::string updated = with_contact_tables(text.str());
    write_file_atomically(*models_update, updated, "the contact tables");
  });
}

} // namespace

void add_inspect_commands(Cli& cli) {
  auto analyze_dir_name = std::make_shared<std::string>();
  auto* analyze = cli.app.add_subcommand(
      "analyze", "Fit the growth curve, average the steady state, read the wave speeds; write "
                 "DIR/analysis.json");
  analyze
      ->add_option("dir", *analyze_dir_name,
                   "Run directory (with run.h5), or an ensemble's (seed_* folders, from "
                   "run --seeds): then every seed is analysed and DIR/ensemble.json written")
      ->required()
      ->check(CLI::ExistingDirectory);
  cli.handlers.emplace_back(analyze, [analyze_dir_name] {
    const std::string& dir = *analyze_dir_name;
    if (is_ensemble_dir(dir))
      std::cout << analyze_ensemble(dir)["quantities"].dump(2) << "\n";
    else
      std::cout << json_text(analyze_dir(dir).json) << "\n";
  });

  struct Info {
    std::string scene;
    std::vector<std::string> sets;
    bool json = false;
  };
  auto info = std::make_shared<Info>();
  auto* info_cmd = cli.app.add_subcommand(
      "info", "Print what a scene resolves to (t_c, dt, damping, masses, passes) without running");
  info_cmd->add_option("scene", info->scene, "Scene file (TOML)")
      ->required()
      ->check(CLI::ExistingFile);
  info_cmd->add_option("--set", info->sets, "Override a scene key")->type_name("KEY=VALUE");
  info_cmd->add_flag("--json", info->json, "Print JSON");
  cli.handlers.emplace_back(info_cmd, [info] {
    const auto j = scene_info(info->scene, info->sets);
    std::cout << (info->json ? json_text(j) + "\n" : format_info(j));
  });

  struct Series {
    std::string dir;
    std::vector<std::string> names;
    int every = 1;
  };
  auto series = std::make_shared<Series>();
  auto* series_cmd = cli.app.add_subcommand(
      "series", "Print recorded series of a run directory as a table (from DIR/series.json)");
  series_cmd->add_option("dir", series->dir, "Run directory")->required();
  series_cmd->add_option("names", series->names, "Series names, e.g. heap_area_m2 phi_deg")
      ->required();
  series_cmd->add_option("--every", series->every, "Print every K-th sample (and the last)")
      ->check(CLI::PositiveNumber);
  cli.handlers.emplace_back(series_cmd, [series] {
    std::cout << series_table(series->dir, series->names, series->every);
  });

  auto recover_dir = std::make_shared<std::string>();
  auto* recover = cli.app.add_subcommand(
      "recover", "After a killed run: undo the flush it left unfinished in DIR/run.h5 and make "
                 "run.xdmf and fields.xdmf again from it, so that any HDF5 or XDMF reader opens "
                 "them as of the last flush (heapflow's own commands undo the flush first)");
  recover->add_option("dir", *recover_dir, "Run directory")
      ->required()
      ->check(CLI::ExistingDirectory);
  cli.handlers.emplace_back(recover,
                            [recover_dir] { fmt::print("{}\n", recover_run_file(*recover_dir)); });
  add_models_command(cli);
}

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

int run_cli(Cli& cli, int argc, char** argv) {
  cli.app.require_subcommand(1);
  CLI11_PARSE(cli.app, argc, argv);
  cli.command_line = command_line(argc, argv);
  try {
    for (auto& [cmd, handler] : cli.handlers)
      if (*cmd) handler();
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const RunError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 4;
  }
  return 0;
}

} // namespace hf
