#include "sim/Simulation.hpp"

#include "core/BinaryIO.hpp"
#include "core/Sha256.hpp"
#include "core/Subnormals.hpp"
#include "integrate/VelocityVerlet.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

namespace hf {

Simulation::Simulation(SimulationSetup setup)
    : m_store(std::move(setup.particles)), m_walls(std::move(setup.walls)),
      m_gravity(setup.gravity), m_dt(setup.dt), m_skin(setup.skin), m_sort_every(setup.sort_every),
      m_box(setup.box), m_contact(std::move(setup.contact)),
      m_boundaries(std::move(setup.boundaries)), m_boundary_every(setup.boundary_every),
      m_r_max_hint(setup.r_max_hint) {
  m_rotation = m_contact->produces_torque();
  flush_subnormals();
  rebuild_neighbors();
  compute_forces();
}

namespace {
double max_radius(const ParticleStore& s) {
  double r = 0;
  for (double q : s.radius)
    r = std::max(r, q);
  return r;
}

} // namespace

void Simulation::rebuild_neighbors() {
  std::vector<std::uint32_t> same(m_store.size());
  std::iota(same.begin(), same.end(), 0u);
  rebuild_neighbors(std::move(same));
}

void Simulation::rebuild_neighbors(std::vector<std::uint32_t> new_to_old) {
  wrap_periodic(m_store, m_box);
  const double cell = cell_size();
  m_grid.bin(m_store, cell, m_box);
  // Spatial sort: particles of one cell become neighbours in memory, so the
  // contact loops read nearby cache lines (counting sort by cell, stable; the
  // cells numbered with their longest axis slowest, CellGrid.hpp).
  // (A Z-order curve of the cells halves the pairs between the contact pass's
  // row groups, but was slower on 2 threads: the threads' boundary is then no
  // longer one plane, and grains on it cross between the cores' caches.)
  if (m_sort_every > 0 && m_rebuilds % m_sort_every == 0) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<std::uint32_t> order = m_grid.order();
    m_store.permute(order);
    std::vector<std::uint32_t> composed(order.size());
    for (std::size_t k = 0; k < order.size(); ++k)
      composed[k] = new_to_old[order[k]];
    new_to_old.swap(composed);
    m_grid.bin(m_store, cell, m_box);
    if (m_profiling) // counted in the neighbour time too; the split subtracts it
      m_profile.sort +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  PairList old_pairs = std::move(m_pairs);
  WallList old_walls = std::move(m_wall_list);
  build_lists();
  m_contact->carry_history(old_pairs, old_walls, m_pairs, m_wall_list, new_to_old);
  m_ref_x = m_store.x;
  m_ref_y = m_store.y;
  m_ref_z = m_store.z;
  m_wall_travel = 0;
  ++m_rebuilds;
}

BoundaryOperator* Simulation::boundary(const std::string& name) {
  for (auto& b : m_boundaries)
    if (b->name() == name) return b.get();
  return nullptr;
}

void Simulation::move_wall(std::size_t wall, const Vec3& target, double speed) {
  if (wall >= m_walls.size()) throw std::out_of_range("move_wall: no wall " + std::to_string(wall));
  if (!(speed > 0)) throw std::invalid_argument("move_wall: the speed must be positive");
  m_wall_motion.resize(m_walls.size());
  m_wall_motion[wall] = {target, speed, true};
  m_walls_moving = true;
}

void Simulation::advance_walls() {
  bool any = false;
  double travel = 0;
  for (std::size_t w = 0; w < m_wall_motion.size(); ++w) {
    WallMotion& m = m_wall_motion[w];
    Plane& p = m_walls[w];
    if (!m.active) {
      p.velocity = Vec3(0, 0, 0);
      continue;
    }
    const Vec3 to_go = m.target - p.point;
    const double dist = to_go.norm(), reach = m.speed * m_dt; // [m]
    if (dist <= reach) { // arrives this step: the last stretch at dist/dt
      p.velocity = to_go / m_dt;
      p.point = m.target;
      m.active = false;
      travel = std::max(travel, dist);
      any = true; // one more step to set its velocity back to zero
      continue;
    }
    p.velocity = to_go * (m.speed / dist);
    p.point += p.velocity * m_dt;
    travel = std::max(travel, reach);
    any = true;
  }
  m_wall_travel += travel;
  m_walls_moving = any;
}

double Simulation::cell_size() const {
  return 2.0 * std::max(m_r_max_hint, max_radius(m_store)) + m_skin;
}

void Simulation::build_lists() {
  m_pairs = PairList{};
  m_wall_list = WallList{};
  build_pair_list(m_store, m_grid, m_skin, m_box, m_pairs);
  build_wall_list(m_store, m_walls, m_skin, m_wall_list);
}

ForceContext Simulation::force_context() const {
  return {&m_pairs, &m_wall_list, &m_walls, m_gravity, m_dt, m_box};
}

void Simulation::compute_forces() {
  m_contact->compute(m_store, force_context());
}

void Simulation::step(std::int64_t n) {
  flush_subnormals(); // on every thread, each call: whoever drives the steps (core/Subnormals.hpp)
  if (m_profiling)
    step_impl<true>(n);
  else
    step_impl<false>(n);
}

namespace {
using Clock = std::chrono::steady_clock;
double lap(Clock::time_point& t) { // seconds since t, and t = now
  const auto now = Clock::now();
  const double s = std::chrono::duration<double>(now - t).count();
  t = now;
  return s;
}
} // namespace

template <bool Profile> void Simulation::step_impl(std::int64_t n) {
  // Rebuild when a particle may have moved half the skin: then no pair closer
  // than its contact distance can be missing from the list.
  // A moving wall uses up the same half skin: a grain and a wall that
  // approach each other by skin/2 in all must trigger a rebuild.
  const double trigger = 0.25 * m_skin * m_skin;
  Clock::time_point t;
  if constexpr (Profile) t = Clock::now();
  // A step's second half and the next step's first half run as one pass
  // when nothing comes between them: not at the last step of the call (the
  // caller sees the grains whole), and not before boundaries apply.
  double moved = 0; // [m^2] the largest squared displacement since the rebuild
  bool first_half_done = false;
  for (std::int64_t k = 0; k < n; ++k) {
    if (!first_half_done)
      moved = verlet_first_half(m_store, m_dt, m_rotation, m_ref_x, m_ref_y, m_ref_z,
                                m_contact->row_split());
    if (m_walls_moving) advance_walls();
    if constexpr (Profile) m_profile.integrate += lap(t);
    if (moved > trigger || (m_wall_travel > 0 && std::sqrt(moved) + m_wall_travel > 0.5 * m_skin)) {
      rebuild_neighbors();
      if constexpr (Profile) {
        m_profile.neighbor += lap(t);
        ++m_profile.rebuilds;
      }
    }
    const ForceContext ctx = force_context();
    m_contact->compute_pair_forces(m_store, ctx);
    if constexpr (Profile) m_profile.pair_forces += lap(t);
    m_contact->reduce_forces(m_store, ctx);
    if constexpr (Profile) m_profile.reduce_walls += lap(t);
    ++m_step;
    m_time = static_cast<double>(m_step) * m_dt;
    const bool boundaries_due = !m_boundaries.empty() && m_step % m_boundary_every == 0;
    first_half_done = k + 1 < n && !boundaries_due;
    if (first_half_done)
      moved = verlet_second_then_first(m_store, m_dt, m_rotation, m_ref_x, m_ref_y, m_ref_z,
                                       m_contact->row_split());
    else
      verlet_second_half(m_store, m_dt, m_rotation, m_contact->row_split());
    if constexpr (Profile) m_profile.integrate += lap(t);
    if (boundaries_due) {
      apply_boundaries();
      if constexpr (Profile) m_profile.boundaries += lap(t);
    }
  }
  if constexpr (Profile) m_profile.steps += n;
}

void Simulation::apply_boundaries() {
  const std::size_t n = m_store.size();
  BoundaryChange c;
  c.remove.assign(n, 0);
  for (auto& b : m_boundaries)
    b->apply(m_store, m_time, m_time - m_last_boundary_time, c);
  m_last_boundary_time = m_time;
  const bool removes = std::find(c.remove.begin(), c.remove.end(), 1) != c.remove.end();
  if (!removes && c.add.empty()) return;
  std::vector<std::uint32_t> new_to_old;
  new_to_old.reserve(n + c.add.size());
  for (std::size_t i = 0; i < n; ++i)
    if (!c.remove[i]) new_to_old.push_back(static_cast<std::uint32_t>(i));
  if (removes) m_store.permute(new_to_old);
  constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  for (const ParticleInit& p : c.add) {
    m_store.add(p);
    // A new grain touches nothing: its load until the next force pass is its weight.
    const std::size_t i = m_store.size() - 1;
    m_store.fx[i] = m_store.mass[i] * m_gravity.x();
    m_store.fy[i] = m_store.mass[i] * m_gravity.y();
    m_store.fz[i] = m_store.mass[i] * m_gravity.z();
    new_to_old.push_back(none);
  }
  rebuild_neighbors(std::move(new_to_old));
}

Counters Simulation::boundary_counters() const {
  Counters out;
  for (const auto& b : m_boundaries)
    b->counters(out);
  return out;
}

std::vector<std::string> Simulation::passes() const {
  std::vector<std::string> out;
  out.push_back(std::string("velocity Verlet, first half (translation") +
                (m_rotation ? " + rotation)" : ")"));
  out.push_back("neighbour check: rebuild cell grid + Verlet list when a grain moved skin/2" +
                std::string(m_sort_every > 0 ? ", spatial sort every " +
                                                   std::to_string(m_sort_every) + " rebuilds"
                                             : "") +
                (m_box.any() ? ", periodic wrap" : "") + (m_walls.empty() ? "" : ", wall list"));
  for (auto& p : m_contact->passes())
    out.push_back(p);
  out.push_back(std::string("velocity Verlet, second half (translation") +
                (m_rotation ? " + rotation)" : ")"));
  for (const auto& b : m_boundaries)
    out.push_back(b->name() + ", every " + std::to_string(m_boundary_every) +
                  " steps, then a neighbour rebuild if grains came or went");
  return out;
}

std::string Simulation::state_sha256() const {
  const std::size_t n = m_store.size();
  std::vector<std::size_t> by_id(n);
  std::iota(by_id.begin(), by_id.end(), std::size_t{0});
  std::sort(by_id.begin(), by_id.end(),
            [&](std::size_t a, std::size_t b) { return m_store.id[a] < m_store.id[b]; });
  Sha256 h;
  for (std::size_t i : by_id) {
    const double v[9] = {m_store.x[i],  m_store.y[i],  m_store.z[i],  m_store.vx[i], m_store.vy[i],
                         m_store.vz[i], m_store.wx[i], m_store.wy[i], m_store.wz[i]};
    h.update(&m_store.id[i], sizeof(std::int64_t));
    h.update(v, sizeof v);
  }
  return h.hex_digest();
}

std::int64_t Simulation::first_nonfinite() const {
  const auto& s = m_store;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (!std::isfinite(s.x[i] + s.y[i] + s.z[i] + s.vx[i] + s.vy[i] + s.vz[i] + s.wx[i] + s.wy[i] +
                       s.wz[i]))
      return static_cast<std::int64_t>(i);
  return -1;
}

std::size_t Simulation::memory_bytes() const {
  const auto& s = m_store;
  std::size_t b = 0;
  for (const auto* a :
       {&s.x,    &s.y,        &s.z,           &s.vx,    &s.vy,    &s.vz,   &s.wx, &s.wy,
        &s.wz,   &s.fx,       &s.fy,          &s.fz,    &s.tx,    &s.ty,   &s.tz, &s.radius,
        &s.mass, &s.inv_mass, &s.inv_inertia, &m_ref_x, &m_ref_y, &m_ref_z})
    b += a->capacity() * sizeof(double);
  b += s.material.capacity() * 2 + s.state.capacity() + s.id.capacity() * 8 + s.size() * 8;
  b += (m_pairs.row_start.capacity() + m_pairs.partner.capacity()) * 4;
  b += m_pairs.shift_x.capacity() + m_pairs.shift_y.capacity();
  b += (m_wall_list.row_start.capacity()) * 4 + m_wall_list.wall.capacity() * 2;
  b += m_contact->history_bytes() + m_contact->buffer_bytes();
  return b;
}

void Simulation::write_state(std::ostream& out) const {
  m_store.write(out);
  write_pod(out, m_time);
  write_pod(out, m_step);
  write_pod(out, m_rebuilds);
  write_pod(out, m_last_boundary_time);
  write_vector(out, m_ref_x);
  write_vector(out, m_ref_y);
  write_vector(out, m_ref_z);
  const std::uint64_t pairs = m_pairs.pairs(), walls = m_wall_list.candidates();
  write_pod(out, pairs);
  write_pod(out, walls);
  m_contact->write_history(out);
  for (const auto& b : m_boundaries)
    b->write_state(out);
}

void Simulation::read_state(std::istream& in) {
  m_store.read(in);
  read_pod(in, m_time);
  read_pod(in, m_step);
  read_pod(in, m_rebuilds);
  read_pod(in, m_last_boundary_time);
  read_vector(in, m_ref_x);
  read_vector(in, m_ref_y);
  read_vector(in, m_ref_z);
  const std::size_t n = m_store.size();
  if (m_ref_x.size() != n || m_ref_y.size() != n || m_ref_z.size() != n)
    throw std::runtime_error("reference positions do not match the particles");
  std::uint64_t pairs = 0, walls = 0;
  read_pod(in, pairs);
  read_pod(in, walls);
  // Rebuild the lists exactly as they were: at the reference positions, in
  // the saved order, without sorting or wrapping.
  std::vector<double> x = m_store.x, y = m_store.y, z = m_store.z;
  m_store.x = m_ref_x;
  m_store.y = m_ref_y;
  m_store.z = m_ref_z;
  m_grid.bin(m_store, cell_size(), m_box);
  build_lists();
  m_store.x.swap(x);
  m_store.y.swap(y);
  m_store.z.swap(z);
  if (m_pairs.pairs() != pairs || m_wall_list.candidates() != walls)
    throw std::runtime_error("the neighbour lists rebuilt from the saved reference positions "
                             "differ from the saved ones (another scene or build?)");
  m_contact->read_history(in);
  for (auto& b : m_boundaries)
    b->read_state(in);
}

} // namespace hf
