#pragma once
// The window's widgets. Each change becomes a steer::Command sent through
// Session::apply, exactly as a --script line would be; nothing here touches
// the simulation otherwise.
#include "GlWindow.hpp"
#include "app/SteerSession.hpp"

#include <string>

namespace hf::ui {

struct ControlState {
  // Widget values between frames (the session holds the applied ones).
  float rate = 0, gap_mm = 0, tilt = 0;
  float range_lo = 0, range_hi = 1;
  bool auto_range = true;
  int step_count = 100;
  // Requests the main loop carries out after the widgets.
  bool save_snapshot = false;
  bool growth_changed = false; // "Analyse growth" was pressed: redraw the chart
  std::string status;          // the last refused command, or what was saved
  std::string rate_text;       // frames/s and steps/s; empty in script mode
  GlWindow::Texture scene, chart;
};

// Sends one command; a refused one leaves its message in state.status.
void send(steer::Session& s, const steer::Command& c, ControlState& state);

// Sets the widget values from the session (at start and after a reset).
void sync(const steer::Session& s, ControlState& state);

// The controls panel, the scene image, the live plots and the growth result.
void draw_controls(steer::Session& s, ControlState& state);

} // namespace hf::ui
