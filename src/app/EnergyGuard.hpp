#pragma once
// The divergence guard (issue: hard cases stay numerically sound). In a
// scene that only dissipates (no hopper or outlet adds or removes energy),
// the total energy E = kinetic (translation + rotation) + gravitational +
// normal elastic (the normal law's energy at each pair's and wall contact's
// overlap: k_n delta^2 / 2 for Hooke) cannot rise.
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

// The elastic part from the simulation's own contact law.
EnergyBalance energy_balance(const Simulation& sim);

class EnergyGuard {
public:
  EnergyGuard(const ContactPass& law, double tolerance) : m_law(law), m_tolerance(tolerance) {}
  // Returns a message when the energy rose too far since its lowest value.
  std::optional<std::string> check(const Simulation& sim);

private:
  const ContactPass& m_law;
  double m_tolerance;
  double m_lowest = 0, m_kinetic_max = 0;
  std::int64_t m_lowest_step = 0;
  bool m_started = false;
};

} // namespace hf
