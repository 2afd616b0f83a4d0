#pragma once

namespace hf {

// Geometry and kinematics of one contact, as seen from particle i. The partner
// is particle j, or a wall (a particle of infinite radius and mass). R is the
// law's arithmetic: double, or float in the mixed-precision pair pass
// (contact/PairBlock.hpp, evaluate_block; docs/precision.md).
template <class R> struct BasicContactGeom {
  using Real = R;
  R nx, ny, nz;      // unit normal from the partner towards i [-]
  R delta;           // overlap, R_i + R_j - r (or R_i - d for a wall) [m]
  R vn;              // normal relative velocity (v_i - v_j).n [m/s]; d(delta)/dt = -vn
  R vtx, vty, vtz;   // tangential relative velocity of the surfaces at the contact [m/s]
  R wrx, wry, wrz;   // omega_i - omega_j [rad/s], filled only when a rolling role is on
  R r_eff;           // R_i R_j / (R_i + R_j), R_i for a wall [m]; rolling role only
  R inv_inertia_sum; // 1/I_i + 1/I_j, 1/I_i for a wall [1/(kg m^2)]; rolling role only
  R m_eff;           // reduced mass m_i m_j / (m_i + m_j); m_i for a wall or frozen partner [kg]
  R dt;              // time step [s], for sub-models that integrate a history
};
using ContactGeom = BasicContactGeom<double>;

// What a law returns for one contact.
template <class R> struct BasicContactForce {
  R fx, fy, fz; // force on i [N]; the partner gets the opposite
  R gx, gy, gz; // n x F_t [N]; torque on each side is -(lever arm) * g
  R rx, ry, rz; // pure torque on i from a rolling role [N m]; the partner gets the opposite
};
using ContactForce = BasicContactForce<double>;

} // namespace hf
