// heapflow's versions of the peers' throughput scenes (../shared/peers,
// RESULTS.md sections 2/3), read from the same data files the LAMMPS and
// LIGGGHTS runs read (bench/peers makes them):
//   bed:     bed.data, walls x = 0 | 0.04 m, y = 0 | 0.02 m and a floor z = 0;
//   incline: incline_flow.data, periodic in x and y over a floor, type 2 frozen,
//            gravity 9.81 m/s^2 tilted 26 degrees (in.incline.lmp).
// Contacts as in.bed.lmp (gran/hooke/history 1e4 NULL 69219.84 NULL 0.5 1):
// F_n = k_n delta - gamma_n m* v_n, k_n = 1e4 N/m, gamma_n = 69219.84 1/s,
// k_t = 2/7 k_n, gamma_t = gamma_n / 2, mu = 0.5, Cundall-Strack history.
// dt = 5e-7 s, skin 0.15 mm, displacement check every step; 1000 untimed
// warm-up steps, then the timed steps (the peers' "Loop time").
//
// Prints one "RESULT" line per run for bench/peers, the step profile, the
// memory per grain, and the kinetic energy (and mean vx of the flow) after the
// run, to compare with the peers' thermo output.
//
// Usage: bench_peer_scenes --data DIR [--scene bed|incline|both|none] [--steps N]
//                          [--warmup N] [--threads 1,2] [--profile] [--scaling]
//                          [--label NAME] [--precision double|mixed]
// --scaling times the bed cut to about 1e3 and 1e4 grains and tiled along x to
// about 1e5 and 1e6 (2 threads), printing one "SCALING" line per size.
#include "PairStats.hpp"
#include "contact/Registry.hpp"
#include "sim/Simulation.hpp"

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using namespace hf;

namespace {

struct Grain {
  int type = 1;
  double diameter = 0, density = 0; // [m], [kg/m^3]
  Vec3 x{0, 0, 0}, v{0, 0, 0}, w{0, 0, 0};
};

// The 7-column LAMMPS "sphere" data file (id type diameter density x y z) and
// its optional Velocities section (id vx vy vz wx wy wz), ordered by id.
std::vector<Grain> read_data(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open (run bench/peers to make it)");
  std::vector<Grain> grains;
  std::string line, section;
  std::size_t count = 0;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    std::string first;
    if (!(words >> first)) continue;
    if (first == "Atoms" || first == "Velocities") {
      section = first;
      continue;
    }
    if (section.empty()) {
      std::string second;
      if (words >> second && second == "atoms") {
        count = std::stoul(first);
        grains.resize(count);
      }
      continue;
    }
    const std::size_t id = std::stoul(first);
    if (id < 1 || id > count)
      throw std::runtime_error(
          fmt::format("{}:{}: atom id {} outside 1..{}", path, lineno, id, count));
    Grain& g = grains[id - 1];
    bool ok;
    if (section == "Atoms")
      ok = static_cast<bool>(words >> g.type >> g.diameter >> g.density >> g.x.x() >> g.x.y() >>
                             g.x.z());
    else
      ok = static_cast<bool>(words >> g.v.x() >> g.v.y() >> g.v.z() >> g.w.x() >> g.w.y() >>
                             g.w.z());
    if (!ok) throw std::runtime_error(fmt::format("{}:{}: short {} line", path, lineno, section));
  }
  if (grains.empty()) throw std::runtime_error(path + ": no atoms");
  return grains;
}

Plane wall(const char* name, Vec3 point, Vec3 normal) {
  Plane p;
  p.name = name;
  p.point = point;
  p.normal = normal;
  return p;
}

// The bed cut to the grains with x below `cut`, or `tiles` copies side by side
// along x (the extended bed of the scaling table); returns the new box length.
double reshape_bed(std::vector<Grain>& grains, double cut, int tiles) {
  std::vector<Grain> out;
  for (int t = 0; t < tiles; ++t)
    for (Grain g : grains) {
      if (g.x.x() > cut) continue;
      g.x.x() += 0.04 * t;
      out.push_back(g);
    }
  grains.swap(out);
  return tiles > 1 ? 0.04 * tiles : 0.04;
}

