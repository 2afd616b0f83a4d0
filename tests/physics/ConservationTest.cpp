#include "support/TestSupport.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace hf {
namespace {

// Kinetic plus elastic energy, computed here from the state by brute force:
// E = sum 1/2 m v^2 + 1/2 I w^2 + sum_contacts 1/2 k_n delta^2 [J].
double total_energy(const Simulation& sim, double k_n) {
  const ParticleStore& s = sim.particles();
  double e = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    e += 0.5 * s.mass[i] * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]);
    e += 0.5 * 0.4 * s.mass[i] * s.radius[i] * s.radius[i] *
         (s.wx[i] * s.wx[i] + s.wy[i] * s.wy[i] + s.wz[i] * s.wz[i]);
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      const double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j], dz = s.z[i] - s.z[j];
      const double delta = s.radius[i] + s.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
      if (delta > 0) e += 0.5 * k_n * delta * delta;
    }
    for (const Plane& w : sim.walls()) {
      const double d = (Vec3(s.x[i], s.y[i], s.z[i]) - w.point).dot(w.normal);
      const double delta = s.radius[i] - d;
      if (delta > 0) e += 0.5 * k_n * delta * delta;
    }
  }
  return e;
}

} // namespace

TEST(Conservation, ElasticGasEnergyDriftBelow1e5Over1e5Steps) {
  BuiltScene b = test::build_scene("elastic_gas");
  Simulation& sim = *b.sim;
  ASSERT_EQ(sim.particles().size(), 100u);
  const double e0 = total_energy(sim, 1e4);
  // Stepped 10 at a time, a fifth of a contact's 50 steps: every
  // grain-grain contact is seen overlapping at least once, so its onsets
  // are counted here, independently of the simulator's contact lists.
  std::size_t collisions = 0;
  std::vector<char> touching(100 * 100, 0);
  for (int chunk = 0; chunk < 10000; ++chunk) {
    sim.step(10);
    const ParticleStore& s = sim.particles();
    for (std::size_t i = 0; i < s.size(); ++i)
      for (std::size_t j = i + 1; j < s.size(); ++j) {
        const double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j], dz = s.z[i] - s.z[j];
        const double reach = s.radius[i] + s.radius[j];
        const char now = dx * dx + dy * dy + dz * dz < reach * reach;
        char& was = touching[std::min(s.id[i], s.id[j]) * 100 + std::max(s.id[i], s.id[j])];
        collisions += now && !was;
        was = now;
      }
  }
  const double e1 = total_energy(sim, 1e4);
  const double drift = std::fabs(e1 - e0) / e0;
  RecordProperty("relative_energy_drift", std::to_string(drift));
  std::printf("elastic gas: relative energy drift %.3e over 1e5 steps\n", drift);
  EXPECT_LT(drift, 1e-5);
  // Grains must actually have collided (free flight alone also triggers
  // neighbour rebuilds, so those prove nothing): two collisions a grain.
  std::printf("elastic gas: %zu grain-grain collisions\n", collisions);
  EXPECT_GE(collisions, 100u);
}

TEST(Conservation, CollidingCloudConservesLinearMomentum) {
  BuiltScene b = test::build_scene("colliding_cloud");
  Simulation& sim = *b.sim;
  auto momentum = [&](double& scale) {
    const ParticleStore& s = sim.particles();
    Vec3 p = Vec3::Zero();
    scale = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      p += s.mass[i] * Vec3(s.vx[i], s.vy[i], s.vz[i]);
      scale += s.mass[i] * std::sqrt(s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]);
    }
    return p;
  };
  double scale0, scale1;
  const Vec3 p0 = momentum(scale0);
  sim.step(20000);
  const Vec3 p1 = momentum(scale1);
  const double err = (p1 - p0).norm() / scale0;
  std::printf("colliding cloud: |dP| / sum m|v| = %.3e; sum m|v| fell by %.1f %%\n", err,
              100 * (1 - scale1 / scale0));
  EXPECT_LT(err, 1e-12);
  EXPECT_LT(scale1, 0.9 * scale0) << "too few collisions to test anything";
}

} // namespace hf
