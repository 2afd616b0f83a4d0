#pragma once
// The command layer between a front end and a running channel scene: every
// control the window offers (ui/) and every line of a --script is a Command,
// and Session::apply is the one place that turns it into changes of the
// simulation. No ImGui here, and no physics in ui/.
#include "analysis/GrowthFit.hpp"
#include "app/RunLoop.hpp"
#include "observe/Observer.hpp"
#include "observe/SeriesStore.hpp"
#include "scene/Build.hpp"
#include "scene/SceneSpec.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace hf::steer {

struct SetHopperRate {
  double per_s_per_mm = 0; // Q_in [particles/s/mm]
};
struct SetWallGap {
  double width_m = 0; // W [m]; the side wall moves there at Limits::wall_speed
};
struct SetTilt {
  double degrees = 0; // theta
};
struct Pause {};
struct Resume {};
struct Step {
  std::int64_t steps = 1;
};
struct Reset {};
struct SetColorField {
  std::string field; // FrameView::field names
};
struct SetColorRange {
  std::optional<std::pair<double, double>> range; // none: 0 .. max of the frame
};
struct AnalyseGrowth {};

using Command = std::variant<SetHopperRate, SetWallGap, SetTilt, Pause, Resume, Step, Reset,
                             SetColorField, SetColorRange, AnalyseGrowth>;

// What the controls may ask for: apply() refuses anything outside, naming the range.
struct Limits {
  double rate_max = 0;             // Q_in in [0, rate_max] [particles/s/mm]: 4x the scene's
  double gap_min = 0, gap_max = 0; // W [m]: two largest diameters .. the scene's W (its base)
  double tilt_max = 60;            // theta in [0, tilt_max] [deg]
  double wall_speed = 0.05;        // the side wall's speed [m/s]
};

struct GrowthResult {
  std::optional<GrowthFit> fit;
  std::string error; // why there is no fit (too few samples, ...)
  std::size_t samples = 0;
};

class Session {
public:
  // Loads and builds a channel scene (with [channel], [hopper] and
  // [observe.heap]); throws InputError otherwise.
  Session(const std::string& scene_path, const std::vector<std::string>& overrides = {});
  ~Session();

  // Throws InputError for a value outside its Limits or an unknown field.
  void apply(const Command& command);
  // One frame of the front end: steps_per_frame() steps if running (and the
  // steps a Step command queued), with the observers at their intervals.
  void advance();

  const Simulation& sim() const { return *m_built.sim; }
  const SceneSpec& scene() const { return m_spec; }
  const Limits& limits() const { return m_limits; }
  bool running() const { return m_running; }
  double hopper_rate() const { return m_rate; } // [particles/s/mm]
  double wall_gap() const { return m_gap; }     // target [m]
  double wall_position() const;                 // where the side wall is now [m]
  double tilt_deg() const { return m_tilt_deg; }
  const std::string& color_field() const { return m_field; }
  const std::optional<std::pair<double, double>>& color_range() const { return m_range; }
  std::int64_t steps_per_frame() const { return m_steps_per_frame; }
  void set_steps_per_frame(std::int64_t n) { m_steps_per_frame = n > 0 ? n : 1; }
  // heap_area_m2, m_out_kg, q_out_kg_per_s, ... as recorded so far.
  const SeriesStore& series() const { return m_series; }
  const Series* series(const std::string& name) const;
  const GrowthResult& growth() const { return m_growth; }
  // The series A_t is read from (and `analyse` fits): the coarse-grained
  // heap_area_cg_m2 when the scene has [observe.fields], else the grain count.
  const char* heap_area_name() const;

private:
  void build();
  void step_with_observers(std::int64_t steps);
  void update_hopper();

  std::string m_path;
  std::vector<std::string> m_overrides;
  SceneSpec m_spec;
  BuiltScene m_built;
  SeriesStore m_series;
  std::vector<std::unique_ptr<Observer>> m_observers;
  std::unique_ptr<RunLoop> m_loop; // steps the scene, with m_observers as triggers
  bool m_walls_were_moving = false;
  Limits m_limits;
  std::size_t m_side_wall = 0; // index of side_yW
  bool m_running = false;
  std::int64_t m_pending_steps = 0;
  std::int64_t m_steps_per_frame = 100;
  double m_rate = 0, m_gap = 0, m_tilt_deg = 0;
  std::string m_field = "speed";
  std::optional<std::pair<double, double>> m_range;
  GrowthResult m_growth;
};

} // namespace hf::steer
