#pragma once
#include "contact/ContactGeom.hpp"
#include "contact/ModelDecl.hpp"

#include <cmath>
#include <utility>

namespace hf {

// Tsuji's nonlinear dashpot for the Hertz law (Tsuji, Tanaka & Ishida,
// Powder Technol. 71 (1992) 239):
//   c_n = alpha sqrt(m* k) delta^(1/4) = alpha sqrt((4/3) E*) sqrt(m* sqrt(R* delta))  [kg/s],
// k = (4/3) E* sqrt(R*). The restitution then depends on alpha alone, not on
// the impact speed or the pair's sizes; alpha comes from e by the normal law
// (NormalHertz::damping_from_restitution).
struct DampingTsuji {
  static constexpr Role role = Role::damping;
  static constexpr const char* name = "tsuji";
  static constexpr const char* doc =
      "c_n = alpha sqrt(m* k) delta^(1/4), alpha from e (Tsuji et al. 1992): e at any speed";
  static constexpr unsigned works_with = kHertzianNormal;
  static constexpr const char* chosen_by = "restitution";
  static constexpr bool needs_r_eff = true;
  static constexpr std::array params{
      required_param("restitution", "-", "coefficient of restitution e", 0, 1, true, false)};
  struct Params {
    double alpha_sqrt_k; // alpha sqrt((4/3) E*) [Pa^(1/2)]
    double alpha;        // Tsuji's alpha [-], for heapflow info
  };
  template <class Normal> static Params make(const ContactInputs& in) {
    const double alpha = Normal::damping_from_restitution(in["restitution"]);
    return {alpha * std::sqrt(Normal::make(in).four_thirds_e_star), alpha};
  }
  template <class R> static R coefficient(const BasicContactGeom<R>& g, const Params& p) {
    return R(p.alpha_sqrt_k) * std::sqrt(g.m_eff * std::sqrt(g.r_eff * g.delta));
  }
  static std::pair<const char*, double> derived(const Params& p) {
    return {"tsuji_alpha", p.alpha};
  }
};
HF_CONTACT_MODEL(DampingTsuji);

} // namespace hf
