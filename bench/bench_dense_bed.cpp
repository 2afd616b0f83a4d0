// Dense-bed throughput: a settled bed of 20,000 polydisperse grains
// (scenes/bench_bed.toml: hooke + linear_history, mu = 0.5, dt = t_c/50),
// timed on 1 and 2 threads; then the time per particle-step for beds of
// 1e3, 1e4, 1e5 and 1e6 grains (cut from, or tiled side by side from, the
// settled bed), which should stay flat if the step is O(N).
//
// The bed is poured at k_n = 1e3 N/m until its kinetic energy is below 1e-8 J
// and then relaxed at the benchmark law (as ../shared/peers/bench/in.settle.lmp).
//
// Usage: bench_dense_bed [--steps N] [--settle-steps N] [--scaling-only] [--mixed]
// --mixed times each size of the scaling table also with the pair law in
// float ([numerics] precision = "mixed"), on the same settled bed.
#include "contact/Registry.hpp"
#include "contact/Restitution.hpp"
#include "scene/Build.hpp"

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <optional>
#include <string>

using namespace hf;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A fresh simulation of `store` (at rest) with the scene's law and box walls
// stretched to `length_x`; `tangential` replaces the scene's tangential law,
// and side_walls = false keeps the floor only (the effect-selection table).
std::unique_ptr<Simulation> with_law(const SceneSpec& spec, const DerivedQuantities& d,
                                     const ParticleStore& store, double length_x,
                                     std::optional<std::string> tangential = std::nullopt,
                                     bool side_walls = true, bool mixed = false) {
  SimulationSetup setup;
  // Positions, velocities, radii and masses carry over (contact history does not).
  for (std::size_t i = 0; i < store.size(); ++i) {
    ParticleInit p;
    p.position = Vec3(store.x[i], store.y[i], store.z[i]);
    p.velocity = Vec3(store.vx[i], store.vy[i], store.vz[i]);
    p.angular_velocity = Vec3(store.wx[i], store.wy[i], store.wz[i]);
    p.radius = store.radius[i];
    p.density = spec.materials[0].density;
    setup.particles.add(p);
  }
  for (const auto& w : spec.walls)
    if (side_walls || w.name == "floor") setup.walls.push_back(w);
  for (auto& w : setup.walls)
    if (w.name == "x_high") w.point.x() = length_x;
  setup.gravity = spec.gravity;
  setup.dt = d.dt;
  setup.skin = d.skin;
  setup.sort_every = spec.sort_every;
  ContactChoice choice = spec.contact.choice;
  if (tangential) choice.tangential = *tangential;
  choice.mixed_precision = mixed;
  setup.contact = make_contact_pass(choice, spec.contact.inputs, false, !setup.walls.empty());
  return std::make_unique<Simulation>(std::move(setup));
}

double time_steps(Simulation& sim, std::int64_t steps, int threads, bool profile = false) {
  omp_set_num_threads(threads);
  sim.step(200); // warm-up: caches, history
  sim.set_profiling(profile);
  const auto t0 = std::chrono::steady_clock::now();
  sim.step(steps);
  return seconds_since(t0);
}

// Keeps the grains with x below `cut`, or copies the bed `tiles` times along x.
ParticleStore reshape(const ParticleStore& bed, double box_x, double cut, int tiles) {
  ParticleStore out;
  for (int t = 0; t < tiles; ++t)
    for (std::size_t i = 0; i < bed.size(); ++i) {
      if (bed.x[i] > cut) continue;
      ParticleInit p;
      p.position = Vec3(bed.x[i] + t * box_x, bed.y[i], bed.z[i]);
      p.radius = bed.radius[i];
      p.density = bed.mass[i] / (4.0 / 3.0 * M_PI * std::pow(bed.radius[i], 3));
      out.add(p);
    }
  return out;
}

} // namespace

