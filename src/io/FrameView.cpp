#include "io/FrameView.hpp"

#include "sim/Simulation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hf {

std::vector<double> FrameView::field(const std::string& name) const {
  const std::size_t n = size();
  std::vector<double> out(n);
  auto column = [&](const std::vector<double>& rows, int c) {
    for (std::size_t i = 0; i < n; ++i)
      out[i] = rows[3 * i + static_cast<std::size_t>(c)];
  };
  if (name == "speed") return speed;
  if (name == "radius") return radius;
  if (name == "vx")
    column(velocity, 0);
  else if (name == "vy")
    column(velocity, 1);
  else if (name == "vz")
    column(velocity, 2);
  else if (name == "id")
    std::copy(id.begin(), id.end(), out.begin());
  else if (name == "state")
    std::copy(state.begin(), state.end(), out.begin());
  else
    throw std::invalid_argument("unknown particle field '" + name +
                                "' (allowed: speed, vx, vy, vz, radius, id, state)");
  return out;
}

FrameView frame_view(const Simulation& sim) {
  const ParticleStore& s = sim.particles();
  const std::size_t n = s.size();
  FrameView f;
  f.time = sim.time();
  f.step = static_cast<std::int64_t>(sim.step_count());
  f.position.resize(3 * n);
  f.velocity.resize(3 * n);
  f.angular_velocity.resize(3 * n);
  f.speed.resize(n);
  f.state.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    f.position[3 * i] = s.x[i];
    f.position[3 * i + 1] = s.y[i];
    f.position[3 * i + 2] = s.z[i];
    f.velocity[3 * i] = s.vx[i];
    f.velocity[3 * i + 1] = s.vy[i];
    f.velocity[3 * i + 2] = s.vz[i];
    f.angular_velocity[3 * i] = s.wx[i];
    f.angular_velocity[3 * i + 1] = s.wy[i];
    f.angular_velocity[3 * i + 2] = s.wz[i];
    f.speed[i] = std::sqrt(s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]);
    f.state[i] = static_cast<std::uint8_t>(s.state[i]);
  }
  f.radius = s.radius;
  f.id = s.id;
  return f;
}

} // namespace hf
