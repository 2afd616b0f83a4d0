#include "boundary/Walls.hpp"
#include "core/Error.hpp"
#include "scene/ContactReader.hpp"
#include "scene/Overrides.hpp"
#include "scene/SceneSpec.hpp"
#include "scene/TomlReader.hpp"

#include <fmt/core.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

namespace hf {
namespace {

constexpr std::int64_t kMaxCount = 100'000'000;
// What a scene may imply, whatever its values (docs/scene-format.md,
// "Limits"): far past what 2 cores run, so that a typo (radius = 1e-308,
// width = 2e5) is a one-line error, not an exhausted memory or an int
// overflow. At about 500 bytes a grain, 1e8 grains are 50 GB.
// A grain's radius: from a micron to 10 m (sand to boulders); below, a
// grain's mass underflows the contact laws (radius = 1e-308 crashed a run).
const Range kRadius{1e-6, 10.0, false, false}; // [m]
constexpr double kMaxGrains = 1e8;             // grains of the rough base, grains/s from a hopper
constexpr double kMaxGridCells = 1e8;          // cells of the hopper's overlap grid
constexpr double kMaxObserverBins = 1e6;       // bins of the heap observer along one axis

void check_limit(const TomlReader& t, std::string_view key, double amount, double limit,
                 const std::string& what);

// The heap observer's grids as it will use them (HeapObserveSpec's *_for:
// bins 2 d, slices d / 2, the profile 30 d high by default).
void check_heap_bins(const TomlReader& t, const HeapObserveSpec& h, const SceneSpec& s) {
  const double d = observed_diameter(s), slice = h.slice_for(d);
  check_limit(t, "bin_width", s.channel->length / h.bin_width_for(d), kMaxObserverBins,
              "the bins along the channel (length / bin_width)");
  check_limit(t, "slice", s.channel->width / slice, kMaxObserverBins,
              "the slices across the gap (width / slice)");
  check_limit(t, h.profile_height > 0 ? "profile_height" : "slice", h.profile_height_for(d) / slice,
              kMaxObserverBins, "the slices of the depth profile (profile_height / slice)");
}

// Fails `key` of `t` when `amount` of `what` passes `limit`.
void check_limit(const TomlReader& t, std::string_view key, double amount, double limit,
                 const std::string& what) {
  if (!(amount <= limit))
    t.fail(key, fmt::format("{} would be {:.3g}, at most {:.0e} (docs/scene-format.md, "
                            "\"Limits\")",
                            what, amount, limit));
}

void read_time(TomlReader& t, SceneSpec& s) {
  const bool by_duration = t.has("duration"), by_steps = t.has("steps");
  if (by_duration == by_steps)
    t.fail("duration", "give exactly one of time.duration and time.steps");
  if (by_duration) s.duration = t.number("duration", Range::positive());
  if (by_steps) s.steps = t.integer("steps", 1, std::int64_t(1) << 50);
  if (t.has("dt") && t.has("steps_per_collision"))
    t.fail("dt", "give at most one of time.dt and time.steps_per_collision");
  s.time_step.dt = t.number_or("dt", 0.0, Range::positive());
  s.time_step.steps_per_collision =
      t.number_or("steps_per_collision", 50.0, {1, 1e9, false, false});
  s.time_step.allow_coarse_dt = t.boolean_or("allow_coarse_dt", false);
  s.energy_guard = t.boolean_or("energy_guard", false);
  s.boundary_every = static_cast<int>(t.integer_or("boundary_every", 100, 1, 1'000'000));
  t.finish();
}

void read_gravity(TomlReader& g, SceneSpec& s) {
  if (g.has("vector")) {
    if (g.has("magnitude") || g.has("tilt_deg"))
      g.fail("vector", "give either gravity.vector or gravity.magnitude with gravity.tilt_deg");
    s.gravity = g.vec3("vector");
  } else {
    // Channel tilt theta: x runs down the slope, z is normal to the base,
    // g = |g| (sin theta, 0, -cos theta).
    const double mag = g.number_or("magnitude", 9.81, Range::non_negative());
    const double tilt = g.number_or("tilt_deg", 0.0, {-90, 90, false, false});
    const double th = tilt * std::numbers::pi / 180.0;
    s.gravity = Vec3(mag * std::sin(th), 0.0, -mag * std::cos(th));
  }
  g.finish();
}

Vec3 read_box(TomlReader& t, std::string_view lo_key, std::string_view hi_key, Vec3& hi) {
  const Vec3 lo = t.vec3(lo_key);
  hi = t.vec3(hi_key);
  for (int d = 0; d < 3; ++d)
    if (!(hi[d] > lo[d])) t.fail(hi_key, fmt::format("must be above {} in x, y and z", lo_key));
  return lo;
}

// hopper.surface_gap and max_rise: a box that follows the pile under it.
void read_following_box(TomlReader& h, HopperSpec& q) {
  q.surface_gap = h.number("surface_gap", {0, 10, false, false});
  q.max_rise = h.number("max_rise", {0, 100, true, false});
  if (!(q.velocity.z() < 0))
    h.fail("velocity", "a box that follows the surface (surface_gap) releases its grains "
                       "downwards: give velocity[2] < 0 [m/s]");
  const double d = 2 * q.radius; // the probe's bins: 2 d along x, d in height
  const double cells = ((q.region_max.x() - q.region_min.x()) / (2 * d) + 1) *
                       ((q.region_min.z() + q.max_rise) / d + 1);
  check_limit(h, "max_rise", cells, kMaxGridCells,
              "the surface probe's bins (box length / 2 d x (region_min.z + max_rise) / d)");
}

// [channel], [rough_base], [hopper], [outlet]: each present only when named.
void read_channel(TomlReader& top, SceneSpec& s) {
  if (auto c = top.table("channel")) {
    ChannelSpec ch;
    ch.length = c->number("length", Range::positive());
    ch.width = c->number("width", Range::positive());
    ch.base = c->boolean_or("base", true);
    ch.side_walls = c->boolean_or("side_walls", true);
    ch.end_wall = c->boolean_or("end_wall", true);
    c->finish();
    s.channel = ch;
  }
  if (auto r = top.table("rough_base")) {
    if (!s.channel) r->fail("radius", "[rough_base] needs a [channel] to lie in");
    RoughBaseSpec b;
    b.where = r->location("radius");
    b.material = r->string("material");
    b.radius = r->number("radius", kRadius);
    b.polydispersity = r->number_or("polydispersity", 0.0, {0, 1, false, true});
    b.coverage = r->number_or("coverage", 0.5, {0, 0.54, true, false});
    b.length = r->number_or("length", s.channel->length + 4 * b.radius, Range::positive());
    if (2 * b.radius * (1 + b.polydispersity) > s.channel->width)
      r->fail("radius", "the base grains must fit in the channel's width");
    check_limit(*r, "radius", rough_base_grains(b, s.channel->width), kMaxGrains,
                "the base's grains (coverage x length x width / (pi radius^2))");
    r->finish();
    s.rough_base = b;
  }
  if (auto h = top.table("hopper")) {
    HopperSpec q;
    q.where = h->location("radius");
    q.material = h->string("material");
    q.radius = h->number("radius", kRadius);
    q.polydispersity = h->number_or("polydispersity", 0.0, {0, 1, false, true});
    const bool by_count = h->has("rate_per_mm"), by_mass = h->has("mass_rate_per_m");
    if (by_count == by_mass)
      h->fail("rate_per_mm", "give exactly one of hopper.rate_per_mm [particles/s/mm] and "
                             "hopper.mass_rate_per_m [kg/s/m]");
    if (by_count) q.rate_per_mm = h->number("rate_per_mm", Range::positive());
    if (by_mass) q.mass_rate_per_m = h->number("mass_rate_per_m", Range::positive());
    q.region_min = read_box(*h, "region_min", "region_max", q.region_max);
    q.velocity = h->vec3_or("velocity", Vec3::Zero());
    const double d_max = 2 * q.radius * (1 + q.polydispersity);
    for (int d = 0; d < 3; ++d)
      if (q.region_max[d] - q.region_min[d] < d_max)
        h->fail("region_max", fmt::format("the insertion box must be at least one largest grain "
                                          "({:.4g} m) wide on every axis",
                                          d_max));
    if (!s.channel) h->fail("rate_per_mm", "[hopper] needs a [channel]: its rate is per width");
    double cells = 1; // the overlap grid: cells of a largest contact distance, d_max or more
    for (int d = 0; d < 3; ++d)
      cells *= (q.region_max[d] - q.region_min[d]) / d_max + 2;
    check_limit(*h, "region_max", cells, kMaxGridCells,
                "the insertion box's cells (its volume over the largest grain's cube)");
    if (h->has("surface_gap")) read_following_box(*h, q);
    if (by_count)
      check_limit(*h, "rate_per_mm", *q.rate_per_mm * s.channel->width * 1e3, kMaxGrains,
                  "the grains inserted per second (rate_per_mm x width in mm)");
    h->finish();
    s.hopper = q;
  }
  if (auto o = top.table("outlet")) {
    if (o->has("x"))
      s.outlet_x = o->number("x", Range::any());
    else if (s.channel)
      s.outlet_x = s.channel->length;
    else
      o->fail("x", "give outlet.x, or a [channel] whose length is the outlet");
    o->finish();
  }
}

Vec3 read_unit_normal(TomlReader& t, std::string_view key) {
  const Vec3 n = t.vec3(key);
  if (!(n.norm() > 0)) t.fail(key, "must not be the zero vector");
  return unit_normal(n);
}

// An observer's period: exactly one of every_s [s] and every_steps.
void read_period(TomlReader& t, double& every_s, std::int64_t& every_steps) {
  if (t.has("every_s") == t.has("every_steps"))
    t.fail("every_s", "give exactly one of every_s [s] and every_steps");
  every_s = t.number_or("every_s", 0.0, Range::positive());
  every_steps = t.integer_or("every_steps", 0, 1, INT64_MAX);
}

// [observe.fields]: the grid and kernel sizes bound the work per observation
// (at most 1e5 columns of at most 1e5 nodes' spacing in z).
FieldObserveSpec load_fields(TomlReader& fo, const SceneSpec& s) {
  if (!s.channel) fo.fail("every_s", "[observe.fields] needs a [channel]");
  FieldObserveSpec f;
  read_period(fo, f.every_s, f.every_steps);
  const double L = s.channel->length;
  f.kernel_width = fo.number_or("kernel_width", 0.0, {0, L, true, false});
  f.dx = fo.number_or("dx", 0.0, {L * 1e-5, L, false, false});
  f.dz = fo.number_or("dz", 0.0, {L * 1e-5, L, false, false});
  f.static_speed = fo.number_or("static_speed", 0.1, Range::positive());
  f.fit_x_min = fo.number_or("fit_x_min", 0.1 * L, Range::non_negative());
  f.fit_x_max = fo.number_or("fit_x_max", 0.9 * L, Range::positive());
  if (!(f.fit_x_max > f.fit_x_min)) fo.fail("fit_x_max", "must be above fit_x_min");
  f.interface_average_s = fo.number_or("interface_average_s", 0.0, {0, 1e3, false, false});
  fo.finish();
  return f;
}

} // namespace

SceneSpec load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the scene file", path));
  std::stringstream buf;
  buf << in.rdbuf();
  return load_scene_text(buf.str(), path, overrides);
}

