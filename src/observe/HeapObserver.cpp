#include "observe/HeapObserver.hpp"

#include "core/BinaryIO.hpp"
#include "observe/ChannelNow.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace hf {

namespace {

constexpr double kNoTop = -std::numeric_limits<double>::infinity();

// A_t by profile, and the line fit of the static surface over the bins
// where the heap is at least d thick: phi_t [deg] and the rms residual [m].
void fit_surface(const HeapParams& p, const std::vector<double>& top, double tilt,
                 HeapObserver::Measure& m) {
  const int nb = static_cast<int>(top.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
  for (int b = 0; b < nb; ++b) {
    const double thick = top[b] == kNoTop ? 0.0 : std::max(0.0, top[b] - p.z_base);
    m.area_profile += thick * p.bin_width;
    const double xc = (b + 0.5) * p.bin_width;
    if (thick < p.diameter || xc < p.fit_x_min || xc > p.fit_x_max) continue;
    sx += xc;
    sy += top[b];
    sxx += xc * xc;
    sxy += xc * top[b];
    n += 1;
  }
  m.phi_deg = m.residual = std::numeric_limits<double>::quiet_NaN();
  if (!(n >= 3 && n * sxx - sx * sx > 0)) return;
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx); // dz/dx [-]
  const double icpt = (sy - slope * sx) / n;
  double rss = 0;
  for (int b = 0; b < nb; ++b) {
    const double xc = (b + 0.5) * p.bin_width;
    const double thick = top[b] == kNoTop ? 0.0 : top[b] - p.z_base;
    if (thick < p.diameter || xc < p.fit_x_min || xc > p.fit_x_max) continue;
    const double r = top[b] - (icpt + slope * xc);
    rss += r * r;
  }
  m.residual = std::sqrt(rss / n);
  m.phi_deg = (tilt + std::atan(-slope)) * 180.0 / std::numbers::pi;
}

// Flow height per bin [m]: the slices (with at least 2 grains) moving
// faster than flow_fraction of the fastest slice; and its mean over the fit range.
void flow_heights(const HeapParams& p, const std::vector<double>& sum_vx,
                  const std::vector<int>& count, int nb, int nz, double v_static,
                  HeapObserver::Measure& m) {
  m.h.assign(nb, 0.0);
  double h_sum = 0, h_n = 0;
  for (int b = 0; b < nb; ++b) {
    double v_surface = 0;
    for (int k = 0; k < nz; ++k) {
      const std::size_t c = std::size_t(b) * nz + k;
      if (count[c] >= 2) v_surface = std::max(v_surface, sum_vx[c] / count[c]);
    }
    if (v_surface <= v_static) continue;
    int flowing = 0;
    for (int k = 0; k < nz; ++k) {
      const std::size_t c = std::size_t(b) * nz + k;
      if (count[c] >= 2 && sum_vx[c] / count[c] > p.flow_fraction * v_surface) ++flowing;
    }
    m.h[b] = flowing * p.slice;
    const double xc = (b + 0.5) * p.bin_width;
    if (xc >= p.fit_x_min && xc <= p.fit_x_max) {
      h_sum += m.h[b];
      h_n += 1;
    }
  }
  m.flow_height = h_n > 0 ? h_sum / h_n : 0.0;
}

// Mean v_x per z slice and, of the moving grains, per y slice, over the fit range [m/s].
void velocity_profiles(const HeapParams& p, const ParticleStore& s, double v_static,
                       HeapObserver::Measure& m) {
  const int nzp = std::max(1, static_cast<int>(std::ceil(p.profile_height / p.slice)));
  // The y profile's axis is the scene's gap: a recorded grid keeps its columns.
  const int nyp = std::max(1, static_cast<int>(std::ceil(p.width / p.slice)));
  std::vector<double> vz(nzp, 0.0), vy(nyp, 0.0);
  std::vector<int> cz(nzp, 0), cy(nyp, 0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.state[i] != ParticleState::free || s.x[i] < p.fit_x_min || s.x[i] > p.fit_x_max) continue;
    const int k = static_cast<int>((s.z[i] - p.z_base) / p.slice);
    if (k >= 0 && k < nzp) {
      vz[k] += s.vx[i];
      cz[k] += 1;
    }
    const double speed = std::sqrt(s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]);
    const int j = std::clamp(static_cast<int>(s.y[i] / p.slice), 0, nyp - 1);
    if (speed >= v_static) {
      vy[j] += s.vx[i];
      cy[j] += 1;
    }
  }
  for (int k = 0; k < nzp; ++k)
    vz[k] = cz[k] > 0 ? vz[k] / cz[k] : 0.0;
  for (int j = 0; j < nyp; ++j)
    vy[j] = cy[j] > 0 ? vy[j] / cy[j] : 0.0;
  m.vx_z = std::move(vz);
  m.vx_y = std::move(vy);
}

} // namespace

