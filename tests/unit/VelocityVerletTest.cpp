// The velocity Verlet halves against their formulas (Allen & Tildesley,
// sec. 3.2): v(t + dt/2) = v + dt/2 F/m, x(t + dt) = x + dt v(t + dt/2),
// w(t + dt/2) = w + dt/2 T/I; and the largest squared displacement from the
// reference positions, wherever the grain that moved most sits (the loops run
// 8 grains at a time and then a tail: 21 grains have both).
#include "integrate/VelocityVerlet.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace hf {
namespace {

constexpr std::size_t kGrains = 21;
constexpr double kDt = 1e-4; // [s]

ParticleStore grains() {
  ParticleStore s;
  for (std::size_t i = 0; i < kGrains; ++i) {
    ParticleInit p;
    p.position = Vec3(1e-3 * i, 2e-3, 3e-3);
    p.velocity = Vec3(0.1 + 0.01 * i, -0.2, 0.05);
    p.angular_velocity = Vec3(1.0, 2.0, -3.0);
    p.radius = 5e-4;
    p.density = 2500;
    s.add(p);
    s.fx[i] = 1e-3 * (i + 1);
    s.fy[i] = -2e-3;
    s.fz[i] = 0.5e-3;
    s.tx[i] = 1e-7;
    s.ty[i] = 0;
    s.tz[i] = -2e-7 * (i + 1);
  }
  return s;
}

TEST(VelocityVerlet, FirstHalfKicksThenDrifts) {
  ParticleStore s = grains();
  const ParticleStore before = s;
  const std::vector<double> rx = s.x, ry = s.y, rz = s.z;
  verlet_first_half(s, kDt, true, rx, ry, rz);
  for (std::size_t i = 0; i < kGrains; ++i) {
    // m = 4/3 pi R^3 rho, I = 2/5 m R^2 for a solid sphere.
    const double m = 4.0 / 3.0 * M_PI * std::pow(5e-4, 3) * 2500, inertia = 0.4 * m * 25e-8;
    const double vx = before.vx[i] + 0.5 * kDt * before.fx[i] / m;
    const double vz = before.vz[i] + 0.5 * kDt * before.fz[i] / m;
    EXPECT_NEAR(s.vx[i], vx, 1e-12 * std::abs(vx)) << i;
    EXPECT_NEAR(s.vz[i], vz, 1e-12 * std::abs(vz)) << i;
    EXPECT_NEAR(s.x[i], before.x[i] + kDt * vx, 1e-15) << i;
    EXPECT_NEAR(s.z[i], before.z[i] + kDt * vz, 1e-15) << i;
    const double wz = before.wz[i] + 0.5 * kDt * before.tz[i] / inertia;
    EXPECT_NEAR(s.wz[i], wz, 1e-12 * std::abs(wz)) << i;
  }
}

TEST(VelocityVerlet, WithoutRotationTheSpinStays) {
  ParticleStore s = grains();
  const std::vector<double> rx = s.x, ry = s.y, rz = s.z;
  verlet_first_half(s, kDt, false, rx, ry, rz);
  verlet_second_half(s, kDt, false);
  for (std::size_t i = 0; i < kGrains; ++i) {
    EXPECT_EQ(s.wx[i], 1.0);
    EXPECT_EQ(s.wz[i], -3.0);
  }
}

TEST(VelocityVerlet, SecondHalfKicksAgain) {
  ParticleStore s = grains();
  const ParticleStore before = s;
  verlet_second_half(s, kDt, true);
  const double m = 4.0 / 3.0 * M_PI * std::pow(5e-4, 3) * 2500;
  for (std::size_t i = 0; i < kGrains; ++i) {
    const double vx = before.vx[i] + 0.5 * kDt * before.fx[i] / m;
    EXPECT_NEAR(s.vx[i], vx, 1e-12 * std::abs(vx)) << i;
    EXPECT_EQ(s.x[i], before.x[i]) << i; // no drift
  }
}

// The fused pass must give the two passes' result bit for bit (two half
// kicks of dt/2, not one of dt: (v + a) + a and v + 2a differ in the last bit
// for most v), with and without rotation, in the 8-wide loop and its tail.
TEST(VelocityVerlet, SecondThenFirstInOnePassIsBothPassesBitForBit) {
  for (const bool rotation : {true, false}) {
    ParticleStore fused = grains();
    for (std::size_t i = 0; i < kGrains; ++i) { // velocities whose last bits a 2a kick would change
      fused.vx[i] = 0.1 + 1.37e-3 * std::sqrt(double(i + 2));
      fused.fx[i] = 1e-4 * std::sqrt(i + 1.3); // [N] (6 of the 21 tell the kicks apart)
      fused.wy[i] = 2.0 + 3.1e-2 * std::sqrt(double(i + 3));
    }
    ParticleStore apart = fused, one_kick = fused;
    std::vector<double> rx = fused.x, ry = fused.y, rz = fused.z;
    rz[kGrains - 1] -= 2e-6; // the largest displacement in the tail
    verlet_second_half(apart, kDt, rotation);
    const double apart_worst = verlet_first_half(apart, kDt, rotation, rx, ry, rz);
    const double fused_worst = verlet_second_then_first(fused, kDt, rotation, rx, ry, rz);
    EXPECT_EQ(fused_worst, apart_worst);
    std::size_t differs_from_one_kick = 0;
    for (std::size_t i = 0; i < kGrains; ++i) {
      EXPECT_EQ(fused.vx[i], apart.vx[i]) << i;
      EXPECT_EQ(fused.vz[i], apart.vz[i]) << i;
      EXPECT_EQ(fused.x[i], apart.x[i]) << i;
      EXPECT_EQ(fused.z[i], apart.z[i]) << i;
      EXPECT_EQ(fused.wy[i], apart.wy[i]) << i;
      const double kick = kDt * one_kick.inv_mass[i]; // one kick of dt [s/kg]
      differs_from_one_kick += fused.vx[i] != one_kick.vx[i] + kick * one_kick.fx[i];
    }
    // The check above could not tell the two kinds of kick apart otherwise.
    EXPECT_GT(differs_from_one_kick, 0u) << "no grain tells two half kicks from one";
  }
}

TEST(VelocityVerlet, LargestDisplacementWhereverItIs) {
  for (std::size_t far = 0; far < kGrains; ++far) {
    ParticleStore s = grains();
    for (std::size_t i = 0; i < kGrains; ++i) { // at rest and unloaded
      s.vx[i] = s.vy[i] = s.vz[i] = 0;
      s.fx[i] = s.fy[i] = s.fz[i] = 0;
    }
    std::vector<double> rx = s.x, ry = s.y, rz = s.z;
    for (std::size_t i = 0; i < kGrains; ++i)
      rx[i] -= 1e-6; // every grain 1 um from its reference in x ...
    rz[far] -= 3e-6; // ... and this one also 3 um in z: 1 + 9 = 10 um^2
    const double worst = verlet_first_half(s, kDt, true, rx, ry, rz);
    EXPECT_NEAR(worst, 10e-12, 1e-20) << "the grain at " << far;
  }
}

} // namespace
} // namespace hf
