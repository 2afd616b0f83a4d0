// pile_surface, the hopper's probe of the pile under its box, on hand-made
// packings whose answer follows from their geometry: a simple cubic lattice
// of spacing d fills each bin of height d with one layer at the solid
// fraction pi / 6 = 0.52, above the probe's 0.25.
#include "boundary/HopperSurface.hpp"

#include <gtest/gtest.h>

namespace hf {
namespace {
constexpr double d = 0.004; // grain diameter [m]

SurfaceProbe probe() {
  SurfaceProbe p;
  p.x_min = 0;
  p.x_max = 0.04; // 5 columns of 2 d
  p.width = 0.02; // 5 grains across
  p.column = 2 * d;
  p.layer = d;
  p.z_top = 0.2;
  p.falling_vz = -0.75; // released at -1.5 m/s
  return p;
}

// Layers [from, to) of a simple cubic lattice over x in [x0, x1), at v_z.
void lattice(ParticleStore& s, double x0, double x1, int from, int to, double vz) {
  for (int k = from; k < to; ++k)
    for (double x = x0 + d / 2; x < x1; x += d)
      for (int j = 0; j < 5; ++j) {
        ParticleInit g;
        g.position = Vec3(x, d / 2 + j * d, d / 2 + k * d);
        g.velocity = Vec3(0.3, 0, vz);
        g.radius = d / 2;
        g.density = 2500;
        s.add(g);
      }
}
} // namespace

TEST(PileSurface, IsTheTopOfALatticeBedAndZeroWithoutOne) {
  ParticleStore s;
  EXPECT_EQ(pile_surface(s, probe()), 0.0);
  lattice(s, 0, 0.04, 0, 7, 0.0);
  EXPECT_DOUBLE_EQ(pile_surface(s, probe()), 7 * d);
}

TEST(PileSurface, LooseGrainsAndTheFallingStreamDoNotLiftIt) {
  ParticleStore s;
  lattice(s, 0, 0.04, 0, 7, 0.0);
  // One grain per bin of 2 d x 5 d x d: solid fraction (pi / 6) / 10 = 0.05.
  for (double x = d; x < 0.04; x += 2 * d) {
    ParticleInit g;
    g.position = Vec3(x, 0.01, 12.5 * d);
    g.radius = d / 2;
    g.density = 2500;
    s.add(g);
  }
  lattice(s, 0, 0.04, 15, 25, -1.5); // a dense stream still falling
  EXPECT_DOUBLE_EQ(pile_surface(s, probe()), 7 * d);
}

TEST(PileSurface, LandedGrainsCountAndTheHighestColumnSetsIt) {
  ParticleStore s;
  lattice(s, 0, 0.04, 0, 3, 0.0);
  lattice(s, 0, 0.016, 3, 9, -0.5); // a mound over the first two columns, landed
  EXPECT_DOUBLE_EQ(pile_surface(s, probe()), 9 * d);
  // Nothing at or above z_top is looked at: the probe sees the box's underside.
  SurfaceProbe low = probe();
  low.z_top = 5 * d;
  EXPECT_DOUBLE_EQ(pile_surface(s, low), 5 * d);
}

TEST(PileSurface, GrainsOutsideTheFootprintAreNotCounted) {
  ParticleStore s;
  lattice(s, 0.04, 0.08, 0, 9, 0.0); // a bed downstream of the box
  lattice(s, 0, 0.04, 0, 2, 0.0);
  EXPECT_DOUBLE_EQ(pile_surface(s, probe()), 2 * d);
}

} // namespace hf
