#include "scene/BuildChannel.hpp"

#include "boundary/Hopper.hpp"
#include "boundary/Outlet.hpp"
#include "boundary/RoughBase.hpp"
#include "core/Error.hpp"

#include <fmt/core.h>

#include <numbers>

namespace hf {
std::uint16_t material_index(const SceneSpec& s, const std::string& name, const std::string& where,
                             const std::string& key) {
  for (std::size_t k = 0; k < s.materials.size(); ++k)
    if (s.materials[k].name == name) return static_cast<std::uint16_t>(k);
  throw InputError(
      fmt::format("{}: {}: material \"{}\" is not defined in [[materials]]", where, key, name));
}

namespace {
// Distinct streams from the one scene seed (splitmix64 constants).
constexpr std::uint64_t kBaseStream = 0x9E3779B97F4A7C15ull;
constexpr std::uint64_t kHopperStream = 0xBF58476D1CE4E5B9ull;
} // namespace

std::vector<Plane> scene_walls(const SceneSpec& s) {
  std::vector<Plane> walls = s.walls;
  if (!s.channel) return walls;
  const ChannelSpec& c = *s.channel;
  auto add = [&](const char* name, Vec3 point, Vec3 normal) {
    Plane p;
    p.name = name;
    p.point = point;
    p.normal = normal;
    walls.push_back(p);
  };
  if (c.base) add("base", {0, 0, 0}, {0, 0, 1});
  if (c.side_walls) {
    add("side_y0", {0, 0, 0}, {0, 1, 0});
    add("side_yW", {0, c.width, 0}, {0, -1, 0});
  }
  if (c.end_wall) add("end", {0, 0, 0}, {1, 0, 0});
  return walls;
}

void add_rough_base(const SceneSpec& s, ParticleStore& store) {
  if (!s.rough_base) return;
  const RoughBaseSpec& b = *s.rough_base;
  RoughBaseParams p;
  p.x_min = 0;
  p.x_max = b.length;
  p.y_min = 0;
  p.y_max = s.channel->width;
  p.radius = b.radius;
  p.polydispersity = b.polydispersity;
  p.coverage = b.coverage;
  p.height = 0; // centres on the base plane: half of each grain sticks out
  p.material = material_index(s, b.material, b.where, "rough_base.material");
  p.density = s.materials[p.material].density;
  Random rng(s.seed ^ kBaseStream);
  std::vector<ParticleInit> grains;
  try {
    grains = rough_base(p, rng);
  } catch (const std::runtime_error& e) {
    throw InputError(fmt::format("{}: rough_base.coverage: {}", b.where, e.what()));
  }
  for (const auto& g : grains)
    store.add(g);
}

std::pair<double, double> hopper_radius_range(const SceneSpec& s) {
  if (!s.hopper) return {0, 0};
  return {s.hopper->radius * (1 - s.hopper->polydispersity),
          s.hopper->radius * (1 + s.hopper->polydispersity)};
}

double hopper_rate(const SceneSpec& s) {
  const HopperSpec& h = *s.hopper;
  const double w = s.channel->width; // [m]
  if (h.rate_per_mm) return *h.rate_per_mm * w * 1e3;
  // Mean grain mass for radii uniform in R (1 +- p): <R^3> = R^3 (1 + p^2).
  const std::uint16_t m = material_index(s, h.material, h.where, "hopper.material");
  const double p = h.polydispersity;
  const double mean_mass = 4.0 / 3.0 * std::numbers::pi * h.radius * h.radius * h.radius *
                           (1 + p * p) * s.materials[m].density; // [kg]
  return *h.mass_rate_per_m * w / mean_mass;
}

std::vector<std::unique_ptr<BoundaryOperator>> make_boundaries(const SceneSpec& s) {
  std::vector<std::unique_ptr<BoundaryOperator>> out;
  if (s.hopper) {
    const HopperSpec& h = *s.hopper;
    const ChannelSpec& c = *s.channel;
    if (h.region_min.x() < 0 || h.region_max.x() > c.length || h.region_min.y() < 0 ||
        h.region_max.y() > c.width || h.region_min.z() < 0)
      throw InputError(fmt::format("{}: hopper.region_min: the insertion box must lie inside the "
                                   "channel (0 <= x <= {:.4g} m, 0 <= y <= {:.4g} m, z >= 0)",
                                   h.where, c.length, c.width));
    Hopper::Params p;
    p.region_min = h.region_min;
    p.region_max = h.region_max;
    p.rate = hopper_rate(s);
    p.radius = h.radius;
    p.polydispersity = h.polydispersity;
    p.material = material_index(s, h.material, h.where, "hopper.material");
    p.density = s.materials[p.material].density;
    p.velocity = h.velocity;
    p.surface_gap = h.surface_gap.value_or(-1.0);
    p.max_rise = h.max_rise;
    p.seed = s.seed ^ kHopperStream;
    out.push_back(std::make_unique<Hopper>(p));
  }
  if (s.outlet_x) out.push_back(std::make_unique<Outlet>(*s.outlet_x));
  return out;
}

} // namespace hf
