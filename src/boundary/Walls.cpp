#include "boundary/Walls.hpp"

#include <stdexcept>

namespace hf {

int first_wall_behind(const std::vector<Plane>& walls, const Vec3& p) {
  for (std::size_t k = 0; k < walls.size(); ++k)
    if (!((p - walls[k].point).dot(walls[k].normal) > 0)) return static_cast<int>(k);
  return -1;
}

Vec3 unit_normal(const Vec3& n) {
  const double len = n.norm();
  if (!(len > 0)) throw std::invalid_argument("normal must not be zero");
  return n / len;
}

} // namespace hf
