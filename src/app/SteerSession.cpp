#include "app/SteerSession.hpp"

#include "app/ObserverFactory.hpp"
#include "boundary/Hopper.hpp"
#include "core/Error.hpp"
#include "io/FrameView.hpp"
#include "observe/FieldObserver.hpp"
#include "scene/BuildChannel.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hf::steer {
namespace {

void check_range(const char* what, double v, double lo, double hi, const char* unit) {
  if (!(v >= lo && v <= hi))
    throw InputError(
        fmt::format("{} = {:.6g} {}: allowed {:.6g} to {:.6g} {}", what, v, unit, lo, hi, unit));
}

} // namespace

Session::Session(const std::string& scene_path, const std::vector<std::string>& overrides)
    : m_path(scene_path), m_overrides(overrides) {
  m_spec = load_scene(scene_path, overrides);
  if (!m_spec.channel || !m_spec.hopper || !m_spec.observe.heap)
    throw InputError(fmt::format("{}: the front end steers a channel scene: it needs [channel], "
                                 "[hopper] and [observe.heap]",
                                 scene_path));
  const double w = m_spec.channel->width;
  const double scene_rate = hf::hopper_rate(m_spec) / (w * 1e3); // [particles/s/mm]
  const double d_max = 2 * hopper_radius_range(m_spec).second;
  m_limits.rate_max = 4 * scene_rate;
  m_limits.gap_min = std::min(2 * d_max, w);
  m_limits.gap_max = w; // the rough base covers the scene's gap, no more
  build();
}

Session::~Session() = default;

void Session::build() {
  m_observers.clear();
  m_series = SeriesStore{};
  m_built = hf::build(m_spec);
  const auto& walls = m_built.sim->walls();
  const auto side =
      std::find_if(walls.begin(), walls.end(), [](const Plane& p) { return p.name == "side_yW"; });
  if (side == walls.end())
    throw InputError(m_path + ": the front end moves the side wall: [channel] side_walls = true");
  m_side_wall = static_cast<std::size_t>(side - walls.begin());
  m_gap = m_spec.channel->width;
  m_rate = hf::hopper_rate(m_spec) / (m_gap * 1e3);
  const Vec3 g = m_spec.gravity;
  m_tilt_deg = std::atan2(g.x(), -g.z()) * 180.0 / std::numbers::pi;
  m_observers = make_observers(m_spec, *m_built.sim, m_series);
  for (auto& ob : m_observers)
    ob->observe(*m_built.sim);
  // The same loop and triggers as `heapflow run` (app/RunLoop.hpp), with no
  // last step; when the side wall stops, the hopper learns the new gap.
  m_loop = std::make_unique<RunLoop>(*m_built.sim, RunLoop::open_ended);
  m_loop->observe(m_observers);
  m_loop->before_each_stretch([this](std::int64_t) { m_walls_were_moving = sim().walls_moving(); });
  m_loop->at_each_stop([this] {
    if (m_walls_were_moving && !sim().walls_moving()) update_hopper(); // the gap is open to W now
  });
  m_growth = GrowthResult{};
  m_pending_steps = 0;
}

double Session::wall_position() const {
  return sim().walls()[m_side_wall].point.y();
}

const Series* Session::series(const std::string& name) const {
  const auto it = m_series.series().find(name);
  return it == m_series.series().end() ? nullptr : &it->second;
}

void Session::update_hopper() {
  auto* hopper = dynamic_cast<Hopper*>(m_built.sim->boundary("hopper"));
  if (!hopper) return;
  // Grains are placed inside the gap as it is now and as it will be.
  Vec3 hi = m_spec.hopper->region_max;
  hi.y() = std::min(m_gap, wall_position());
  hopper->set_region(m_spec.hopper->region_min, hi);
  hopper->set_rate(m_rate * hi.y() * 1e3); // per mm of the gap [particles/s]
}

void Session::apply(const Command& command) {
  std::visit(
      [&](const auto& c) {
        using T = std::decay_t<decltype(c)>;
        if constexpr (std::is_same_v<T, SetHopperRate>) {
          check_range("hopper rate Q_in", c.per_s_per_mm, 0, m_limits.rate_max, "/s/mm");
          m_rate = c.per_s_per_mm;
          update_hopper();
        } else if constexpr (std::is_same_v<T, SetWallGap>) {
          check_range("wall gap W", c.width_m, m_limits.gap_min, m_limits.gap_max, "m");
          m_gap = c.width_m;
          m_built.sim->move_wall(m_side_wall, Vec3(0, m_gap, 0), m_limits.wall_speed);
          update_hopper();
        } else if constexpr (std::is_same_v<T, SetTilt>) {
          check_range("tilt theta", c.degrees, 0, m_limits.tilt_max, "deg");
          m_tilt_deg = c.degrees;
          const double t = c.degrees * std::numbers::pi / 180, g = m_spec.gravity.norm();
          m_built.sim->set_gravity(Vec3(g * std::sin(t), 0, -g * std::cos(t)));
        } else if constexpr (std::is_same_v<T, Pause>) {
          m_running = false;
        } else if constexpr (std::is_same_v<T, Resume>) {
          m_running = true;
        } else if constexpr (std::is_same_v<T, Step>) {
          if (c.steps < 1) throw InputError("step: the number of steps must be at least 1");
          m_pending_steps += c.steps;
        } else if constexpr (std::is_same_v<T, Reset>) {
          build();
        } else if constexpr (std::is_same_v<T, SetColorField>) {
          FrameView probe;
          probe.field(c.field); // throws std::invalid_argument naming the fields
          m_field = c.field;
        } else if constexpr (std::is_same_v<T, SetColorRange>) {
          if (c.range && !(c.range->second > c.range->first))
            throw InputError(fmt::format("colour range {:.6g} to {:.6g}: the top must be above "
                                         "the bottom",
                                         c.range->first, c.range->second));
          m_range = c.range;
        } else if constexpr (std::is_same_v<T, AnalyseGrowth>) {
          m_growth = GrowthResult{};
          const Series* a = series(heap_area_name());
          m_growth.samples = a ? a->t.size() : 0;
          try {
            if (!a) throw std::invalid_argument(fmt::format("no {} recorded", heap_area_name()));
            m_growth.fit = fit_growth(a->t, a->value);
          } catch (const std::exception& e) {
            m_growth.error = e.what();
          }
        }
      },
      command);
}

const char* Session::heap_area_name() const {
  return heap_area_series(m_spec.observe.fields.has_value());
}

void Session::step_with_observers(std::int64_t steps) {
  m_loop->run_to(sim().step_count() + steps);
}

void Session::advance() {
  const std::int64_t steps = (m_running ? m_steps_per_frame : 0) + m_pending_steps;
  m_pending_steps = 0;
  if (steps > 0) step_with_observers(steps);
}

} // namespace hf::steer
