#pragma once
#include "contact/ContactGeom.hpp"
#include "contact/ModelDecl.hpp"

#include <algorithm>
#include <cmath>

namespace hf {

// Elastic-plastic spring-dashpot (EPSD) rolling resistance, model C of Ai,
// Chen, Rotter & Ooi, Powder Technol. 206 (2011) 269, after Iwashita & Oda
// (1998) (LIGGGHTS `rolling_friction epsd`):
//   M_k += -k_r w_rel dt, capped at |M_k| <= M_m = mu_r R* max(F_n, 0)   [N m]
//   M_r = M_k - f C_r w_rel, f = 0 at full mobilisation (|M_k| = M_m), else 1
// with k_r = 2.25 k_n mu_r^2 R*^2 [N m/rad] (Ai et al.'s stiffness for 3D, the
// prefactor LIGGGHTS epsd uses), C_r = eta_r 2 sqrt(I_r k_r) [N m s], and I_r
// the reduced moment of inertia about the contact point,
// 1 / (1/(I_i + m_i R_i^2) + 1/(I_j + m_j R_j^2)).
// For solid spheres I + m R^2 = 3.5 I, so I_r = 3.5 / (1/I_i + 1/I_j) [kg m^2].
//
// Unlike the constant torque, the spring holds a steady torque below M_m
// exactly: a grain on a slope with tan(theta) < mu_r deflects by M/k_r and
// stays, where the capped constant torque lets it creep at w = T dt / I.
// In the plastic range (|M_k| = M_m) it is the constant torque. As with the
// constant torque it acts on the whole relative angular velocity w_i - w_j
// (twisting too). M_k [N m] is the history, 3 doubles per contact, kept in the
// lab frame (not rotated with the pair, as in LIGGGHTS).
struct RollingSpringDashpot {
  static constexpr Role role = Role::rolling;
  static constexpr const char* name = "spring_dashpot";
  static constexpr const char* doc =
      "elastic-plastic spring-dashpot, k_r = 2.25 k_n mu_r^2 R*^2 (Ai et al. 2011, model C)";
  static constexpr unsigned works_with = kLinearNormal; // k_r from k_n
  static constexpr bool enabled = true;
  static constexpr bool needs_r_eff = true;
  static constexpr bool needs_rotation = true;
  static constexpr int history_size = 3;
  static constexpr std::array params{
      required_param("mu_rolling", "-", "rolling friction coefficient mu_r", 0, kInf, false),
      default_param("rolling_damping_ratio", "-", "eta_r of the rolling dashpot", 0.3)};
  struct Params {
    double mu_r;       // rolling friction coefficient [-]
    double k_r_per_r2; // k_r / R*^2 = 2.25 k_n mu_r^2 [N/m]
    double eta_r;      // damping ratio of the rolling dashpot [-]
  };
  // k_r / R*^2 = 2.25 k_n mu_r^2 (Ai et al. 2011).
  template <class Normal> static Params make(const ContactInputs& in) {
    const double mu_r = in["mu_rolling"];
    return {mu_r, 2.25 * in["k_n"] * mu_r * mu_r, in["rolling_damping_ratio"]};
  }
  template <class R>
  static void torque(const BasicContactGeom<R>& g, const Params& p, R fn, R* m_k, R& rx, R& ry,
                     R& rz) {
    const R k_r = R(p.k_r_per_r2) * g.r_eff * g.r_eff; // [N m/rad]
    m_k[0] -= k_r * g.wrx * g.dt;
    m_k[1] -= k_r * g.wry * g.dt;
    m_k[2] -= k_r * g.wrz * g.dt;
    const R m_m = R(p.mu_r) * g.r_eff * std::max(fn, R(0)); // [N m]
    const R m2 = m_k[0] * m_k[0] + m_k[1] * m_k[1] + m_k[2] * m_k[2];
    // Selects, not branches, so that the law vectorises.
    const bool full = m2 > m_m * m_m; // then also m2 > 0
    const R scale = full ? m_m / std::sqrt(full ? m2 : R(1)) : R(1);
    m_k[0] *= scale;
    m_k[1] *= scale;
    m_k[2] *= scale;
    // I_r = 3.5 / inv_inertia_sum; a pair of frozen grains (no inertia) gets no dashpot.
    const bool free = g.inv_inertia_sum > 0;
    const R c_r = R(p.eta_r) * R(2) * std::sqrt(k_r * R(3.5) / (free ? g.inv_inertia_sum : R(1)));
    const R c = full || !free ? R(0) : c_r; // [N m s]
    rx = m_k[0] - c * g.wrx;
    ry = m_k[1] - c * g.wry;
    rz = m_k[2] - c * g.wrz;
  }
};
HF_CONTACT_MODEL(RollingSpringDashpot);

} // namespace hf
