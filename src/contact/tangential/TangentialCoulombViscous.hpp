#pragma once
#include "contact/ContactGeom.hpp"
#include "contact/ModelDecl.hpp"

#include <cmath>

namespace hf {

// The paper's regularised Coulomb law (Taberlet et al., "Simulation methods"):
// F_t = -min(mu |F_n|, c_t |V_s|) V_s/|V_s|, opposite to the sliding velocity
// V_s, with no spring and no history. Same as LAMMPS `pair granular ...
// tangential linear_nohistory`, whose cap also uses |F_n| with its damping part.
struct TangentialCoulombViscous {
  static constexpr Role role = Role::tangential;
  static constexpr const char* name = "linear_nohistory";
  static constexpr const char* doc =
      "F_t = -min(mu |F_n|, c_t |v_t|) v_t/|v_t| (the paper's law), no history";
  static constexpr bool enabled = true;
  static constexpr int history_size = 0;
  static constexpr std::array params{
      required_param("mu", "-", "friction coefficient", 0, kInf, false),
      default_param("tangential_damping_ratio", "-", "c_t / c_n", 0.5)};
  struct Params {
    double mu;            // friction coefficient [-]
    double damping_ratio; // c_t = damping_ratio * c_n [-]
  };
  template <class Normal> static Params make(const ContactInputs& in) {
    return {in["mu"], in["tangential_damping_ratio"]};
  }
  template <class R>
  static void force(const BasicContactGeom<R>& g, const Params& p, R fn, R c_n, R*, R& ftx, R& fty,
                    R& ftz) {
    const R c_t = R(p.damping_ratio) * c_n; // [kg/s]
    ftx = -c_t * g.vtx;
    fty = -c_t * g.vty;
    ftz = -c_t * g.vtz;
    const R ft2 = ftx * ftx + fty * fty + ftz * ftz;
    const R cap = R(p.mu) * std::fabs(fn);
    // A select, not a branch, so the law vectorises.
    const bool slip = ft2 > cap * cap;
    const R scale = cap / std::sqrt(slip ? ft2 : R(1));
    ftx = slip ? ftx * scale : ftx;
    fty = slip ? fty * scale : fty;
    ftz = slip ? ftz * scale : ftz;
  }
};
HF_CONTACT_MODEL(TangentialCoulombViscous);

} // namespace hf
