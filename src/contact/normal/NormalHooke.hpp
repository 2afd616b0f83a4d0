#pragma once
#include "contact/ContactGeom.hpp"
#include "contact/ModelDecl.hpp"
#include "contact/Restitution.hpp"
#include "core/Error.hpp"

#include <fmt/core.h>

namespace hf {

// Linear spring, elastic part of F_n = k_n delta + gamma_n d(delta)/dt
// (the paper's eq. for the normal force; Cundall & Strack 1979).
struct NormalHooke {
  static constexpr Role role = Role::normal;
  static constexpr const char* name = "hooke";
  static constexpr const char* doc = "linear spring F_n = k_n delta (Cundall & Strack 1979)";
  static constexpr unsigned kind = kLinearNormal;
  // The total normal force may pull briefly at the end of a contact, as in
  // LAMMPS's gran/hooke (default, no limit_damping).
  static constexpr bool clips = false;
  static constexpr std::array params{required_param("k_n", "N/m", "normal stiffness")};
  struct Params {
    double k_n; // normal stiffness [N/m]
  };
  static Params make(const ContactInputs& in) { return {in["k_n"]}; }
  template <class R> static R spring(const BasicContactGeom<R>& g, const Params& p) {
    return R(p.k_n) * g.delta;
  }
  // Elastic energy stored in the spring, k_n delta^2 / 2 [J].
  static double energy(const Params& p, double delta, double) {
    return 0.5 * p.k_n * delta * delta;
  }
  // The damping ratio zeta [-] that gives restitution e (contact/Restitution.hpp).
  static double damping_from_restitution(double e) { return damping_ratio_from_restitution(e); }
  // t_c = pi / sqrt(k_n/m* - (c_n/2m*)^2) [s], with c_n [kg/s] constant in the contact.
  static ContactTime collision_time(const Params& p, const ContactPair& c, double c_n) {
    const double eta = c_n / (2.0 * c.m_eff);
    if (eta * eta >= p.k_n / c.m_eff) return {kInf, c_n, true};
    return {hf::collision_time(p.k_n, c.m_eff, c_n), c_n, false};
  }
};
HF_CONTACT_MODEL(NormalHooke);

// The same spring, with the total normal force clipped at zero (LIGGGHTS
// `limitForce on`, Yade, LAMMPS `limit_damping`): grains never attract.
// Chosen by contact.clip_normal = true.
struct NormalHookeClipped : NormalHooke {
  static constexpr const char* doc = "the same, with the total normal force clipped at zero "
                                     "(contact.clip_normal = true)";
  static constexpr bool clips = true;
  // Schwager & Poeschel's closed form, inverted (contact/Restitution.hpp).
  static double damping_from_restitution(double e) {
    if (e < clipped_restitution_min())
      throw InputError(fmt::format("contact.restitution: {} is below {:.4f}, the lowest e the "
                                   "clipped law reaches while underdamped",
                                   e, clipped_restitution_min()));
    return clipped_damping_ratio_from_restitution(e);
  }
};
HF_CONTACT_MODEL(NormalHookeClipped);

} // namespace hf
