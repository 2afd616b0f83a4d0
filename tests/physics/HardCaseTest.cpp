// Hard cases stay numerically sound: impacts at ten times the channel's
// typical speed on a wall and on a frozen grain (tests/scenes/hard/).
#include "contact/Restitution.hpp"
#include "support/TestSupport.hpp"

#include <gtest/gtest.h>

#include <cmath>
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
Impact follow(const std::string& scene, double surface) {
  auto built = test::build_scene(kHard + scene);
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
  const Impact r = follow("fast_frozen_impact", 0.004);
  std::printf("frozen grain: largest overlap %.4g m (analytic %.4g m), rebound %.3g m/s\n",
              r.max_overlap, bound, r.final_vz);
  EXPECT_NEAR(r.max_overlap / bound, 1.0, 0.02);
  EXPECT_GT(r.final_z, 0.008);
  EXPECT_NEAR(r.final_vz / 18.0, 0.4, 0.01);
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
