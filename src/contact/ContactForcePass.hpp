#pragma once
// The pair and wall force loops, written once for every contact law.
//
// Determinism (ARCHITECTURE.md, "One step"): the rows of the half pair list are cut
// into groups of a fixed size that depends on the particle count only, never on
// the thread count. A thread takes a whole group and computes its pairs in list
// order (in blocks, by the SIMD loop of contact/PairBlock.hpp), adding each
// force to both grains at once when the partner is in the group too. A pair
// whose partner lies in a later group writes its force to a buffer slot
// instead, and the reduction adds those slots to the partner in row order,
// then its walls. So every grain's sum has one fixed order: no atomics, and
// the result is bit-identical for any number of threads.
#include "contact/ContactLaw.hpp"
#include "contact/ContactPass.hpp"
#include "contact/PairBlock.hpp"
#include "contact/PairKernel.hpp"
#include "core/BinaryIO.hpp"

#include <cmath>
#include <istream>
#include <limits>
#include <memory>
#include <omp.h>
#include <ostream>
#include <type_traits>

namespace hf {

template <class Law, bool Periodic, bool Walls> class ContactForcePass final : public ContactPass {
public:
  using Params = typename Law::Params;
  // table: the law's parameters per pair of materials (i, j) at i M + j
  // (ContactLaw::make_table); one entry for a law that reads no material key.
  // mixed: the pair contacts' law and history in float (evaluate_block with R =
  // float, docs/precision.md); walls stay double.
  ContactForcePass(std::vector<Params> table, bool mixed)
      : m_params(table.at(0)), m_table(std::move(table)),
        m_materials(static_cast<std::uint32_t>(std::lround(std::sqrt(double(m_table.size()))))),
        m_mixed(mixed) {}

  void compute_pair_forces(ParticleStore& s, const ForceContext& ctx) override {
    pair_pass(s, ctx);
  }
  void reduce_forces(ParticleStore& s, const ForceContext& ctx) override { reduce(s, ctx); }

  void carry_history(const PairList& old_pairs, const WallList& old_walls,
                     const PairList& new_pairs, const WallList& new_walls,
                     const std::vector<std::uint32_t>& new_to_old) override {
    m_indexed = false; // the pairs and their buffer slots are renumbered
    if constexpr (H > 0) {
      if (m_mixed)
        m_pair_history_f = carry_pairs(m_pair_history_f, old_pairs, new_pairs, new_to_old);
      else
        m_pair_history = carry_pairs(m_pair_history, old_pairs, new_pairs, new_to_old);
      if constexpr (Walls) m_wall_history = carry_walls(old_walls, new_walls, new_to_old);
    }
  }

  const RowSplit& row_split() const override { return m_rows; }
  std::string law_name() const override { return Law::name(); }
  std::vector<std::string> passes() const override {
    std::vector<std::string> out;
    out.push_back(std::string("pair contacts [") + Law::name() + "]" +
                  (Periodic ? " with periodic images" : "") +
                  (m_mixed ? " in mixed precision (float law and history)" : ""));
    if constexpr (Walls) out.push_back(std::string("wall contacts [") + Law::name() + "]");
    out.push_back(std::string("force reduction: gravity + contacts") +
                  (Law::produces_torque ? " + torques" : ""));
    return out;
  }
  bool produces_torque() const override { return Law::produces_torque; }
  // The shortest over the pairs of materials.
  ContactTime collision_time(const ContactPair& c) const override {
    ContactTime out = Law::collision_time(m_table[0], c);
    for (const Params& p : m_table) {
      const ContactTime t = Law::collision_time(p, c);
      if (t.overdamped || t.t_c < out.t_c) out = t;
    }
    return out;
  }
  std::vector<std::pair<std::string, double>> derived_parameters() const override {
    return Law::derived(m_params);
  }
  double elastic_energy(double delta, double r_eff, int material_i, int material_j) const override {
    return Law::NormalModel::energy(params_of(material_i, material_j).normal, delta, r_eff);
  }
  int history_per_contact() const override { return H; }
  std::size_t history_bytes() const override {
    return (m_pair_history.capacity() + m_wall_history.capacity()) * sizeof(double) +
           m_pair_history_f.capacity() * sizeof(float);
  }
  std::size_t buffer_bytes() const override {
    return m_buffer.capacity() * sizeof(double) + m_touching.capacity() +
           m_load.capacity() * sizeof(Load) + m_pos.capacity() * sizeof(GrainPos) +
           m_motion.capacity() * sizeof(GrainMotion) + m_pair_rows.first.capacity() +
           (m_pair_rows.row.capacity() + m_group_row_before.capacity()) * 4 +
           (m_cross_rev.capacity() + m_cross_rev_start.capacity() +
            m_group_cross_start.capacity()) *
               sizeof(std::uint32_t);
  }

  // A checkpoint holds the history in double in either precision (a float
  // converts to double and back exactly), so it resumes in either.
  void write_history(std::ostream& out) const override {
    if (m_mixed)
      write_vector(out, std::vector<double>(m_pair_history_f.begin(), m_pair_history_f.end()));
    else
      write_vector(out, m_pair_history);
    write_vector(out, m_wall_history);
  }
  void read_history(std::istream& in) override {
    m_indexed = false;
    read_vector(in, m_pair_history);
    if (m_mixed) {
      m_pair_history_f.assign(m_pair_history.begin(), m_pair_history.end());
      m_pair_history = {};
    }
    read_vector(in, m_wall_history);
  }

private:
  static constexpr int H = Law::history_size;
  static constexpr int B = SlotLayout<Law>::size;
  static constexpr int kLever = SlotLayout<Law>::lever, kRoll = SlotLayout<Law>::roll;
  using Load = GrainLoad<Law::produces_torque>;
  // The four-wide gather and scatter (contact/PairKernel.hpp).
  static constexpr bool kFourWide = PairKernel::four_wide<Law>;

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

  // Stages 1b to 3: the block's kinematics gathered, the law over the block,
  // each contact's history home, and its loads added up in list order
  // (contact/PairScatter.hpp).
  // Hist: the history's storage, double or (mixed precision) float; the law
  // runs in float with float history.
  template <class Hist>
  void flush(const PairList& pl, double lx, double ly, PairBlock<Law>& b, int count,
             double* __restrict buffer, Hist* __restrict history, double dt) {
    const GrainPos* __restrict pos = m_pos.data();
    {
      const PairLanes<Law> lanes(b);
      const GrainMotion* __restrict motion = m_motion.data();
      // The partners first, so that the gather can prefetch a partner's motion
      // kAhead contacts early (perf puts most of the gather's samples on that load;
      // measured 7-8 % faster on the peers' bed, 8 or 16 ahead). Lanes past the
      // block point at grain 0 and pair 0.
      for (int c = 0; c < count; ++c)
        lanes.hi[c] = pl.partner[lanes.entry[c]];
      for (int c = count; c < count + kAhead + kRowTestPad; ++c)
        lanes.hi[c] = 0;
      if constexpr (kFourWide) {
        for (int c = count; c < count + kRowTestPad; ++c)
          lanes.lo[c] = lanes.entry[c] = 0;
        for (int c = 0; c < count; c += 4) {
          for (int l = 0; l < 4; ++l)
            __builtin_prefetch(&motion[lanes.hi[c + kAhead + l]]);
          PairKernel::gather<Law, Periodic>(pos, motion, pl, lx, ly, c, history, lanes);
        }
      } else {
        for (int c = 0; c < count; ++c) {
          __builtin_prefetch(&motion[lanes.hi[c + kAhead]]);
          gather_contact<Law, Periodic>(pos, motion, pl, lx, ly, c, history, lanes);
        }
      }
    }
    // Each contact's pair of materials, when there are several (with one,
    // the law runs with no lookup: 18 % faster on tests/scenes/hertz_mindlin_pile).
    if constexpr (Law::per_material) {
      if (m_materials > 1) {
        for (int c = 0; c < count; ++c)
          b.pair_kind[c] = m_material[b.lo[c]] * m_materials + m_material[b.hi[c]];
        evaluate<Hist, true>(b, count, dt);
      } else {
        evaluate<Hist, false>(b, count, dt);
      }
    } else {
      evaluate<Hist, false>(b, count, dt);
    }
    for (int c = 0; c < count; ++c)
      for (int q = 0; q < H; ++q)
        history[std::size_t(b.entry[c]) * H + q] = static_cast<Hist>(b.history[q][c]);
    // One flat loop over the contacts (rows are a few contacts long, so a loop
    // per row would mispredict its exit at every row). A row's contacts are
    // consecutive and its partners come later in the list, so adding each
    // contact straight onto grain i keeps i's sum in list order.
    const ScatterTo<Law::produces_torque> to{m_load.data(), buffer, pos, kInGroup};
    if constexpr (kFourWide) {
      for (int c = 0; c < count; c += 4)
        PairKernel::scatter<Law>(b, c, std::min(4, count - c), to);
    } else {
      for (int c = 0; c < count; ++c)
        scatter_contact<Law>(b, c, to);
    }
  }

  // Stage 2, in the scene's precision (float history: the law in float).
  template <class Hist, bool PerPair> void evaluate(PairBlock<Law>& b, int count, double dt) const {
    evaluate_block<Law, PerPair, Hist>(b, count, m_params, m_table.data(), dt);
  }

  // Rows per group: a function of the particle count only (see the top).
  static std::size_t group_rows(std::size_t n) {
    return std::max<std::size_t>(kMinGroupRows, (n + kGroups - 1) / kGroups);
  }
  static std::size_t group_count(std::size_t n) { return (n + group_rows(n) - 1) / group_rows(n); }

  // After the lists change: which pairs cross into a later group, their
  // buffer slots (numbered in list order), and each partner's slots in row order.
  void index_cross_pairs(const PairList& pl, std::size_t n) {
    const std::size_t rows = group_rows(n), groups = group_count(n);
    m_group_cross_start.assign(groups + 1, 0);
    std::vector<std::uint32_t> partner_of_slot; // slots in list order
    for (std::size_t g = 0; g < groups; ++g) {
      const std::size_t end = std::min(n, (g + 1) * rows);
      for (std::size_t i = g * rows; i < end; ++i)
        for (std::uint32_t k = pl.row_start[i]; k < pl.row_start[i + 1]; ++k)
          if (pl.partner[k] >= end) partner_of_slot.push_back(pl.partner[k]);
      m_group_cross_start[g + 1] = static_cast<std::uint32_t>(partner_of_slot.size());
    }
    const std::uint32_t cross = static_cast<std::uint32_t>(partner_of_slot.size());
    // Until a pass times them, a group's time is taken as 10 ns per pair.
    m_group_time.resize(groups);
    m_group_work.assign(groups + 1, 0);
    for (std::size_t g = 0; g < groups; ++g) {
      if (m_group_time[g] == 0)
        m_group_time[g] =
            1e-8 * (pl.row_start[std::min(n, (g + 1) * rows)] - pl.row_start[g * rows]);
      m_group_work[g + 1] = m_group_work[g] + m_group_time[g];
    }
    // Each partner's slots, by a stable counting sort: in row order.
    m_cross_rev_start.assign(n + 1, 0);
    for (std::uint32_t j : partner_of_slot)
      ++m_cross_rev_start[j + 1];
    for (std::size_t j = 0; j < n; ++j)
      m_cross_rev_start[j + 1] += m_cross_rev_start[j];
    m_cross_rev.resize(cross);
    std::vector<std::uint32_t> fill(m_cross_rev_start.begin(), m_cross_rev_start.end() - 1);
    for (std::uint32_t slot = 0; slot < cross; ++slot)
      m_cross_rev[fill[partner_of_slot[slot]]++] = slot;
    // Grown by 1/16 over the need, not doubled as resize would (memory per grain).
    const std::size_t need = std::size_t(cross) * B;
    if (m_buffer.capacity() < need) m_buffer.reserve(need * 17 / 16);
    m_buffer.assign(need, 0.0);
    // Every pair may have touched: the first pass forgets the history of those apart.
    m_touching.assign(pl.pairs() + kRowTestPad, 1);
    if constexpr (PairKernel::wide) { // each pair's row, for the wide row test
      std::vector<std::size_t> group_first(groups);
      for (std::size_t g = 0; g < groups; ++g)
        group_first[g] = g * rows;
      m_pair_rows.index(pl, group_first, m_group_row_before);
    }
    m_indexed = true;
  }

  // One group's pairs (rows begin .. end) through the row test into the
  // block, and the block through the law whenever it is full: four or eight
  // pairs at a time across the rows in a wide build, row by row otherwise
  // (contact/PairKernel.hpp). The same contacts in the same order either way.
  // Not inlined: inlined into the pass's parallel region, GCC 12 left the law's
  // loop of the 8 laws with a tangential spring and a rolling model scalar
  // ("control flow in loop"), and with one instantiation per history
  // precision 6 of the 14 loops of PassTangentialCoulombViscous.cpp too; out
  // of line, all vectorise (scripts/check-vectorised).
  template <class Hist>
  [[gnu::noinline]] void pass_group(const RowTestIn& in, std::size_t grp, std::size_t begin,
                                    std::size_t end, std::unique_ptr<PairBlock<Law>>& block,
                                    RowTestOut& out, Hist* history, double dt) {
    const PairList& pl = *in.pl;
    std::uint32_t cross = m_group_cross_start[grp];
    int count = 0;
    if constexpr (PairKernel::wide) {
      std::uint32_t k = pl.row_start[begin];
      const std::uint32_t k_end = pl.row_start[end];
      std::int32_t r = m_group_row_before[grp];
      for (;;) {
        count = PairKernel::test_pairs<Periodic, B, H>(in, m_pair_rows, k, k_end, r, cross, out,
                                                       count, block->capacity);
        if (k >= k_end) break;
        flush(pl, in.lx, in.ly, *block, count, out.buffer, history, dt);
        count = 0;
      }
    } else {
      for (std::size_t i = begin; i < end; ++i) {
        const std::uint32_t row_begin = pl.row_start[i], row_end = pl.row_start[i + 1];
        const int row_length = static_cast<int>(row_end - row_begin);
        if (count + row_length > block->capacity) {
          flush(pl, in.lx, in.ly, *block, count, out.buffer, history, dt);
          count = 0;
          if (row_length > block->capacity) { // a big grain among small ones
            block = std::make_unique<PairBlock<Law>>(row_length);
            out.entry = block->entry.data();
            out.lo = block->lo.data();
            out.slot = block->slot.data();
          }
        }
        const std::uint32_t row = static_cast<std::uint32_t>(i);
        count = test_row_scalar<Periodic, B, H>(in, row, row_begin, row_end, cross, out, count);
      }
    }
    flush(pl, in.lx, in.ly, *block, count, out.buffer, history, dt);
  }

  void pair_pass(ParticleStore& s, const ForceContext& ctx) {
    const PairList& pl = *ctx.pairs;
    const std::size_t n = s.size();
    if constexpr (H > 0) {
      if (m_mixed)
        m_pair_history_f.resize(pl.pairs() * H, 0.0f);
      else
        m_pair_history.resize(pl.pairs() * H, 0.0);
    }
    if (!m_indexed || m_cross_rev_start.size() != n + 1) index_cross_pairs(pl, n);
    m_material = s.material.data();
    const double lx = ctx.box.length_x(), ly = ctx.box.length_y();
    const double dt = ctx.dt;
    const Vec3 g = ctx.gravity;
    double* buffer = m_buffer.data();
    double* history = m_mixed ? nullptr : m_pair_history.data();
    float* history_f = m_mixed ? m_pair_history_f.data() : nullptr;
    std::uint8_t* touching = m_touching.data();
    const std::size_t rows = group_rows(n), groups = group_count(n);
    const int threads = RowSplit::threads(n);
    while (static_cast<int>(m_blocks.size()) < threads)
      m_blocks.push_back(std::make_unique<PairBlock<Law>>(kBlockContacts));
    // Thread t takes the groups from group_at_work(t) on, and so their rows.
    m_rows.first.resize(std::size_t(threads) + 1);
    for (int t = 0; t <= threads; ++t)
      m_rows.first[std::size_t(t)] =
          std::min(n, group_at_work(std::size_t(t), std::size_t(threads)) * rows);
    m_pos.resize(n);
    m_motion.resize(n);
    m_load.resize(n);
    GrainPos* __restrict pos = m_pos.data();
    GrainMotion* __restrict motion = m_motion.data();
#pragma omp parallel num_threads(threads) if (threads > 1)
    {
      const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
      // Each thread packs the grains of its own rows.
      for (std::size_t i = m_rows.first[t]; i < m_rows.first[t + 1]; ++i) {
        pos[i] = {s.x[i], s.y[i], s.z[i], s.radius[i]};
        motion[i] = {s.vx[i], s.vy[i], s.vz[i], s.inv_mass[i],
                     s.wx[i], s.wy[i], s.wz[i], s.inv_inertia[i]};
      }
#pragma omp barrier
      std::unique_ptr<PairBlock<Law>>& block = m_blocks[t];
      RowTestOut out{block->entry.data(),
                     block->lo.data(),
                     block->slot.data(),
                     touching,
                     history,
                     history_f,
                     buffer};
      // Each thread takes a contiguous run of groups, about its share of the
      // time the groups took at the last passes: mostly the same run from step
      // to step, so its grains stay in its core's cache.
      // (a share's first row is a group's first, or n: rounding up gives the group)
      const std::size_t first_group = (m_rows.first[t] + rows - 1) / rows,
                        last_group = (m_rows.first[t + 1] + rows - 1) / rows;
      for (std::size_t grp = first_group; grp < last_group; ++grp) {
        const std::size_t begin = grp * rows, end = std::min(n, begin + rows);
        const std::uint32_t group_end = static_cast<std::uint32_t>(end);
        const RowTestIn in{pos, &pl, lx, ly, group_end, kInGroup};
        for (std::size_t i = begin; i < end; ++i) { // each grain's weight first [N]
          m_load[i] = Load{};
          m_load[i].fx = s.mass[i] * g.x();
          m_load[i].fy = s.mass[i] * g.y();
          m_load[i].fz = s.mass[i] * g.z();
        }
        const double started = omp_get_wtime();
        if (m_mixed)
          pass_group(in, grp, begin, end, block, out, history_f, dt);
        else
          pass_group(in, grp, begin, end, block, out, history, dt);
        // Smoothed, so that one slow step (another process) does not swing the split.
        m_group_time[grp] = 0.5 * m_group_time[grp] + 0.5 * (omp_get_wtime() - started);
      }
    }
    for (std::size_t grp = 0; grp < groups; ++grp)
      m_group_work[grp + 1] = m_group_work[grp] + m_group_time[grp];
  }

  // The first group of share t of nt: the group boundary nearest to a
  // fraction t/nt of the groups' time.
  std::size_t group_at_work(std::size_t t, std::size_t nt) const {
    const std::size_t groups = m_group_work.size() - 1;
    if (t == 0) return 0;
    if (t == nt) return groups;
    const double target = m_group_work[groups] * static_cast<double>(t) / static_cast<double>(nt);
    std::size_t g = 1;
    while (g < groups && m_group_work[g] < target)
      ++g;
    const bool lower = target - m_group_work[g - 1] < m_group_work[g] - target;
    return lower ? g - 1 : g;
  }

  void reduce(ParticleStore& s, const ForceContext& ctx) {
    const std::size_t n = s.size();
    if constexpr (Walls && H > 0) m_wall_history.resize(ctx.walls->candidates() * H, 0.0);
    const int threads = RowSplit::threads(n);
#pragma omp parallel num_threads(threads) if (threads > 1)
    {
      const auto [begin, end] =
          m_rows.rows(n, std::size_t(omp_get_thread_num()), std::size_t(omp_get_num_threads()));
      for (std::size_t i = begin; i < end; ++i)
        reduce_row(s, ctx, i);
    }
  }

  // A grain's load: what the pair pass left, plus its cross-group pairs and walls.
  void reduce_row(ParticleStore& s, const ForceContext& ctx, std::size_t i) {
    {
      if (s.state[i] == ParticleState::frozen) {
        s.fx[i] = s.fy[i] = s.fz[i] = 0.0;
        if constexpr (Law::produces_torque) s.tx[i] = s.ty[i] = s.tz[i] = 0.0;
        return;
      }
      // The pair pass left the weight plus the pairs within the grain's group.
      const double ri = s.radius[i];
      const Load& load = m_load[i];
      double fx = load.fx, fy = load.fy, fz = load.fz, tx = 0, ty = 0, tz = 0;
      if constexpr (Law::produces_torque) {
        tx = load.tx;
        ty = load.ty;
        tz = load.tz;
      }
      // Pairs from earlier groups, in row order (a pair apart has a zero slot).
      for (std::uint32_t q = m_cross_rev_start[i]; q < m_cross_rev_start[i + 1]; ++q) {
        const double* b = &m_buffer[std::size_t(m_cross_rev[q]) * B];
        fx -= b[0];
        fy -= b[1];
        fz -= b[2];
        if constexpr (Law::has_tangential) {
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
      if constexpr (Law::needs_r_eff) g.r_eff = ri;
      if constexpr (Law::has_rolling) {
        g.wrx = s.wx[i];
        g.wry = s.wy[i];
        g.wrz = s.wz[i];
        g.inv_inertia_sum = s.inv_inertia[i];
      }
      ContactForce f;
      Law::evaluate(g, params_of(s.material[i], s.material[i]), h, f);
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
  template <class Hist>
  static std::vector<Hist> carry_pairs(const std::vector<Hist>& history, const PairList& old_pairs,
                                       const PairList& new_pairs,
                                       const std::vector<std::uint32_t>& new_to_old) {
    std::vector<Hist> fresh(new_pairs.pairs() * H, Hist(0));
    if (history.size() != old_pairs.pairs() * H) return fresh;
    const std::size_t n = new_pairs.row_start.size() - 1;
    const std::size_t old_n = old_pairs.row_start.size() - 1;
    constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
    for (std::size_t i = 0; i < n; ++i) {
      for (std::uint32_t k = new_pairs.row_start[i]; k < new_pairs.row_start[i + 1]; ++k) {
        const std::uint32_t a = new_to_old[i], b = new_to_old[new_pairs.partner[k]];
        if (a == none || b == none) continue;
        const std::uint32_t row = a < b ? a : b, other = a < b ? b : a;
        const Hist sign = a < b ? Hist(1) : Hist(-1);
        if (row >= old_n) continue;
        for (std::uint32_t q = old_pairs.row_start[row]; q < old_pairs.row_start[row + 1]; ++q) {
          if (old_pairs.partner[q] != other) continue;
          for (int c = 0; c < H; ++c)
            fresh[std::size_t(k) * H + c] = sign * history[std::size_t(q) * H + c];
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

  // Contacts per block: the larger, the fewer switches between the row test
  // and the flush. Paired A/B over 5-6 rounds on the peers' bed (2 threads),
  // against 256: 64 x0.82, 128 x0.90, 512 x1.04, 1024 x1.04-1.07, 2048 x1.00,
  // 4096 x0.97; on the incline 1024 x0.99-1.01. Block size changes no result
  // (every contact is added in list order whatever the block).
  static constexpr int kBlockContacts = 1024;
  // 4 groups (16 until 2026-12-16, then 8): the fewer the groups, the fewer
  // pairs cross into a later group, through a buffer slot and the reduction.
  // 16 -> 8 measured 10-20 % faster on the peers' bed and incline (2 threads);
  // 8 -> 4 the same speed within the noise, and 19 bytes per grain less on the
  // bed (the slots). 4 groups split evenly over 1, 2 or 4 threads, not over 3.
  static constexpr std::size_t kGroups = 4, kMinGroupRows = 512;
  static constexpr std::uint32_t kInGroup = std::numeric_limits<std::uint32_t>::max();
  // A wall is of its grain's material.
  const Params& params_of(int material_i, int material_j) const {
    if constexpr (Law::per_material)
      return m_table[std::size_t(material_i) * m_materials + std::size_t(material_j)];
    return m_params;
  }

  Params m_params;             // m_table[0]
  std::vector<Params> m_table; // per pair of materials (Law::per_material)
  std::uint32_t m_materials;   // M
  bool m_mixed;                // the pair law in float ([numerics] precision = "mixed")
  const std::uint16_t* m_material = nullptr;      // the grains' materials, this pass
  bool m_indexed = false;                         // the cross-group index fits the lists
  std::vector<double> m_buffer;                   // B doubles per cross-group pair
  std::vector<std::uint32_t> m_group_cross_start; // each group's first buffer slot
  // The split of the groups over the threads follows the time each group took
  // (it changes which thread computes a group, never a result).
  std::vector<double> m_group_time; // [s] per pass, smoothed
  std::vector<double> m_group_work; // m_group_time summed over the groups before g [s]
  RowSplit m_rows;                  // thread t's rows, a run of whole groups
  std::vector<std::uint32_t> m_cross_rev_start, m_cross_rev; // each partner's slots, row order
  std::vector<std::uint8_t> m_touching;         // per pair: touched at the last pass (or unknown)
  PairRows m_pair_rows;                         // each pair's row, for the four-wide test
  std::vector<std::int32_t> m_group_row_before; // where that test starts each group
  std::vector<GrainPos> m_pos;                  // positions and radii, packed for the pass
  std::vector<GrainMotion> m_motion;            // velocities and inverse masses, the same
  std::vector<Load> m_load;                     // each grain's load as the pair pass adds it up
  std::vector<std::unique_ptr<PairBlock<Law>>> m_blocks; // one per thread
  std::vector<double> m_pair_history;                    // H per pair of the list, in double
  std::vector<float> m_pair_history_f; // the same in mixed precision (docs/precision.md)
  std::vector<double> m_wall_history;
};

} // namespace hf
