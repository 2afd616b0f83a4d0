// heapflow-ui [SCENE]: the SSH channel running in a window, steered live
// (ui/README in docs/ui.md). Without a display it says so and names the
// headless commands.
#include "App.hpp"
#include "GlWindow.hpp"
#include "app/DemoCommand.hpp"
#include "core/Error.hpp"

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <omp.h>

int main(int argc, char** argv) {
  CLI::App cli{"heapflow-ui: run a channel scene in a window and steer Q_in, W and the tilt live"};
  hf::ui::AppOptions o;
  std::string scene = "ssh_quick", script;
  std::vector<std::string> sets;
  std::int64_t frames = 0;
  int threads = 0;
  cli.add_option("scene", scene, "Scene file or name (default: ssh_quick)");
  cli.add_option("--set", sets, "Override a scene key, e.g. --set hopper.rate_per_mm=200");
  cli.add_option("--frames", frames, "Run N frames, then quit (with --screenshot: save the window)")
      ->check(CLI::PositiveNumber);
  cli.add_option("--screenshot", o.screenshot, "With --frames: the window as a PNG at the end");
  cli.add_option("--script", script, "Run the commands of FILE (docs/ui.md), then quit")
      ->check(CLI::ExistingFile);
  cli.add_option("--steps-per-frame", o.steps_per_frame, "Simulation steps per window frame")
      ->check(CLI::PositiveNumber);
  cli.add_option("--size", o.width, "Window width [px] (height 5/8 of it)")
      ->check(CLI::Range(800, 3840));
  cli.add_option("--threads", threads, "OpenMP threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  cli.add_flag("--update-baselines", o.update_baselines,
               "expect_image in a script writes the baseline instead of comparing");
  CLI11_PARSE(cli, argc, argv);
  if (!o.screenshot.empty() && frames == 0) {
    fmt::print(stderr, "heapflow-ui: --screenshot needs --frames N\n");
    return 2;
  }
  if (const std::string why = hf::ui::GlWindow::no_display_reason(); !why.empty()) {
    fmt::print(stderr,
               "heapflow-ui: {}; without a display use the headless commands: heapflow run, "
               "heapflow render, heapflow analyze, heapflow demo\n",
               why);
    return 2;
  }
  try {
    if (threads > 0) omp_set_num_threads(threads);
    o.scene = scene.ends_with(".toml") ? scene : hf::find_scene(scene);
    o.sets = sets;
    o.height = o.width * 5 / 8;
    if (frames > 0) {
      o.frames = frames;
      o.scripted = true;
    }
    if (!script.empty()) {
      o.script = hf::steer::read_script(script);
      o.script_file = script;
      o.scripted = true;
    }
    return hf::ui::run_app(o);
  } catch (const hf::InputError& e) { // the exit codes of heapflow's (README)
    fmt::print(stderr, "heapflow-ui: {}\n", e.what());
    return 2;
  } catch (const hf::RunError& e) {
    fmt::print(stderr, "heapflow-ui: {}\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    fmt::print(stderr, "heapflow-ui: {}\n", e.what());
    return 4;
  }
}
