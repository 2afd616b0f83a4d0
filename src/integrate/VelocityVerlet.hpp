#pragma once
// Velocity Verlet for translation and rotation (Allen & Tildesley, sec. 3.2),
// split as LAMMPS fix nve/sphere does: the force pass runs between the halves
// and sees the half-step velocities.
#include "core/ParticleStore.hpp"
#include "core/RowSplit.hpp"

#include <vector>

namespace hf {

// v += dt/2 F/m; x += dt v; w += dt/2 T/I (rotation only when something makes
// torque). Frozen grains have 1/m = 1/I = 0 and v = 0, so they stay put.
// Returns the largest squared displacement from the reference positions [m^2],
// used to decide when the neighbour list must be rebuilt. `split` says which
// particles each thread takes.
double verlet_first_half(ParticleStore& s, double dt, bool rotation,
                         const std::vector<double>& ref_x, const std::vector<double>& ref_y,
                         const std::vector<double>& ref_z, const RowSplit& split = {});
// verlet_second_half, then the next step's verlet_first_half, in one pass
// over the grains: the same result bit for bit, for the steps between which
// nothing else touches the grains (v, w, F, T, 1/m and 1/I are read once
// instead of twice, and v and w written once).
double verlet_second_then_first(ParticleStore& s, double dt, bool rotation,
                                const std::vector<double>& ref_x, const std::vector<double>& ref_y,
                                const std::vector<double>& ref_z, const RowSplit& split = {});
// v += dt/2 F/m; w += dt/2 T/I.
void verlet_second_half(ParticleStore& s, double dt, bool rotation, const RowSplit& split = {});

} // namespace hf
