#pragma once
#include "scene/SceneSpec.hpp"
#include "sim/Simulation.hpp"

#include <memory>

namespace hf {

// Quantities derived from a scene before it runs (`heapflow info`).
struct DerivedQuantities {
  double t_c = 0;            // collision time of the stiffest contact [s]
  double m_eff_stiffest = 0; // its reduced mass [kg]
  double c_n_stiffest = 0;   // its normal damping coefficient [kg/s]
  double m_eff_pair_min = 0; // smallest free-free reduced mass [kg] (0 if < 2 free grains)
  double m_eff_wall_min = 0; // smallest free-wall/frozen reduced mass [kg] (0 if none)
  double dt = 0;             // [s]
  std::int64_t steps = 0;
  double skin = 0;             // [m]
  double r_min = 0, r_max = 0; // [m]
  std::size_t particles = 0, frozen = 0;
};

struct BuiltScene {
  std::unique_ptr<Simulation> sim;
  DerivedQuantities derived;
};

// Generates the particles (seeded), resolves the contact law and time step,
// and makes the Simulation. Throws InputError for scenes that cannot run,
// among them one whose grains at the start would need more memory than
// memory_limit() (estimated at kBytesPerGrain each, before allocating).
BuiltScene build(const SceneSpec& spec);

// Measured 490-494 bytes a grain on the benchmark scenes
// (docs/performance.md); with the neighbour lists' slack, 600.
inline constexpr double kBytesPerGrain = 600;
// The most grains a scene holds at once: those it starts with, plus what a
// hopper may insert (at most the channel below the hopper's top at packing
// 0.74), and the key that asks for most of them (docs/scene-format.md).
struct GrainBound {
  double grains = 0;
  std::string key;
};
GrainBound grains_at_most(const SceneSpec& spec);
// The machine's physical memory unless set (`heapflow run --max-memory`) [bytes].
double memory_limit();
void set_memory_limit(double bytes);

} // namespace hf
