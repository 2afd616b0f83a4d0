#pragma once
#include "contact/ContactGeom.hpp"
#include "contact/ModelDecl.hpp"

#include <cmath>
#include <numbers>

namespace hf {

// Hertz's elastic sphere contact (Johnson, Contact Mechanics, 1985, sec. 4.2):
//   F_n = (4/3) E* sqrt(R*) delta^(3/2)   [N],
// with R* = R_i R_j / (R_i + R_j) (R_i for a wall) and, for grains of
// materials i and j (a wall is of its grain's material),
//   1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j.
// The stiffness grows with the overlap, so the collision time depends on the
// impact speed v (Johnson eq. 11.24):
//   delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5),  t_c = 2.9432 delta_max / v,
// 2.9432 = 2 sqrt(pi) Gamma(7/5) / Gamma(9/10). The time step comes from t_c at
// contact.impact_speed: a faster impact is shorter, as v^(-1/5).
struct NormalHertz {
  static constexpr Role role = Role::normal;
  static constexpr const char* name = "hertz";
  static constexpr const char* doc =
      "Hertz F_n = (4/3) E* sqrt(R*) delta^(3/2) (Johnson 1985), E* from each material's E, nu";
  static constexpr unsigned kind = kHertzianNormal;
  static constexpr bool clips = false; // the damping may pull briefly at the end, as for hooke
  static constexpr bool needs_r_eff = true;
  static constexpr std::array params{
      material_param("youngs_modulus", "Pa", "Young's modulus E"),
      material_param("poisson_ratio", "-", "Poisson ratio nu", 0, 0.5, false, true),
      default_param("impact_speed", "m/s",
                    "impact speed whose Hertz contact time sets the time step", 1.0, 0, kInf,
                    true)};
  struct Params {
    double four_thirds_e_star; // (4/3) E* [Pa]
    double impact_speed;       // [m/s], for the time step only
  };
  static Params make(const ContactInputs& in) {
    const double nu_i = in["poisson_ratio"], nu_j = in.partner("poisson_ratio");
    const double e_star = 1.0 / ((1.0 - nu_i * nu_i) / in["youngs_modulus"] +
                                 (1.0 - nu_j * nu_j) / in.partner("youngs_modulus")); // [Pa]
    return {4.0 / 3.0 * e_star, in["impact_speed"]};
  }
  template <class R> static R spring(const BasicContactGeom<R>& g, const Params& p) {
    return R(p.four_thirds_e_star) * std::sqrt(g.r_eff * g.delta) * g.delta;
  }
  // (8/15) E* sqrt(R*) delta^(5/2) = (2/5) F_n delta [J].
  static double energy(const Params& p, double delta, double r_eff) {
    return 0.4 * p.four_thirds_e_star * std::sqrt(r_eff * delta) * delta * delta;
  }
  // The undamped t_c at the impact speed (the damping lengthens it a little).
  static ContactTime collision_time(const Params& p, const ContactPair& c, double c_n) {
    const double v = p.impact_speed;
    const double e_star = 0.75 * p.four_thirds_e_star;
    const double delta_max =
        std::pow(15.0 * c.m_eff * v * v / (16.0 * e_star * std::sqrt(c.r_eff)), 0.4); // [m]
    const double factor = 2.0 * std::sqrt(std::numbers::pi) * std::tgamma(1.4) / std::tgamma(0.9);
    return {factor * delta_max / v, c_n, false};
  }
  // Tsuji's damping parameter alpha [-] for restitution e (DampingTsuji): with
  // c_n = alpha sqrt(m* k) delta^(1/4), k = (4/3) E* sqrt(R*), the contact in
  // units of delta_0 = (m* v^2 / k)^(2/5) and delta_0 / v is
  //   x'' = -x^(3/2) - alpha x^(1/4) x',  x(0) = 0, x'(0) = 1,
  // so e depends on alpha alone, and
  //   alpha = sqrt(5) |ln e| / sqrt(ln^2 e + pi^2)
  // (LIGGGHTS's hertz model, 2 sqrt(5/6) beta sqrt(S_n m*) with S_n = 2 E*
  // sqrt(R* delta), in these terms). Integrating the equation gives back e
  // to 1e-7 (tests/contact/HertzMindlinTest.cpp).
  static double damping_from_restitution(double e) {
    const double ln_e = std::log(e);
    return std::sqrt(5.0) * std::fabs(ln_e) /
           std::sqrt(ln_e * ln_e + std::numbers::pi * std::numbers::pi);
  }
};
HF_CONTACT_MODEL(NormalHertz);

} // namespace hf
