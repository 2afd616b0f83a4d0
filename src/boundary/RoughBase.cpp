#include "boundary/RoughBase.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace hf {

std::vector<ParticleInit> rough_base(const RoughBaseParams& p, Random& rng) {
  const double lx = p.x_max - p.x_min, ly = p.y_max - p.y_min;
  const double r_max = p.radius * (1.0 + p.polydispersity);
  const double target = p.coverage * lx * ly; // disc area to place [m^2]
  const double cell = 2.0 * r_max;
  const int nx = std::max(1, int(std::ceil(lx / cell))),
            ny = std::max(1, int(std::ceil(ly / cell)));
  std::vector<std::vector<std::uint32_t>> cells(std::size_t(nx) * ny);
  std::vector<ParticleInit> out;
  double covered = 0;
  // RSA slows down near its limit; give up after many consecutive misses.
  const long max_misses = 20000;
  long misses = 0;
  while (covered < target) {
    const double r = p.radius * (1.0 + p.polydispersity * rng.uniform(-1.0, 1.0));
    const double x = rng.uniform(p.x_min, p.x_max);
    const double y = rng.uniform(p.y_min + r, p.y_max - r);
    const int cx = std::clamp(int((x - p.x_min) / cell), 0, nx - 1);
    const int cy = std::clamp(int((y - p.y_min) / cell), 0, ny - 1);
    bool ok = true;
    for (int j = std::max(0, cy - 1); j <= std::min(ny - 1, cy + 1) && ok; ++j)
      for (int i = std::max(0, cx - 1); i <= std::min(nx - 1, cx + 1) && ok; ++i)
        for (std::uint32_t k : cells[std::size_t(j) * nx + i]) {
          const double dx = out[k].position.x() - x, dy = out[k].position.y() - y;
          const double reach = r + out[k].radius;
          if (dx * dx + dy * dy < reach * reach) {
            ok = false;
            break;
          }
        }
    if (!ok) {
      if (++misses > max_misses)
        throw std::runtime_error("rough base: coverage not reached (RSA jammed); lower it");
      continue;
    }
    misses = 0;
    cells[std::size_t(cy) * nx + cx].push_back(static_cast<std::uint32_t>(out.size()));
    ParticleInit g;
    g.position = Vec3(x, y, p.height);
    g.radius = r;
    g.density = p.density;
    g.material = p.material;
    g.state = ParticleState::frozen;
    out.push_back(g);
    covered += std::numbers::pi * r * r;
  }
  return out;
}

} // namespace hf
