#include "boundary/Walls.hpp"

#include <stdexcept>

namespace hf {

bool inside_walls(const std::vector<Plane>& walls, const Vec3& p, double margin) {
  for (const Plane& w : walls)
    if ((p - w.point).dot(w.normal) < margin) return false;
  return true;
}

Vec3 unit_normal(const Vec3& n) {
  const double len = n.norm();
  if (!(len > 0)) throw std::invalid_argument("normal must not be zero");
  return n / len;
}

} // namespace hf
