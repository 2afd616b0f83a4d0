#include "boundary/Hopper.hpp"

#include "boundary/HopperSurface.hpp"

#include "core/BinaryIO.hpp"
#include "core/Log.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

namespace hf {

Hopper::Hopper(const Params& p) : m_p(p), m_rng(p.seed) {}

namespace {
// Uniform grid over the insertion box for the overlap checks (cell >= the
// largest contact distance, so only the 27 cells around a trial are read).
struct LocalGrid {
  Vec3 lo;
  double cell;
  int nx, ny, nz;
  std::vector<std::vector<std::uint32_t>> cells;
  std::vector<Vec3> pos;
  std::vector<double> rad;
  LocalGrid(const Vec3& lo_, const Vec3& hi, double cell_) : lo(lo_), cell(cell_) {
    nx = std::max(1, int(std::ceil((hi.x() - lo.x()) / cell)));
    ny = std::max(1, int(std::ceil((hi.y() - lo.y()) / cell)));
    nz = std::max(1, int(std::ceil((hi.z() - lo.z()) / cell)));
    cells.resize(std::size_t(nx) * ny * nz);
  }
  int clampi(double v, int n) const { return std::clamp(int(std::floor(v / cell)), 0, n - 1); }
  std::size_t index(const Vec3& p) const {
    const Vec3 d = p - lo;
    return (std::size_t(clampi(d.z(), nz)) * ny + clampi(d.y(), ny)) * nx + clampi(d.x(), nx);
  }
  void add(const Vec3& p, double r) {
    cells[index(p)].push_back(static_cast<std::uint32_t>(pos.size()));
    pos.push_back(p);
    rad.push_back(r);
  }
  bool free_at(const Vec3& p, double r) const {
    const Vec3 d = p - lo;
    const int cx = clampi(d.x(), nx), cy = clampi(d.y(), ny), cz = clampi(d.z(), nz);
    for (int z = std::max(0, cz - 1); z <= std::min(nz - 1, cz + 1); ++z)
      for (int y = std::max(0, cy - 1); y <= std::min(ny - 1, cy + 1); ++y)
        for (int x = std::max(0, cx - 1); x <= std::min(nx - 1, cx + 1); ++x)
          for (std::uint32_t k : cells[(std::size_t(z) * ny + y) * nx + x]) {
            const double reach = r + rad[k];
            if ((pos[k] - p).squaredNorm() < reach * reach) return false;
          }
    return true;
  }
};
} // namespace

// The box's rise above region_min.z that puts its bottom surface_gap above
// the pile in its footprint, within [0, max_rise] [m].
double Hopper::follow_surface(const ParticleStore& s) const {
  const double d = 2.0 * m_p.radius; // mean diameter [m]
  SurfaceProbe p;
  p.x_min = m_p.region_min.x();
  p.x_max = m_p.region_max.x();
  p.width = m_p.region_max.y() - m_p.region_min.y();
  p.column = 2.0 * d; // a bin of 2 d x W x d holds about 2 W / d grains when packed
  p.layer = d;
  p.z_top = m_p.region_min.z() + m_rise; // below the box as it stands
  p.falling_vz = 0.5 * m_p.velocity.z(); // the loader requires velocity.z < 0
  const double bottom = pile_surface(s, p) + m_p.surface_gap;
  return std::clamp(bottom - m_p.region_min.z(), 0.0, m_p.max_rise);
}

void Hopper::apply(const ParticleStore& s, double time, double elapsed, BoundaryChange& c) {
  if (m_p.surface_gap >= 0) m_rise = follow_surface(s);
  const Vec3 box_min = m_p.region_min + Vec3(0, 0, m_rise);
  const Vec3 box_max = m_p.region_max + Vec3(0, 0, m_rise);
  const double due = m_p.rate * elapsed; // grains due since the last call
  m_owed += due;
  const auto want = static_cast<std::int64_t>(std::floor(m_owed));
  if (want <= 0) return;
  const double r_new_max = m_p.radius * (1.0 + m_p.polydispersity);
  double r_old_max = r_new_max;
  for (double r : s.radius)
    r_old_max = std::max(r_old_max, r);
  const double reach = r_new_max + r_old_max; // largest contact distance [m]
  const Vec3 margin(reach, reach, reach);
  LocalGrid grid(box_min - margin, box_max + margin, reach);
  const Vec3 lo = box_min - margin, hi = box_max + margin;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Vec3 p(s.x[i], s.y[i], s.z[i]);
    if ((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all())
      grid.add(p, s.radius[i]);
  }
  std::int64_t placed = 0;
  for (std::int64_t n = 0; n < want; ++n) {
    const double r = m_p.radius * (1.0 + m_p.polydispersity * m_rng.uniform(-1.0, 1.0));
    bool done = false;
    for (int a = 0; a < m_p.attempts && !done; ++a) {
      const Vec3 p(m_rng.uniform(box_min.x() + r, box_max.x() - r),
                   m_rng.uniform(box_min.y() + r, box_max.y() - r),
                   m_rng.uniform(box_min.z() + r, box_max.z() - r));
      if (!grid.free_at(p, r)) continue;
      grid.add(p, r);
      ParticleInit g;
      g.position = p;
      g.velocity = m_p.velocity;
      g.radius = r;
      g.density = m_p.density;
      g.material = m_p.material;
      c.add.push_back(g);
      m_mass_in += 4.0 / 3.0 * std::numbers::pi * r * r * r * m_p.density;
      done = true;
    }
    if (!done) break; // the box is full: the rest stays owed
    ++placed;
  }
  m_inserted += placed;
  m_owed -= static_cast<double>(placed);
  // Warn once the backlog exceeds two calls' worth (and 10 grains).
  if (!m_warned && m_owed > std::max(10.0, 2.0 * due)) {
    m_warned = true;
    log::warn("hopper: cannot keep up with {:.6g} particles/s at t = {:.4g} s: {:.0f} grains owed "
              "(the insertion box is full; enlarge it or lower the rate)",
              m_p.rate, time, m_owed);
  }
}

void Hopper::counters(Counters& out) const {
  out.emplace_back("inserted", static_cast<double>(m_inserted));
  out.emplace_back("m_in_kg", m_mass_in);
  // Whole grains owed beyond the one in progress: 0 when the hopper kept up.
  out.emplace_back("insertion_shortfall", std::floor(m_owed));
  if (m_p.surface_gap >= 0) out.emplace_back("hopper_rise_m", m_rise);
}

void Hopper::write_state(std::ostream& out) const {
  std::ostringstream engine;
  engine << m_rng.engine_const();
  write_string(out, engine.str());
  write_pod(out, m_owed);
  write_pod(out, m_inserted);
  write_pod(out, m_mass_in);
  write_pod(out, m_warned);
  if (m_p.surface_gap >= 0) write_pod(out, m_rise); // only a following box has it
}

void Hopper::read_state(std::istream& in) {
  std::string text;
  read_string(in, text);
  std::istringstream engine(text);
  engine >> m_rng.engine();
  if (!engine) throw std::runtime_error("corrupt hopper generator state");
  read_pod(in, m_owed);
  read_pod(in, m_inserted);
  read_pod(in, m_mass_in);
  read_pod(in, m_warned);
  if (m_p.surface_gap >= 0) read_pod(in, m_rise);
}

} // namespace hf
