#pragma once
#include "contact/ContactGeom.hpp"
#include "contact/ModelDecl.hpp"
#include "contact/tangential/CappedSpring.hpp"

#include <cmath>

namespace hf {

// Cundall-Strack tangential spring with Coulomb cap (Cundall & Strack,
// Geotechnique 29, 1979), in the form of LAMMPS gran/hooke/history, with a
// constant k_t and the cap mu |F_n| (contact/tangential/CappedSpring.hpp). The
// history xi [m] lives beside the neighbour list, 3 doubles per contact.
struct TangentialCundallStrack {
  static constexpr Role role = Role::tangential;
  static constexpr const char* name = "linear_history";
  static constexpr const char* doc =
      "spring k_t = k_t_ratio k_n on the sliding history, Coulomb cap (Cundall & Strack 1979)";
  static constexpr unsigned works_with = kLinearNormal; // k_t from k_n
  static constexpr bool enabled = true;
  static constexpr int history_size = 3;
  static constexpr std::array params{
      required_param("mu", "-", "friction coefficient", 0, kInf, false),
      default_param("tangential_damping_ratio", "-", "c_t / c_n", 0.5),
      default_param("k_t_ratio", "-", "k_t / k_n", 2.0 / 7.0, 0, kInf, true)};
  struct Params {
    double k_t;           // tangential stiffness [N/m]
    double mu;            // friction coefficient [-]
    double damping_ratio; // c_t = damping_ratio * c_n [-]
  };
  template <class Normal> static Params make(const ContactInputs& in) {
    return {in["k_t_ratio"] * in["k_n"], in["mu"], in["tangential_damping_ratio"]};
  }
  template <class R>
  static void force(const BasicContactGeom<R>& g, const Params& p, R fn, R c_n, R* xi, R& ftx,
                    R& fty, R& ftz) {
    capped_spring(g, R(p.k_t), R(p.damping_ratio) * c_n, R(p.mu) * std::fabs(fn), xi, ftx, fty,
                  ftz);
  }
};
HF_CONTACT_MODEL(TangentialCundallStrack);

} // namespace hf
