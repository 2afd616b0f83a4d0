// Hard case: a dense pile of 10,000 grains at rest for 2e5 steps
// (tests/scenes/hard/dense_pile.toml). Four CTest tests chained by fixtures,
// so that each stays under two minutes: DensePile.Pours pours the pile for
// 1.5e5 steps; DensePile.Settles continues until it is settled and saves its
// state; DensePile.AtRestFirstHalf continues from it for 1e5 steps and saves
// its state and energies; DensePile.AtRestSecondHalf runs the other 1e5 steps
// and judges the whole 2e5; DensePile.MixedAtRestFirstHalf and SecondHalf run
// the same 2e5 steps from the settled pile with the pair law in float
// ([numerics] precision = "mixed"). All run on 2 threads (PROCESSORS 2 in
// tests/CMakeLists.txt), or on one while another process keeps a core busy
// (core/CoreShare, as `heapflow run` does): 2 spinning threads beside a busy
// process run 3-4 times slower than alone, past the tests' timeouts.
//
// Bounds, from the pile's own energy scale: its potential energy above the
// floor is about N m g H/2 = 1e4 x 1.3e-6 kg x 9.81 m/s^2 x 10 mm = 1.3e-3 J.
// - At rest: kinetic energy below 1e-9 J, a millionth of that, all along;
//   the mean over the last tenth is not above the mean over the first tenth
//   (it does not grow), and no NaN appears.
// - Settled, before that: below a tenth of the at-rest bound at three checks
//   in a row, 5000 steps apart. One check below the bound is not enough: a
//   pile can pass it and still rearrange, its energy rising above the bound
//   tens of thousands of steps later (seen under another summation order).
// - The step at which the pile meets that criterion is one chaotic
//   trajectory's, and it moves with the order in which each grain's forces are
//   summed: 155,000 under one order, 215,000 under another (docs/hard-cases.md).
//   So the settling may take up to 3e5 steps in all (0.43 s): a budget of run
//   time, not a bound on the physics, which the bounds above are.
#include "core/CoreShare.hpp"
#include "scene/Build.hpp"
#include "scene/SceneSpec.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace hf {
namespace {

constexpr double kAtRestKe = 1e-9;             // [J]
constexpr double kSettledKe = 0.1 * kAtRestKe; // [J]
constexpr int kSettledChecks = 3;
constexpr std::int64_t kPourSteps = 150000, kSettleCap = 300000;
const char* const kPoured = "/tmp/hf_dense_pile_poured.state";
const char* const kState = "/tmp/hf_dense_pile.state";

BuiltScene pile() {
  return build(load_scene(std::string(HEAPFLOW_SOURCE_DIR) + "/tests/scenes/hard/dense_pile.toml"));
}

double kinetic(const ParticleStore& s) { // translation + rotation [J]
  double ke = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double i_mom = s.mass[i] * 0.4 * s.radius[i] * s.radius[i]; // solid sphere
    ke += 0.5 * s.mass[i] * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]) +
          0.5 * i_mom * (s.wx[i] * s.wx[i] + s.wy[i] * s.wy[i] + s.wz[i] * s.wz[i]);
  }
  return ke;
}

// n steps on the cores other processes leave idle (of 2).
void step_sharing(Simulation& sim, std::int64_t n) {
  static CoreShare share(2);
  omp_set_num_threads(share.threads());
  sim.step(n);
}

// The pile resumed from a state an earlier test saved.
BuiltScene resumed_pile(const char* state) {
  BuiltScene b = pile();
  std::ifstream in(state, std::ios::binary);
  b.sim->read_state(in);
  return b;
}

