// linear_history keeps the tangential spring across neighbour rebuilds, also
// when the rebuild sorts the particles and the pair's order flips.
#include "contact/Registry.hpp"
#include "contact/Restitution.hpp"
#include "support/TestSupport.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <sstream>

namespace hf {
namespace {

// An oblique collision: particle 0 comes from +x, offset in y, so the
// tangential spring loads.
const std::vector<std::string> kOblique = {"contact.tangential=linear_history",
                                           "contact.mu=0.5",
                                           "neighbor.sort_every=1",
                                           "particles.0.position=[0.000505, 0.0003, 0]",
                                           "particles.0.velocity=[-0.5, 0, 0]",
                                           "particles.1.position=[-0.000505, 0, 0]",
                                           "particles.1.velocity=[0.5, 0, 0]"};

double max_abs_history(const ContactPass& c) {
  std::ostringstream out;
  c.write_history(out);
  const std::string bytes = out.str();
  double worst = 0;
  // Two blocks, each a uint64 count followed by that many doubles.
  std::size_t at = 0;
  while (at + 8 <= bytes.size()) {
    std::uint64_t count;
    std::memcpy(&count, bytes.data() + at, 8);
    at += 8;
    for (std::uint64_t k = 0; k < count; ++k, at += 8) {
      double v;
      std::memcpy(&v, bytes.data() + at, 8);
      worst = std::max(worst, std::fabs(v));
    }
  }
  return worst;
}

bool in_contact(const Simulation& sim) {
  const ParticleStore& s = sim.particles();
  const double dx = s.x[0] - s.x[1], dy = s.y[0] - s.y[1], dz = s.z[0] - s.z[1];
  return std::sqrt(dx * dx + dy * dy + dz * dz) < s.radius[0] + s.radius[1];
}

} // namespace

TEST(History, ForcedRebuildMidContactChangesNothing) {
  BuiltScene a = test::build_scene("binary_collision", kOblique);
  BuiltScene b = test::build_scene("binary_collision", kOblique);
  const std::int64_t total = a.derived.steps;
  std::int64_t k = 0;
  while (!in_contact(*b.sim)) {
    b.sim->step(1);
    ++k;
  }
  b.sim->step(300); // well into the contact (1000 steps per collision)
  k += 300;
  ASSERT_TRUE(in_contact(*b.sim));
  ASSERT_GT(max_abs_history(b.sim->contact()), 1e-9) << "tangential spring not loaded";
  const std::int64_t rebuilds = b.sim->rebuild_count();
  b.sim->rebuild_neighbors();
  EXPECT_EQ(b.sim->rebuild_count(), rebuilds + 1);
  b.sim->step(total - k);
  a.sim->step(total);
  EXPECT_EQ(a.sim->state_sha256(), b.sim->state_sha256());
  // The collision must have spun the grains up, or there was nothing to keep.
  const auto& s = a.sim->particles();
  EXPECT_GT(std::fabs(s.wz[0]), 1.0);
}

TEST(History, CarriedWithFlippedSignWhenTheSortSwapsAPair) {
  // Two grains in contact, sliding past each other. Pass A keeps its list; pass
  // B is rebuilt after the particles were reordered (the pair's i and j swap),
  // so its history must come across negated. Both then evaluate again: the
  // forces on each grain must agree bit for bit.
  ContactChoice choice;
  choice.tangential = "linear_history";
  ContactInputs params = contact_defaults(); // k_t = 2/7 k_n
  params.set("k_n", 1e4);
  params.set("restitution", restitution_from_damping_ratio(0.28));
  params.set("mu", 0.5);
  auto make_store = [](bool swapped) {
    ParticleStore s;
    ParticleInit a, b;
    a.position = Vec3(0, 0, 0);
    a.velocity = Vec3(0, 0.3, 0);
    b.position = Vec3(0.00099, 0.0001, 0);
    b.velocity = Vec3(0, -0.3, 0.1);
    b.angular_velocity = Vec3(5, 0, 1);
    for (auto* p : {&a, &b}) {
      p->radius = 0.0005;
      p->density = 2500;
    }
    if (swapped) std::swap(a, b);
    s.add(a);
    s.add(b);
    return s;
  };
  auto lists = [](const ParticleStore& s, PairList& pl, WallList& wl) {
    CellGrid grid;
    grid.bin(s, 0.0012, PeriodicBox{});
    build_pair_list(s, grid, 1e-4, PeriodicBox{}, pl);
    build_wall_list(s, {}, 1e-4, wl);
  };
  ParticleStore sa = make_store(false), sb = make_store(false);
  PairList pa, pb, pb_swapped;
  WallList wa, wb, wb_swapped;
  lists(sa, pa, wa);
  lists(sb, pb, wb);
  auto pass_a = make_contact_pass(choice, params, false, false);
  auto pass_b = make_contact_pass(choice, params, false, false);
  const std::vector<std::uint32_t> identity = {0, 1};
  pass_a->carry_history(PairList{}, WallList{}, pa, wa, identity);
  pass_b->carry_history(PairList{}, WallList{}, pb, wb, identity);
  const ForceContext ca{&pa, &wa, nullptr, Vec3::Zero(), 1e-6, PeriodicBox{}};
  const ForceContext cb{&pb, &wb, nullptr, Vec3::Zero(), 1e-6, PeriodicBox{}};
  for (int k = 0; k < 3; ++k) { // load the spring
    pass_a->compute(sa, ca);
    pass_b->compute(sb, cb);
  }
  ASSERT_GT(max_abs_history(*pass_b), 1e-9);
  // Reorder B's particles: new index 0 is old 1.
  sb.permute({1, 0});
  lists(sb, pb_swapped, wb_swapped);
  ASSERT_EQ(pb_swapped.pairs(), 1u);
  pass_b->carry_history(pb, wb, pb_swapped, wb_swapped, {1, 0});
  const ForceContext cs{&pb_swapped, &wb_swapped, nullptr, Vec3::Zero(), 1e-6, PeriodicBox{}};
  pass_a->compute(sa, ca);
  pass_b->compute(sb, cs);
  for (std::int64_t id = 0; id < 2; ++id) {
    const auto i = sa.index_of(id), j = sb.index_of(id);
    EXPECT_EQ(sa.fx[i], sb.fx[j]);
    EXPECT_EQ(sa.fy[i], sb.fy[j]);
    EXPECT_EQ(sa.fz[i], sb.fz[j]);
    EXPECT_EQ(sa.tx[i], sb.tx[j]);
    EXPECT_EQ(sa.ty[i], sb.ty[j]);
    EXPECT_EQ(sa.tz[i], sb.tz[j]);
  }
}

} // namespace hf
