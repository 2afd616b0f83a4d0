#pragma once
// Composition of contact sub-models, one per role, resolved at compile time
// (ARCHITECTURE.md, "Only the named effects run"). A role whose model is
// disabled costs nothing: its code is removed by `if constexpr`.
#include "contact/ContactGeom.hpp"
#include "contact/ModelDecl.hpp"
#include "contact/rolling/RollingNone.hpp"

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

namespace hf {

template <class Normal, class Damping, class Tangential, class Rolling = RollingNone>
struct ContactLaw {
  using NormalModel = Normal;
  using DampingModel = Damping;
  using TangentialModel = Tangential;
  using RollingModel = Rolling;
  struct Params {
    typename Normal::Params normal;
    typename Damping::Params damping;
    typename Tangential::Params tangential;
    typename Rolling::Params rolling;
  };
  static constexpr int tangential_history = Tangential::history_size;
  static constexpr int history_size = Tangential::history_size + Rolling::history_size;
  static constexpr bool has_tangential = Tangential::enabled;
  static constexpr bool has_rolling = Rolling::enabled;
  static constexpr bool produces_torque = Tangential::enabled || Rolling::enabled;
  // The geometry the pass loads for the law (ContactGeom's optional members),
  // as the roles declare it (contact/ModelDecl.hpp).
  static constexpr bool needs_r_eff = model_info<Normal>().needs_r_eff ||
                                      model_info<Tangential>().needs_r_eff ||
                                      model_info<Rolling>().needs_r_eff;
  static constexpr bool needs_rotation = model_info<Rolling>().needs_rotation;
  // Parameters per pair of materials (a model reads a material key): the pass
  // then looks each contact's up by its grains' materials.
  static constexpr bool per_material = reads_materials<Normal>() || reads_materials<Damping>() ||
                                       reads_materials<Tangential>() || reads_materials<Rolling>();

  static std::string name() {
    return std::string(Normal::name) + (Normal::clips ? "(clipped)" : "") + " + " + Damping::name +
           " + " + Tangential::name +
           (Rolling::enabled ? std::string(" + ") + Rolling::name : std::string());
  }

  // The scene's numbers, into each role's parameters.
  static Params make(const ContactInputs& in) {
    return {Normal::make(in), Damping::template make<Normal>(in),
            Tangential::template make<Normal>(in), Rolling::template make<Normal>(in)};
  }
  // Per pair of materials (i, j) at i M + j, M materials; one entry unless
  // per_material.
  static std::vector<Params> make_table(const ContactInputs& in) {
    if constexpr (!per_material) {
      return {make(in)};
    } else {
      const int m = in.material_count();
      std::vector<Params> table(std::size_t(m) * std::size_t(m));
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j)
          table[std::size_t(i) * std::size_t(m) + std::size_t(j)] = make(in.for_pair(i, j));
      return table;
    }
  }

  // Numbers the law derives from the scene's (e -> damping ratio), by name.
  static std::vector<std::pair<std::string, double>> derived(const Params& p) {
    if constexpr (requires { Damping::derived(p.damping); }) {
      const auto [key, value] = Damping::derived(p.damping);
      return {{key, value}};
    }
    return {};
  }

  // The collision time of a contact of reduced mass m* and radius R* (the
  // time step comes from it), as the normal law gives it, with the damping
  // coefficient at first touch.
  static ContactTime collision_time(const Params& p, const ContactPair& c) {
    ContactGeom g{};
    g.m_eff = c.m_eff;
    g.r_eff = c.r_eff;
    return Normal::collision_time(p.normal, c, Damping::coefficient(g, p.damping));
  }

  // Force on i for one contact in overlap. history points at history_size
  // numbers (tangential first, then rolling), or is null when there are none.
  // R is the arithmetic: double, or float in the mixed-precision pair pass.
  template <class R>
  static void evaluate(const BasicContactGeom<R>& g, const Params& p, R* history,
                       BasicContactForce<R>& out) {
    const R c_n = Damping::coefficient(g, p.damping); // [kg/s]
    // F_n = k_n delta + c_n d(delta)/dt, d(delta)/dt = -v_n [N]
    R fn = Normal::spring(g, p.normal) - c_n * g.vn;
    if constexpr (Normal::clips) fn = std::max(fn, R(0));
    out.fx = fn * g.nx;
    out.fy = fn * g.ny;
    out.fz = fn * g.nz;
    if constexpr (Tangential::enabled) {
      R tx, ty, tz;
      Tangential::force(g, p.tangential, fn, c_n, history, tx, ty, tz);
      out.fx += tx;
      out.fy += ty;
      out.fz += tz;
      out.gx = g.ny * tz - g.nz * ty;
      out.gy = g.nz * tx - g.nx * tz;
      out.gz = g.nx * ty - g.ny * tx;
    }
    if constexpr (Rolling::enabled) {
      Rolling::torque(g, p.rolling, fn, history + Tangential::history_size, out.rx, out.ry, out.rz);
    }
  }
};

} // namespace hf
