#pragma once
#include "contact/ContactGeom.hpp"
#include "contact/ModelDecl.hpp"

namespace hf {

// No rolling resistance. A rolling model (RollingConstantTorque,
// RollingSpringDashpot) is a struct with the same members and enabled = true;
// ContactForcePass already applies its torque (ContactForce::r*), so adding
// one does not touch the force loop.
struct RollingNone {
  static constexpr Role role = Role::rolling;
  static constexpr const char* name = "none";
  static constexpr const char* doc = "no rolling resistance";
  static constexpr bool enabled = false;
  static constexpr int history_size = 0;
  static constexpr std::array<ParamDecl, 0> params{};
  struct Params {};
  template <class Normal> static Params make(const ContactInputs&) { return {}; }
  template <class R>
  static void torque(const BasicContactGeom<R>&, const Params&, R, R*, R&, R&, R&) {}
};
HF_CONTACT_MODEL(RollingNone);

} // namespace hf
