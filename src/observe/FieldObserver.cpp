#include "observe/FieldObserver.hpp"

#include "core/BinaryIO.hpp"
#include "observe/ChannelNow.hpp"
#include "observe/HeapSurfaces.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

namespace hf {
namespace {

double area_above(const std::vector<double>& zi, double z_base, double dx) {
  double a = 0;
  for (double z : zi)
    a += std::max(0.0, z - z_base) * dx;
  return a;
}

// The kernel and the mirror at the closed upstream end, for the observer
// and the frames' snapshots alike; averaged over the gap the channel has now.
CgOptions cg_options(const FieldParams& p, const Simulation& sim) {
  CgOptions o;
  o.gap = channel_gap_now(sim, p.width);
  o.kernel = LucyKernel2D::of_width(p.kernel_width);
  o.mirror_x = 0.0;
  return o;
}

std::size_t column_count(const FieldParams& p) {
  return std::size_t(std::ceil(p.length / p.dx));
}

} // namespace

std::vector<double> FieldObserver::columns() const {
  const std::size_t nx = column_count(m_p);
  std::vector<double> x(nx);
  for (std::size_t b = 0; b < nx; ++b)
    x[b] = (double(b) + 0.5) * m_p.dx;
  return x;
}

CgFields FieldObserver::fields(const Simulation& sim) const {
  const ParticleStore& s = sim.particles();
  const CgOptions o = cg_options(m_p, sim);
  double z_top = m_p.z_base;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.state[i] == ParticleState::free && s.x[i] < m_p.length) z_top = std::max(z_top, s.z[i]);
  CgGrid g;
  g.dx = m_p.dx;
  g.dz = m_p.dz;
  g.nx = column_count(m_p);
  // Averages need one grid for the whole run: up to the hopper's top.
  if (m_p.average_observations > 0) z_top = std::max(m_p.z_top, m_p.z_base);
  g.nz = std::size_t(std::ceil((z_top + o.kernel.c) / m_p.dz)) + 1;
  return coarse_grain(s, g, o);
}

void FieldObserver::update_average(const CgFields& f) {
  if (m_p.average_observations <= 0) return;
  const std::size_t n = f.rho.size();
  const bool fresh = m_rho.size() != n;
  const double a = fresh ? 1.0 : 1.0 / double(m_p.average_observations);
  if (fresh) m_rho.assign(n, 0.0), m_px.assign(n, 0.0), m_py.assign(n, 0.0), m_pz.assign(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    m_rho[k] += a * (f.rho[k] - m_rho[k]);
    m_px[k] += a * (f.rho[k] * f.vx[k] - m_px[k]);
    m_py[k] += a * (f.rho[k] * f.vy[k] - m_py[k]);
    m_pz[k] += a * (f.rho[k] * f.vz[k] - m_pz[k]);
  }
}

CgFields FieldObserver::averaged(CgFields f) const {
  if (m_p.average_observations <= 0 || m_rho.size() != f.rho.size()) return f;
  for (std::size_t k = 0; k < f.rho.size(); ++k) {
    const bool some = m_rho[k] > 0;
    f.vx[k] = some ? m_px[k] / m_rho[k] : 0.0;
    f.vy[k] = some ? m_py[k] / m_rho[k] : 0.0;
    f.vz[k] = some ? m_pz[k] / m_rho[k] : 0.0;
  }
  return f;
}

FieldObserver::Measure FieldObserver::measure(const Simulation& sim) const {
  return measure_fields(averaged(fields(sim)), channel_tilt_now(sim, m_p.tilt));
}

