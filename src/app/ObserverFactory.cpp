#include "app/ObserverFactory.hpp"

#include "core/Steps.hpp"

#include "observe/CollisionObserver.hpp"
#include "observe/FieldObserver.hpp"
#include "observe/HeapObserver.hpp"
#include "observe/OutflowObserver.hpp"
#include "observe/SettleObserver.hpp"
#include "observe/SpeedRatioObserver.hpp"

#include <algorithm>
#include <cmath>

namespace hf {

namespace {
// A trigger given in steps, or in simulated time rounded to whole steps.
std::int64_t steps_for(std::int64_t every_steps, double every_s, double dt) {
  if (every_steps > 0) return every_steps;
  return steps_in(every_s, dt);
}
// The channel frame both heap observers measure in: L, W, g, theta, d and
// the top of the base, and the trigger.
template <class Params>
Params channel_params(const SceneSpec& scene, const Simulation& sim, std::int64_t every_steps,
                      double every_s) {
  Params p;
  p.interval_steps = steps_for(every_steps, every_s, sim.dt());
  p.length = scene.channel->length;
  p.width = scene.channel->width;
  const Vec3& g = sim.gravity();
  p.g = g.norm();
  p.tilt = std::atan2(g.x(), -g.z()); // g = |g| (sin theta, 0, -cos theta)
  p.diameter = observed_diameter(scene);
  p.z_base = scene.rough_base ? scene.rough_base->radius : 0.0;
  return p;
}
} // namespace

FieldParams field_params(const SceneSpec& scene, const Simulation& sim) {
  const FieldObserveSpec& f = *scene.observe.fields;
  auto p = channel_params<FieldParams>(scene, sim, f.every_steps, f.every_s);
  p.kernel_width = f.kernel_width > 0 ? f.kernel_width : 0.5 * p.diameter;
  p.dx = f.dx > 0 ? f.dx : 0.5 * p.diameter;
  p.dz = f.dz > 0 ? f.dz : 0.25 * p.diameter;
  p.static_speed = f.static_speed;
  p.fit_x_min = f.fit_x_min;
  p.fit_x_max = f.fit_x_max;
  // Snapshots reach the hopper's top, where the heap can never be higher.
  p.z_top = scene.hopper ? scene.hopper->region_max.z() : p.length;
  if (f.interface_average_s > 0)
    p.average_observations = steps_in(f.interface_average_s, double(p.interval_steps) * sim.dt());
  return p;
}

std::vector<std::unique_ptr<Observer>> make_observers(const SceneSpec& scene, const Simulation& sim,
                                                      SeriesStore& series) {
  const ObserveSpec& spec = scene.observe;
  std::vector<std::unique_ptr<Observer>> out;
  if (spec.outflow_every_s)
    out.push_back(std::make_unique<OutflowObserver>(
        steps_for(spec.outflow_every_steps, *spec.outflow_every_s, sim.dt()), series));
  if (spec.fields) out.push_back(std::make_unique<FieldObserver>(field_params(scene, sim), series));
  if (spec.heap) {
    const HeapObserveSpec& h = *spec.heap;
    auto p = channel_params<HeapParams>(scene, sim, h.every_steps, h.every_s);
    p.static_speed = h.static_speed;
    p.static_samples = h.static_samples;
    p.release_speed = std::max(h.release_speed, h.static_speed);
    p.packing_fraction = h.packing_fraction;
    p.bin_width = h.bin_width_for(p.diameter);
    p.slice = h.slice_for(p.diameter);
    p.flow_fraction = h.flow_fraction;
    p.fit_x_min = h.fit_x_min;
    p.fit_x_max = h.fit_x_max;
    p.profile_height = h.profile_height_for(p.diameter);
    out.push_back(std::make_unique<HeapObserver>(p, series));
  }
  if (spec.pair_collision)
    out.push_back(std::make_unique<PairCollisionObserver>(spec.pair_collision->first,
                                                          spec.pair_collision->second));
  if (spec.wall_collision)
    out.push_back(std::make_unique<WallCollisionObserver>(spec.wall_collision->first,
                                                          spec.wall_collision->second));
  if (spec.speed_ratio) out.push_back(std::make_unique<SpeedRatioObserver>(*spec.speed_ratio));
  if (spec.settle_box)
    out.push_back(
        std::make_unique<SettleObserver>(spec.settle_box->first, spec.settle_box->second));
  return out;
}

} // namespace hf
