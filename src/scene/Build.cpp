#include "scene/Build.hpp"

#include "boundary/Walls.hpp"
#include "contact/Restitution.hpp"
#include "core/Error.hpp"
#include "core/Random.hpp"
#include "core/Steps.hpp"
#include "scene/BuildChannel.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <unistd.h>

namespace hf {
namespace {

void add_fill(const SceneSpec& s, std::size_t index, const FillSpec& f, Random& rng,
              ParticleStore& store) {
  const std::string key = fmt::format("fill[{}]", index);
  const std::uint16_t mat = material_index(s, f.material, f.where, key + ".material");
  // Simple cubic lattice with the largest grain's diameter plus 2 % as spacing,
  // filled x first, then y, then z, so no two grains overlap.
  const double r_max = f.radius * (1.0 + f.polydispersity);
  const double a = 2.0 * r_max * 1.02; // [m]
  // Counted in double: a region of 1e6 m holds 1e25 sites, past int64 (found
  // under UBSan by Fuzz.Scenes). A side needs at most `count` sites, so the
  // sides cast to int64 are at most 1e8.
  double sites[3];
  for (int d = 0; d < 3; ++d)
    sites[d] = std::max(0.0, std::floor((f.region_max[d] - f.region_min[d]) / a));
  const double capacity = sites[0] * sites[1] * sites[2];
  if (!(capacity >= double(f.count)))
    throw InputError(fmt::format(
        "{}: {}.count: {} grains do not fit: the region holds at most {:.6g} on a lattice of "
        "spacing {:.4g} m",
        f.where, key, f.count, capacity, a));
  std::int64_t n[3];
  for (int d = 0; d < 3; ++d)
    n[d] = static_cast<std::int64_t>(std::min(sites[d], double(f.count)));
  for (std::int64_t k = 0; k < f.count; ++k) {
    const std::int64_t ix = k % n[0], iy = (k / n[0]) % n[1], iz = k / (n[0] * n[1]);
    ParticleInit p;
    p.radius = f.radius * (1.0 + f.polydispersity * rng.uniform(-1.0, 1.0));
    const double room = 0.5 * (0.5 * a - p.radius); // random offset stays inside the cell
    p.position = f.region_min + Vec3((ix + 0.5) * a + rng.uniform(-room, room),
                                     (iy + 0.5) * a + rng.uniform(-room, room),
                                     (iz + 0.5) * a + rng.uniform(-room, room));
    p.velocity = f.velocity;
    if (f.velocity_jitter > 0)
      for (int d = 0; d < 3; ++d)
        p.velocity[d] += rng.uniform(-f.velocity_jitter, f.velocity_jitter);
    p.density = s.materials[mat].density;
    p.material = mat;
    p.state = f.frozen ? ParticleState::frozen : ParticleState::free;
    store.add(p);
  }
}

// Free grains must start inside every wall (frozen ones, like the rough base,
// may sit in a wall).
void check_inside_walls(const SceneSpec& s, const std::vector<Plane>& walls,
                        const ParticleStore& store) {
  for (std::size_t i = 0; i < store.size(); ++i) {
    if (store.state[i] == ParticleState::frozen) continue;
    const Vec3 p(store.x[i], store.y[i], store.z[i]);
    if (const int k = first_wall_behind(walls, p); k >= 0) {
      const Plane& w = walls[k];
      const std::string where = i < s.particles.size() ? s.particles[i].where : s.file;
      throw InputError(fmt::format(
          "{}: walls: particle {} at ({:.4g}, {:.4g}, {:.4g}) m is behind wall \"{}\" (point "
          "({:.4g}, {:.4g}, {:.4g}), normal ({:.3g}, {:.3g}, {:.3g})): the walls must enclose "
          "every particle",
          where, store.id[i], p.x(), p.y(), p.z(), w.name, w.point.x(), w.point.y(), w.point.z(),
          w.normal.x(), w.normal.y(), w.normal.z()));
    }
  }
}

} // namespace

namespace {
double g_memory_limit = 0; // [bytes], 0: the machine's memory

// The most grains a hopper can have in the scene at once [-]: all it inserts
// over the run (rate x W x duration), and never more than fill the channel
// below the hopper's top (at its highest) at the densest packing (0.74) of its smallest grains;
// infinite where neither is known. Returns the key that sets the bound.
std::pair<double, std::string> hopper_grains_at_most(const SceneSpec& s) {
  const double inf = std::numeric_limits<double>::infinity();
  if (!s.hopper) return {0.0, ""};
  const HopperSpec& h = *s.hopper;
  double inserted = inf, fits = inf;
  const double width = s.channel ? s.channel->width : h.region_max.y() - h.region_min.y(); // [m]
  if (h.rate_per_mm && s.duration > 0) inserted = *h.rate_per_mm * 1e3 * width * s.duration;
  if (s.channel) {
    const double r = h.radius * (1 - h.polydispersity); // > 0: polydispersity < 1
    fits = 0.74 * s.channel->length * s.channel->width * (h.region_max.z() + h.max_rise) /
           (4.0 / 3.0 * std::numbers::pi * r * r * r);
  }
  if (inserted <= fits) return {inserted, "hopper.rate_per_mm"};
  return {fits, "hopper.region_max"};
}

} // namespace

GrainBound grains_at_most(const SceneSpec& s) {
  double grains = double(s.particles.size()), most = grains;
  std::string key = "particles";
  for (std::size_t k = 0; k < s.fills.size(); ++k) {
    grains += double(s.fills[k].count);
    if (double(s.fills[k].count) > most)
      most = double(s.fills[k].count), key = fmt::format("fill[{}].count", k);
  }
  if (s.rough_base && s.channel) {
    const double n = rough_base_grains(*s.rough_base, s.channel->width);
    grains += n;
    if (n > most) most = n, key = "rough_base.radius";
  }
  if (const auto [n, hopper_key] = hopper_grains_at_most(s); n > 0 && std::isfinite(n)) {
    grains += n;
    if (n > most) key = hopper_key;
  }
  return {grains, key};
}

namespace {
void check_memory(const SceneSpec& s) {
  const auto [grains, key] = grains_at_most(s);
  const double need = grains * kBytesPerGrain, limit = memory_limit();
  if (need > limit)
    throw InputError(fmt::format("{}: {}: the scene's {:.3g} grains (at most, with what a "
                                 "hopper inserts) need about {:.3g} GB "
                                 "({:.0f} bytes each), more than the {:.3g} GB allowed (the "
                                 "machine's memory, or --max-memory)",
                                 s.file, key, grains, need / 1e9, kBytesPerGrain, limit / 1e9));
}
} // namespace

double memory_limit() {
  if (g_memory_limit > 0) return g_memory_limit;
  return double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE));
}

