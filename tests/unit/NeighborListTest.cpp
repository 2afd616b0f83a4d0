// The Verlet list holds exactly the pairs closer than R_i + R_j + skin, each
// once, with the right periodic image: checked against a brute-force search.
#include "neighbor/NeighborList.hpp"
#include "core/Random.hpp"
#include "neighbor/CellGrid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace hf {
namespace {

ParticleStore random_gas(std::size_t n, double side, Random& rng) {
  ParticleStore s;
  for (std::size_t i = 0; i < n; ++i) {
    ParticleInit p;
    p.position = Vec3(rng.uniform(0, side), rng.uniform(0, side), rng.uniform(0, side));
    p.radius = rng.uniform(0.4, 0.6);
    p.density = 1;
    p.state = i % 7 == 0 ? ParticleState::frozen : ParticleState::free;
    s.add(p);
  }
  return s;
}

void check(bool px, bool py) {
  Random rng(42);
  const double side = 12.0, skin = 0.2;
  ParticleStore s = random_gas(3000, side, rng);
  PeriodicBox box;
  box.periodic_x = px;
  box.periodic_y = py;
  box.x_hi = box.y_hi = side;
  CellGrid grid;
  grid.bin(s, 2 * 0.6 + skin, box);
  PairList list;
  build_pair_list(s, grid, skin, box, list);

  std::set<std::pair<std::uint32_t, std::uint32_t>> listed;
  for (std::uint32_t i = 0; i < s.size(); ++i)
    for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
      const std::uint32_t j = list.partner[k];
      ASSERT_LT(i, j);
      ASSERT_TRUE(listed.insert({i, j}).second) << "pair listed twice";
      if (box.any()) {
        const double dx = s.x[i] - s.x[j] + list.shift_x[k] * side;
        const double dy = s.y[i] - s.y[j] + list.shift_y[k] * side;
        EXPECT_LE(std::fabs(dx), side / 2);
        EXPECT_LE(std::fabs(dy), side / 2);
      }
    }
  std::size_t expected = 0;
  for (std::uint32_t i = 0; i < s.size(); ++i)
    for (std::uint32_t j = i + 1; j < s.size(); ++j) {
      if (s.state[i] == ParticleState::frozen && s.state[j] == ParticleState::frozen) continue;
      double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
      const double dz = s.z[i] - s.z[j];
      if (px) dx -= side * std::round(dx / side);
      if (py) dy -= side * std::round(dy / side);
      const double cut = s.radius[i] + s.radius[j] + skin;
      if (dx * dx + dy * dy + dz * dz < cut * cut) {
        ++expected;
        EXPECT_TRUE(listed.count({i, j})) << "missing pair " << i << " " << j;
      }
    }
  EXPECT_EQ(listed.size(), expected);
  EXPECT_GT(expected, 1000u);
}

} // namespace

TEST(NeighborList, OpenBoxMatchesBruteForce) {
  check(false, false);
}
TEST(NeighborList, PeriodicXMatchesBruteForce) {
  check(true, false);
}
TEST(NeighborList, PeriodicXYMatchesBruteForce) {
  check(true, true);
}

} // namespace hf
