#pragma once
// Flat walls: geometry that particles touch (design.md: walls vs boundaries).
#include "core/Plane.hpp"
#include "core/Vec3.hpp"

#include <vector>

namespace hf {

// True if p lies on the inner side of every wall, by at least `margin` [m].
bool inside_walls(const std::vector<Plane>& walls, const Vec3& p, double margin = 0.0);

// Returns the unit normal, or throws std::invalid_argument for a zero vector.
Vec3 unit_normal(const Vec3& n);

} // namespace hf
