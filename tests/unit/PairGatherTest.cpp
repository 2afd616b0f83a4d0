// The pair pass's gather and scatter (contact/PairGather.hpp, PairScatter.hpp):
// one contact worked out by hand, then the four-at-a-time AVX2 versions
// against the one at a time on random blocks (both must fill the block, the
// grains' loads and the buffer slots alike, bit for bit).
#include "contact/PairGather.hpp"
#include "contact/ContactLaw.hpp"
#include "contact/PairScatter.hpp"
#include "contact/damping/DampingMassScaled.hpp"
#include "contact/normal/NormalHooke.hpp"
#include "contact/tangential/TangentialCundallStrack.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace hf {
namespace {

using Law = ContactLaw<NormalHooke, DampingMassScaled, TangentialCundallStrack>;
constexpr int B = SlotLayout<Law>::size, H = Law::history_size;
constexpr std::uint32_t kInGroup = std::numeric_limits<std::uint32_t>::max();

// Two grains: lo at (1, 2, 3) mm, R = 0.5 mm, v = (1, 0, 0) m/s, w = (0, 0, 10)
// rad/s, 1/m = 1000 /kg; hi at (1.8, 2, 3) mm, R = 0.4 mm, v = (0, 2, 0),
// w = (0, 5, 0), 1/m = 2000 /kg; pair 0, history (1, 2, 3) um.
struct HandPair {
  std::vector<GrainPos> pos{{1e-3, 2e-3, 3e-3, 0.5e-3}, {1.8e-3, 2e-3, 3e-3, 0.4e-3}};
  std::vector<GrainMotion> motion{{1, 0, 0, 1000, 0, 0, 10, 0}, {0, 2, 0, 2000, 0, 5, 0, 0}};
  PairList pl;
  std::vector<double> history{1e-6, 2e-6, 3e-6};
  HandPair() {
    pl.row_start = {0, 1, 1};
    pl.partner = {1};
  }
};

void expect_hand_lanes(const PairBlock<Law>& b) {
  EXPECT_DOUBLE_EQ(b.dx[0], -0.8e-3);
  EXPECT_DOUBLE_EQ(b.dy[0], 0.0);
  EXPECT_DOUBLE_EQ(b.dz[0], 0.0);
  EXPECT_DOUBLE_EQ(b.rsq[0], 0.64e-6);
  EXPECT_DOUBLE_EQ(b.sum_r[0], 0.9e-3);
  EXPECT_DOUBLE_EQ(b.vrx[0], 1.0);
  EXPECT_DOUBLE_EQ(b.vry[0], -2.0);
  EXPECT_DOUBLE_EQ(b.vrz[0], 0.0);
  EXPECT_DOUBLE_EQ(b.inv_mass_sum[0], 3000.0);
  // R_lo w_lo + R_hi w_hi = (0, 0.4e-3 * 5, 0.5e-3 * 10) m/s
  EXPECT_DOUBLE_EQ(b.sx[0], 0.0);
  EXPECT_DOUBLE_EQ(b.sy[0], 2e-3);
  EXPECT_DOUBLE_EQ(b.sz[0], 5e-3);
  for (int q = 0; q < H; ++q)
    EXPECT_DOUBLE_EQ(b.history[q][0], (q + 1) * 1e-6);
}

TEST(PairGather, OneAtATimeGathersAHandWorkedPair) {
  HandPair p;
  PairBlock<Law> b(8);
  b.entry[0] = 0;
  b.lo[0] = 0;
  b.hi[0] = 1;
  gather_contact<Law, false>(p.pos.data(), p.motion.data(), p.pl, 0, 0, 0, p.history.data(),
                             PairLanes<Law>(b));
  expect_hand_lanes(b);
}

// A contact on lo = 0 with F = (1, 2, 3) N, n x F_t = (4, 5, 6) N and
// delta = 0.1 mm, its partner hi = 1 in the group: lever arms R - delta/2 are
// 0.45 mm and 0.35 mm.
void fill_hand_loads(PairBlock<Law>& b, std::uint32_t slot) {
  b.lo[0] = 0;
  b.hi[0] = 1;
  b.slot[0] = slot;
  b.fx[0] = 1;
  b.fy[0] = 2;
  b.fz[0] = 3;
  b.gx[0] = 4;
  b.gy[0] = 5;
  b.gz[0] = 6;
  b.delta[0] = 1e-4;
}

template <class Scatter> void check_hand_scatter(Scatter scatter) {
  HandPair p;
  PairBlock<Law> b(8);
  fill_hand_loads(b, kInGroup);
  std::vector<GrainLoad<true>> load(2, GrainLoad<true>{10, 20, 30, 0, 0, 0});
  std::vector<double> buffer(B, -1.0);
  scatter(b, ScatterTo<true>{load.data(), buffer.data(), p.pos.data(), kInGroup});
  EXPECT_DOUBLE_EQ(load[0].fx, 11);
  EXPECT_DOUBLE_EQ(load[0].fz, 33);
  EXPECT_DOUBLE_EQ(load[0].tx, -0.45e-3 * 4);
  EXPECT_DOUBLE_EQ(load[0].tz, -0.45e-3 * 6);
  EXPECT_DOUBLE_EQ(load[1].fx, 9);
  EXPECT_DOUBLE_EQ(load[1].fy, 18);
  EXPECT_DOUBLE_EQ(load[1].ty, -0.35e-3 * 5);
  EXPECT_EQ(buffer, std::vector<double>(B, -1.0)) << "an in-group pair has no slot";
  // The same contact with its partner in a later group: its slot, not grain 1.
  fill_hand_loads(b, 0);
  load.assign(2, GrainLoad<true>{0, 0, 0, 0, 0, 0});
  scatter(b, ScatterTo<true>{load.data(), buffer.data(), p.pos.data(), kInGroup});
  EXPECT_EQ(buffer, (std::vector<double>{1, 2, 3, 4, 5, 6, 0.5e-4}));
  EXPECT_DOUBLE_EQ(load[0].fy, 2);
  EXPECT_DOUBLE_EQ(load[1].fy, 0);
  EXPECT_DOUBLE_EQ(load[1].tz, 0);
}

TEST(PairScatter, OneAtATimeLoadsAHandWorkedContact) {
  check_hand_scatter(
      [](const PairBlock<Law>& b, const ScatterTo<true>& to) { scatter_contact<Law>(b, 0, to); });
}

#ifdef HF_SIMD4
TEST(PairGather, FourAtATimeGathersAHandWorkedPair) {
  HandPair p;
  PairBlock<Law> b(8);
  for (int c = 0; c < 4; ++c) { // lanes past the contact name pair 0 too
    b.entry[c] = 0;
    b.lo[c] = 0;
    b.hi[c] = 1;
  }
  gather_four<Law, false>(p.pos.data(), p.motion.data(), p.pl, 0, 0, 0, p.history.data(),
                          PairLanes<Law>(b));
  expect_hand_lanes(b);
}

TEST(PairScatter, FourAtATimeLoadsAHandWorkedContact) {
  check_hand_scatter(
      [](const PairBlock<Law>& b, const ScatterTo<true>& to) { scatter_four<Law>(b, 0, 1, to); });
}

// Random grains and a random block of 203 contacts (rows of 1-5 contacts,
// partners later in the list, about one in four in a later group, periodic
// shifts of -1, 0 or 1): the four-wide versions must give the one at a time's
// lanes, loads and slots, bit for bit.
template <bool Periodic> void compare_on_a_random_block() {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::uint32_t n = 300;
  const int count = 203;
  std::vector<GrainPos> pos(n);
  std::vector<GrainMotion> motion(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    pos[i] = {4e-3 * u(rng), 4e-3 * u(rng), 4e-3 * u(rng), 0.5e-3 + 0.1e-3 * u(rng)};
    motion[i] = {u(rng),      u(rng),      u(rng),      1000 + 100 * u(rng),
                 50 * u(rng), 50 * u(rng), 50 * u(rng), 1e6};
  }
  PairList pl;
  PairBlock<Law> a(256), b(256);
  std::uint32_t cross = 0;
  for (int c = 0; c < count; ++c) {
    const std::uint32_t i = static_cast<std::uint32_t>(c / 3);
    const std::uint32_t j = i + 1 + static_cast<std::uint32_t>(rng() % (n - i - 1));
    pl.partner.push_back(j);
    pl.shift_x.push_back(static_cast<std::int8_t>(Periodic ? int(rng() % 3) - 1 : 0));
    pl.shift_y.push_back(static_cast<std::int8_t>(Periodic ? int(rng() % 3) - 1 : 0));
    a.entry[c] = static_cast<std::uint32_t>(c);
    a.lo[c] = i;
    a.hi[c] = j;
    a.slot[c] = rng() % 4 == 0 ? cross++ : kInGroup;
  }
  for (int c = count; c < count + kRowTestPad; ++c)
    a.entry[c] = a.lo[c] = a.hi[c] = 0;
  std::vector<double> history(std::size_t(count) * H);
  for (double& h : history)
    h = 1e-5 * u(rng);
  b.entry = a.entry;
  b.lo = a.lo;
  b.hi = a.hi;
  b.slot = a.slot;
  const double lx = 8e-3, ly = 6e-3;
  for (int c = 0; c < count; ++c)
    gather_contact<Law, Periodic>(pos.data(), motion.data(), pl, lx, ly, c, history.data(),
                                  PairLanes<Law>(a));
  for (int c = 0; c < count; c += 4)
    gather_four<Law, Periodic>(pos.data(), motion.data(), pl, lx, ly, c, history.data(),
                               PairLanes<Law>(b));
  const auto same = [count](const std::vector<double>& x, const std::vector<double>& y) {
    return std::memcmp(x.data(), y.data(), sizeof(double) * std::size_t(count)) == 0;
  };
  EXPECT_TRUE(same(a.dx, b.dx) && same(a.dy, b.dy) && same(a.dz, b.dz));
  EXPECT_TRUE(same(a.rsq, b.rsq) && same(a.sum_r, b.sum_r));
  EXPECT_TRUE(same(a.vrx, b.vrx) && same(a.vry, b.vry) && same(a.vrz, b.vrz));
  EXPECT_TRUE(same(a.inv_mass_sum, b.inv_mass_sum));
  EXPECT_TRUE(same(a.sx, b.sx) && same(a.sy, b.sy) && same(a.sz, b.sz));
  for (int q = 0; q < H; ++q)
    EXPECT_TRUE(same(a.history[q], b.history[q])) << q;
  // The scatter, from random loads on the same block.
  for (auto* lane : {&a.fx, &a.fy, &a.fz, &a.gx, &a.gy, &a.gz})
    for (int c = 0; c < count; ++c)
      (*lane)[std::size_t(c)] = u(rng);
  for (int c = 0; c < count; ++c)
    a.delta[std::size_t(c)] = 1e-4 * (1 + u(rng));
  for (auto lane :
       {&PairBlock<Law>::fx, &PairBlock<Law>::fy, &PairBlock<Law>::fz, &PairBlock<Law>::gx,
        &PairBlock<Law>::gy, &PairBlock<Law>::gz, &PairBlock<Law>::delta})
    b.*lane = a.*lane;
  std::vector<GrainLoad<true>> load_a(n), load_b(n);
  for (std::uint32_t i = 0; i < n; ++i)
    load_a[i] = {u(rng), u(rng), u(rng), u(rng), u(rng), u(rng)};
  load_b = load_a;
  std::vector<double> buffer_a(std::size_t(cross) * B, 0.0), buffer_b = buffer_a;
  for (int c = 0; c < count; ++c)
    scatter_contact<Law>(a, c, {load_a.data(), buffer_a.data(), pos.data(), kInGroup});
  for (int c = 0; c < count; c += 4)
    scatter_four<Law>(b, c, std::min(4, count - c),
                      {load_b.data(), buffer_b.data(), pos.data(), kInGroup});
  EXPECT_EQ(std::memcmp(load_a.data(), load_b.data(), sizeof(GrainLoad<true>) * n), 0);
  EXPECT_EQ(buffer_a, buffer_b);
  EXPECT_GT(cross, 30u);
}

TEST(PairGather, FourAtATimeMatchesOneAtATimeOnARandomBlock) {
  compare_on_a_random_block<false>();
}
TEST(PairGather, FourAtATimeMatchesOneAtATimeAcrossPeriodicImages) {
  compare_on_a_random_block<true>();
}
#endif

} // namespace
} // namespace hf
