#pragma once
// Where the pile under the hopper's box ends, so that the box can follow it
// (hopper.surface_gap): the paper's hopper pours onto the heap's upstream end
// (Taberlet et al., EPL, Super stable heap growth, Sec. 3), whereas a box
// fixed high above the base drops the early grains from tens of grain
// diameters, and the tilted gravity carries them a fall height times tan theta
// downstream before they land.
#include "core/ParticleStore.hpp"

namespace hf {

struct SurfaceProbe {
  double x_min = 0, x_max = 0; // the box's footprint along the channel [m]
  double width = 0;            // across the channel [m]
  double column = 0;           // footprint split into columns at most this long [m]
  double layer = 0;            // each column binned in height by this [m]
  double z_top = 0;            // nothing at or above this is looked at [m]
  // A grain belongs to the pile unless it is still falling from the box: a
  // grain released at v_z = -u only falls faster in free flight, so v_z above
  // -u/2 means it has landed or been stopped by a collision [m/s].
  double falling_vz = 0;
  double dense = 0.25; // solid fraction of a bin that counts as pile [-]
};

// The height [m] of the top of the highest bin, over all columns, whose
// solid fraction of pile grains is at least `dense`; 0 when there is none.
// Loose grains (a bounce, a stray in the stream) fill no bin to that fraction,
// so they do not lift the surface.
double pile_surface(const ParticleStore& s, const SurfaceProbe& p);

} // namespace hf
