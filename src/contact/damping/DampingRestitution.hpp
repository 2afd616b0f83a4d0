#pragma once
#include "contact/ContactGeom.hpp"
#include "contact/ModelDecl.hpp"

#include <cmath>
#include <utility>

namespace hf {

// Viscous normal damping that gives the same restitution coefficient e to every
// pair whatever its masses: c_n = 2 zeta sqrt(k_n m*) [kg/s], with the damping
// ratio zeta from e by the normal law's own conversion (contact/Restitution.hpp;
// LIGGGHTS hooke does the same).
struct DampingRestitution {
  static constexpr Role role = Role::damping;
  static constexpr const char* name = "restitution";
  static constexpr const char* doc =
      "c_n = 2 zeta sqrt(k_n m*), zeta from e: every pair has the same e";
  static constexpr unsigned works_with = kLinearNormal;
  static constexpr const char* chosen_by = "restitution";
  static constexpr std::array params{
      required_param("restitution", "-", "coefficient of restitution e", 0, 1, true, false)};
  struct Params {
    double two_zeta_sqrt_kn; // 2 zeta sqrt(k_n) [kg^(1/2)/s]
    double zeta;             // damping ratio [-], for heapflow info
  };
  template <class Normal> static Params make(const ContactInputs& in) {
    const double zeta = Normal::damping_from_restitution(in["restitution"]);
    return {2.0 * zeta * std::sqrt(in["k_n"]), zeta};
  }
  static std::pair<const char*, double> derived(const Params& p) {
    return {"damping_ratio", p.zeta};
  }
  template <class R> static R coefficient(const BasicContactGeom<R>& g, const Params& p) {
    return R(p.two_zeta_sqrt_kn) * std::sqrt(g.m_eff);
  }
};
HF_CONTACT_MODEL(DampingRestitution);

} // namespace hf
