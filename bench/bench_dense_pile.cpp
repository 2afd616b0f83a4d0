// The step on the hard case's dense pile (tests/scenes/hard/dense_pile.toml:
// 10,000 grains at rest, hooke + linear_history + constant-torque rolling
// resistance, dt = t_c/50), the pile the HardCase.DensePileAtRest tests keep
// at rest for 2e5 steps. Prints the time per particle-step on 2 threads (--threads),
// its split over the parts of the step, and the pairs and contacts per grain
// (the skin sets how many of the pairs are apart).
//
// The pile is poured first (as DensePile.Settles: until its kinetic energy is
// below 1e-9 J, at most 1.5e5 steps), or read from --state if that file exists
// (it is written there after a pour).
//
// Usage: bench_dense_pile [--steps N] [--state FILE] [--set key=value]...
#include "scene/Build.hpp"
#include "scene/SceneSpec.hpp"

#include "PairStats.hpp"

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <omp.h>

#include <chrono>
#include <filesystem>
#include <fstream>

using namespace hf;

int main(int argc, char** argv) {
  CLI::App app{"The step on the dense pile of the HardCase.DensePileAtRest tests"};
  std::int64_t steps = 20000;
  std::string state = "/tmp/hf_bench_dense_pile.state";
  std::vector<std::string> overrides;
  int threads = 2;
  app.add_option("--steps", steps, "Timed steps on the settled pile")->check(CLI::PositiveNumber);
  app.add_option("--state", state,
                 "The settled pile: read if it exists, else written after a pour");
  app.add_option("--threads", threads, "OpenMP threads")->check(CLI::PositiveNumber);
  app.add_option("--set", overrides, "Scene override key=value (as heapflow run --set)");
  CLI11_PARSE(app, argc, argv);

  const std::string scene = std::string(HEAPFLOW_SOURCE_DIR) + "/tests/scenes/hard/dense_pile.toml";
  BuiltScene b = build(load_scene(scene, overrides));
  Simulation& sim = *b.sim;
  omp_set_num_threads(threads);
  if (std::filesystem::exists(state)) {
    std::ifstream in(state, std::ios::binary);
    sim.read_state(in);
    fmt::print("read the settled pile from {} (step {})\n", state, sim.step_count());
  } else {
    double ke = kinetic_energy(sim.particles());
    while (sim.step_count() < 150000 && (sim.step_count() < 20000 || ke >= 1e-9)) {
      sim.step(5000);
      ke = kinetic_energy(sim.particles());
    }
    fmt::print("poured the pile: {} steps, kinetic energy {:.3e} J\n", sim.step_count(), ke);
    std::ofstream out(state, std::ios::binary);
    sim.write_state(out);
  }
  const double n = static_cast<double>(sim.particles().size());
  fmt::print("{} grains, skin {:.3g} m: {:.2f} pairs and {:.2f} contacts per grain (half list)\n",
             sim.particles().size(), sim.skin(), static_cast<double>(sim.pairs().pairs()) / n,
             static_cast<double>(bench::touching_pairs(sim)) / n);

  sim.step(1000); // warm-up
  const auto t0 = std::chrono::steady_clock::now();
  sim.step(steps);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double per = 1e9 / (n * static_cast<double>(steps));
  fmt::print("RESULT dense_pile {} threads: {:.1f} ns per particle-step ({:.1f} s for 2e5 steps)\n",
             threads, wall * per, wall * 2e5 / static_cast<double>(steps));

  sim.set_profiling(true);
  sim.step(steps / 4);
  const StepProfile& p = sim.profile();
  const double pp = 1e9 / (n * static_cast<double>(p.steps));
  for (const auto& [name, sec] :
       {std::pair<const char*, double>{"pair contacts (contact law)", p.pair_forces},
        {"reduction + wall contacts", p.reduce_walls},
        {"integration + displacement check", p.integrate},
        {"neighbour rebuild", p.neighbor}})
    fmt::print("PROFILE {:<34} {:>7.1f} ns\n", name, sec * pp);
  fmt::print("kinetic energy after: {:.3e} J\n", kinetic_energy(sim.particles()));
  return 0;
}
