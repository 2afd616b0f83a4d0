#pragma once
// The rough base: frozen grains glued at random on the base plane z = 0.
#include "core/ParticleStore.hpp"
#include "core/Random.hpp"

#include <vector>

namespace hf {

struct RoughBaseParams {
  double x_min = 0, x_max = 0; // extent along the channel [m]
  double y_min = 0, y_max = 0; // across the gap [m]
  double radius = 0;           // mean radius [m]
  double polydispersity = 0;   // radii uniform in R (1 +- p) [-]
  double coverage = 0.5;       // projected area fraction covered, (0, 0.54] [-]
  double height = 0;           // height of the centres above the base plane [m]
  double density = 0;          // [kg/m^3] (frozen: only the partner's mass matters)
  std::uint16_t material = 0;
};

// Random sequential addition of non-overlapping discs (in projection) until
// the coverage is reached; 0.547 is the jamming limit of RSA (Feder, J. Theor.
// Biol. 87, 1980), so coverage is refused above 0.54 by the scene loader.
// Grains overlap neither each other nor the side walls y_min, y_max.
std::vector<ParticleInit> rough_base(const RoughBaseParams& p, Random& rng);

} // namespace hf