// Time per particle-step on 2 threads for beds cut from, or tiled along x
// from, the settled 40 mm bed: about 1e3, 1e4, 1e5 and 1e6 grains. Each
// size runs steps x 2e4 / N steps (200 at least), so every size does about
// the same work.
void print_scaling(const SceneSpec& spec, const DerivedQuantities& derived,
                   const ParticleStore& bed, std::int64_t steps, bool with_mixed) {
  fmt::print("\nscaling (2 threads): time per particle-step\n");
  fmt::print("{:>10} {:>7} {:>10} {:>16} {:>9} {:>9} {:>9} {:>9}\n", "grains", "law", "steps",
             "ns/particle-step", "pairs", "walls", "verlet", "rebuilds");
  struct Size {
    double cut;
    int tiles;
  };
  for (const Size sz : {Size{0.002, 1}, Size{0.02, 1}, Size{0.04, 5}, Size{0.04, 50}}) {
    ParticleStore shaped = reshape(bed, 0.04, sz.cut, sz.tiles);
    for (const bool mixed : {false, true}) {
      if (mixed && !with_mixed) continue;
      auto run = with_law(spec, derived, shaped, sz.tiles > 1 ? 0.04 * sz.tiles : 0.04,
                          std::nullopt, true, mixed);
      const std::size_t m = run->particles().size();
      const std::int64_t k =
          std::max<std::int64_t>(200, steps * 20000 / static_cast<std::int64_t>(m));
      const double wall = time_steps(*run, k, 2, true);
      // Where the time goes, in ns per particle-step: the pair forces, the
      // reduction with the wall contacts, the integration, and the rebuilds
      // (grid, sort, lists, history) with their count.
      const StepProfile& p = run->profile();
      const double per = 1e9 / (static_cast<double>(m) * static_cast<double>(k));
      fmt::print("{:>10} {:>7} {:>10} {:>16.1f} {:>9.1f} {:>9.1f} {:>9.1f} {:>5.1f} ({})\n", m,
                 mixed ? "mixed" : "double", k, wall * per, p.pair_forces * per,
                 p.reduce_walls * per, p.integrate * per, p.neighbor * per, p.rebuilds);
    }
  }
}

