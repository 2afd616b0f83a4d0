#include "core/ParticleStore.hpp"

#include "core/BinaryIO.hpp"

#include <numbers>

namespace hf {

std::int64_t ParticleStore::add(const ParticleInit& p) {
  const bool frozen = p.state == ParticleState::frozen;
  // Sphere mass m = 4/3 pi R^3 rho [kg]; moment of inertia I = 2/5 m R^2 [kg m^2].
  const double m = 4.0 / 3.0 * std::numbers::pi * p.radius * p.radius * p.radius * p.density;
  const double inertia = 0.4 * m * p.radius * p.radius;
  x.push_back(p.position.x());
  y.push_back(p.position.y());
  z.push_back(p.position.z());
  const Vec3 v = frozen ? Vec3::Zero() : p.velocity;
  const Vec3 w = frozen ? Vec3::Zero() : p.angular_velocity;
  vx.push_back(v.x());
  vy.push_back(v.y());
  vz.push_back(v.z());
  wx.push_back(w.x());
  wy.push_back(w.y());
  wz.push_back(w.z());
  for (auto* f : {&fx, &fy, &fz, &tx, &ty, &tz})
    f->push_back(0.0);
  radius.push_back(p.radius);
  mass.push_back(m);
  // A frozen grain has infinite mass: the integrator then leaves it where it is
  // without a branch, and the reduced mass of a contact with it is that of the
  // free partner, m* = 1 / (1/m_i + 0).
  inv_mass.push_back(frozen ? 0.0 : 1.0 / m);
  inv_inertia.push_back(frozen ? 0.0 : 1.0 / inertia);
  material.push_back(p.material);
  state.push_back(p.state);
  const std::int64_t new_id = m_next_id++;
  id.push_back(new_id);
  m_index_of_id.push_back(static_cast<std::int64_t>(size() - 1));
  return new_id;
}

namespace {
template <typename T> void apply(std::vector<T>& a, const std::vector<std::uint32_t>& new_to_old) {
  std::vector<T> out(new_to_old.size());
  for (std::size_t k = 0; k < out.size(); ++k)
    out[k] = a[new_to_old[k]];
  a.swap(out);
}
} // namespace

void ParticleStore::permute(const std::vector<std::uint32_t>& new_to_old) {
  for (std::int64_t old_id : id)
    m_index_of_id[old_id] = -1; // removed unless listed
  for (auto* a : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz, &radius,
                  &mass, &inv_mass, &inv_inertia})
    apply(*a, new_to_old);
  apply(material, new_to_old);
  apply(state, new_to_old);
  apply(id, new_to_old);
  for (std::size_t k = 0; k < id.size(); ++k)
    m_index_of_id[id[k]] = static_cast<std::int64_t>(k);
}

std::int64_t ParticleStore::index_of(std::int64_t stable_id) const {
  if (stable_id < 0 || stable_id >= static_cast<std::int64_t>(m_index_of_id.size())) return -1;
  return m_index_of_id[stable_id];
}

std::size_t ParticleStore::count_free() const {
  std::size_t n = 0;
  for (auto s : state)
    n += s == ParticleState::free;
  return n;
}

void ParticleStore::write(std::ostream& out) const {
  for (const auto* a : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz,
                        &radius, &mass, &inv_mass, &inv_inertia})
    write_vector(out, *a);
  write_vector(out, material);
  write_vector(out, state);
  write_vector(out, id);
  write_vector(out, m_index_of_id);
  write_pod(out, m_next_id);
}

void ParticleStore::read(std::istream& in) {
  for (auto* a : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz, &radius,
                  &mass, &inv_mass, &inv_inertia})
    read_vector(in, *a);
  read_vector(in, material);
  read_vector(in, state);
  read_vector(in, id);
  read_vector(in, m_index_of_id);
  read_pod(in, m_next_id);
  const std::size_t n = x.size();
  for (const auto* a : {&y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz, &radius,
                        &mass, &inv_mass, &inv_inertia})
    if (a->size() != n) throw std::runtime_error("particle arrays of different lengths");
  if (m_next_id < 0 || material.size() != n || state.size() != n || id.size() != n ||
      m_index_of_id.size() != static_cast<std::size_t>(m_next_id))
    throw std::runtime_error("particle arrays of different lengths");
  // Ids index m_index_of_id (permute, index_of): ids and an index that
  // disagree would read and write out of bounds (found by run_file_fuzz).
  for (std::size_t k = 0; k < n; ++k) {
    if (id[k] < 0 || id[k] >= m_next_id ||
        m_index_of_id[static_cast<std::size_t>(id[k])] != static_cast<std::int64_t>(k))
      throw std::runtime_error("particle ids and their index disagree");
    if (state[k] != ParticleState::free && state[k] != ParticleState::frozen)
      throw std::runtime_error("a particle state that is neither free nor frozen");
  }
  for (const std::int64_t k : m_index_of_id)
    if (k < -1 || k >= static_cast<std::int64_t>(n))
      throw std::runtime_error("particle ids and their index disagree");
}

double kinetic_energy(const ParticleStore& s) {
  double ke = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.state[i] != ParticleState::free) continue;
    const double inertia = s.inv_inertia[i] > 0 ? 1.0 / s.inv_inertia[i] : 0.0; // [kg m^2]
    ke += 0.5 * s.mass[i] * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]) +
          0.5 * inertia * (s.wx[i] * s.wx[i] + s.wy[i] * s.wy[i] + s.wz[i] * s.wz[i]);
  }
  return ke;
}

} // namespace hf
