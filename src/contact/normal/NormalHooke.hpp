#pragma once
#include "contact/ContactGeom.hpp"

namespace hf {

// Linear spring, elastic part of F_n = k_n delta + gamma_n d(delta)/dt
// (the paper's eq. for the normal force; Cundall & Strack 1979).
struct NormalHooke {
  static constexpr const char* name = "hooke";
  // The total normal force may pull briefly at the end of a contact, as in
  // LAMMPS's gran/hooke (default, no limit_damping).
  static constexpr bool clips = false;
  struct Params {
    double k_n; // normal stiffness [N/m]
  };
  static double spring(const ContactGeom& g, const Params& p) { return p.k_n * g.delta; }
};

// The same spring, with the total normal force clipped at zero (LIGGGHTS
// `limitForce on`, Yade, LAMMPS `limit_damping`): grains never attract.
struct NormalHookeClipped {
  static constexpr const char* name = "hooke(clipped)";
  static constexpr bool clips = true;
  using Params = NormalHooke::Params;
  static double spring(const ContactGeom& g, const Params& p) { return p.k_n * g.delta; }
};

} // namespace hf
