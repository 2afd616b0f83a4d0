#pragma once
#include "core/Vec3.hpp"

#include <string>

namespace hf {

// An infinite flat wall. Particles live on the side the normal points to.
struct Plane {
  Vec3 point{0, 0, 0};  // a point on the plane [m]
  Vec3 normal{0, 0, 1}; // unit normal, into the domain [-]
  // Set only while Simulation::move_wall moves it: the contact laws see the
  // grain's velocity relative to the wall.
  Vec3 velocity{0, 0, 0}; // [m/s]
  std::string name;
};

} // namespace hf
