#pragma once
#include "contact/ContactGeom.hpp"

namespace hf {

// No tangential force: frictionless grains, no torque, no angular update.
struct TangentialNone {
  static constexpr const char* name = "none";
  static constexpr bool enabled = false;
  static constexpr int history_size = 0;
  struct Params {};
  static void force(const ContactGeom&, const Params&, double, double, double*, double&, double&,
                    double&) {}
};

} // namespace hf
