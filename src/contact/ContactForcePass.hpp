#pragma once
// The pair and wall force loops, written once for every contact law.
//
// Determinism (design.md, "Hot loops"): each pair's force is computed once
// (in blocks, by the SIMD loop of contact/PairBlock.hpp) into a per-pair buffer; then every
// particle sums its own contacts in a fixed order (its row, then its reverse row, then its walls).
// No atomics, and the result is bit-identical for any number of threads.
#include "contact/ContactLaw.hpp"
#include "contact/ContactPass.hpp"
#include "contact/PairBlock.hpp"
#include "core/BinaryIO.hpp"

#include <cmath>
#include <istream>
#include <limits>
#include <memory>
#include <omp.h>
#include <ostream>

namespace hf {

template <class Law, bool Periodic, bool Walls> class ContactForcePass final : public ContactPass {
public:
  using Params = typename Law::Params;
  explicit ContactForcePass(const Params& p) : m_params(p) {}

  void compute_pair_forces(ParticleStore& s, const ForceContext& ctx) override {
    pair_pass(s, ctx);
  }
  void reduce_forces(ParticleStore& s, const ForceContext& ctx) override { reduce(s, ctx); }

  void carry_history(const PairList& old_pairs, const WallList& old_walls,
                     const PairList& new_pairs, const WallList& new_walls,
                     const std::vector<std::uint32_t>& new_to_old) override {
    m_touching.clear(); // the buffer slots are renumbered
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
  std::size_t buffer_bytes() const override {
    return m_buffer.capacity() * sizeof(double) + m_touching.capacity();
  }

  void write_history(std::ostream& out) const override {
    write_vector(out, m_pair_history);
    write_vector(out, m_wall_history);
  }
  void read_history(std::istream& in) override {
    m_touching.clear();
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

  // Stage 1a for one pair, without a branch on the outcome (a coin toss in a
  // dense packing): its geometry goes into the block at `count`, which
  // advances only if the pair touches. touching[k] says whether pair k touched
  // at its last step: a contact that broke zeroes its buffer slot and forgets
  // its history; a pair that stays apart touches neither (both stay zero).
  static int test_pair(const ParticleStore& s, std::uint32_t i, std::uint32_t j, double dx,
                       double dy, std::uint32_t k, double* __restrict buffer,
                       double* __restrict history, std::uint8_t* __restrict touching, int count,
                       const PairLanes<Law>& b) {
    const double dz = s.z[i] - s.z[j];
    const double rsq = dx * dx + dy * dy + dz * dz;
    const double sum_r = s.radius[i] + s.radius[j];
    const bool touches = rsq < sum_r * sum_r;
    if (touching[k] && !touches) { // rare: the contact just broke
      for (int q = 0; q < B; ++q)
        buffer[std::size_t(k) * B + q] = 0.0;
      for (int q = 0; q < H; ++q)
        history[std::size_t(k) * H + q] = 0.0;
    }
    touching[k] = touches;
    b.dx[count] = dx;
    b.dy[count] = dy;
    b.dz[count] = dz;
    b.rsq[count] = rsq;
    b.sum_r[count] = sum_r;
    b.entry[count] = k;
    return count + touches;
  }

  // Stage 1b for a contact found by test_pair: the kinematics and history.
  static void gather(const ParticleStore& s, std::uint32_t i, std::uint32_t j, int c,
                     const double* __restrict history, const PairLanes<Law>& b) {
    b.vrx[c] = s.vx[i] - s.vx[j];
    b.vry[c] = s.vy[i] - s.vy[j];
    b.vrz[c] = s.vz[i] - s.vz[j];
    b.inv_mass_sum[c] = s.inv_mass[i] + s.inv_mass[j];
    if constexpr (Law::has_tangential) {
      const double ri = s.radius[i], rj = s.radius[j];
      b.sx[c] = ri * s.wx[i] + rj * s.wx[j];
      b.sy[c] = ri * s.wy[i] + rj * s.wy[j];
      b.sz[c] = ri * s.wz[i] + rj * s.wz[j];
    }
    if constexpr (Law::has_rolling) {
      b.wrx[c] = s.wx[i] - s.wx[j];
      b.wry[c] = s.wy[i] - s.wy[j];
      b.wrz[c] = s.wz[i] - s.wz[j];
      b.r_lo[c] = s.radius[i];
      b.r_hi[c] = s.radius[j];
      b.inv_inertia_sum[c] = s.inv_inertia[i] + s.inv_inertia[j];
    }
    if constexpr (H > 0)
      for (int q = 0; q < H; ++q)
        b.history[q][c] = history[std::size_t(b.entry[c]) * H + q];
  }

  // A grain's force [N] and, if the law makes any, torque [N m].
  static void store_load(ParticleStore& s, std::size_t i, double fx, double fy, double fz,
                         double tx, double ty, double tz) {
    s.fx[i] = fx;
    s.fy[i] = fy;
    s.fz[i] = fz;
    if constexpr (Law::produces_torque) {
      s.tx[i] = tx;
      s.ty[i] = ty;
      s.tz[i] = tz;
    }
  }

  // Stages 2 and 3: the law over the block; each contact's results to its
  // buffer slot and its history home; then each row's grain starts its load:
  // its weight plus the pairs of its row, in row order (the reduction adds the
  // pairs in which it is the partner, and its walls).
  void flush(ParticleStore& s, PairBlock<Law>& b, int count, double* __restrict buffer,
             double* __restrict history, const Vec3& gravity, double dt) const {
    b.count = count;
    evaluate_block<Law>(b, m_params, dt);
    for (int c = 0; c < count; ++c) {
      const std::size_t k = b.entry[c];
      double* slot = buffer + k * B;
      slot[0] = b.fx[c];
      slot[1] = b.fy[c];
      slot[2] = b.fz[c];
      if constexpr (Law::has_tangential) {
        slot[3] = b.gx[c];
        slot[4] = b.gy[c];
        slot[5] = b.gz[c];
        slot[kLever] = 0.5 * b.delta[c];
      }
      if constexpr (Law::has_rolling) {
        slot[kRoll] = b.rx[c];
        slot[kRoll + 1] = b.ry[c];
        slot[kRoll + 2] = b.rz[c];
      }
      for (int q = 0; q < H; ++q)
        history[k * H + q] = b.history[q][c];
    }
    int c = 0;
    for (int r = 0; r < b.rows; ++r) {
      const std::uint32_t i = b.row[r];
      const double m = s.mass[i], ri = s.radius[i];
      double fx = m * gravity.x(), fy = m * gravity.y(), fz = m * gravity.z(); // weight [N]
      double tx = 0, ty = 0, tz = 0;
      for (; c < static_cast<int>(b.row_end[r]); ++c) {
        fx += b.fx[c];
        fy += b.fy[c];
        fz += b.fz[c];
        if constexpr (Law::has_tangential) {
          const double lever = ri - 0.5 * b.delta[c]; // [m]
          tx -= lever * b.gx[c];
          ty -= lever * b.gy[c];
          tz -= lever * b.gz[c];
        }
        if constexpr (Law::has_rolling) {
          tx += b.rx[c];
          ty += b.ry[c];
          tz += b.rz[c];
        }
      }
      store_load(s, i, fx, fy, fz, tx, ty, tz);
    }
    b.rows = 0;
  }

  void pair_pass(ParticleStore& s, const ForceContext& ctx) {
    const PairList& pl = *ctx.pairs;
    const std::size_t n = s.size();
    // Grown by 1/16 over the need, not doubled as resize would (memory per grain).
    if (m_buffer.capacity() < pl.pairs() * B) m_buffer.reserve(pl.pairs() * B * 17 / 16);
    m_buffer.resize(pl.pairs() * B);
    if constexpr (H > 0) m_pair_history.resize(pl.pairs() * H, 0.0);
    // After a rebuild or a restart every slot may hold anything: all "touching",
    // so the first pass zeroes the slots of the pairs apart.
    if (m_touching.size() != pl.pairs()) m_touching.assign(pl.pairs(), 1);
    const double lx = ctx.box.length_x(), ly = ctx.box.length_y();
    const double dt = ctx.dt;
    double* buffer = m_buffer.data();
    double* history = m_pair_history.data();
    std::uint8_t* touching = m_touching.data();
    const int threads = n >= kParallelMin ? omp_get_max_threads() : 1;
    while (static_cast<int>(m_blocks.size()) < threads)
      m_blocks.push_back(std::make_unique<PairBlock<Law>>(kBlockContacts));
#pragma omp parallel num_threads(threads) if (threads > 1)
    {
      // Each thread takes one contiguous range of rows (the static schedule).
      const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
      const std::size_t nt = static_cast<std::size_t>(omp_get_num_threads());
      const std::size_t begin = n * t / nt, end = n * (t + 1) / nt;
      std::unique_ptr<PairBlock<Law>>& block = m_blocks[t];
      PairLanes<Law> lanes(*block);
      int count = 0;
      for (std::size_t i = begin; i < end; ++i) {
        const std::uint32_t row_begin = pl.row_start[i], row_end = pl.row_start[i + 1];
        const int row_length = static_cast<int>(row_end - row_begin);
        if (count + row_length > block->capacity || block->rows == block->capacity) {
          flush(s, *block, count, buffer, history, ctx.gravity, dt);
          count = 0;
          if (row_length > block->capacity) { // a big grain among small ones
            block = std::make_unique<PairBlock<Law>>(row_length);
            lanes = PairLanes<Law>(*block);
          }
        }
        const std::uint32_t row = static_cast<std::uint32_t>(i);
        const double xi = s.x[i], yi = s.y[i];
        const int first = count;
        for (std::uint32_t k = row_begin; k < row_end; ++k) {
          const std::uint32_t j = pl.partner[k];
          double dx = xi - s.x[j], dy = yi - s.y[j];
          if constexpr (Periodic) {
            dx += pl.shift_x[k] * lx;
            dy += pl.shift_y[k] * ly;
          }
          count = test_pair(s, row, j, dx, dy, k, buffer, history, touching, count, lanes);
        }
        for (int c = first; c < count; ++c)
          gather(s, row, pl.partner[block->entry[c]], c, history, lanes);
        block->row[block->rows] = row;
        block->row_end[block->rows] = static_cast<std::uint32_t>(count);
        ++block->rows;
      }
      flush(s, *block, count, buffer, history, ctx.gravity, dt);
    }
  }

  void reduce(ParticleStore& s, const ForceContext& ctx) {
    const PairList& pl = *ctx.pairs;
    const std::size_t n = s.size();
    if constexpr (Walls && H > 0) m_wall_history.resize(ctx.walls->candidates() * H, 0.0);
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
    for (std::size_t i = 0; i < n; ++i) {
      if (s.state[i] == ParticleState::frozen) {
        s.fx[i] = s.fy[i] = s.fz[i] = 0.0;
        if constexpr (Law::produces_torque) s.tx[i] = s.ty[i] = s.tz[i] = 0.0;
        continue;
      }
      // The pair pass left the weight plus the row's own pairs.
      const double ri = s.radius[i];
      double fx = s.fx[i], fy = s.fy[i], fz = s.fz[i];
      double tx = 0, ty = 0, tz = 0;
      if constexpr (Law::produces_torque) {
        tx = s.tx[i];
        ty = s.ty[i];
        tz = s.tz[i];
      }
      for (std::uint32_t q = pl.rev_start[i]; q < pl.rev_start[i + 1]; ++q) {
        // A pair apart has a zero slot: skip it rather than fetch its line
        // (the reverse slots are scattered over the buffer).
        if (!m_touching[pl.rev_pair[q]]) continue;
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
      store_load(s, i, fx, fy, fz, tx, ty, tz);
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

  static constexpr int kBlockContacts = 256;
  Params m_params;
  std::vector<double> m_buffer;
  std::vector<std::uint8_t> m_touching; // per pair: touched at the last pass (or unknown)
  std::vector<std::unique_ptr<PairBlock<Law>>> m_blocks; // one per thread
  std::vector<double> m_pair_history;
  std::vector<double> m_wall_history;
};

} // namespace hf
