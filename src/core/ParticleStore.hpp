#pragma once
// Structure-of-arrays particle storage: one contiguous array per field, so the
// hot loops stream exactly the fields they use.
#include "core/Vec3.hpp"

#include <cstdint>
#include <istream>
#include <ostream>
#include <vector>

namespace hf {

enum class ParticleState : std::uint8_t { free = 0, frozen = 1 };

// What a new particle is made of; the store derives mass and inertia.
struct ParticleInit {
  Vec3 position{0, 0, 0};         // [m]
  Vec3 velocity{0, 0, 0};         // [m/s]
  Vec3 angular_velocity{0, 0, 0}; // [rad/s]
  double radius = 0;              // [m]
  double density = 0;             // [kg/m^3]
  std::uint16_t material = 0;
  ParticleState state = ParticleState::free;
};

struct ParticleStore {
  // Kinematics.
  std::vector<double> x, y, z;    // position [m]
  std::vector<double> vx, vy, vz; // velocity [m/s]
  std::vector<double> wx, wy, wz; // angular velocity [rad/s]
  // Loads, rewritten by the force passes every step.
  std::vector<double> fx, fy, fz; // force [N]
  std::vector<double> tx, ty, tz; // torque [N m]
  // Properties.
  std::vector<double> radius;      // [m]
  std::vector<double> mass;        // [kg]
  std::vector<double> inv_mass;    // [1/kg]; 0 for a frozen grain (infinite mass)
  std::vector<double> inv_inertia; // [1/(kg m^2)]; solid sphere I = 2/5 m R^2; 0 if frozen
  std::vector<std::uint16_t> material;
  std::vector<ParticleState> state;
  std::vector<std::int64_t> id; // stable id, kept through sorting and removal

  std::size_t size() const { return x.size(); }
  // Adds a particle and returns its stable id (ids count up from 0).
  std::int64_t add(const ParticleInit& p);
  // Reorders every array: new index k holds what was at new_to_old[k]. A
  // particle not listed is removed (its id is never reused).
  void permute(const std::vector<std::uint32_t>& new_to_old);
  // Index of a stable id, or -1 if absent.
  std::int64_t index_of(std::int64_t stable_id) const;
  std::size_t count_free() const;
  // Every array and the id bookkeeping, bit for bit (checkpoints).
  void write(std::ostream& out) const;
  void read(std::istream& in);

private:
  std::vector<std::int64_t> m_index_of_id; // stable id -> index, -1 when gone
  std::int64_t m_next_id = 0;
};

} // namespace hf

namespace hf {
// Loops over fewer items than this run on one thread: below it, starting the
// OpenMP team costs more than the work (a two-grain collision would run 3x
// slower on 2 threads). Results do not depend on it.
constexpr std::size_t kParallelMin = 1024;

// Kinetic energy of the free grains, translation + rotation [J]:
// sum of m v^2 / 2 + I w^2 / 2.
double kinetic_energy(const ParticleStore& s);
} // namespace hf
