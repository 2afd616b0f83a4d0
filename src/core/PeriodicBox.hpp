#pragma once

namespace hf {

// Optional periodic boundaries along x and y (chute-flow validation, incline bench).
struct PeriodicBox {
  bool periodic_x = false;
  bool periodic_y = false;
  double x_lo = 0, x_hi = 0; // [m], used only when periodic_x
  double y_lo = 0, y_hi = 0; // [m], used only when periodic_y
  bool any() const { return periodic_x || periodic_y; }
  double length_x() const { return x_hi - x_lo; }
  double length_y() const { return y_hi - y_lo; }
};

} // namespace hf