namespace {

void read_scene_table(TomlReader& top, SceneSpec& s, const std::string& path) {
  if (auto scene = top.table("scene")) {
    s.name = scene->string_or("name", "");
    s.seed = static_cast<std::uint64_t>(scene->integer_or("seed", 1, 0, INT64_MAX));
    scene->string_or("description", "");
    scene->finish();
  }
  if (s.name.empty()) {
    const auto slash = path.find_last_of('/');
    std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
    s.name = base.substr(0, base.find('.'));
  }
}

void read_materials(TomlReader& top, SceneSpec& s) {
  auto materials = top.tables("materials");
  if (materials.empty()) top.fail("materials", "missing (required): at least one [[materials]]");
  for (auto& m : materials) {
    MaterialSpec spec;
    spec.name = m.string("name");
    for (const auto& other : s.materials)
      if (other.name == spec.name)
        m.fail("name", fmt::format("material \"{}\" is defined twice", spec.name));
    spec.density = m.number("density", Range::positive());
    read_material_keys(m, spec);
    m.finish();
    s.materials.push_back(spec);
  }
}

// [numerics]: the pair law's arithmetic (docs/precision.md).
void read_numerics(TomlReader& top, SceneSpec& s) {
  if (auto nm = top.table("numerics")) {
    s.contact.choice.mixed_precision =
        nm->string_or("precision", "double", {"double", "mixed"}) == "mixed";
    nm->finish();
  }
}

// [neighbor] and [domain] (the periodic axes).
void read_neighbor_and_domain(TomlReader& top, SceneSpec& s) {
  if (auto nb = top.table("neighbor")) {
    if (nb->has("skin")) s.skin = nb->number("skin", Range::positive());
    s.sort_every = static_cast<int>(nb->integer_or("sort_every", 20, 0, 1'000'000));
    nb->finish();
  }
  if (auto d = top.table("domain")) {
    for (int axis = 0; axis < 2; ++axis) {
      const char* key = axis == 0 ? "periodic_x" : "periodic_y";
      if (!d->has(key)) continue;
      const auto v = d->numbers(key, 2, Range::any());
      if (!(v[1] > v[0])) d->fail(key, "expected [low, high] with high > low");
      (axis == 0 ? s.periodic_x : s.periodic_y) = true;
      (axis == 0 ? s.x_lo : s.y_lo) = v[0];
      (axis == 0 ? s.x_hi : s.y_hi) = v[1];
    }
    d->finish();
  }
}

// [[walls]], [[particles]] and [[fill]].
void read_walls_and_particles(TomlReader& top, SceneSpec& s) {
  for (auto& w : top.tables("walls")) {
    Plane p;
    p.name = w.string_or("name", fmt::format("wall{}", s.walls.size()));
    p.point = w.vec3("point");
    p.normal = read_unit_normal(w, "normal");
    w.finish();
    s.walls.push_back(p);
  }
  for (auto& p : top.tables("particles")) {
    ParticleSpec q;
    q.where = p.location("radius");
    q.position = p.vec3("position");
    q.velocity = p.vec3_or("velocity", Vec3::Zero());
    q.angular_velocity = p.vec3_or("angular_velocity", Vec3::Zero());
    q.radius = p.number("radius", kRadius);
    q.material = p.string("material");
    q.frozen = p.boolean_or("frozen", false);
    p.finish();
    s.particles.push_back(q);
  }
  for (auto& f : top.tables("fill")) {
    FillSpec q;
    q.where = f.location("count");
    q.material = f.string("material");
    q.count = f.integer("count", 1, kMaxCount);
    q.region_min = f.vec3("region_min");
    q.region_max = f.vec3("region_max");
    for (int d = 0; d < 3; ++d)
      if (!(q.region_max[d] > q.region_min[d]))
        f.fail("region_max", "must be above region_min in x, y and z");
    q.radius = f.number("radius", kRadius);
    q.polydispersity = f.number_or("polydispersity", 0.0, {0, 1, false, true});
    q.velocity = f.vec3_or("velocity", Vec3::Zero());
    q.velocity_jitter = f.number_or("velocity_jitter", 0.0, Range::non_negative());
    q.frozen = f.boolean_or("frozen", false);
    f.finish();
    s.fills.push_back(q);
  }
}

void read_output(TomlReader& top, SceneSpec& s) {
  if (auto out = top.table("output")) {
    s.frames_every_s = out->number_or("frames_every_s", 0.0, Range::non_negative());
    s.flush_every_s = out->number_or("flush_every_s", 0.5, Range::positive());
    s.checkpoint_every_s = out->number_or("checkpoint_every_s", 0.0, Range::non_negative());
    out->finish();
  }
}

// [observe.heap]: the static grains, A_t, phi_t, h and their bins.
HeapObserveSpec read_heap_observe(TomlReader& hp, const SceneSpec& s) {
  if (!s.channel) hp.fail("every_s", "[observe.heap] needs a [channel]");
  HeapObserveSpec h;
  read_period(hp, h.every_s, h.every_steps);
  h.static_speed = hp.number_or("static_speed", 0.1, Range::positive());
  h.static_samples = static_cast<int>(hp.integer_or("static_samples", 1, 1, 1000));
  h.release_speed = hp.number_or("release_speed", h.static_speed, Range::positive());
  if (h.release_speed < h.static_speed)
    hp.fail("release_speed",
            "must be at least static_speed (" + std::to_string(h.static_speed) + ")");
  h.packing_fraction = hp.number_or("packing_fraction", 0.6, {0, 0.75, true, false});
  h.bin_width = hp.number_or("bin_width", 0.0, Range::positive());
  h.slice = hp.number_or("slice", 0.0, Range::positive());
  h.flow_fraction = hp.number_or("flow_fraction", 0.1, {0, 1, true, true});
  h.fit_x_min = hp.number_or("fit_x_min", 0.1 * s.channel->length, Range::non_negative());
  h.fit_x_max = hp.number_or("fit_x_max", 0.9 * s.channel->length, Range::positive());
  if (!(h.fit_x_max > h.fit_x_min)) hp.fail("fit_x_max", "must be above fit_x_min");
  h.profile_height = hp.number_or("profile_height", 0.0, Range::positive());
  check_heap_bins(hp, h, s);
  hp.finish();
  return h;
}

// [observe.pair_collision], [observe.wall_collision], [observe.speed_ratio].
void read_particle_observers(TomlReader& ob, SceneSpec& s) {
  if (auto pc = ob.table("pair_collision")) {
    const auto v = pc->integers("particles", 2, 0, kMaxCount);
    s.observe.pair_collision = {v[0], v[1]};
    pc->finish();
  }
  if (auto wc = ob.table("wall_collision")) {
    const std::int64_t id = wc->integer("particle", 0, kMaxCount);
    const std::string wall = wc->string("wall");
    std::size_t index = s.walls.size();
    for (std::size_t k = 0; k < s.walls.size(); ++k)
      if (s.walls[k].name == wall) index = k;
    if (index == s.walls.size()) wc->fail("wall", fmt::format("no wall named \"{}\"", wall));
    s.observe.wall_collision = {id, index};
    wc->finish();
  }
  if (auto sr = ob.table("speed_ratio")) {
    s.observe.speed_ratio = sr->integer("particle", 0, kMaxCount);
    sr->finish();
  }
}

void read_observe(TomlReader& top, SceneSpec& s) {
  auto ob = top.table("observe");
  if (!ob) return;
  read_particle_observers(*ob, s);
  if (auto hp = ob->table("heap")) s.observe.heap = read_heap_observe(*hp, s);
  if (auto fo = ob->table("fields")) s.observe.fields = load_fields(*fo, s);
  if (auto of = ob->table("outflow")) {
    if (!s.outlet_x) of->fail("every_s", "[observe.outflow] needs an [outlet]");
    double every_s = 0;
    read_period(*of, every_s, s.observe.outflow_every_steps);
    s.observe.outflow_every_s = every_s;
    of->finish();
  }
  if (auto st = ob->table("settle")) {
    s.observe.settle_box = {st->vec3("box_min"), st->vec3("box_max")};
    st->finish();
  }
  ob->finish();
}

} // namespace

