// Hard cases stay numerically sound: impacts at ten times the channel's
// typical speed on a wall and on a frozen grain (tests/scenes/hard/).
#include "contact/Restitution.hpp"
#include "support/TestSupport.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

namespace hf {
namespace {
const std::string kHard = std::string(HEAPFLOW_SOURCE_DIR) + "/tests/scenes/hard/";

// Largest overlap of a linear spring-dashpot hit at v0 (damped oscillator:
// x = v0/omega_d e^{-zeta omega_0 t} sin(omega_d t), maximal where
// tan(omega_d t) = sqrt(1 - zeta^2) / zeta).
double analytic_max_overlap(double v0, double k, double m, double e) {
  const double zeta = damping_ratio_from_restitution(e);
  const double s = std::sqrt(1 - zeta * zeta);
  return v0 / std::sqrt(k / m) * std::exp(-zeta / s * std::atan(s / zeta));
}

struct Impact {
  double max_overlap = 0, final_vz = 0, final_z = 0;
};

// Steps the scene and follows the free grain (the last particle) against a
// surface at height `surface`: the floor (z = 0) or the frozen grain's top.
Impact follow(const std::string& scene, double surface, const std::vector<std::string>& sets = {}) {
  auto built = test::build_scene(kHard + scene, sets);
  Simulation& sim = *built.sim;
  const std::size_t steps = static_cast<std::size_t>(built.derived.steps);
  Impact out;
  for (std::size_t k = 0; k < steps; ++k) {
    sim.step();
    const ParticleStore& s = sim.particles();
    const std::int64_t i = s.index_of(static_cast<std::int64_t>(s.size()) - 1);
    out.max_overlap = std::max(out.max_overlap, surface - (s.z[i] - s.radius[i]));
    out.final_vz = s.vz[i];
    out.final_z = s.z[i];
  }
  return out;
}
} // namespace

TEST(HardCase, ImpactOnAWallAtTenTimesTheTypicalSpeed) {
  const double m = 4.0 / 3.0 * std::numbers::pi * std::pow(0.004, 3) * 2500;
  const double bound = analytic_max_overlap(18.0, 4e4, m, 0.4); // 1.60 mm
  const Impact r = follow("fast_wall_impact", 0.0);
  std::printf("wall: largest overlap %.4g m (analytic %.4g m, R = 0.004 m), rebound %.3g m/s\n",
              r.max_overlap, bound, r.final_vz);
  EXPECT_NEAR(r.max_overlap / bound, 1.0, 0.02);
  EXPECT_LT(r.max_overlap, 0.004) << "the centre reached the wall plane";
  EXPECT_GT(r.final_z, 0.004) << "the grain is not back in front of the wall";
  EXPECT_NEAR(r.final_vz / 18.0, 0.4, 0.01); // e = 0.4 within the t_c/50 band
}

TEST(HardCase, ImpactOnAFrozenGrainAtTenTimesTheTypicalSpeed) {
  const double m = 4.0 / 3.0 * std::numbers::pi * std::pow(0.004, 3) * 2500;
  const double bound = analytic_max_overlap(18.0, 4e4, m, 0.4);
  // The frozen grain's top is at z = 0.004; the free grain touches it at z = 0.008.
  // A pair contact, so also with the law in float ([numerics] precision =
  // "mixed", docs/precision.md): the same bounds, which are the method's.
  for (const char* precision : {"double", "mixed"}) {
    const Impact r =
        follow("fast_frozen_impact", 0.004, {std::string("numerics.precision=") + precision});
    std::printf("frozen grain (%s): largest overlap %.4g m (analytic %.4g m), rebound %.3g m/s\n",
                precision, r.max_overlap, bound, r.final_vz);
    EXPECT_NEAR(r.max_overlap / bound, 1.0, 0.02) << precision;
    EXPECT_GT(r.final_z, 0.008) << precision;
    EXPECT_NEAR(r.final_vz / 18.0, 0.4, 0.01) << precision;
  }
}

} // namespace hf

namespace hf {
TEST(HardCase, RadiusRatio3WithTheTimeStepOfTheSmallestPair) {
  const std::string scene = kHard + "radius_ratio_3";
  const auto info = scene_info(scene + ".toml", {});
  const double rho = 2500, k = 1e4;
  const double m_s = 4.0 / 3.0 * std::numbers::pi * std::pow(0.002, 3) * rho;
  const double m_b = 27 * m_s;
  // dt from the small-small pair: m* = m_s / 2.
  EXPECT_NEAR(info["stiffest_contact"]["m_eff_kg"].get<double>(), m_s / 2, 1e-12 * m_s);
  const double zeta = damping_ratio_from_restitution(0.4);
  auto t_c = [&](double m) {
    return std::numbers::pi / (std::sqrt(k / m) * std::sqrt(1 - zeta * zeta));
  };
  EXPECT_NEAR(info["dt_s"].get<double>(), t_c(m_s / 2) / 50, 1e-9 * t_c(m_s / 2));
  // The small-big collision: restitution and contact time against the analytic values.
  const auto r = test::run(scene);
  const double m_sb = m_s * m_b / (m_s + m_b);
  EXPECT_NEAR(r["observables"]["restitution"].get<double>(), 0.4, 0.004);
  EXPECT_NEAR(r["observables"]["contact_duration_s"].get<double>(), t_c(m_sb), 0.01 * t_c(m_sb));
  EXPECT_EQ(r["observables"].value("nonfinite", 0.0), 0.0);
}
} // namespace hf

