#pragma once
// The pair and wall force loops, written once for every contact law.
//
// Determinism (design.md, "Hot loops"): each pair's force is computed once into
// a per-pair buffer; then every particle sums its own contacts in a fixed
// order (its row, then its reverse row, then its walls). No atomics, and the
// result is bit-identical for any number of threads.
#include "contact/ContactLaw.hpp"
#include "contact/ContactPass.hpp"
#include "core/BinaryIO.hpp"

#include <cmath>
#include <istream>
#include <limits>
#include <ostream>

namespace hf {

template <class Law, bool Periodic, bool Walls> class ContactForcePass final : public ContactPass {
public:
  using Params = typename Law::Params;
  explicit ContactForcePass(const Params& p) : m_params(p) {}

  void compute_pair_forces(const ParticleStore& s, const ForceContext& ctx) override {
    pair_pass(s, ctx);
  }
  void reduce_forces(ParticleStore& s, const ForceContext& ctx) override { reduce(s, ctx); }

  void carry_history(const PairList& old_pairs, const WallList& old_walls,
                     const PairList& new_pairs, const WallList& new_walls,
                     const std::vector<std::uint32_t>& new_to_old) override {
    if constexpr (H > 0) {
      m_pair_history = carry_pairs(old_pairs, new_pairs, new_to_old);
      if constexpr (Walls) m_wall_history = carry_walls(old_walls, new_walls, new_to_old);
    }
  }

  std::string law_name() const override { return Law::name(); }
  std::vector<std::string> passes() const override {
    std::vector<std::string> out;
    out.push_back(std::string("pair contacts [") + Law::name() + "]" +
                  (Periodic ? " with periodic images" : ""));
    if constexpr (Walls) out.push_back(std::string("wall contacts [") + Law::name() + "]");
    out.push_back(std::string("force reduction: gravity + contacts") +
                  (Law::produces_torque ? " + torques" : ""));
    return out;
  }
  bool produces_torque() const override { return Law::produces_torque; }
  int history_per_contact() const override { return H; }
  std::size_t history_bytes() const override {
    return (m_pair_history.capacity() + m_wall_history.capacity()) * sizeof(double);
  }
  std::size_t buffer_bytes() const override { return m_buffer.capacity() * sizeof(double); }

  void write_history(std::ostream& out) const override {
    write_vector(out, m_pair_history);
    write_vector(out, m_wall_history);
  }
  void read_history(std::istream& in) override {
    read_vector(in, m_pair_history);
    read_vector(in, m_wall_history);
  }

private:
  static constexpr int H = Law::history_size;
  // Per-pair buffer: force on i (3); with a tangential role n x F_t (3) and
  // delta/2 (1) for the lever arm R - delta/2; with a rolling role its torque (3).
  static constexpr int kLever = 6;
  static constexpr int kRoll = Law::has_tangential ? 7 : 3;
  static constexpr int B = 3 + (Law::has_tangential ? 4 : 0) + (Law::has_rolling ? 3 : 0);

  void pair_pass(const ParticleStore& s, const ForceContext& ctx) {
    const PairList& pl = *ctx.pairs;
    const std::size_t n = s.size();
    m_buffer.resize(pl.pairs() * B);
    if constexpr (H > 0) m_pair_history.resize(pl.pairs() * H, 0.0);
    const double lx = ctx.box.length_x(), ly = ctx.box.length_y();
    const double dt = ctx.dt;
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
    for (std::size_t i = 0; i < n; ++i) {
      const double xi = s.x[i], yi = s.y[i], zi = s.z[i], ri = s.radius[i];
      for (std::uint32_t k = pl.row_start[i]; k < pl.row_start[i + 1]; ++k) {
        const std::uint32_t j = pl.partner[k];
        double dx = xi - s.x[j], dy = yi - s.y[j];
        if constexpr (Periodic) {
          dx += pl.shift_x[k] * lx;
          dy += pl.shift_y[k] * ly;
        }
        const double dz = zi - s.z[j];
        const double rsq = dx * dx + dy * dy + dz * dz;
        const double sum_r = ri + s.radius[j];
        double* b = &m_buffer[std::size_t(k) * B];
        double* h = nullptr;
        if constexpr (H > 0) h = &m_pair_history[std::size_t(k) * H];
        if (rsq >= sum_r * sum_r) {
          for (int q = 0; q < B; ++q)
            b[q] = 0.0;
          if constexpr (H > 0)
            for (int q = 0; q < H; ++q)
              h[q] = 0.0; // a broken contact forgets its history
          continue;
        }
        const double r = std::sqrt(rsq);
        const double rinv = 1.0 / r;
        ContactGeom g;
        g.nx = dx * rinv;
        g.ny = dy * rinv;
        g.nz = dz * rinv;
        g.delta = sum_r - r;
        const double vrx = s.vx[i] - s.vx[j], vry = s.vy[i] - s.vy[j], vrz = s.vz[i] - s.vz[j];
        g.vn = vrx * g.nx + vry * g.ny + vrz * g.nz;
        g.m_eff = 1.0 / (s.inv_mass[i] + s.inv_mass[j]);
        g.dt = dt;
        if constexpr (Law::has_tangential) {
          // Surface velocity of i relative to j at the contact point:
          // v_rel - v_n n + n x (R_i w_i + R_j w_j) (both radii, not the lever arms).
          const double rj = s.radius[j];
          const double sx = ri * s.wx[i] + rj * s.wx[j];
          const double sy = ri * s.wy[i] + rj * s.wy[j];
          const double sz = ri * s.wz[i] + rj * s.wz[j];
          g.vtx = vrx - g.vn * g.nx + (g.ny * sz - g.nz * sy);
          g.vty = vry - g.vn * g.ny + (g.nz * sx - g.nx * sz);
          g.vtz = vrz - g.vn * g.nz + (g.nx * sy - g.ny * sx);
        }
        if constexpr (Law::has_rolling) {
          g.wrx = s.wx[i] - s.wx[j];
          g.wry = s.wy[i] - s.wy[j];
          g.wrz = s.wz[i] - s.wz[j];
          g.r_eff = ri * s.radius[j] / (ri + s.radius[j]);
          g.inv_inertia_sum = s.inv_inertia[i] + s.inv_inertia[j];
        }
        ContactForce f;
        Law::evaluate(g, m_params, h, f);
        b[0] = f.fx;
        b[1] = f.fy;
        b[2] = f.fz;
        if constexpr (Law::has_tangential) {
          b[3] = f.gx;
          b[4] = f.gy;
          b[5] = f.gz;
          b[kLever] = 0.5 * g.delta;
        }
        if constexpr (Law::has_rolling) {
          b[kRoll] = f.rx;
          b[kRoll + 1] = f.ry;
          b[kRoll + 2] = f.rz;
        }
      }
    }
  }

  void reduce(ParticleStore& s, const ForceContext& ctx) {
    const PairList& pl = *ctx.pairs;
    const std::size_t n = s.size();
    const double gx = ctx.gravity.x(), gy = ctx.gravity.y(), gz = ctx.gravity.z();
    if constexpr (Walls && H > 0) m_wall_history.resize(ctx.walls->candidates() * H, 0.0);
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
    for (std::size_t i = 0; i < n; ++i) {
      if (s.state[i] == ParticleState::frozen) {
        s.fx[i] = s.fy[i] = s.fz[i] = 0.0;
        if constexpr (Law::produces_torque) s.tx[i] = s.ty[i] = s.tz[i] = 0.0;
        continue;
      }
      const double m = s.mass[i], ri = s.radius[i];
      double fx = m * gx, fy = m * gy, fz = m * gz; // weight [N]
      double tx = 0, ty = 0, tz = 0;
      for (std::uint32_t k = pl.row_start[i]; k < pl.row_start[i + 1]; ++k) {
        const double* b = &m_buffer[std::size_t(k) * B];
        fx += b[0];
        fy += b[1];
        fz += b[2];
        if constexpr (Law::has_tangential) {
          const double lever = ri - b[kLever]; // [m]
          tx -= lever * b[3];
          ty -= lever * b[4];
          tz -= lever * b[5];
        }
        if constexpr (Law::has_rolling) {
          tx += b[kRoll];
          ty += b[kRoll + 1];
          tz += b[kRoll + 2];
        }
      }
      for (std::uint32_t q = pl.rev_start[i]; q < pl.rev_start[i + 1]; ++q) {
        const double* b = &m_buffer[std::size_t(pl.rev_pair[q]) * B];
        fx -= b[0];
        fy -= b[1];
        fz -= b[2];
        if constexpr (Law::has_tangential) {
          // n and F_t both change sign for the partner, so n x F_t does not.
          const double lever = ri - b[kLever];
          tx -= lever * b[3];
          ty -= lever * b[4];
          tz -= lever * b[5];
        }
        if constexpr (Law::has_rolling) {
          tx -= b[kRoll];
          ty -= b[kRoll + 1];
          tz -= b[kRoll + 2];
        }
      }
      if constexpr (Walls) wall_contacts(s, ctx, i, fx, fy, fz, tx, ty, tz);
      s.fx[i] = fx;
      s.fy[i] = fy;
      s.fz[i] = fz;
      if constexpr (Law::produces_torque) {
        s.tx[i] = tx;
        s.ty[i] = ty;
        s.tz[i] = tz;
      }
    }
  }

  // A wall is a particle of infinite radius and mass (the paper, "Simulation
  // methods"): same law, m* = m_i, lever arm R_i.
  void wall_contacts(const ParticleStore& s, const ForceContext& ctx, std::size_t i, double& fx,
                     double& fy, double& fz, double& tx, double& ty, double& tz) {
    const WallList& wl = *ctx.walls;
    const std::vector<Plane>& planes = *ctx.planes;
    const double ri = s.radius[i];
    for (std::uint32_t c = wl.row_start[i]; c < wl.row_start[i + 1]; ++c) {
      const Plane& p = planes[wl.wall[c]];
      const double nx = p.normal.x(), ny = p.normal.y(), nz = p.normal.z();
      const double d =
          (s.x[i] - p.point.x()) * nx + (s.y[i] - p.point.y()) * ny + (s.z[i] - p.point.z()) * nz;
      double* h = nullptr;
      if constexpr (H > 0) h = &m_wall_history[std::size_t(c) * H];
      if (d >= ri) {
        if constexpr (H > 0)
          for (int q = 0; q < H; ++q)
            h[q] = 0.0;
        continue;
      }
      ContactGeom g;
      g.nx = nx;
      g.ny = ny;
      g.nz = nz;
      g.delta = ri - d;
      const double vrx = s.vx[i] - p.velocity.x(), vry = s.vy[i] - p.velocity.y(),
                   vrz = s.vz[i] - p.velocity.z();
      g.vn = vrx * nx + vry * ny + vrz * nz;
      g.m_eff = s.mass[i];
      g.dt = ctx.dt;
      if constexpr (Law::has_tangential) {
        const double sx = ri * s.wx[i], sy = ri * s.wy[i], sz = ri * s.wz[i];
        g.vtx = vrx - g.vn * nx + (ny * sz - nz * sy);
        g.vty = vry - g.vn * ny + (nz * sx - nx * sz);
        g.vtz = vrz - g.vn * nz + (nx * sy - ny * sx);
      }
      if constexpr (Law::has_rolling) {
        g.wrx = s.wx[i];
        g.wry = s.wy[i];
        g.wrz = s.wz[i];
        g.r_eff = ri;
        g.inv_inertia_sum = s.inv_inertia[i];
      }
      ContactForce f;
      Law::evaluate(g, m_params, h, f);
      fx += f.fx;
      fy += f.fy;
      fz += f.fz;
      if constexpr (Law::has_tangential) {
        tx -= ri * f.gx;
        ty -= ri * f.gy;
        tz -= ri * f.gz;
      }
      if constexpr (Law::has_rolling) {
        tx += f.rx;
        ty += f.ry;
        tz += f.rz;
      }
    }
  }

  // History of i relative to j; swapping the roles of the two flips its sign.
  std::vector<double> carry_pairs(const PairList& old_pairs, const PairList& new_pairs,
                                  const std::vector<std::uint32_t>& new_to_old) const {
    std::vector<double> fresh(new_pairs.pairs() * H, 0.0);
    if (m_pair_history.size() != old_pairs.pairs() * H) return fresh;
    const std::size_t n = new_pairs.row_start.size() - 1;
    const std::size_t old_n = old_pairs.row_start.size() - 1;
    constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
    for (std::size_t i = 0; i < n; ++i) {
      for (std::uint32_t k = new_pairs.row_start[i]; k < new_pairs.row_start[i + 1]; ++k) {
        const std::uint32_t a = new_to_old[i], b = new_to_old[new_pairs.partner[k]];
        if (a == none || b == none) continue;
        const std::uint32_t row = a < b ? a : b, other = a < b ? b : a;
        const double sign = a < b ? 1.0 : -1.0;
        if (row >= old_n) continue;
        for (std::uint32_t q = old_pairs.row_start[row]; q < old_pairs.row_start[row + 1]; ++q) {
          if (old_pairs.partner[q] != other) continue;
          for (int c = 0; c < H; ++c)
            fresh[std::size_t(k) * H + c] = sign * m_pair_history[std::size_t(q) * H + c];
          break;
        }
      }
    }
    return fresh;
  }

  std::vector<double> carry_walls(const WallList& old_walls, const WallList& new_walls,
                                  const std::vector<std::uint32_t>& new_to_old) const {
    std::vector<double> fresh(new_walls.candidates() * H, 0.0);
    if (m_wall_history.size() != old_walls.candidates() * H) return fresh;
    const std::size_t n = new_walls.row_start.size() - 1;
    const std::size_t old_n = old_walls.row_start.size() - 1;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t a = new_to_old[i];
      if (a >= old_n) continue;
      for (std::uint32_t k = new_walls.row_start[i]; k < new_walls.row_start[i + 1]; ++k)
        for (std::uint32_t q = old_walls.row_start[a]; q < old_walls.row_start[a + 1]; ++q)
          if (old_walls.wall[q] == new_walls.wall[k]) {
            for (int c = 0; c < H; ++c)
              fresh[std::size_t(k) * H + c] = m_wall_history[std::size_t(q) * H + c];
            break;
          }
    }
    return fresh;
  }

  Params m_params;
  std::vector<double> m_buffer;
  std::vector<double> m_pair_history;
  std::vector<double> m_wall_history;
};

} // namespace hf
