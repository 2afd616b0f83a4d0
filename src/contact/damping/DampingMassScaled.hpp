#pragma once
#include "contact/ContactGeom.hpp"
#include "contact/ModelDecl.hpp"

namespace hf {

// Viscous normal damping proportional to the reduced mass: c_n = gamma_n m*
// [kg/s] with gamma_n in 1/s (LAMMPS gran/hooke, LIGGGHTS hooke/stiffness with
// absolute_damping off). e then depends on m*, so on the pair's sizes.
struct DampingMassScaled {
  static constexpr Role role = Role::damping;
  static constexpr const char* name = "mass_scaled";
  static constexpr const char* doc = "c_n = gamma_n m* (LAMMPS gran/hooke): e depends on m*";
  static constexpr unsigned works_with = kLinearNormal;
  static constexpr const char* chosen_by = "gamma_n";
  static constexpr std::array params{
      required_param("gamma_n", "1/s", "damping rate, c_n = gamma_n m*", 0, kInf, false)};
  struct Params {
    double gamma_n; // [1/s]
  };
  template <class Normal> static Params make(const ContactInputs& in) { return {in["gamma_n"]}; }
  template <class R> static R coefficient(const BasicContactGeom<R>& g, const Params& p) {
    return R(p.gamma_n) * g.m_eff;
  }
};
HF_CONTACT_MODEL(DampingMassScaled);

} // namespace hf
