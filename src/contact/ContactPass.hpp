#pragma once
// The interface the simulation sees: one virtual call per pass per step, none
// per contact. Implementations are ContactForcePass<Law, ...> instantiations
// chosen once by the registry.
#include "contact/ModelDecl.hpp"
#include "core/ParticleStore.hpp"
#include "core/PeriodicBox.hpp"
#include "core/Plane.hpp"
#include "core/RowSplit.hpp"
#include "core/Vec3.hpp"
#include "neighbor/NeighborList.hpp"

#include <cstdint>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

namespace hf {

struct ForceContext {
  const PairList* pairs;
  const WallList* walls;
  const std::vector<Plane>* planes;
  Vec3 gravity; // [m/s^2]
  double dt;    // [s]
  PeriodicBox box;
};

class ContactPass {
public:
  virtual ~ContactPass() = default;
  // Sets every particle's force and torque: gravity, pair contacts, wall
  // contacts. Two passes, timed apart by the step profile: the pairs (each
  // added to both grains within a row group, or to a buffer slot when the
  // partner is in a later group), then each particle's buffer slots and walls.
  void compute(ParticleStore& store, const ForceContext& ctx) {
    compute_pair_forces(store, ctx);
    reduce_forces(store, ctx);
  }
  virtual void compute_pair_forces(ParticleStore& store, const ForceContext& ctx) = 0;
  virtual void reduce_forces(ParticleStore& store, const ForceContext& ctx) = 0;
  // After a neighbour rebuild: carries the history of each contact present in
  // both lists. new_to_old maps new particle indices to those of the old lists.
  virtual void carry_history(const PairList& old_pairs, const WallList& old_walls,
                             const PairList& new_pairs, const WallList& new_walls,
                             const std::vector<std::uint32_t>& new_to_old) = 0;
  // The rows each thread took in the last pair pass (the per-particle loops
  // follow it: core/RowSplit.hpp).
  virtual const RowSplit& row_split() const = 0;
  virtual std::string law_name() const = 0;
  virtual std::vector<std::string> passes() const = 0;
  virtual bool produces_torque() const = 0;
  // The law's collision time for a contact of reduced mass m* [kg] and radius
  // R* [m] (the time step comes from it; the shortest over the pairs of
  // materials), and its elastic energy [J] at overlap delta [m] between
  // grains of materials i and j (the energy guard, app/EnergyGuard.hpp).
  virtual ContactTime collision_time(const ContactPair& c) const = 0;
  virtual double elastic_energy(double delta, double r_eff, int material_i,
                                int material_j) const = 0;
  // What the law derived from the scene's numbers (e -> damping ratio), by name.
  virtual std::vector<std::pair<std::string, double>> derived_parameters() const = 0;
  virtual int history_per_contact() const = 0; // doubles per contact, 0 if none
  virtual std::size_t history_bytes() const = 0;
  virtual std::size_t buffer_bytes() const = 0;
  // Raw history for checkpoints.
  virtual void write_history(std::ostream& out) const = 0;
  virtual void read_history(std::istream& in) = 0;
};

} // namespace hf
