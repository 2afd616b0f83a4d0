#pragma once
// A frame of the particle state as plain arrays: what run.h5 /frames/NNNNNN
// holds and what render/ draws (ARCHITECTURE.md, io/).
#include <cstdint>
#include <string>
#include <vector>

namespace hf {

class Simulation;

// One frame as written by RunWriter; positions and velocities are xyz rows.
struct FrameView {
  double time = 0;                                          // [s]
  std::int64_t step = 0;                                    // [-]
  std::vector<double> position, velocity, angular_velocity; // (N, 3) [m], [m/s], [rad/s]
  std::vector<double> speed, radius;                        // (N) [m/s], [m]
  std::vector<std::int64_t> id;
  std::vector<std::uint8_t> state; // 0 free, 1 frozen
  std::size_t size() const { return radius.size(); }
  // A per-particle field by name: speed, vx, vy, vz, radius, id, state.
  // Throws std::invalid_argument naming the allowed fields otherwise.
  std::vector<double> field(const std::string& name) const;
};

// The simulation's current state as a frame.
FrameView frame_view(const Simulation& sim);

} // namespace hf