// Poured from its lattice, the grains fall a few mm and pile up: 1.5e5 steps
// (0.21 s), in a test of its own so that each test stays under two minutes.
TEST(DensePile, Pours) {
  omp_set_num_threads(2);
  BuiltScene b = pile();
  Simulation& sim = *b.sim;
  ASSERT_EQ(sim.particles().size(), 10000u);
  while (sim.step_count() < kPourSteps) {
    step_sharing(sim, 5000);
    ASSERT_LT(sim.first_nonfinite(), 0) << "NaN at step " << sim.step_count();
    std::printf("step %lld: kinetic energy %.3e J\n", static_cast<long long>(sim.step_count()),
                kinetic(sim.particles()));
  }
  std::ofstream out(kPoured, std::ios::binary);
  sim.write_state(out);
  ASSERT_TRUE(out.good());
}

TEST(DensePile, Settles) {
  omp_set_num_threads(2);
  ASSERT_TRUE(std::filesystem::exists(kPoured)) << "DensePile.Pours must run first";
  BuiltScene b = resumed_pile(kPoured);
  Simulation& sim = *b.sim;
  ASSERT_EQ(sim.step_count(), kPourSteps);
  double ke = kinetic(sim.particles());
  int quiet = 0; // checks in a row below the settled bound
  // At most kSettleCap steps in all (see the top).
  while (sim.step_count() < kSettleCap && quiet < kSettledChecks) {
    step_sharing(sim, 5000);
    ke = kinetic(sim.particles());
    quiet = ke < kSettledKe ? quiet + 1 : 0;
    std::printf("step %lld: kinetic energy %.3e J\n", static_cast<long long>(sim.step_count()), ke);
    ASSERT_LT(sim.first_nonfinite(), 0) << "NaN at step " << sim.step_count();
  }
  std::printf("dense pile: settled in %lld steps, kinetic energy %.3e J\n",
              static_cast<long long>(sim.step_count()), ke);
  ASSERT_EQ(quiet, kSettledChecks) << "not settled after " << sim.step_count() << " steps";
  std::ofstream out(kState, std::ios::binary);
  sim.write_state(out);
  ASSERT_TRUE(out.good());
}

// The 2e5 steps at rest run as two tests of 1e5 steps each, so that each
// stays under two minutes; the second continues the first bit for bit from its
// state and its kinetic-energy series (a checkpoint resumes exactly), so the
// pair checks the same trajectory as one run of 2e5 steps would.
constexpr std::int64_t kAtRestSteps = 200000, kCheckEvery = 2000;
const char* const kHalfState = "/tmp/hf_dense_pile_half.state";
const char* const kHalfSeries = "/tmp/hf_dense_pile_half.ke";

// Runs `steps` more steps, appending the kinetic energy every kCheckEvery
// steps to ke; each must be finite and below the at-rest bound.
void stay_at_rest(Simulation& sim, std::int64_t steps, std::vector<double>& ke) {
  for (std::int64_t done = 0; done < steps; done += kCheckEvery) {
    step_sharing(sim, kCheckEvery);
    ASSERT_LT(sim.first_nonfinite(), 0) << "NaN at step " << sim.step_count();
    ke.push_back(kinetic(sim.particles()));
    ASSERT_LT(ke.back(), kAtRestKe)
        << "kinetic energy " << ke.back() << " J at step " << sim.step_count();
  }
}

// One precision's 2e5 steps at rest from the settled pile: the law in double,
// or in float ([numerics] precision = "mixed", docs/precision.md), which must
// keep the pile at rest under the same bounds.
struct AtRest {
  const char* precision;
  const char* half_state; // after the first 1e5 steps
  const char* half_series;
};
constexpr AtRest kDouble{"double", kHalfState, kHalfSeries};
constexpr AtRest kMixed{"mixed", "/tmp/hf_dense_pile_half_mixed.state",
                        "/tmp/hf_dense_pile_half_mixed.ke"};

// The pile resumed from a saved state, in the run's precision.
BuiltScene resumed_pile(const char* state, const AtRest& run) {
  SceneSpec spec =
      load_scene(std::string(HEAPFLOW_SOURCE_DIR) + "/tests/scenes/hard/dense_pile.toml",
                 {std::string("numerics.precision=") + run.precision});
  BuiltScene b = build(spec);
  std::ifstream in(state, std::ios::binary);
  b.sim->read_state(in);
  return b;
}

