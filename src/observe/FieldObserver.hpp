#pragma once
// The heap measured from coarse-grained fields ([observe.fields]): at each
// observation the free grains are coarse-grained on an (x, z) grid across the
// gap (observe/CoarseGrain.hpp), and the free surface z_s(x) and the
// static/flowing interface z_i(x) are found in every column
// (observe/HeapSurfaces.hpp). From them, in the channel frame:
// - A_t (`heap_area_cg_m2`) = integral over 0..L of (z_i - z_base) dx [m^2],
//   with the interface at static_speed sqrt(g d); the same at half and at
//   twice the threshold (`heap_area_cg_half_m2`, `heap_area_cg_double_m2`),
//   which says how much A_t depends on it;
// - phi_t (`phi_cg_deg`) = theta + atan(-slope) of a line fitted to z_i over
//   the columns of the fit range where the heap is at least d thick, with its
//   rms residual (`phi_cg_residual_m`): how flat the heap's surface is;
// - h(x, t) = z_s - z_i in every column (grid `h_cg_m`, the space-time
//   diagram at the grid's dx), and its mean over the fit range
//   (`flow_height_cg_m`).
// The per-grain count of HeapObserver stays beside it as the second method.
#include "observe/CoarseGrain.hpp"
#include "observe/Observer.hpp"
#include "observe/SeriesStore.hpp"

namespace hf {

// The series A_t is read from, by analyze, render and the front end alike:
// the coarse-grained one when a run records fields, else HeapObserver's
// grain count (then the only method).
inline const char* heap_area_series(bool has_fields) {
  return has_fields ? "heap_area_cg_m2" : "heap_area_m2";
}

struct FieldParams {
  std::int64_t interval_steps = 1;
  double length = 0, width = 0;        // L, W [m]
  double tilt = 0;                     // theta [rad]
  double g = 9.81;                     // [m/s^2]
  double diameter = 0;                 // d [m]
  double z_base = 0;                   // top of the base [m]
  double kernel_width = 0;             // w, the kernel's standard deviation [m]
  double dx = 0, dz = 0;               // grid spacing [m]
  double static_speed = 0.1;           // interface threshold [sqrt(g d)]
  double fit_x_min = 0, fit_x_max = 0; // [m]
  double z_top = 0;                    // snapshots cover z in 0..z_top [m]
  // The interface from the velocity averaged over this many observations
  // (an exponential moving average of density and momentum, weight 1/n per
  // observation; 0: the instantaneous velocity). The free surface, and so
  // h(x, t), stays instantaneous.
  std::int64_t average_observations = 0;
};

// The fields themselves, for run.h5's frames (docs/data-format.md): packing
// fraction and speed on a fixed grid over 0..L x 0..z_top, nodes every dx
// and every 2 dz (columns contiguous: value[b * nz + k]), with both surfaces.
struct FieldSnapshot {
  CgGrid grid;
  std::vector<double> packing_fraction, speed; // [-], [m/s]
  std::vector<double> free_surface, interface; // z_s, z_i per column [m] (NaN: none)
};
FieldSnapshot field_snapshot(const Simulation& sim, const FieldParams& p);
// The grid of those snapshots (fixed for a run).
CgGrid snapshot_grid(const FieldParams& p);

class FieldObserver final : public Observer {
public:
  FieldObserver(const FieldParams& p, SeriesStore& store) : m_p(p), m_store(store) {}
  std::int64_t interval() const override { return m_p.interval_steps; }
  void observe(const Simulation& sim) override;
  void results(const Simulation& sim, Results& out) const override;
  std::string name() const override { return "fields"; }
  bool resumable() const override { return true; } // the averages, and the series
  void write_state(std::ostream& out) const override;
  void read_state(std::istream& in) override;

  struct Measure {
    double area = 0, area_half = 0, area_double = 0; // [m^2]
    double phi_deg = 0, residual = 0, flow_height = 0;
    double nu_bulk = 0;
    std::vector<double> h; // per column [m]
  };
  Measure measure(const Simulation& sim) const;
  std::vector<double> columns() const; // x of each column [m]

private:
  CgFields fields(const Simulation& sim) const;
  // The fields with the averaged velocity in place of the instantaneous one.
  CgFields averaged(CgFields f) const;
  void update_average(const CgFields& f);
  Measure measure_fields(const CgFields& f, double tilt) const; // theta now [rad]
  std::vector<double> m_rho, m_px, m_py, m_pz;                  // averages [kg/m^3], [kg/(m^2 s)]
  std::int64_t m_last_update = -1;                              // step of the averages' last update
  FieldParams m_p;
  SeriesStore& m_store;
};

} // namespace hf
