#pragma once
#include "contact/ContactGeom.hpp"
#include "contact/ModelDecl.hpp"
#include "contact/tangential/CappedSpring.hpp"

#include <cmath>

namespace hf {

// Mindlin's no-slip tangential spring for Hertz contacts (Mindlin, J. Appl.
// Mech. 16 (1949) 259; Johnson 1985, sec. 7.2): k_t = 8 G* sqrt(R* delta)
// [N/m], with, for grains of materials i and j (a wall is of its grain's),
//   1/G* = (2 - nu_i)/G_i + (2 - nu_j)/G_j,
// on the sliding history xi with a Coulomb cap mu |F_n|, as LAMMPS `tangential
// mindlin` (contact/tangential/CappedSpring.hpp). F_t = -k_t xi uses the
// current k_t, so F_t follows the contact's stiffness as delta changes (LAMMPS
// notes the same). c_t = tangential_damping_ratio c_n. History: xi [m], 3
// doubles per contact.
struct TangentialMindlin {
  static constexpr Role role = Role::tangential;
  static constexpr const char* name = "mindlin";
  static constexpr const char* doc =
      "spring k_t = 8 G* sqrt(R* delta) on the sliding history, Coulomb cap (Mindlin 1949)";
  static constexpr unsigned works_with = kHertzianNormal;
  static constexpr bool enabled = true;
  static constexpr bool needs_r_eff = true;
  static constexpr int history_size = 3;
  static constexpr std::array params{
      required_param("mu", "-", "friction coefficient", 0, kInf, false),
      default_param("tangential_damping_ratio", "-", "c_t / c_n", 0.5),
      material_param("shear_modulus", "Pa", "shear modulus G"),
      material_param("poisson_ratio", "-", "Poisson ratio nu", 0, 0.5, false, true)};
  struct Params {
    double eight_g_star;  // 8 G* [Pa]
    double mu;            // friction coefficient [-]
    double damping_ratio; // c_t = damping_ratio * c_n [-]
  };
  template <class Normal> static Params make(const ContactInputs& in) {
    const double g_star =
        1.0 / ((2.0 - in["poisson_ratio"]) / in["shear_modulus"] +
               (2.0 - in.partner("poisson_ratio")) / in.partner("shear_modulus")); // [Pa]
    return {8.0 * g_star, in["mu"], in["tangential_damping_ratio"]};
  }
  template <class R>
  static void force(const BasicContactGeom<R>& g, const Params& p, R fn, R c_n, R* xi, R& ftx,
                    R& fty, R& ftz) {
    const R k_t = R(p.eight_g_star) * std::sqrt(g.r_eff * g.delta); // [N/m]
    capped_spring(g, k_t, R(p.damping_ratio) * c_n, R(p.mu) * std::fabs(fn), xi, ftx, fty, ftz);
  }
};
HF_CONTACT_MODEL(TangentialMindlin);

} // namespace hf
