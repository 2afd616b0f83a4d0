#pragma once
// A scene as plain validated data (the description apart from the running
// Simulation). Units are SI throughout.
#include "contact/Registry.hpp"
#include "core/Plane.hpp"
#include "core/Vec3.hpp"
#include "integrate/TimeStep.hpp"

#include <cstdint>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

namespace hf {

struct MaterialSpec {
  std::string name;
  double density = 0; // [kg/m^3]
  // The contact models' material keys this material gives (youngs_modulus...),
  // in the units of their declarations (contact/ModelDecl.hpp).
  std::map<std::string, double, std::less<>> values;
};

// The contact law: a model per role, by keyword, and every [contact] key the
// registered models declare (given, or its default), validated against the
// declarations (contact/ModelDecl.hpp, docs/scene-format.md).
struct ContactSpec {
  ContactChoice choice;
  ContactInputs inputs;
};

struct ParticleSpec {
  Vec3 position{0, 0, 0};         // [m]
  Vec3 velocity{0, 0, 0};         // [m/s]
  Vec3 angular_velocity{0, 0, 0}; // [rad/s]
  double radius = 0;              // [m]
  std::string material;
  bool frozen = false;
  std::string where; // file:line for messages
};

// Grains on a lattice inside a box, with random radii and a small random offset.
struct FillSpec {
  std::string material;
  std::int64_t count = 0;
  Vec3 region_min{0, 0, 0}, region_max{0, 0, 0}; // [m]
  double radius = 0;                             // mean radius [m]
  double polydispersity = 0;                     // radii uniform in R (1 +- p) [-]
  Vec3 velocity{0, 0, 0};                        // [m/s]
  double velocity_jitter = 0;                    // random velocity components in +-this [m/s]
  bool frozen = false;
  std::string where;
};

// The inclined channel of the paper (x down the slope, y across the gap, z
// normal to the base): base plane z = 0, side walls y = 0 and y = W, closed
// upstream end x = 0. The tilt is [gravity] tilt_deg.
struct ChannelSpec {
  double length = 0; // L [m]: the outlet, when there is one, is at x = L
  double width = 0;  // W [m]
  bool base = true;  // flat base plane z = 0
  bool side_walls = true;
  bool end_wall = true; // closed upstream end x = 0
};

struct RoughBaseSpec {
  std::string material;
  double radius = 0;         // mean radius [m]
  double polydispersity = 0; // [-]
  double coverage = 0.5;     // projected area fraction [-]
  double length = 0;         // base extent from x = 0 [m]; default L + 4 R
  std::string where;
};

// About how many grains the base holds: its projected area fraction over one
// grain's disc, coverage x length x width / (pi R^2); for the loader's limit
// and the build's memory estimate alike.
inline double rough_base_grains(const RoughBaseSpec& b, double width) {
  return b.coverage * b.length * width / (std::numbers::pi * b.radius * b.radius);
}

// Q_in is given per unit width, as in the paper: particles per second per mm
// of width, or kg/s per m of width.
struct HopperSpec {
  std::string material;
  double radius = 0;                             // mean radius [m]
  double polydispersity = 0;                     // [-]
  std::optional<double> rate_per_mm;             // [particles/s/mm]
  std::optional<double> mass_rate_per_m;         // [kg/s/m]
  Vec3 region_min{0, 0, 0}, region_max{0, 0, 0}; // insertion box [m]
  Vec3 velocity{0, 0, 0};                        // [m/s]
  // The box follows the pile: its bottom surface_gap above the pile's top,
  // at most max_rise above region_min.z [m]; off when surface_gap is unset.
  std::optional<double> surface_gap;
  double max_rise = 0;
  std::string where;
};

// [observe.heap]; zero means "derive from the channel" (build fills them).
struct HeapObserveSpec {
  double every_s = 0; // trigger, simulated time [s] (or every_steps)
  std::int64_t every_steps = 0;
  double static_speed = 0.1; // [sqrt(g d)]
  int static_samples = 1;    // slow in this many observations in a row [-]
  double release_speed =
      0; // a static grain leaves the heap above this [sqrt(g d)]; 0: static_speed
  double packing_fraction = 0.6;
  double bin_width = 0; // [m], default 2 d
  double slice = 0;     // [m], default d / 2
  double flow_fraction = 0.1;
  double fit_x_min = -1, fit_x_max = -1; // [m], default 0.1 L and 0.9 L
  double profile_height = 0;             // [m], default 30 d
  // The grids as the observer uses them, for a grain diameter d [m].
  double bin_width_for(double d) const { return bin_width > 0 ? bin_width : 2.0 * d; }
  double slice_for(double d) const { return slice > 0 ? slice : 0.5 * d; }
  double profile_height_for(double d) const {
    return profile_height > 0 ? profile_height : 30.0 * d;
  }
};

// [observe.fields]: the heap from coarse-grained fields; zero means "derive
// from the grain diameter d" (docs/scene-format.md).
struct FieldObserveSpec {
  double every_s = 0; // trigger, simulated time [s] (or every_steps)
  std::int64_t every_steps = 0;
  double kernel_width = 0;               // [m], default d / 2
  double dx = 0, dz = 0;                 // [m], default d / 2 and d / 4
  double static_speed = 0.1;             // [sqrt(g d)]
  double fit_x_min = -1, fit_x_max = -1; // [m], default 0.1 L and 0.9 L
  double interface_average_s = 0;        // [s], 0: the instantaneous velocity
};

struct ObserveSpec {
  std::optional<std::pair<std::int64_t, std::int64_t>> pair_collision; // particle ids
  std::optional<std::pair<std::int64_t, std::size_t>> wall_collision;  // particle id, wall index
  std::optional<std::int64_t> speed_ratio;                             // particle id
  std::optional<std::pair<Vec3, Vec3>> settle_box;                     // [m]
  std::optional<HeapObserveSpec> heap;
  std::optional<FieldObserveSpec> fields;
  std::optional<double> outflow_every_s; // [s] (or outflow_every_steps)
  std::int64_t outflow_every_steps = 0;
};

struct SceneSpec {
  std::string file;
  std::string text; // the scene file as read, for provenance
  std::string name;
  std::uint64_t seed = 1;
  double duration = 0;    // [s]; 0 when steps is given
  std::int64_t steps = 0; // 0 when duration is given
  TimeStepPolicy time_step;
  bool energy_guard = false; // time.energy_guard: stop if a dissipative scene gains energy
  Vec3 gravity{0, 0, 0};     // [m/s^2]
  std::vector<MaterialSpec> materials;
  ContactSpec contact;
  std::optional<double> skin; // [m]
  int sort_every = 20;
  bool periodic_x = false, periodic_y = false;
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0; // periodic box [m]
  std::vector<Plane> walls;
  std::vector<ParticleSpec> particles;
  std::vector<FillSpec> fills;
  std::optional<ChannelSpec> channel;
  std::optional<RoughBaseSpec> rough_base;
  std::optional<HopperSpec> hopper;
  std::optional<double> outlet_x; // [m]: free grains past it are removed
  int boundary_every = 100;       // hopper and outlet act every this many steps
  double frames_every_s = 0;      // [s] frames into run.h5; 0: none
  double flush_every_s = 0.5;     // [s] series written to run.h5 at least this often
  double checkpoint_every_s = 0;  // [s] checkpoints; 0: every tenth of the run
  ObserveSpec observe;
};

// Reads and validates a scene file; overrides are "dotted.key=value" strings
// (the command line's --set), applied before validation.
// The grain diameter the observers' defaults are counted in: the hopper's,
// else the rough base's, else 1 mm [m].
inline double observed_diameter(const SceneSpec& s) {
  const double d =
      s.hopper ? 2.0 * s.hopper->radius : (s.rough_base ? 2.0 * s.rough_base->radius : 0.0);
  return d > 0 ? d : 1e-3;
}

SceneSpec load_scene(const std::string& path, const std::vector<std::string>& overrides = {});
// The same from a scene's text; `path` names it in messages (a resume reads
// the text its checkpoint holds, whatever the file holds now).
SceneSpec load_scene_text(const std::string& text, const std::string& path,
                          const std::vector<std::string>& overrides = {});

} // namespace hf
