#pragma once
// The tangential spring with Coulomb cap that the history laws share (not a
// model itself: it has no HF_CONTACT_MODEL line). In the form of LAMMPS
// gran/hooke/history (Cundall & Strack, Geotechnique 29, 1979):
//   xi += v_t dt, then xi is projected onto the current tangent plane;
//   F_t = -(k_t xi + c_t v_t), capped at `cap`; on slip xi is set back so
//   that k_t xi + c_t v_t has the capped length.
// k_t [N/m], c_t [kg/s], cap [N], xi [m] (3 doubles of history), F_t [N].
#include "contact/ContactGeom.hpp"

#include <cmath>

namespace hf {

template <class R>
inline void capped_spring(const BasicContactGeom<R>& g, R k_t, R c_t, R cap, R* xi, R& ftx, R& fty,
                          R& ftz) {
  // xi is read once and written once, whole: a select written back to xi
  // itself becomes a store under a condition, and the law's loop then does
  // not vectorise (GCC 12, "control flow in loop").
  R s0 = xi[0] + g.vtx * g.dt, s1 = xi[1] + g.vty * g.dt, s2 = xi[2] + g.vtz * g.dt;
  const R along_n = s0 * g.nx + s1 * g.ny + s2 * g.nz;
  s0 -= along_n * g.nx;
  s1 -= along_n * g.ny;
  s2 -= along_n * g.nz;
  ftx = -(k_t * s0 + c_t * g.vtx);
  fty = -(k_t * s1 + c_t * g.vty);
  ftz = -(k_t * s2 + c_t * g.vtz);
  const R ft2 = ftx * ftx + fty * fty + ftz * ftz;
  // Written as selects, not a branch, so the law vectorises; the sticking
  // path keeps xi and F_t exactly as computed above.
  const bool slip = ft2 > cap * cap; // then also ft2 > 0
  const R scale = cap / std::sqrt(slip ? ft2 : R(1));
  const R damp = c_t / k_t; // [s]
  const R x0 = scale * (s0 + damp * g.vtx) - damp * g.vtx;
  const R x1 = scale * (s1 + damp * g.vty) - damp * g.vty;
  const R x2 = scale * (s2 + damp * g.vtz) - damp * g.vtz;
  xi[0] = slip ? x0 : s0;
  xi[1] = slip ? x1 : s1;
  xi[2] = slip ? x2 : s2;
  ftx = slip ? ftx * scale : ftx;
  fty = slip ? fty * scale : fty;
  ftz = slip ? ftz * scale : ftz;
}

} // namespace hf
