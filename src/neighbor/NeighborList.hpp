#pragma once
// Verlet lists with a skin: pairs (and particle-wall candidates) closer than
// their contact distance plus the skin. Valid until some particle has moved half
// the skin since the build (Allen & Tildesley, Computer Simulation of Liquids,
// sec. 5.3).
#include "core/ParticleStore.hpp"
#include "core/PeriodicBox.hpp"
#include "core/Plane.hpp"
#include "neighbor/CellGrid.hpp"

#include <cstdint>
#include <vector>

namespace hf {

// Half list in compressed rows: pair k = (i, partner[k]) for k in
// [row_start[i], row_start[i+1]), each unordered pair once, i < partner
// (the contact pass indexes the pairs it needs in reverse itself).
struct PairList {
  std::vector<std::uint32_t> row_start{0};
  std::vector<std::uint32_t> partner;
  // Periodic image: dx = x_i - x_j + shift_x * L_x. With a periodic box, both
  // have kShiftPad zero bytes past the last pair (the row tests of
  // contact/RowTest.hpp read four or eight at a time); without one, both are empty.
  std::vector<std::int8_t> shift_x, shift_y;
  std::size_t pairs() const { return partner.size(); }
};
inline constexpr std::size_t kShiftPad = 8;

// Particle-wall candidates in compressed rows, wall[k] for k in [row_start[i], row_start[i+1]).
struct WallList {
  std::vector<std::uint32_t> row_start{0};
  std::vector<std::uint16_t> wall;
  std::size_t candidates() const { return wall.size(); }
};

// Moves particles that left a periodic box back into it (done only at rebuilds,
// so the image shifts stored in the pair list stay valid in between).
void wrap_periodic(ParticleStore& store, const PeriodicBox& box);

void build_pair_list(const ParticleStore& store, const CellGrid& grid, double skin,
                     const PeriodicBox& box, PairList& out);
void build_wall_list(const ParticleStore& store, const std::vector<Plane>& walls, double skin,
                     WallList& out);

// Largest squared displacement since positions were recorded in ref_x/y/z [m^2].
double max_displacement_sq(const ParticleStore& store, const std::vector<double>& ref_x,
                           const std::vector<double>& ref_y, const std::vector<double>& ref_z);

} // namespace hf
