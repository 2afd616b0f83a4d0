#pragma once
// Flat walls: geometry that particles touch (boundaries, which add or remove them:
// BoundaryOperator.hpp).
#include "core/Plane.hpp"
#include "core/Vec3.hpp"

#include <vector>

namespace hf {

// Index of the first wall that p is not strictly inside of (distance <= 0
// along its normal), or -1 if p is inside every wall.
int first_wall_behind(const std::vector<Plane>& walls, const Vec3& p);

// Returns the unit normal, or throws std::invalid_argument for a zero vector.
Vec3 unit_normal(const Vec3& n);

} // namespace hf