int main(int argc, char** argv) {
  CLI::App app{"Dense-bed throughput on 1 and 2 threads, and the cost per grain from 1e3 to 1e6 "
               "grains (a settled bed of scenes/bench_bed.toml)"};
  std::int64_t steps = 5000, settle_steps = 200000;
  bool scaling_only = false, with_mixed = false;
  app.add_option("--steps", steps,
                 "Timed steps on the 20,000-grain bed (the scaling table runs "
                 "steps x 2e4 / N at N grains, 200 at least)")
      ->check(CLI::PositiveNumber);
  app.add_option("--settle-steps", settle_steps, "At most this many steps to pour the bed")
      ->check(CLI::PositiveNumber);
  app.add_flag("--scaling-only", scaling_only, "Settle, then print the scaling table alone");
  app.add_flag("--mixed", with_mixed,
               "Time each size of the scaling table also with [numerics] precision = \"mixed\"");
  CLI11_PARSE(app, argc, argv);
  const std::string scene = std::string(HEAPFLOW_SOURCE_DIR) + "/scenes/bench_bed.toml";
  const SceneSpec spec = load_scene(scene);
  const BuiltScene bench = build(spec);

  // As the peers' in.settle.lmp: pour with contacts 10x softer (t_c 3x
  // longer) until the kinetic energy is below 1e-8 J, then switch to the
  // benchmark law, keeping the velocities, and let it relax; not timed.
  fmt::print("settling {} grains (k_n = 1e3 N/m until KE < 1e-8 J, at most {} steps) ...\n",
             bench.derived.particles, settle_steps);
  omp_set_num_threads(omp_get_num_procs());
  const auto t_settle = std::chrono::steady_clock::now();
  const SceneSpec soft = load_scene(scene, {"contact.k_n=1000"});
  BuiltScene pour = build(soft);
  auto kinetic = [](const ParticleStore& b) {
    double ke = 0;
    for (std::size_t i = 0; i < b.size(); ++i)
      ke += 0.5 * b.mass[i] * (b.vx[i] * b.vx[i] + b.vy[i] * b.vy[i] + b.vz[i] * b.vz[i]);
    return ke;
  };
  pour.sim->step(20000);
  for (std::int64_t done = 20000; done < settle_steps && kinetic(pour.sim->particles()) >= 1e-8;
       done += 4000)
    pour.sim->step(4000);
  fmt::print("poured: {} steps, kinetic energy {:.3g} J\n", pour.sim->step_count(),
             kinetic(pour.sim->particles()));
  std::unique_ptr<Simulation> stage = std::move(pour.sim);
  auto sim = with_law(spec, bench.derived, stage->particles(), 0.04);
  // Relax to the stiffer contacts' overlaps: the switch releases the soft
  // overlaps and drops the tangential springs, so the bed re-settles.
  for (int k = 0; k < 25 && (k < 3 || kinetic(sim->particles()) >= 1e-8); ++k)
    sim->step(4000);
  fmt::print("relaxed at k_n = 1e4: {} steps, kinetic energy {:.3g} J\n", sim->step_count(),
             kinetic(sim->particles()));
  double vmax = 0, top = 0;
  {
    const ParticleStore& bed = sim->particles();
    for (std::size_t i = 0; i < bed.size(); ++i) {
      vmax = std::max(
          vmax, std::sqrt(bed.vx[i] * bed.vx[i] + bed.vy[i] * bed.vy[i] + bed.vz[i] * bed.vz[i]));
      top = std::max(top, bed.z[i]);
    }
  }
  fmt::print("settled in {:.1f} s: bed top {:.1f} mm, largest speed {:.3g} m/s\n\n",
             seconds_since(t_settle), top * 1e3, vmax);

  if (scaling_only) {
    print_scaling(spec, bench.derived, sim->particles(), steps, with_mixed);
    return 0;
  }
  const std::size_t n = sim->particles().size();
  std::size_t contacts = 0;
  {
    const ParticleStore& s = sim->particles();
    const PairList& pl = sim->pairs();
    for (std::size_t i = 0; i < s.size(); ++i)
      for (std::uint32_t k = pl.row_start[i]; k < pl.row_start[i + 1]; ++k) {
        const std::uint32_t j = pl.partner[k];
        const double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j], dz = s.z[i] - s.z[j];
        contacts += std::sqrt(dx * dx + dy * dy + dz * dz) < s.radius[i] + s.radius[j];
      }
  }
  fmt::print("dense bed: {} grains, {:.2f} pair contacts per grain, dt = {:.4g} s = t_c/{:.0f}, "
             "memory {:.0f} bytes/grain\n",
             n, static_cast<double>(contacts) / n, bench.derived.dt,
             bench.derived.t_c / bench.derived.dt, static_cast<double>(sim->memory_bytes()) / n);
  fmt::print("{:>8} {:>10} {:>10} {:>22}\n", "threads", "steps", "wall s", "particle-steps/s");
  for (int threads : {1, 2}) {
    auto run = with_law(spec, bench.derived, sim->particles(), 0.04);
    const double wall = time_steps(*run, steps, threads);
    fmt::print("{:>8} {:>10} {:>10.2f} {:>22.3e}\n", threads, steps, wall, n * steps / wall);
  }

  // Where a step's time goes (Simulation's step profile, 2 threads).
  {
    auto run = with_law(spec, bench.derived, sim->particles(), 0.04);
    omp_set_num_threads(2);
    run->step(200);
    run->set_profiling(true);
    const auto t0 = std::chrono::steady_clock::now();
    run->step(steps);
    const double wall = seconds_since(t0);
    const StepProfile& p = run->profile();
    const double per = 1e9 / (static_cast<double>(n) * static_cast<double>(steps));
    fmt::print("\nprofile (2 threads, {} steps, {} rebuilds): ns/particle-step and share\n", steps,
               p.rebuilds);
    const double neighbor = p.neighbor - p.sort;
    for (const auto& [name, sec] :
         {std::pair<const char*, double>{"pair forces (contact law)", p.pair_forces},
          {"reduction + wall contacts", p.reduce_walls},
          {"integration (velocity Verlet)", p.integrate},
          {"neighbour rebuild (grid + list + history)", neighbor},
          {"spatial sort", p.sort},
          {"boundaries", p.boundaries}})
      fmt::print("{:>44} {:>10.1f} {:>6.1f} %\n", name, sec * per, 100 * sec / wall);
    fmt::print("{:>44} {:>10.1f}\n", "total (wall clock)", wall * per);
  }

  // Effect selection: the same packing with only the effects named. Over
  // the short timed run the bed without side walls hardly moves.
  fmt::print("\neffect selection (2 threads, {} steps): time per particle-step\n", steps);
  fmt::print("{:>44} {:>16}\n", "effects", "ns/particle-step");
  struct Effects {
    const char* name;
    std::string tangential;
    bool side_walls;
  };
  for (const Effects& e : {Effects{"(a) normal force only (+ floor)", "none", false},
                           Effects{"(b) + linear_nohistory", "linear_nohistory", false},
                           Effects{"(c) + linear_history instead", "linear_history", false},
                           Effects{"(d) (c) + four side walls", "linear_history", true}}) {
    auto run = with_law(spec, bench.derived, sim->particles(), 0.04, e.tangential, e.side_walls);
    const double wall = time_steps(*run, steps, 2);
    fmt::print("{:>44} {:>16.1f}\n", e.name, wall / (static_cast<double>(n) * steps) * 1e9);
  }

  print_scaling(spec, bench.derived, sim->particles(), steps, with_mixed);
  return 0;
}
