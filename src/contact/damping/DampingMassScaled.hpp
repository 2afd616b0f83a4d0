#pragma once
#include "contact/ContactGeom.hpp"

namespace hf {

// Viscous normal damping proportional to the reduced mass: c_n = gamma_n m*
// [kg/s] with gamma_n in 1/s (LAMMPS gran/hooke, LIGGGHTS hooke/stiffness with
// absolute_damping off). e then depends on m*, so on the pair's sizes.
struct DampingMassScaled {
  static constexpr const char* name = "mass_scaled";
  struct Params {
    double gamma_n; // [1/s]
  };
  static double coefficient(const ContactGeom& g, const Params& p) { return p.gamma_n * g.m_eff; }
};

} // namespace hf