void set_memory_limit(double bytes) {
  g_memory_limit = bytes;
}

namespace {

// The scene's listed particles into the store.
void add_listed_particles(const SceneSpec& s, ParticleStore& store) {
  for (std::size_t k = 0; k < s.particles.size(); ++k) {
    const ParticleSpec& q = s.particles[k];
    ParticleInit p;
    p.position = q.position;
    p.velocity = q.velocity;
    p.angular_velocity = q.angular_velocity;
    p.radius = q.radius;
    p.material = material_index(s, q.material, q.where, fmt::format("particles[{}].material", k));
    p.density = s.materials[p.material].density;
    p.state = q.frozen ? ParticleState::frozen : ParticleState::free;
    store.add(p);
  }
}

// The radii present now and those the hopper will insert [m]; returns the
// mean radius the skin is sized by (the hopper's, or the grains' mean).
double radius_range(const SceneSpec& s, const ParticleStore& store, DerivedQuantities& d) {
  const auto [r_hopper_min, r_hopper_max] = hopper_radius_range(s);
  d.r_min = std::numeric_limits<double>::infinity();
  double r_sum = 0;
  for (double r : store.radius) {
    d.r_min = std::min(d.r_min, r);
    d.r_max = std::max(d.r_max, r);
    r_sum += r;
  }
  if (s.hopper) {
    d.r_min = std::min(d.r_min, r_hopper_min);
    d.r_max = std::max(d.r_max, r_hopper_max);
  }
  return s.hopper ? s.hopper->radius : r_sum / static_cast<double>(store.size());
}

// The inputs of the contact models: the [contact] keys, and each material's
// keys (a law that reads them forms its parameters per pair of materials).
ContactInputs contact_inputs(const SceneSpec& s) {
  ContactInputs in = s.contact.inputs;
  for (const MaterialSpec& m : s.materials)
    in.materials.push_back(m.values);
  return in;
}

// The contact pass, its parameters from the models' declarations; a model's
// InputError (an e the law cannot reach) is given the scene's file.
std::unique_ptr<ContactPass> contact_pass(const SceneSpec& s, bool walls) {
  try {
    return make_contact_pass(s.contact.choice, contact_inputs(s), s.periodic_x || s.periodic_y,
                             walls);
  } catch (const InputError& e) {
    if (std::string_view(e.what()).starts_with(s.file)) throw;
    throw InputError(fmt::format("{}: {}", s.file, e.what()));
  }
}

// The contacts [m*, R*] a scene can have at their stiffest: the two lightest
// free grains (the hopper's lightest counting twice) and the lightest on a
// wall or frozen grain.
std::vector<ContactPair> stiffest_contacts(const SceneSpec& s, const ParticleStore& store,
                                           bool walls, DerivedQuantities& d) {
  std::vector<std::pair<double, double>> free; // [kg], [m]
  for (std::size_t i = 0; i < store.size(); ++i)
    if (store.state[i] == ParticleState::free) free.emplace_back(store.mass[i], store.radius[i]);
  if (s.hopper) {
    const double r = hopper_radius_range(s).first;
    const double rho_h =
        s.materials[material_index(s, s.hopper->material, s.hopper->where, "hopper.material")]
            .density;
    const double m = 4.0 / 3.0 * std::numbers::pi * r * r * r * rho_h;
    free.emplace_back(m, r);
    free.emplace_back(m, r);
  }
  std::sort(free.begin(), free.end());
  std::vector<ContactPair> candidates;
  if (free.size() >= 2) {
    const auto [m0, r0] = free[0];
    const auto [m1, r1] = free[1];
    d.m_eff_pair_min = m0 * m1 / (m0 + m1);
    candidates.push_back({d.m_eff_pair_min, r0 * r1 / (r0 + r1)});
  }
  if (!free.empty() && (walls || d.frozen > 0)) {
    d.m_eff_wall_min = free[0].first;
    candidates.push_back({free[0].first, free[0].second});
  }
  if (candidates.empty())
    throw InputError(fmt::format("{}: particles: the scene has no contact that can happen (it "
                                 "needs two free grains, or a free grain and a wall)",
                                 s.file));
  return candidates;
}

// Collision time t_c [s] of the stiffest contact, as the normal law gives it,
// and the time step from it.
void collision_time_and_step(const SceneSpec& s, const ContactPass& pass,
                             const std::vector<ContactPair>& contacts, DerivedQuantities& d) {
  d.t_c = std::numeric_limits<double>::infinity();
  for (const ContactPair& c : contacts) {
    const ContactTime t = pass.collision_time(c);
    if (t.overdamped) {
      const ModelInfo* damping = find_contact_model(Role::damping, s.contact.choice.damping);
      const char* key = damping && damping->chosen_by ? damping->chosen_by : "damping";
      throw InputError(fmt::format("{}: contact.{}: the contact with m* = {:.4g} kg is overdamped "
                                   "(it would not rebound); lower contact.{}",
                                   s.file, key, c.m_eff, key));
    }
    if (t.t_c < d.t_c) {
      d.t_c = t.t_c;
      d.m_eff_stiffest = c.m_eff;
      d.c_n_stiffest = t.c_n;
    }
  }
  d.dt = choose_time_step(d.t_c, s.time_step, s.file.c_str());
}

// Steps and skin, bounded before they size anything (docs/scene-format.md,
// "Limits"): a count past 1e12 steps is years on 2 cores and near the int64
// conversion's edge; a skin over 4 largest diameters lists nearly every
// grain as every other's neighbour (skin = 0.5 m hung a bed).
void steps_and_skin(const SceneSpec& s, double r_mean, DerivedQuantities& d) {
  const double steps = s.steps > 0 ? double(s.steps) : std::ceil(s.duration / d.dt * (1 - 1e-12));
  if (!(steps <= double(kMaxSteps)))
    throw InputError(fmt::format("{}: time.duration: {:.4g} s is {:.3g} steps of {:.4g} s, at most "
                                 "1e12",
                                 s.file, s.duration, steps, d.dt));
  d.steps = static_cast<std::int64_t>(steps);
  d.skin = s.skin ? *s.skin : 0.15 * 2.0 * r_mean;
  if (d.skin > 8.0 * d.r_max)
    throw InputError(fmt::format("{}: neighbor.skin: {:.4g} m is more than 4 largest diameters "
                                 "({:.4g} m); use about 0.1 to 0.3 diameters",
                                 s.file, d.skin, 8.0 * d.r_max));
}

// The periodic box, each periodic length at least 3 cut-offs.
PeriodicBox periodic_box(const SceneSpec& s, const DerivedQuantities& d) {
  PeriodicBox box;
  box.periodic_x = s.periodic_x;
  box.periodic_y = s.periodic_y;
  box.x_lo = s.x_lo;
  box.x_hi = s.x_hi;
  box.y_lo = s.y_lo;
  box.y_hi = s.y_hi;
  const double cell = 2.0 * d.r_max + d.skin;
  for (int axis = 0; axis < 2; ++axis) {
    const bool on = axis == 0 ? s.periodic_x : s.periodic_y;
    const double len = axis == 0 ? box.length_x() : box.length_y();
    if (on && len < 3.0 * cell)
      throw InputError(fmt::format(
          "{}: domain.periodic_{}: the periodic length {:.4g} m must be at least 3 cut-offs "
          "(3 x (2 R_max + skin) = {:.4g} m)",
          s.file, axis == 0 ? 'x' : 'y', len, 3.0 * cell));
  }
  return box;
}

// The particles the observers name must exist.
void check_observed_particles(const SceneSpec& s, const ParticleStore& store) {
  const auto n = static_cast<std::int64_t>(store.size());
  if (const auto& id = s.observe.speed_ratio; id && (*id < 0 || *id >= n))
    throw InputError(fmt::format("{}: observe.speed_ratio.particle: no particle {} (the scene "
                                 "has {})",
                                 s.file, *id, store.size()));
  if (s.observe.pair_collision) {
    const auto [a, b] = *s.observe.pair_collision;
    if (a >= n || b >= n || a == b)
      throw InputError(fmt::format("{}: observe.pair_collision.particles: [{}, {}] must name two "
                                   "different particles below {}",
                                   s.file, a, b, n));
  }
  if (s.observe.wall_collision && s.observe.wall_collision->first >= n)
    throw InputError(fmt::format("{}: observe.wall_collision.particle: no particle {}", s.file,
                                 s.observe.wall_collision->first));
}

} // namespace

