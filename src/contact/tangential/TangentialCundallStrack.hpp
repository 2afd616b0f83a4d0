#pragma once
#include "contact/ContactGeom.hpp"

#include <cmath>

namespace hf {

// Cundall-Strack tangential spring with Coulomb cap (Cundall & Strack,
// Geotechnique 29, 1979), in the form of LAMMPS gran/hooke/history:
//   xi += v_t dt, then xi is projected onto the current tangent plane;
//   F_t = -(k_t xi + c_t v_t), capped at mu |F_n|; on slip xi is set back so
//   that k_t xi + c_t v_t has the capped length.
// The history xi [m] lives beside the neighbour list, 3 doubles per contact.
struct TangentialCundallStrack {
  static constexpr const char* name = "linear_history";
  static constexpr bool enabled = true;
  static constexpr int history_size = 3;
  struct Params {
    double k_t;           // tangential stiffness [N/m]
    double mu;            // friction coefficient [-]
    double damping_ratio; // c_t = damping_ratio * c_n [-]
  };
  static void force(const ContactGeom& g, const Params& p, double fn, double c_n, double* xi,
                    double& ftx, double& fty, double& ftz) {
    xi[0] += g.vtx * g.dt;
    xi[1] += g.vty * g.dt;
    xi[2] += g.vtz * g.dt;
    const double along_n = xi[0] * g.nx + xi[1] * g.ny + xi[2] * g.nz;
    xi[0] -= along_n * g.nx;
    xi[1] -= along_n * g.ny;
    xi[2] -= along_n * g.nz;
    const double c_t = p.damping_ratio * c_n; // [kg/s]
    ftx = -(p.k_t * xi[0] + c_t * g.vtx);
    fty = -(p.k_t * xi[1] + c_t * g.vty);
    ftz = -(p.k_t * xi[2] + c_t * g.vtz);
    const double ft2 = ftx * ftx + fty * fty + ftz * ftz;
    const double cap = p.mu * std::fabs(fn);
    // Written as selects, not a branch, so the law vectorises; the sticking
    // path keeps xi and F_t exactly as computed above.
    const bool slip = ft2 > cap * cap; // then also ft2 > 0
    const double scale = cap / std::sqrt(slip ? ft2 : 1.0);
    const double damp = c_t / p.k_t; // [s]
    const double x0 = scale * (xi[0] + damp * g.vtx) - damp * g.vtx;
    const double x1 = scale * (xi[1] + damp * g.vty) - damp * g.vty;
    const double x2 = scale * (xi[2] + damp * g.vtz) - damp * g.vtz;
    xi[0] = slip ? x0 : xi[0];
    xi[1] = slip ? x1 : xi[1];
    xi[2] = slip ? x2 : xi[2];
    ftx = slip ? ftx * scale : ftx;
    fty = slip ? fty * scale : fty;
    ftz = slip ? ftz * scale : ftz;
  }
};

} // namespace hf