namespace hf {
namespace {
// Kinetic (translation + rotation) plus gravitational energy of the free grains [J].
double mechanical_energy(const Simulation& sim) {
  const ParticleStore& s = sim.particles();
  double e = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.state[i] != ParticleState::free) continue;
    const double inertia = 0.4 * s.mass[i] * s.radius[i] * s.radius[i]; // solid sphere
    e += 0.5 * s.mass[i] * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]) +
         0.5 * inertia * (s.wx[i] * s.wx[i] + s.wy[i] * s.wy[i] + s.wz[i] * s.wz[i]) +
         s.mass[i] * 9.81 * s.z[i];
  }
  return e;
}
} // namespace

TEST(HardCase, WedgedGrainUnderAPileGainsNoEnergy) {
  // Both laws, and the history law also with its pair contacts in float
  // ([numerics] precision = "mixed", docs/precision.md), under the same bounds.
  struct Run {
    const char* law;
    const char* precision;
  };
  for (const Run r : {Run{"linear_history", "double"}, Run{"linear_nohistory", "double"},
                      Run{"linear_history", "mixed"}}) {
    const std::string run = std::string(r.law) + " " + r.precision;
    auto built = test::build_scene(kHard + "wedged_grain",
                                   {std::string("contact.tangential=") + r.law,
                                    std::string("numerics.precision=") + r.precision});
    Simulation& sim = *built.sim;
    const double e0 = mechanical_energy(sim);
    // The grains start at rest, so e0 is the most they can ever have; the
    // elastic energy in contacts (not counted) only lowers the sum further.
    double worst_gain = -1e300;
    // The wedged grain on its own, until the first poured grain reaches it:
    // it starts at rest touching the wall and both base grains, so its
    // kinetic plus gravitational energy can only fall (its contacts store
    // energy and damp it). Allowed: its static contact energy scale m g
    // delta, delta = m g / k_n, 60 times less than rattling at 1 cm/s.
    const ParticleStore& s = sim.particles();
    const auto wedged_energy = [&] {
      const std::int64_t w = s.index_of(0);
      const double v2 = s.vx[w] * s.vx[w] + s.vy[w] * s.vy[w] + s.vz[w] * s.vz[w];
      const double w2 = s.wx[w] * s.wx[w] + s.wy[w] * s.wy[w] + s.wz[w] * s.wz[w];
      const double m = s.mass[w], r = s.radius[w];
      return 0.5 * m * v2 + 0.5 * 0.4 * m * r * r * w2 + m * 9.81 * s.z[w];
    };
    const auto reached = [&] { // a poured grain touches the wedged one
      const std::int64_t w = s.index_of(0);
      for (std::size_t i = 0; i < s.size(); ++i) {
        if (s.id[i] < 3) continue; // the wedged grain and the two frozen ones
        const double dx = s.x[i] - s.x[w], dy = s.y[i] - s.y[w], dz = s.z[i] - s.z[w];
        const double reach = s.radius[i] + s.radius[w];
        if (dx * dx + dy * dy + dz * dz < reach * reach) return true;
      }
      return false;
    };
    const double mw = s.mass[s.index_of(0)], wedged0 = wedged_energy();
    const double allowed_local = mw * 9.81 * (mw * 9.81 / 1.0e4);
    double worst_local = -1e300, arrival = -1;
    const std::int64_t chunk = 50, steps = built.derived.steps;
    for (std::int64_t k = 0; k < steps; k += chunk) {
      sim.step(chunk);
      worst_gain = std::max(worst_gain, mechanical_energy(sim) - e0);
      if (arrival < 0 && reached()) arrival = sim.time();
      if (arrival < 0) worst_local = std::max(worst_local, wedged_energy() - wedged0);
    }
    std::printf("%s: wedged grain alone until t = %.4f s: largest gain %.3g J (allowed %.3g J)\n",
                run.c_str(), arrival, worst_local, allowed_local);
    EXPECT_GT(arrival, 0.01) << run << ": the pile must reach it, and only after a while";
    EXPECT_LE(worst_local, allowed_local) << run;
    const std::int64_t w = s.index_of(0);
    const double v = std::sqrt(s.vx[w] * s.vx[w] + s.vy[w] * s.vy[w] + s.vz[w] * s.vz[w]);
    std::printf("%s: E0 = %.6g J, largest gain %.3g J, wedged grain at %.3g m/s, y - r = %.3g m\n",
                run.c_str(), e0, worst_gain, v, s.y[w] - s.radius[w]);
    // While the pile falls freely, velocity Verlet keeps the sum exact up to
    // rounding: allow 1e-9 of it, far above rounding and far below any gain.
    EXPECT_LE(worst_gain, 1e-9 * e0) << run;
    EXPECT_LT(v, 1e-2) << run;                                  // it stays wedged, not rattling
    EXPECT_GT(s.y[w] - s.radius[w], -0.1 * s.radius[w]) << run; // not through the wall
  }
}
} // namespace hf
