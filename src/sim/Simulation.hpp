#pragma once
// Owns the particle store, the neighbour lists and the force passes, and
// advances them. Observers get a const view (particles(), time()).
#include "boundary/BoundaryOperator.hpp"
#include "contact/ContactPass.hpp"
#include "core/ParticleStore.hpp"
#include "core/PeriodicBox.hpp"
#include "core/Plane.hpp"
#include "neighbor/CellGrid.hpp"
#include "neighbor/NeighborList.hpp"

#include <cstdint>
#include <istream>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace hf {

struct SimulationSetup {
  ParticleStore particles;
  std::vector<Plane> walls;
  Vec3 gravity{0, 0, 0}; // [m/s^2]
  double dt = 0;         // [s]
  double skin = 0;       // Verlet skin [m]
  int sort_every = 20;   // spatial sort every this many rebuilds; 0: never
  PeriodicBox box;
  std::unique_ptr<ContactPass> contact;
  // Hopper, outlet...: applied in this order every boundary_every steps.
  std::vector<std::unique_ptr<BoundaryOperator>> boundaries;
  int boundary_every = 100;
  double r_max_hint = 0; // largest radius that can appear (hopper) [m]
};

// Wall-clock seconds per part of the step, summed while profiling is on
// (bench/, heapflow info does not need it). Walls are part of the reduction.
struct StepProfile {
  double integrate = 0, neighbor = 0, sort = 0, pair_forces = 0, reduce_walls = 0,
         boundaries = 0; // [s]
  std::int64_t steps = 0, rebuilds = 0;
};

class Simulation {
public:
  explicit Simulation(SimulationSetup setup);

  void step(std::int64_t n = 1);
  // Times each part of the step from now on (a clock read per part per step).
  void set_profiling(bool on) {
    m_profiling = on;
    m_profile = StepProfile{};
  }
  const StepProfile& profile() const { return m_profile; }
  // Rebuilds the neighbour lists now (tests use it to show history survives).
  void rebuild_neighbors();
  const std::vector<std::unique_ptr<BoundaryOperator>>& boundaries() const { return m_boundaries; }
  // The boundary operator of that name() (hopper, outlet, ...), or nullptr;
  // a steering front end changes its settings between steps.
  BoundaryOperator* boundary(const std::string& name);

  // Steering between steps (src/steer): a new gravity vector, and a wall
  // that moves in a straight line to `target` at `speed` [m/s], one step at a
  // time, so that it pushes grains through contact and never jumps through
  // them (it moves speed * dt per step, a small fraction of the overlap the
  // contact law allows). A moved wall is not part of the checkpoint.
  void set_gravity(const Vec3& g) { m_gravity = g; }
  void move_wall(std::size_t wall, const Vec3& target, double speed);
  bool walls_moving() const { return m_walls_moving; }
  // Every boundary operator's counters (inserted, removed, m_out_kg, ...).
  Counters boundary_counters() const;
  int boundary_every() const { return m_boundary_every; }

  const ParticleStore& particles() const { return m_store; }
  const std::vector<Plane>& walls() const { return m_walls; }
  const PairList& pairs() const { return m_pairs; }
  const ContactPass& contact() const { return *m_contact; }
  double time() const { return m_time; }
  double dt() const { return m_dt; }
  std::int64_t step_count() const { return m_step; }
  std::int64_t rebuild_count() const { return m_rebuilds; }
  const Vec3& gravity() const { return m_gravity; }
  const PeriodicBox& box() const { return m_box; }
  double skin() const { return m_skin; }
  // Every pass a step runs, in order: what `heapflow info` prints.
  std::vector<std::string> passes() const;
  // SHA-256 of the positions, velocities and angular velocities, bit for bit,
  // in stable-id order (independent of the internal sort).
  std::string state_sha256() const;
  std::size_t memory_bytes() const;
  // Index of the first particle whose position, velocity or angular velocity
  // is NaN or infinite, or -1.
  std::int64_t first_nonfinite() const;
  // Everything the next step depends on: particles (with this step's forces),
  // time, counters, the reference positions of the last rebuild, contact
  // history and the boundary operators' state. read_state() rebuilds the
  // neighbour lists from the saved reference positions, which gives the same
  // lists (the build is deterministic), so a resumed run continues bit for bit.
  void write_state(std::ostream& out) const;
  void read_state(std::istream& in);

private:
  void compute_forces();
  ForceContext force_context() const; // this step's lists, walls, gravity and dt
  double cell_size() const;           // grid cell >= the largest cut-off 2 R_max + skin [m]
  void build_lists();                 // pair and wall lists from the current grid and positions
  void apply_boundaries();
  void advance_walls(); // moves the walls in motion by one step
  template <bool Profile> void step_impl(std::int64_t n);
  // new_to_old maps the current particles to those the old lists index
  // (none = a particle added since).
  void rebuild_neighbors(std::vector<std::uint32_t> new_to_old);

  ParticleStore m_store;
  std::vector<Plane> m_walls;
  Vec3 m_gravity;
  double m_dt, m_skin;
  int m_sort_every;
  PeriodicBox m_box;
  std::unique_ptr<ContactPass> m_contact;
  std::vector<std::unique_ptr<BoundaryOperator>> m_boundaries;
  int m_boundary_every;
  double m_r_max_hint;
  double m_last_boundary_time = 0; // [s]
  CellGrid m_grid;
  PairList m_pairs;
  WallList m_wall_list;
  std::vector<double> m_ref_x, m_ref_y, m_ref_z; // positions at the last rebuild [m]
  double m_time = 0;
  std::int64_t m_step = 0;
  std::int64_t m_rebuilds = 0;
  bool m_rotation = false;
  struct WallMotion {
    Vec3 target{0, 0, 0};
    double speed = 0; // [m/s]
    bool active = false;
  };
  std::vector<WallMotion> m_wall_motion; // one per wall
  bool m_walls_moving = false;
  bool m_profiling = false;
  StepProfile m_profile;
  double m_wall_travel = 0; // largest distance a wall moved since the last rebuild [m]
};

} // namespace hf
