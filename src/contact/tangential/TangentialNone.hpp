#pragma once
#include "contact/ContactGeom.hpp"
#include "contact/ModelDecl.hpp"

namespace hf {

// No tangential force: frictionless grains, no torque, no angular update.
struct TangentialNone {
  static constexpr Role role = Role::tangential;
  static constexpr const char* name = "none";
  static constexpr const char* doc = "no tangential force: frictionless grains, no torque";
  static constexpr bool enabled = false;
  static constexpr int history_size = 0;
  static constexpr std::array<ParamDecl, 0> params{};
  struct Params {};
  template <class Normal> static Params make(const ContactInputs&) { return {}; }
  template <class R>
  static void force(const BasicContactGeom<R>&, const Params&, R, R, R*, R&, R&, R&) {}
};
HF_CONTACT_MODEL(TangentialNone);

} // namespace hf
