#pragma once
// The heap's measurements (the paper's A_t, phi_t, h), in the channel frame:
// x down the slope from the closed end, y across the gap, z normal to the base.
//
// - A grain is static when its speed is below static_speed sqrt(g d). With
//   the paper's linear_nohistory law the heap creeps, so the count depends on
//   this threshold (docs/scene-format.md). With static_samples = K > 1 a
//   grain must also have been slow at the K - 1 observations before: a grain
//   of the flowing layer that is slow for an instant does not count, which
//   takes most of the flicker out of the count. With release_speed above
//   static_speed the rule has hysteresis: a grain of the heap stays in it
//   until its speed exceeds release_speed sqrt(g d). Grains of the heap are
//   shaken by the impacts of the flow above them without leaving it; the
//   grains the flow entrains move much faster than either threshold.
// - A_t (counted): static grain volume / (packing fraction x W), as the paper
//   counts it [m^2]; A_t (profile): the static heap's thickness above the base
//   integrated along x, as a cross-check.
// - phi_t: theta + atan(-slope) of a least-squares line through the static
//   heap's top in the x bins where it is at least one diameter thick, with the
//   rms residual [m] that says how flat the surface is.
// - h: in each x bin, the thickness of the z slices whose mean downslope
//   velocity exceeds flow_fraction times the surface (largest slice) velocity;
//   h(x, t) is kept for the space-time diagram, and its mean over the fit
//   range is flow_height_m.
// - velocity profiles over the fit range: mean v_x across the depth (z
//   slices) and, for the moving grains, across the gap (y slices).
#include "observe/Observer.hpp"
#include "observe/SeriesStore.hpp"

#include <unordered_map>

namespace hf {

struct HeapParams {
  std::int64_t interval_steps = 1;
  double length = 0, width = 0; // L, W [m]
  double tilt = 0;              // theta [rad]
  double g = 9.81;              // [m/s^2]
  double diameter = 0;          // reference grain diameter d [m]
  double z_base = 0;            // top of the base (height of the bare heap) [m]
  double static_speed = 0.1;    // threshold in units of sqrt(g d) [-]
  int static_samples = 1;       // observations in a row below it [-]
  double release_speed = 0.1;   // a static grain leaves the heap above this [sqrt(g d)]
  double packing_fraction = 0.6;
  double bin_width = 0;                // x bins [m]
  double slice = 0;                    // z slices for velocity profiles [m]
  double flow_fraction = 0.1;          // of the surface velocity [-]
  double fit_x_min = 0, fit_x_max = 0; // x range of the surface fit and of <h> [m]
  double profile_height = 0;           // velocity profiles cover z_base .. z_base + this [m]
};

class HeapObserver final : public Observer {
public:
  HeapObserver(const HeapParams& p, SeriesStore& store) : m_p(p), m_store(store) {}
  std::int64_t interval() const override { return m_p.interval_steps; }
  void observe(const Simulation& sim) override;
  void results(const Simulation& sim, Results& out) const override;
  std::string name() const override { return "heap"; }
  bool resumable() const override { return true; } // series in the SeriesStore, streaks here
  void write_state(std::ostream& out) const override;
  void read_state(std::istream& in) override;

  struct Measure {
    double static_grains = 0, area_count = 0, area_profile = 0;
    double phi_deg = 0, residual = 0, flow_height = 0;
    std::vector<double> h;    // per x bin [m]
    std::vector<double> vx_z; // mean v_x per z slice over the fit range [m/s]
    std::vector<double> vx_y; // mean v_x of moving grains per y slice, fit range [m/s]
  };
  Measure measure(const Simulation& sim) const;

private:
  // Consecutive slow observations per grain id, capped at static_samples;
  // kept when a grain that has reached the cap is slower than release_speed.
  bool tracks_streaks() const {
    return m_p.static_samples > 1 || m_p.release_speed > m_p.static_speed;
  }
  void update_streaks(const Simulation& sim);
  bool streak_ok(std::int64_t id) const;
  std::unordered_map<std::int64_t, int> m_streak;
  HeapParams m_p;
  SeriesStore& m_store;
  Measure m_last;
};

} // namespace hf
