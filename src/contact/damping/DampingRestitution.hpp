#pragma once
#include "contact/ContactGeom.hpp"

#include <cmath>

namespace hf {

// Viscous normal damping that gives the same restitution coefficient e to every
// pair whatever its masses: c_n = 2 zeta sqrt(k_n m*) [kg/s], with the damping
// ratio zeta from e (contact/Restitution.hpp; LIGGGHTS hooke does the same).
struct DampingRestitution {
  static constexpr const char* name = "restitution";
  struct Params {
    double two_zeta_sqrt_kn; // 2 zeta sqrt(k_n) [kg^(1/2)/s]
  };
  static double coefficient(const ContactGeom& g, const Params& p) {
    return p.two_zeta_sqrt_kn * std::sqrt(g.m_eff);
  }
};

} // namespace hf
