#pragma once
// The channel as it is now, not as the scene began it: the front end
// (src/app/SteerSession) moves the side wall y = W and turns gravity,
// g = |g| (sin theta, 0, -cos theta) in the channel frame (x down the slope,
// z normal to the base). Every observer that needs W or theta asks here, so
// that all of them follow a steered channel alike. Without gravity or a side
// wall the scene's values stand.
#include "sim/Simulation.hpp"

#include <cmath>

namespace hf {

// W [m]: where the wall [channel] names "side_yW" is now.
inline double channel_gap_now(const Simulation& sim, double scene_width) {
  for (const Plane& w : sim.walls())
    if (w.name == "side_yW") return w.point.y();
  return scene_width;
}

// theta [rad], from the direction of gravity.
inline double channel_tilt_now(const Simulation& sim, double scene_tilt) {
  const Vec3& g = sim.gravity();
  return g.squaredNorm() > 0 ? std::atan2(g.x(), -g.z()) : scene_tilt;
}

} // namespace hf