// mixed: the pair law and history in float ([numerics] precision = "mixed",
// docs/precision.md).
std::unique_ptr<Simulation> make_scene(const std::string& scene, const std::vector<Grain>& grains,
                                       bool mixed, double length_x = 0.04) {
  SimulationSetup setup;
  const bool incline = scene == "incline";
  for (const Grain& g : grains) {
    ParticleInit p;
    p.position = g.x;
    p.velocity = g.v;
    p.angular_velocity = g.w;
    p.radius = 0.5 * g.diameter;
    p.density = g.density;
    p.state = incline && g.type == 2 ? ParticleState::frozen : ParticleState::free;
    setup.particles.add(p);
  }
  setup.walls.push_back(wall("floor", Vec3(0, 0, 0), Vec3(0, 0, 1)));
  if (incline) {
    setup.box.periodic_x = setup.box.periodic_y = true;
    setup.box.x_hi = 0.04;
    setup.box.y_hi = 0.02;
    setup.gravity = 9.81 * Vec3(0.4383711, 0, -0.8987940); // 26 degrees [m/s^2]
  } else {
    setup.walls.push_back(wall("x_low", Vec3(0, 0, 0), Vec3(1, 0, 0)));
    setup.walls.push_back(wall("x_high", Vec3(length_x, 0, 0), Vec3(-1, 0, 0)));
    setup.walls.push_back(wall("y_low", Vec3(0, 0, 0), Vec3(0, 1, 0)));
    setup.walls.push_back(wall("y_high", Vec3(0, 0.02, 0), Vec3(0, -1, 0)));
    setup.gravity = Vec3(0, 0, -9.81);
  }
  setup.dt = 5e-7;
  setup.skin = 1.5e-4;
  ContactChoice choice;
  choice.damping = "mass_scaled";
  choice.tangential = "linear_history";
  choice.mixed_precision = mixed;
  ContactInputs in = contact_defaults(); // k_t = 2/7 k_n, c_t = 0.5 c_n
  in.set("k_n", 1e4);
  in.set("gamma_n", 69219.84);
  in.set("mu", 0.5);
  setup.contact = make_contact_pass(choice, in, setup.box.any(), true);
  return std::make_unique<Simulation>(std::move(setup));
}

double mean_vx_free(const ParticleStore& s) { // [m/s]
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.state[i] == ParticleState::free) {
      sum += s.vx[i];
      ++n;
    }
  return n ? sum / static_cast<double>(n) : 0.0;
}

