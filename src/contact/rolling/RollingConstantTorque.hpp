#pragma once
#include "contact/ContactGeom.hpp"
#include "contact/ModelDecl.hpp"

#include <algorithm>
#include <cmath>

namespace hf {

// Constant directional torque (CDT) rolling resistance, model A of Ai, Chen,
// Rotter & Ooi, Powder Technol. 206 (2011) 269 (LIGGGHTS `rolling_friction cdt`):
//   M_r = -mu_r R* max(F_n, 0) w_rel / |w_rel|   [N m],
// with R* = R_i R_j / (R_i + R_j) (R_i for a wall) and w_rel = w_i - w_j.
// It acts on the whole relative angular velocity, so it resists twisting about
// the normal as well as rolling: without it a grain spinning about the line
// through two contacts, or rolling on the floor, never stops (settle_box).
// A sphere rolling on a plane decelerates at (5/7) mu_r g.
//
// The torque may not reverse w_rel within one step: it is capped at the value
// that brings w_rel to zero, |w_rel| / (dt (1/I_i + 1/I_j)), so a grain at rest
// stays at rest instead of chattering.
struct RollingConstantTorque {
  static constexpr Role role = Role::rolling;
  static constexpr const char* name = "constant_torque";
  static constexpr const char* doc = "M_r = -mu_r R* F_n w_rel/|w_rel| (Ai et al. 2011, model A)";
  static constexpr bool enabled = true;
  static constexpr bool needs_r_eff = true;
  static constexpr bool needs_rotation = true;
  static constexpr int history_size = 0;
  static constexpr std::array params{
      required_param("mu_rolling", "-", "rolling friction coefficient mu_r", 0, kInf, false)};
  struct Params {
    double mu_r; // rolling friction coefficient [-]
  };
  template <class Normal> static Params make(const ContactInputs& in) { return {in["mu_rolling"]}; }
  template <class R>
  static void torque(const BasicContactGeom<R>& g, const Params& p, R fn, R*, R& rx, R& ry, R& rz) {
    const R w = std::sqrt(g.wrx * g.wrx + g.wry * g.wry + g.wrz * g.wrz); // [rad/s]
    const R coulomb = R(p.mu_r) * g.r_eff * std::max(fn, R(0));           // [N m]
    const R stop = w / (g.dt * g.inv_inertia_sum);                        // [N m]
    const R m = std::min(coulomb, stop);
    const R s = w > 0 ? -m / w : R(0);
    rx = s * g.wrx;
    ry = s * g.wry;
    rz = s * g.wrz;
  }
};
HF_CONTACT_MODEL(RollingConstantTorque);

} // namespace hf