void at_rest_first_half(const AtRest& run) {
  omp_set_num_threads(2);
  ASSERT_TRUE(std::filesystem::exists(kState)) << "DensePile.Settles must run first";
  BuiltScene b = resumed_pile(kState, run);
  Simulation& sim = *b.sim;
  const std::int64_t start = sim.step_count();
  std::vector<double> ke{kinetic(sim.particles())};
  stay_at_rest(sim, kAtRestSteps / 2, ke);
  ASSERT_FALSE(::testing::Test::HasFatalFailure());
  std::ofstream state(run.half_state, std::ios::binary);
  sim.write_state(state);
  std::FILE* series = std::fopen(run.half_series, "w");
  ASSERT_NE(series, nullptr);
  std::fprintf(series, "%lld\n", static_cast<long long>(start));
  for (double k : ke)
    std::fprintf(series, "%.17g\n", k); // exact round trip of a double
  ASSERT_EQ(std::fclose(series), 0);
  ASSERT_TRUE(state.good());
  std::printf("dense pile at rest (%s), steps %lld to %lld: largest kinetic energy %.3e J\n",
              run.precision, static_cast<long long>(start),
              static_cast<long long>(sim.step_count()), *std::max_element(ke.begin(), ke.end()));
}

void at_rest_second_half(const AtRest& run) {
  omp_set_num_threads(2);
  ASSERT_TRUE(std::filesystem::exists(run.half_state)) << "the first half must run first";
  BuiltScene b = resumed_pile(run.half_state, run);
  Simulation& sim = *b.sim;
  std::ifstream series(run.half_series);
  long long start = 0;
  series >> start;
  std::vector<double> ke;
  for (double k; series >> k;)
    ke.push_back(k);
  ASSERT_EQ(ke.size(), std::size_t(kAtRestSteps / 2 / kCheckEvery + 1)) << run.half_series;
  ASSERT_EQ(sim.step_count(), start + kAtRestSteps / 2);
  stay_at_rest(sim, kAtRestSteps / 2, ke);
  ASSERT_FALSE(::testing::Test::HasFatalFailure());
  EXPECT_EQ(sim.step_count(), start + kAtRestSteps);
  // Over the whole 2e5 steps: the energy does not grow.
  const std::size_t tenth = ke.size() / 10;
  double first = 0, last = 0;
  for (std::size_t k = 0; k < tenth; ++k) {
    first += ke[k] / double(tenth);
    last += ke[ke.size() - 1 - k] / double(tenth);
  }
  EXPECT_LE(last, first) << "the kinetic energy grows at rest";
  // The series every 20,000 steps, so that a failure shows how the energy
  // grew (docs/hard-cases.md: a steady rise over 1e5 steps has been seen).
  std::printf("kinetic energy every 20000 steps [J]:");
  for (std::size_t k = 0; k < ke.size(); k += 10)
    std::printf(" %.2e", ke[k]);
  std::printf("\n");
  std::printf("dense pile at rest (%s) for %lld steps: kinetic energy %.3e J at the start, mean "
              "%.3e J over the first tenth, %.3e J over the last, largest %.3e J\n",
              run.precision, static_cast<long long>(kAtRestSteps), ke.front(), first, last,
              *std::max_element(ke.begin(), ke.end()));
}

TEST(DensePile, AtRestFirstHalf) {
  at_rest_first_half(kDouble);
}
TEST(DensePile, AtRestSecondHalf) {
  at_rest_second_half(kDouble);
}
TEST(DensePile, MixedAtRestFirstHalf) {
  at_rest_first_half(kMixed);
}
TEST(DensePile, MixedAtRestSecondHalf) {
  at_rest_second_half(kMixed);
}

} // namespace
} // namespace hf
