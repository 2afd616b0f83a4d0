#pragma once
// Composition of contact sub-models, one per role, resolved at compile time
// (ARCHITECTURE.md, "Only the named effects run"). A role whose model is
// disabled costs nothing: its code is removed by `if constexpr`.
#include "contact/ContactGeom.hpp"
#include "contact/rolling/RollingNone.hpp"

#include <algorithm>
#include <string>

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

  static std::string name() {
    return std::string(Normal::name) + " + " + Damping::name + " + " + Tangential::name +
           (Rolling::enabled ? std::string(" + ") + Rolling::name : std::string());
  }

  // Force on i for one contact in overlap. history points at history_size
  // doubles (tangential first, then rolling), or is null when there are none.
  static void evaluate(const ContactGeom& g, const Params& p, double* history, ContactForce& out) {
    const double c_n = Damping::coefficient(g, p.damping); // [kg/s]
    // F_n = k_n delta + c_n d(delta)/dt, d(delta)/dt = -v_n [N]
    double fn = Normal::spring(g, p.normal) - c_n * g.vn;
    if constexpr (Normal::clips) fn = std::max(fn, 0.0);
    out.fx = fn * g.nx;
    out.fy = fn * g.ny;
    out.fz = fn * g.nz;
    if constexpr (Tangential::enabled) {
      double tx, ty, tz;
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