FieldObserver::Measure FieldObserver::measure_fields(const CgFields& f, double tilt) const {
  const CgGrid& g = f.grid;
  const double v0 = m_p.static_speed * std::sqrt(m_p.g * m_p.diameter); // [m/s]
  const ColumnSurfaces c = find_surfaces(f, m_p.z_base, {v0, 0.5 * v0, 2.0 * v0});
  Measure m;
  m.nu_bulk = c.nu_bulk;
  m.area = area_above(c.interface[0], m_p.z_base, g.dx);
  m.area_half = area_above(c.interface[1], m_p.z_base, g.dx);
  m.area_double = area_above(c.interface[2], m_p.z_base, g.dx);
  m.h.assign(g.nx, std::numeric_limits<double>::quiet_NaN());
  std::vector<double> xs, zs;
  double h_sum = 0, h_n = 0;
  for (std::size_t b = 0; b < g.nx; ++b) {
    const double x = g.x(b), zi = c.interface[0][b];
    if (std::isfinite(c.free_surface[b])) m.h[b] = std::max(0.0, c.free_surface[b] - zi);
    if (x < m_p.fit_x_min || x > m_p.fit_x_max) continue;
    if (std::isfinite(m.h[b])) {
      h_sum += m.h[b];
      h_n += 1;
    }
    if (zi - m_p.z_base >= m_p.diameter) {
      xs.push_back(x);
      zs.push_back(zi);
    }
  }
  m.flow_height = h_n > 0 ? h_sum / h_n : 0.0;
  m.phi_deg = m.residual = std::numeric_limits<double>::quiet_NaN();
  if (xs.size() >= 3) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = double(xs.size());
    for (std::size_t k = 0; k < xs.size(); ++k) {
      sx += xs[k];
      sy += zs[k];
      sxx += xs[k] * xs[k];
      sxy += xs[k] * zs[k];
    }
    const double den = n * sxx - sx * sx;
    if (den > 0) {
      const double slope = (n * sxy - sx * sy) / den, icpt = (sy - slope * sx) / n;
      double rss = 0;
      for (std::size_t k = 0; k < xs.size(); ++k)
        rss += std::pow(zs[k] - (icpt + slope * xs[k]), 2);
      m.residual = std::sqrt(rss / n);
      m.phi_deg = (tilt + std::atan(-slope)) * 180.0 / std::numbers::pi;
    }
  }
  return m;
}

CgGrid snapshot_grid(const FieldParams& p) {
  CgGrid g;
  g.dx = p.dx;
  g.dz = 2.0 * p.dz;
  g.nx = column_count(p);
  g.nz = std::max<std::size_t>(1, std::size_t(std::ceil(p.z_top / g.dz)));
  return g;
}

FieldSnapshot field_snapshot(const Simulation& sim, const FieldParams& p) {
  const CgOptions o = cg_options(p, sim);
  FieldSnapshot out;
  out.grid = snapshot_grid(p);
  const CgGrid& g = out.grid;
  const CgFields f = coarse_grain(sim.particles(), g, o);
  const double v0 = p.static_speed * std::sqrt(p.g * p.diameter); // [m/s]
  const ColumnSurfaces c = find_surfaces(f, p.z_base, {v0});
  out.packing_fraction = f.nu;
  out.speed.resize(f.nu.size());
  for (std::size_t n = 0; n < f.nu.size(); ++n)
    out.speed[n] = f.speed(n);
  out.free_surface = c.free_surface;
  out.interface = c.interface[0];
  return out;
}

void FieldObserver::observe(const Simulation& sim) {
  CgFields f = fields(sim);
  // The averages advance once per interval: an extra observation off the
  // schedule (a run's last step, where it may later be resumed) records a
  // row with them but leaves them as they are, so that a resumed run
  // averages exactly what one run in one go does.
  const std::int64_t step = sim.step_count();
  if (m_last_update < 0 || step % m_p.interval_steps == 0 ||
      step - m_last_update >= m_p.interval_steps) {
    update_average(f);
    m_last_update = step;
  }
  const Measure m = measure_fields(averaged(std::move(f)), channel_tilt_now(sim, m_p.tilt));
  const double t = sim.time();
  m_store.append("heap_area_cg_m2", t, m.area);
  m_store.append("heap_area_cg_half_m2", t, m.area_half);
  m_store.append("heap_area_cg_double_m2", t, m.area_double);
  m_store.append("phi_cg_deg", t, m.phi_deg);
  m_store.append("phi_cg_residual_m", t, m.residual);
  m_store.append("flow_height_cg_m", t, m.flow_height);
  m_store.append("packing_fraction_bulk", t, m.nu_bulk);
  m_store.append_row("h_cg_m", columns(), t, m.h);
}

void FieldObserver::write_state(std::ostream& out) const {
  write_pod(out, m_last_update);
  write_vector(out, m_rho);
  write_vector(out, m_px);
  write_vector(out, m_py);
  write_vector(out, m_pz);
}

void FieldObserver::read_state(std::istream& in) {
  read_pod(in, m_last_update);
  read_vector(in, m_rho);
  read_vector(in, m_px);
  read_vector(in, m_py);
  read_vector(in, m_pz);
}

void FieldObserver::results(const Simulation& sim, Results& out) const {
  const Measure m = measure(sim);
  out.emplace_back("heap_area_cg_final_m2", m.area);
  out.emplace_back("phi_cg_final_deg", m.phi_deg);
  out.emplace_back("flow_height_cg_m", m.flow_height);
  out.emplace_back("packing_fraction_bulk", m.nu_bulk);
}

} // namespace hf
