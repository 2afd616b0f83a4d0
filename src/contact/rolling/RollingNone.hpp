#pragma once
#include "contact/ContactGeom.hpp"

namespace hf {

// No rolling resistance. A rolling model (RollingConstantTorque,
// RollingSpringDashpot) is a struct with the same members and enabled = true;
// ContactForcePass already applies its torque (ContactForce::r*), so adding
// one does not touch the force loop.
struct RollingNone {
  static constexpr const char* name = "none";
  static constexpr bool enabled = false;
  static constexpr int history_size = 0;
  struct Params {};
  static void torque(const ContactGeom&, const Params&, double, double*, double&, double&,
                     double&) {}
};

} // namespace hf
