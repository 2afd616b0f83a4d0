// The pair pass's candidate test (contact/RowTest.hpp): a row worked out by
// hand, then the four-at-a-time AVX2 version and the eight-at-a-time AVX-512
// one (contact/RowTestAvx512.hpp, where the build has it), which run across
// rows and stop when the block is full, against the one row, one pair at a
// time on many random rows (all must fill the block alike, pair for pair).
#include "contact/RowTest.hpp"
#include "contact/RowTestAvx512.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

namespace hf {
namespace {

constexpr int B = 7, H = 3; // a tangential law's buffer slot and history
constexpr std::uint32_t kInGroup = std::numeric_limits<std::uint32_t>::max();

// One test's state: what the row test reads and writes.
struct Rows {
  std::vector<GrainPos> pos;
  PairList pl;
  std::vector<std::uint8_t> touching;
  std::vector<double> history, buffer;
  std::vector<std::uint32_t> entry, lo, slot;
  RowTestOut out() {
    return {entry.data(),   lo.data(), slot.data(),  touching.data(),
            history.data(), nullptr,   buffer.data()};
  }
};

// Tests row 0's pairs [0, 4) of the hand-worked list; returns the count.
using RowFn = int (*)(const RowTestIn&, Rows&, std::uint32_t& cross);

// Grain 0 at the origin (R = 0.5 mm) with four partners on the x axis: grain 1
// touches (1.0 mm apart, R = 0.55 mm), grain 2 does not (1.2 mm, R = 0.5 mm),
// grain 3 touches and lies in a later group (0.9 mm, R = 0.45 mm), grain 4
// stays apart and had touched: its history and buffer slot are zeroed.
Rows hand_row() {
  Rows r;
  r.pos = {{0, 0, 0, 0.5e-3},
           {1.0e-3, 0, 0, 0.55e-3},
           {0, 1.2e-3, 0, 0.5e-3},
           {0, 0, 0.9e-3, 0.45e-3},
           {0, 0, -1.5e-3, 0.5e-3}};
  r.pl.row_start = {0, 4, 4, 4, 4, 4};
  r.pl.partner = {1, 2, 3, 4};
  r.touching = {1, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1}; // 4 pairs + kRowTestPad
  r.history.assign(4 * H, 7.0);
  r.buffer.assign(2 * B, 9.0);
  r.entry.assign(16, 0);
  r.lo.assign(16, 0);
  r.slot.assign(16, 0);
  return r;
}

void check_hand_row(RowFn fn) {
  Rows r = hand_row();
  std::uint32_t cross = 0;
  const RowTestIn in{r.pos.data(), &r.pl, 0, 0, 3, kInGroup};
  const int count = fn(in, r, cross);
  ASSERT_EQ(count, 2);
  EXPECT_EQ(r.entry[0], 0u);
  EXPECT_EQ(r.entry[1], 2u);
  EXPECT_EQ(r.lo[0], 0u);
  EXPECT_EQ(r.lo[1], 0u);
  EXPECT_EQ(r.slot[0], kInGroup);
  EXPECT_EQ(r.slot[1], 0u); // grains 3 and 4 are in the later group: slots 0 and 1
  EXPECT_EQ(cross, 2u);
  EXPECT_EQ(std::vector<std::uint8_t>(r.touching.begin(), r.touching.begin() + 4),
            (std::vector<std::uint8_t>{1, 0, 1, 0}));
  for (int q = 0; q < H; ++q) {
    EXPECT_EQ(r.history[0 * H + q], 7.0) << "a contact that stays keeps its history";
    EXPECT_EQ(r.history[3 * H + q], 0.0) << "a contact that broke forgets it";
  }
  for (int q = 0; q < B; ++q) {
    EXPECT_EQ(r.buffer[0 * B + q], 9.0);
    EXPECT_EQ(r.buffer[1 * B + q], 0.0) << "the broken contact's slot is zeroed";
  }
  EXPECT_EQ(r.touching[4], 1) << "a flag past the row is kept";
}

TEST(RowTest, OneAtATimeFindsTheContactsOfAHandWorkedRow) {
  check_hand_row([](const RowTestIn& in, Rows& r, std::uint32_t& cross) {
    return test_row_scalar<false, B, H>(in, 0, 0, 4, cross, r.out(), 0);
  });
}

#ifdef HF_SIMD4
// A test over runs of pairs, as test_pairs_avx2 and test_pairs_avx512 are.
using RunFn = int (*)(const RowTestIn&, const PairRows&, std::uint32_t&, std::uint32_t,
                      std::int32_t&, std::uint32_t&, const RowTestOut&, int, int);

// The hand-worked row through a run test, into a block of `capacity` lanes.
int hand_row_in_one_chunk(RunFn fn, int capacity, const RowTestIn& in, Rows& r,
                          std::uint32_t& cross) {
  PairRows rows;
  std::vector<std::int32_t> before;
  rows.index(r.pl, {0}, before);
  EXPECT_EQ(before[0], -1);
  std::uint32_t k = 0;
  std::int32_t at = before[0];
  const int count = fn(in, rows, k, 4, at, cross, r.out(), 0, capacity);
  EXPECT_GE(k, 4u) << "one chunk";
  EXPECT_EQ(at, 0) << "on the first row with pairs";
  return count;
}

TEST(RowTest, FourAtATimeFindsTheContactsOfAHandWorkedRow) {
  check_hand_row([](const RowTestIn& in, Rows& r, std::uint32_t& cross) {
    return hand_row_in_one_chunk(test_pairs_avx2<false, B, H>, 4, in, r, cross);
  });
}
#ifdef HF_SIMD8
TEST(RowTest, EightAtATimeFindsTheContactsOfAHandWorkedRow) {
  check_hand_row([](const RowTestIn& in, Rows& r, std::uint32_t& cross) {
    return hand_row_in_one_chunk(test_pairs_avx512<false, B, H>, 8, in, r, cross);
  });
}
#endif

// Random grains, random rows of 0 to 11 partners, some across periodic
// images, with random touching flags: the run test `fn` (into a block of
// `capacity` lanes) and the one-at-a-time test, run from the same state, must
// leave the same block, flags, history and buffer.
template <bool Periodic> void compare_on_random_rows(RunFn fn, int capacity) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> coord(0.0, 4e-3), radius(0.4e-3, 0.6e-3);
  const std::uint32_t n = 400, group_end = 250;
  Rows a;
  a.pos.resize(n);
  for (auto& p : a.pos)
    p = {coord(rng), coord(rng), coord(rng), radius(rng)};
  for (std::uint32_t i = 0; i < n; ++i) {
    const int len = static_cast<int>(rng() % 12);
    for (int q = 0; q < len && i + 1 < n; ++q) {
      const std::uint32_t j = i + 1 + static_cast<std::uint32_t>(rng() % (n - i - 1));
      a.pl.partner.push_back(j);
      // Across a periodic box, the nearest image, as the neighbour list gives.
      const auto image = [&](double xi, double xj) {
        return static_cast<std::int8_t>(Periodic ? std::lround((xj - xi) / 4e-3) : 0);
      };
      a.pl.shift_x.push_back(image(a.pos[i].x, a.pos[j].x));
      a.pl.shift_y.push_back(image(a.pos[i].y, a.pos[j].y));
    }
    a.pl.row_start.push_back(static_cast<std::uint32_t>(a.pl.partner.size()));
  }
  const std::size_t pairs = a.pl.pairs();
  a.pl.shift_x.resize(pairs + kShiftPad); // as build_pair_list pads them
  a.pl.shift_y.resize(pairs + kShiftPad);
  for (std::size_t k = 0; k < pairs + kRowTestPad; ++k)
    a.touching.push_back(static_cast<std::uint8_t>(rng() % 2));
  a.history.resize(pairs * H);
  for (double& h : a.history)
    h = coord(rng);
  a.buffer.assign(pairs * B, 1.0);
  a.entry.assign(pairs + kRowTestPad, 0);
  a.lo = a.slot = a.entry;
  Rows b = a;
  const double lx = 4e-3, ly = 4e-3;
  std::uint32_t cross_a = 0, cross_b = 0;
  const std::vector<std::uint8_t> before = a.touching;
  int count_a = 0, count_b = 0, contacts = 0, broken = 0;
  const RowTestIn in_a{a.pos.data(), &a.pl, lx, ly, group_end, kInGroup};
  for (std::uint32_t i = 0; i < n; ++i)
    count_a = test_row_scalar<Periodic, B, H>(in_a, i, a.pl.row_start[i], a.pl.row_start[i + 1],
                                              cross_a, a.out(), count_a);
  // The run test: from row 37 (the test's start in a group other than the
  // first), into a block emptied into b's arrays whenever it is full, as the
  // pass flushes it.
  const RowTestIn in_b{b.pos.data(), &b.pl, lx, ly, group_end, kInGroup};
  for (std::uint32_t i = 0; i < 37; ++i)
    count_b = test_row_scalar<Periodic, B, H>(in_b, i, b.pl.row_start[i], b.pl.row_start[i + 1],
                                              cross_b, b.out(), count_b);
  PairRows rows;
  std::vector<std::int32_t> group_before;
  rows.index(b.pl, {0, 37}, group_before);
  std::vector<std::uint32_t> entry(std::size_t(capacity) + kRowTestPad), lo(entry), slot(entry);
  const RowTestOut block{entry.data(),     lo.data(), slot.data(),    b.touching.data(),
                         b.history.data(), nullptr,   b.buffer.data()};
  std::uint32_t k = b.pl.row_start[37];
  std::int32_t r = group_before[1];
  int flushes = 0;
  for (;;) {
    const int count = fn(in_b, rows, k, std::uint32_t(pairs), r, cross_b, block, 0, capacity);
    for (int c = 0; c < count; ++c, ++count_b) {
      b.entry[count_b] = entry[c];
      b.lo[count_b] = lo[c];
      b.slot[count_b] = slot[c];
    }
    if (k >= pairs) break;
    ++flushes;
  }
  ASSERT_GT(flushes, 10);
  ASSERT_EQ(count_a, count_b);
  for (std::size_t k = 0; k < pairs; ++k) {
    contacts += a.touching[k];
    broken += before[k] && !a.touching[k];
  }
  std::printf("%zu pairs: %d contacts, %d just broke, %u in a later group\n", pairs, contacts,
              broken, cross_a);
  ASSERT_GT(contacts, 100);
  ASSERT_GT(broken, 10);
  EXPECT_EQ(cross_a, cross_b);
  for (int c = 0; c < count_a; ++c) {
    ASSERT_EQ(a.entry[c], b.entry[c]) << c;
    ASSERT_EQ(a.lo[c], b.lo[c]) << c;
    ASSERT_EQ(a.slot[c], b.slot[c]) << c;
  }
  EXPECT_EQ(a.touching, b.touching);
  EXPECT_EQ(a.history, b.history);
  EXPECT_EQ(a.buffer, b.buffer);
}

TEST(RowTest, FourAtATimeMatchesOneAtATimeOnRandomRows) {
  compare_on_random_rows<false>(test_pairs_avx2<false, B, H>, 8);
}
TEST(RowTest, FourAtATimeMatchesOneAtATimeAcrossPeriodicImages) {
  compare_on_random_rows<true>(test_pairs_avx2<true, B, H>, 8);
}
#ifdef HF_SIMD8
TEST(RowTest, EightAtATimeMatchesOneAtATimeOnRandomRows) {
  compare_on_random_rows<false>(test_pairs_avx512<false, B, H>, 16);
}
TEST(RowTest, EightAtATimeMatchesOneAtATimeAcrossPeriodicImages) {
  compare_on_random_rows<true>(test_pairs_avx512<true, B, H>, 16);
}
#endif
#endif

} // namespace
} // namespace hf
