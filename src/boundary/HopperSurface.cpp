#include "boundary/HopperSurface.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace hf {

double pile_surface(const ParticleStore& s, const SurfaceProbe& p) {
  const int columns = std::max(1, int(std::ceil((p.x_max - p.x_min) / p.column)));
  const double column = (p.x_max - p.x_min) / columns; // <= p.column [m]
  const int layers = std::max(1, int(std::ceil(p.z_top / p.layer)));
  std::vector<double> solid(std::size_t(columns) * layers, 0.0); // grain volume per bin [m^3]
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.x[i] < p.x_min || s.x[i] >= p.x_max || s.z[i] < 0 || s.z[i] >= p.z_top) continue;
    if (s.vz[i] <= p.falling_vz) continue;
    const int c = std::min(columns - 1, int((s.x[i] - p.x_min) / column));
    const int l = std::min(layers - 1, int(s.z[i] / p.layer));
    const double r = s.radius[i];
    solid[std::size_t(c) * layers + l] += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
  const double bin_volume = column * p.width * p.layer; // [m^3]
  int top = -1;
  for (int c = 0; c < columns; ++c)
    for (int l = layers - 1; l > top; --l)
      if (solid[std::size_t(c) * layers + l] >= p.dense * bin_volume) {
        top = l;
        break;
      }
  return (top + 1) * p.layer;
}

} // namespace hf