// The static grains (by speed, or by streak), A_t by count, the top of the
// static heap per x bin and the mean v_x per bin and z slice, in one pass
// over the grains; then the surface fit, flow heights and profiles from them.
HeapObserver::Measure HeapObserver::measure(const Simulation& sim) const {
  const ParticleStore& s = sim.particles();
  const double width = channel_gap_now(sim, m_p.width), tilt = channel_tilt_now(sim, m_p.tilt);
  const int nb = std::max(1, static_cast<int>(std::ceil(m_p.length / m_p.bin_width)));
  const double v_static = m_p.static_speed * std::sqrt(m_p.g * m_p.diameter); // [m/s]
  std::vector<double> top(nb, kNoTop);
  double z_max = m_p.z_base;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.state[i] == ParticleState::free) z_max = std::max(z_max, s.z[i]);
  const int nz = static_cast<int>((z_max - m_p.z_base) / m_p.slice) + 1;
  std::vector<double> sum_vx(std::size_t(nb) * nz, 0.0);
  std::vector<int> count(std::size_t(nb) * nz, 0);
  Measure m;
  double v_static_total = 0; // [m^3]
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.state[i] != ParticleState::free || s.x[i] < 0 || s.x[i] >= m_p.length) continue;
    const int b = std::min(nb - 1, static_cast<int>(s.x[i] / m_p.bin_width));
    const double speed = std::sqrt(s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]);
    if (tracks_streaks() ? streak_ok(s.id[i]) : speed < v_static) {
      m.static_grains += 1;
      const double r = s.radius[i];
      v_static_total += 4.0 / 3.0 * std::numbers::pi * r * r * r;
      top[b] = std::max(top[b], s.z[i] + r);
    }
    const int k = std::clamp(static_cast<int>((s.z[i] - m_p.z_base) / m_p.slice), 0, nz - 1);
    sum_vx[std::size_t(b) * nz + k] += s.vx[i];
    count[std::size_t(b) * nz + k] += 1;
  }
  m.area_count = v_static_total / (m_p.packing_fraction * width);
  fit_surface(m_p, top, tilt, m);
  flow_heights(m_p, sum_vx, count, nb, nz, v_static, m);
  velocity_profiles(m_p, s, v_static, m);
  return m;
}

bool HeapObserver::streak_ok(std::int64_t id) const {
  const auto it = m_streak.find(id);
  return it != m_streak.end() && it->second >= m_p.static_samples;
}

void HeapObserver::update_streaks(const Simulation& sim) {
  const ParticleStore& s = sim.particles();
  const double v_static = m_p.static_speed * std::sqrt(m_p.g * m_p.diameter);   // [m/s]
  const double v_release = m_p.release_speed * std::sqrt(m_p.g * m_p.diameter); // [m/s]
  std::unordered_map<std::int64_t, int> next; // grains that left are dropped
  next.reserve(m_streak.size() + 16);
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.state[i] != ParticleState::free) continue;
    const double speed = std::sqrt(s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]);
    const auto it = m_streak.find(s.id[i]);
    const int streak = it == m_streak.end() ? 0 : it->second;
    if (speed < v_static)
      next[s.id[i]] = std::min(m_p.static_samples, streak + 1);
    else if (streak >= m_p.static_samples && speed < v_release)
      next[s.id[i]] = streak; // a grain of the heap, shaken but not entrained
  }
  m_streak.swap(next);
}

void HeapObserver::write_state(std::ostream& out) const {
  // Sorted by id: the checkpoint's bytes must not depend on the hash order.
  std::vector<std::pair<std::int64_t, int>> rows(m_streak.begin(), m_streak.end());
  std::sort(rows.begin(), rows.end());
  write_pod(out, static_cast<std::uint64_t>(rows.size()));
  for (const auto& [id, n] : rows) {
    write_pod(out, id);
    write_pod(out, n);
  }
}

void HeapObserver::read_state(std::istream& in) {
  std::uint64_t n = 0;
  read_pod(in, n);
  m_streak.clear();
  for (std::uint64_t k = 0; k < n; ++k) {
    std::int64_t id = 0;
    int c = 0;
    read_pod(in, id);
    read_pod(in, c);
    m_streak[id] = c;
  }
}

void HeapObserver::observe(const Simulation& sim) {
  if (tracks_streaks()) update_streaks(sim);
  m_last = measure(sim);
  const double t = sim.time();
  m_store.append("static_grains", t, m_last.static_grains);
  m_store.append("heap_area_m2", t, m_last.area_count);
  m_store.append("heap_area_profile_m2", t, m_last.area_profile);
  m_store.append("phi_deg", t, m_last.phi_deg);
  m_store.append("phi_fit_residual_m", t, m_last.residual);
  m_store.append("flow_height_m", t, m_last.flow_height);
  std::vector<double> x(m_last.h.size());
  for (std::size_t b = 0; b < x.size(); ++b)
    x[b] = (static_cast<double>(b) + 0.5) * m_p.bin_width;
  m_store.append_row("h_m", x, t, m_last.h);
  auto centres = [&](std::size_t n) {
    std::vector<double> c(n);
    for (std::size_t k = 0; k < n; ++k)
      c[k] = (static_cast<double>(k) + 0.5) * m_p.slice;
    return c;
  };
  m_store.append_row("vx_depth_profile_m_per_s", centres(m_last.vx_z.size()), t, m_last.vx_z);
  m_store.append_row("vx_gap_profile_m_per_s", centres(m_last.vx_y.size()), t, m_last.vx_y);
}

void HeapObserver::results(const Simulation& sim, Results& out) const {
  const Measure m = measure(sim);
  out.emplace_back("static_grains_final", m.static_grains);
  out.emplace_back("heap_area_final_m2", m.area_count);
  out.emplace_back("heap_area_profile_final_m2", m.area_profile);
  out.emplace_back("phi_final_deg", m.phi_deg);
  out.emplace_back("phi_fit_residual_m", m.residual);
  out.emplace_back("flow_height_m", m.flow_height);
}

} // namespace hf