BuiltScene build(const SceneSpec& s) {
  check_memory(s);
  SimulationSetup setup;
  ParticleStore& store = setup.particles;
  add_listed_particles(s, store);
  Random rng(s.seed);
  for (std::size_t k = 0; k < s.fills.size(); ++k)
    add_fill(s, k, s.fills[k], rng, store);
  add_rough_base(s, store);
  const std::vector<Plane> walls = scene_walls(s);
  check_inside_walls(s, walls, store);

  DerivedQuantities d;
  d.particles = store.size();
  d.frozen = store.size() - store.count_free();
  const double r_mean = radius_range(s, store, d);
  std::unique_ptr<ContactPass> pass = contact_pass(s, !walls.empty());
  collision_time_and_step(s, *pass, stiffest_contacts(s, store, !walls.empty(), d), d);
  steps_and_skin(s, r_mean, d);
  setup.box = periodic_box(s, d);
  check_observed_particles(s, store);

  setup.walls = walls;
  setup.boundaries = make_boundaries(s);
  setup.boundary_every = s.boundary_every;
  setup.r_max_hint = d.r_max;
  setup.gravity = s.gravity;
  setup.dt = d.dt;
  setup.skin = d.skin;
  setup.sort_every = s.sort_every;
  setup.contact = std::move(pass);
  BuiltScene out;
  out.derived = d;
  out.sim = std::make_unique<Simulation>(std::move(setup));
  return out;
}

} // namespace hf