SceneSpec load_scene_text(const std::string& text, const std::string& path,
                          const std::vector<std::string>& overrides) {
  SceneSpec s;
  s.file = path;
  s.text = text;
  toml::table root;
  try {
    root = toml::parse(s.text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(
        fmt::format("{}:{}: TOML syntax: {}", path, e.source().begin.line, e.description()));
  }
  TomlReader::Origins origins;
  for (const auto& o : overrides)
    origins[apply_override(root, o)] = "--set " + o;

  // The tables in this order, so that the first error a scene has is the one reported.
  TomlReader top(root, "", path, &origins);
  read_scene_table(top, s, path);
  auto time = top.table("time");
  if (!time) top.fail("time", "missing (required): [time] with duration or steps");
  read_time(*time, s);
  if (auto g = top.table("gravity")) read_gravity(*g, s);
  read_materials(top, s);
  auto contact = top.table("contact");
  if (!contact) top.fail("contact", "missing (required): [contact]");
  read_contact(*contact, s);
  require_material_keys(top, s);
  read_neighbor_and_domain(top, s);
  read_numerics(top, s);
  read_walls_and_particles(top, s);
  read_channel(top, s);
  if (s.particles.empty() && s.fills.empty() && !s.hopper)
    top.fail("particles", "the scene has no particles: add [[particles]], [[fill]] or [hopper]");
  read_output(top, s);
  read_observe(top, s);
  top.finish();
  return s;
}

} // namespace hf