void print_profile(const StepProfile& p, std::size_t n, double wall) {
  const double per = 1e9 / (static_cast<double>(n) * static_cast<double>(p.steps));
  fmt::print("  profile, ns per particle-step ({} rebuilds):\n", p.rebuilds);
  for (const auto& [name, sec] :
       {std::pair<const char*, double>{"pair contacts (contact law)", p.pair_forces},
        {"reduction + wall contacts", p.reduce_walls},
        {"integration + displacement check", p.integrate},
        {"neighbour rebuild (grid, list, history)", p.neighbor - p.sort},
        {"spatial sort", p.sort}})
    fmt::print("PROFILE {:<42} {:>8.1f} {:>6.1f} %\n", name, sec * per, 100 * sec / wall);
  fmt::print("PROFILE {:<42} {:>8.1f}\n", "total", wall * per);
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"heapflow on the peers' bed and incline scenes (../shared/peers)"};
  std::string data_dir, which = "both";
  std::int64_t steps = 20000, warmup = 1000;
  std::vector<int> thread_counts{1, 2};
  bool profile = false, scaling = false;
  std::string label = "heapflow", precision = "double";
  app.add_option("--data", data_dir, "Folder with bed.data and incline_flow.data")->required();
  app.add_option("--label", label,
                 "The code's name in the RESULT lines (bench/peers tells builds apart)");
  app.add_option("--precision", precision,
                 "The pair law's arithmetic: double, or mixed (float law and history)")
      ->check(CLI::IsMember({"double", "mixed"}));
  app.add_option("--scene", which, "bed, incline, both or none")
      ->check(CLI::IsMember({"bed", "incline", "both", "none"}));
  app.add_option("--steps", steps, "Timed steps")->check(CLI::PositiveNumber);
  app.add_option("--warmup", warmup, "Untimed steps first")->check(CLI::NonNegativeNumber);
  app.add_option("--threads", thread_counts, "Thread counts to time")->delimiter(',');
  app.add_flag("--profile", profile, "Also time the parts of the step (2 threads, one more run)");
  app.add_flag("--scaling", scaling,
               "Time the bed at about 1e3, 1e4, 1e5 and 1e6 grains (2 threads)");
  CLI11_PARSE(app, argc, argv);
  const bool mixed = precision == "mixed";

  try {
    for (const std::string scene : {"bed", "incline"}) {
      if (which != "both" && which != scene) continue;
      const auto grains =
          read_data(data_dir + (scene == "bed" ? "/bed.data" : "/incline_flow.data"));
      for (int threads : thread_counts) {
        omp_set_num_threads(threads);
        auto sim = make_scene(scene, grains, mixed);
        const std::size_t n = sim->particles().size();
        sim->step(warmup);
        const std::int64_t rebuilds_before = sim->rebuild_count();
        const auto t0 = std::chrono::steady_clock::now();
        sim->step(steps);
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        fmt::print("RESULT {} {} {} {} {} {:.3f} {:.4e} rebuilds={} ke={:.6e} vx={:.5f} "
                   "bytes_per_grain={:.0f}\n",
                   label, scene, threads, n, steps, wall, static_cast<double>(n) * steps / wall,
                   sim->rebuild_count() - rebuilds_before, kinetic_energy(sim->particles()),
                   mean_vx_free(sim->particles()),
                   static_cast<double>(sim->memory_bytes()) / static_cast<double>(n));
        std::fflush(stdout);
      }
      if (profile) {
        omp_set_num_threads(2);
        auto sim = make_scene(scene, grains, mixed);
        sim->step(warmup);
        sim->set_profiling(true);
        const auto t0 = std::chrono::steady_clock::now();
        sim->step(steps);
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        fmt::print("{} profile (2 threads):\n", scene);
        print_profile(sim->profile(), sim->particles().size(), wall);
        const double n = static_cast<double>(sim->particles().size());
        fmt::print("PAIRS {} pairs and {} contacts per grain (half list, skin {:.3g} m)\n",
                   fmt::format("{:.2f}", static_cast<double>(sim->pairs().pairs()) / n),
                   fmt::format("{:.2f}", static_cast<double>(bench::touching_pairs(*sim)) / n),
                   sim->skin());
        std::fflush(stdout);
      }
    }
    if (scaling) {
      const auto bed = read_data(data_dir + "/bed.data");
      struct Size {
        double cut;
        int tiles;
      };
      // 24,576 grains in 40 mm: a cut at x = 1.6 mm keeps about 1e3, 16 mm
      // about 1e4; 4 and 41 tiles give about 1e5 and 1e6.
      for (const Size sz : {Size{0.0016, 1}, Size{0.016, 1}, Size{1, 4}, Size{1, 41}}) {
        auto grains = bed;
        const double length_x = reshape_bed(grains, sz.cut, sz.tiles);
        omp_set_num_threads(2);
        auto sim = make_scene("bed", grains, mixed, length_x);
        const std::size_t n = sim->particles().size();
        // About 2e8 particle-steps per size, at least 200 steps.
        const std::int64_t k =
            std::max<std::int64_t>(200, 200000000 / static_cast<std::int64_t>(n));
        sim->step(std::min<std::int64_t>(warmup, k / 4));
        const auto t0 = std::chrono::steady_clock::now();
        sim->step(k);
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        fmt::print("SCALING {} {} {:.2f} {:.0f}\n", n, k, wall / (static_cast<double>(n) * k) * 1e9,
                   static_cast<double>(sim->memory_bytes()) / static_cast<double>(n));
        std::fflush(stdout);
      }
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "bench_peer_scenes: {}\n", e.what());
    return 1;
  }
  return 0;
}
