#pragma once
// The divergence guard (issue: hard cases stay numerically sound). In a
// scene that only dissipates (no hopper or outlet adds or removes energy),
// the total energy E = kinetic (translation + rotation) + gravitational +
// normal elastic (k_n delta^2 / 2 per pair and wall contact) cannot rise.
// A rise beyond `tolerance` times the largest kinetic energy seen so far
// means the time step does not resolve the contacts: the run stops with a
// message rather than finishing with wrong numbers. It is on when a scene
// sets time.allow_coarse_dt (waiving the dt <= t_c/10 rule) or
// time.energy_guard. (Tangential spring energy is not counted: releasing it
// can raise E a little, which the tolerance covers.)
#include "sim/Simulation.hpp"

#include <optional>
#include <string>

namespace hf {

struct EnergyBalance {
  double kinetic = 0, gravitational = 0, elastic = 0; // [J]
  double total() const { return kinetic + gravitational + elastic; }
};

// k_n [N/m]: the Hooke stiffness of pairs and walls.
EnergyBalance energy_balance(const Simulation& sim, double k_n);

class EnergyGuard {
public:
  EnergyGuard(double k_n, double tolerance) : m_k_n(k_n), m_tolerance(tolerance) {}
  // Returns a message when the energy rose too far since its lowest value.
  std::optional<std::string> check(const Simulation& sim);

private:
  double m_k_n, m_tolerance;
  double m_lowest = 0, m_kinetic_max = 0;
  std::int64_t m_lowest_step = 0;
  bool m_started = false;
};

} // namespace hf
