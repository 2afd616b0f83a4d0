#include "app/RunCommand.hpp"

#include "app/EnergyGuard.hpp"
#include "app/ObserverFactory.hpp"
#include "app/Progress.hpp"
#include "app/RunLoop.hpp"
#include "app/Summary.hpp"
#include "contact/Registry.hpp"
#include "core/CoreShare.hpp"
#include "core/Error.hpp"
#include "core/Log.hpp"
#include "core/Steps.hpp"
#include "io/Checkpoint.hpp"
#include "io/RunWriter.hpp"
#include "scene/Build.hpp"

#include <fmt/core.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

namespace hf {

namespace {
// Frames times grains, before the run starts: run.h5 must fit in what the
// output's disk has free (docs/scene-format.md "Limits"). A full disk later
// still stops a run cleanly; this says so before hours are spent, naming
// the key to change.
void check_frames_fit(const SceneSpec& spec, std::int64_t steps, std::int64_t frame_every,
                      const std::string& out) {
  const double frames = double(steps / frame_every) + 2; // the first, every interval, the last
  const double grains = grains_at_most(spec).grains;
  const double bytes = frames * grains * double(kFrameBytesPerGrain);
  std::error_code err;
  const auto space = std::filesystem::space(out, err);
  if (err || bytes <= double(space.available)) return;
  throw InputError(fmt::format("{}: output.frames_every_s: {:.3g} frames of up to {:.3g} grains "
                               "would make run.h5 about {:.3g} GB, more than the {:.3g} GB free "
                               "on the disk of {}; write frames less often",
                               spec.file, frames, grains, bytes / 1e9,
                               double(space.available) / 1e9, out));
}

// The scene a checkpoint was made from: its stored text (version 2), with a
// warning if the file now says something else; a version 1 checkpoint has
// only the path.
SceneSpec resumed_scene(const CheckpointHeader& h) {
  if (h.scene_text.empty()) return load_scene(h.scene, h.sets);
  std::ifstream in(h.scene, std::ios::binary);
  std::stringstream now;
  now << in.rdbuf();
  if (!in)
    log::warn("resume: the scene file {} is gone; resuming from the text in the checkpoint",
              h.scene);
  else if (now.str() != h.scene_text)
    log::warn("resume: {} has changed since the run started; resuming from the text in the "
              "checkpoint, as the run began",
              h.scene);
  return load_scene_text(h.scene_text, h.scene, h.sets);
}

} // namespace

namespace {

// What a run holds while it steps (run_scene).
struct Run {
  RunOptions o;
  std::optional<CheckpointHeader> resume;
  SceneSpec spec;
  BuiltScene built;
  SeriesStore series;
  std::vector<std::unique_ptr<Observer>> observers;
  RunWriter* writer = nullptr; // the last observer, with --out
  std::int64_t total = 0, start_step = 0;

  Simulation& sim() const { return *built.sim; }
  std::int64_t steps_of(double s) const { return steps_in(s, sim().dt()); }
  CheckpointHeader base; // scene, sets and total, set once by open_run
  CheckpointHeader header() const {
    CheckpointHeader h = base;
    h.step = sim().step_count();
    return h;
  }
  void checkpoint() const {
    if (writer) writer->sync(sim().step_count()); // every frame the checkpoint counts is in run.h5
    write_checkpoint(o.out, header(), sim(), series, observers);
  }
};

// The scene (from the checkpoint when resuming), built, with its observers;
// the HDF5 writer goes last, so it writes the rows the others just appended.
void open_run(Run& r) {
  RunOptions& o = r.o;
  if (!o.resume.empty()) {
    r.resume = read_checkpoint_header(o.resume);
    o.scene = r.resume->scene;
    o.sets = r.resume->sets;
    o.out = o.resume;
    if (o.steps == 0) o.steps = r.resume->total_steps;
  }
  r.spec = r.resume ? resumed_scene(*r.resume) : load_scene(o.scene, o.sets);
  r.built = build(r.spec);
  r.total = o.steps > 0 ? o.steps : r.built.derived.steps;
  r.base = {std::filesystem::absolute(r.spec.file).string(), r.spec.text, o.sets, r.total, 0};
  r.observers = make_observers(r.spec, r.sim(), r.series);
  if (o.out.empty()) return;
  std::filesystem::create_directories(o.out);
  if (r.spec.frames_every_s > 0)
    check_frames_fit(r.spec, r.total - r.sim().step_count(), r.steps_of(r.spec.frames_every_s),
                     o.out);
  RunWriterParams wp;
  wp.dir = o.out;
  wp.frame_every_steps = r.spec.frames_every_s > 0 ? r.steps_of(r.spec.frames_every_s) : 0;
  wp.flush_every_steps = r.steps_of(r.spec.flush_every_s);
  wp.scene_text = r.spec.text;
  wp.resolved_json = json_text(scene_info(r.spec, r.built));
  if (r.spec.observe.fields) wp.fields = field_params(r.spec, r.sim());
  if (o.on_frame && o.render_every > 0)
    wp.on_frame = [&o](const FrameView& f, std::size_t index) {
      if (index % static_cast<std::size_t>(o.render_every) == 0) o.on_frame(f, index);
    };
  auto w = std::make_unique<RunWriter>(wp, r.series, r.resume.has_value());
  r.writer = w.get();
  r.observers.push_back(std::move(w));
}

// Where the run starts: the checkpoint's state, or step 0 observed.
void start_run(Run& r) {
  if (r.resume) {
    read_checkpoint(r.o.out, r.sim(), r.series, r.observers);
    if (r.sim().step_count() >= r.total)
      throw InputError(fmt::format("--resume {}: the checkpoint is at step {}, the run's end is "
                                   "step {}: ask for more with --steps",
                                   r.o.out, r.sim().step_count(), r.total));
  } else {
    for (auto& ob : r.observers)
      ob->observe(r.sim());
  }
  r.start_step = r.sim().step_count();
}

// The last state found finite, kept in memory to be written if a later one
// is not. The copy holds the whole series store, so it grows with the run:
// it is refreshed at most every 5 s of wall time, and never sooner than 100
// times what the last copy took, so it costs at most 1 % of the run. (With
// observations every 184 steps, a copy after every chunk took a third of a
// channel run; every 5 s, the paper's channel at t = 20 s, 41 MB, still
// spent 7 % of its time here: perf, session 20.)
class GoodState {
public:
  explicit GoodState(const Run& r) : m_run(r), m_step(r.start_step) { keep(true); }
  void keep(bool force = false) {
    if (m_run.o.out.empty()) return;
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - m_kept < m_gap) return;
    m_bytes = checkpoint_bytes(m_run.header(), m_run.sim(), m_run.series, m_run.observers);
    m_step = m_run.sim().step_count();
    m_kept = std::chrono::steady_clock::now();
    m_gap = std::max(std::chrono::duration<double>(5.0),
                     std::chrono::duration<double>(100.0 * (m_kept - now)));
  }
  // When a run must stop: writes the last good state and says where it is.
  std::string save(const std::string& what) const {
    if (m_bytes.empty()) return "no --out, so nothing was saved";
    write_checkpoint_bytes(m_run.o.out, m_bytes);
    return fmt::format("{} is in {}", what, checkpoint_path(m_run.o.out));
  }
  std::int64_t step() const { return m_step; }

private:
  const Run& m_run;
  std::string m_bytes;
  std::int64_t m_step;
  std::chrono::steady_clock::time_point m_kept = std::chrono::steady_clock::now();
  std::chrono::duration<double> m_gap{5.0};
};

// Stops the run on a non-finite state or, for scenes that only dissipate, a
// rise in energy (EnergyGuard.hpp), after writing the last good state.
void check_state(const Run& r, const GoodState& good, std::optional<EnergyGuard>& guard) {
  const Simulation& sim = r.sim();
  if (const std::int64_t bad = sim.first_nonfinite(); bad >= 0) {
    const ParticleStore& p = sim.particles();
    const std::string saved = good.save("that state");
    throw RunError(fmt::format(
        "non-finite state at step {} (t = {:.6g} s): particle {} is at ({:.6g}, {:.6g}, {:.6g}) "
        "m with velocity ({:.6g}, {:.6g}, {:.6g}) m/s; every grain was finite at step {} and {}",
        sim.step_count(), sim.time(), p.id[bad], p.x[bad], p.y[bad], p.z[bad], p.vx[bad], p.vy[bad],
        p.vz[bad], good.step(), saved));
  }
  if (guard)
    if (const auto rise = guard->check(sim))
      throw RunError(*rise + "; " + good.save(fmt::format("the state of step {}", good.step())));
}

// summary.json's content, and summary.json and series.json written with --out.
nlohmann::json finish_summary(const Run& r, double wall, int cores, int fewest_threads) {
  const Simulation& sim = r.sim();
  Results results;
  for (auto& ob : r.observers)
    ob->results(sim, results);
  // Hopper and outlet totals: inserted, removed, m_out_kg, insertion_shortfall.
  if (!sim.boundaries().empty()) {
    for (const auto& c : sim.boundary_counters())
      results.push_back(c);
    results.emplace_back("present", static_cast<double>(sim.particles().count_free()));
  }
  nlohmann::json observables = nlohmann::json::object();
  for (const auto& [k, v] : results)
    observables[k] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
  const std::int64_t done = sim.step_count();
  nlohmann::json j;
  j["scene"] = r.spec.name;
  j["scene_file"] = r.spec.file;
  j["overrides"] = r.o.sets;
  j["particles"] = sim.particles().size();
  j["steps"] = done;
  if (r.resume) j["resumed_from_step"] = r.start_step;
  j["dt_s"] = sim.dt();
  j["t_c_s"] = r.built.derived.t_c;
  j["simulated_time_s"] = sim.time();
  j["wall_seconds"] = wall;
  j["particle_steps_per_second"] = wall > 0 ? static_cast<double>(sim.particles().size()) *
                                                  static_cast<double>(done - r.start_step) / wall
                                            : 0.0;
  j["threads"] = cores;
  j["threads_fewest"] = fewest_threads; // below `threads` when other processes kept cores busy
  j["neighbor_rebuilds"] = sim.rebuild_count();
  j["contact_law"] = sim.contact().law_name();
  j["memory_bytes"] = sim.memory_bytes();
  j["state_sha256"] = sim.state_sha256();
  j["observables"] = observables;
  if (r.o.out.empty()) return j;
  write_json_atomically(r.o.out + "/summary.json", j);
  if (!r.series.series().empty()) {
    nlohmann::json sj;
    for (const auto& [name, ser] : r.series.series())
      sj[name] = {{"t_s", ser.t}, {"value", ser.value}};
    write_json_atomically(r.o.out + "/series.json", sj);
  }
  return j;
}

} // namespace

nlohmann::json run_scene(const RunOptions& options) {
  Run r;
  r.o = options;
  if (r.o.threads > 0) omp_set_num_threads(r.o.threads);
  // Left to choose (no --threads, no OMP_NUM_THREADS), the run uses the
  // cores other processes leave idle, re-read every second (core/CoreShare).
  const int cores = omp_get_max_threads();
  std::optional<CoreShare> share;
  if (r.o.threads == 0 && !std::getenv("OMP_NUM_THREADS")) share.emplace(cores);
  int fewest_threads = cores;
  open_run(r);
  start_run(r);
  const Simulation& sim = r.sim();
  GoodState good(r);
  std::optional<EnergyGuard> guard;
  if ((r.spec.time_step.allow_coarse_dt || r.spec.energy_guard) && sim.boundaries().empty())
    guard.emplace(r.sim().contact(), 1e-3);
  Progress progress(r.total, sim.dt(), r.o.progress, r.start_step);
  const auto start = std::chrono::steady_clock::now();

  // The run's triggers (app/RunLoop.hpp), at each stop in this order: the
  // state's checks, the observers, the checkpoint, the good state kept and
  // the progress line (which stops the loop every 500 steps at least).
  RunLoop loop(r.sim(), r.total);
  loop.before_each_stretch([&](std::int64_t) {
    if (!share) return;
    const int t = share->threads();
    omp_set_num_threads(t);
    fewest_threads = std::min(fewest_threads, t);
  });
  loop.at_each_stop([&] { check_state(r, good, guard); });
  loop.observe(r.observers);
  // Every checkpoint_every_s (default a tenth of the run); the final one, at
  // the end, follows the writer's last frame.
  const std::int64_t checkpoint_every = r.spec.checkpoint_every_s > 0
                                            ? r.steps_of(r.spec.checkpoint_every_s)
                                            : std::max<std::int64_t>(1, r.total / 10);
  if (!r.o.out.empty())
    loop.every(checkpoint_every, [&] {
      if (sim.step_count() < r.total) r.checkpoint();
    });
  loop.every(500, [] {});
  loop.at_each_stop([&] {
    good.keep();
    progress.update(sim.step_count());
  });
  loop.run_to(r.total);

  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.finish(sim.step_count());
  if (r.writer) r.writer->finish(sim);
  if (!r.o.out.empty()) r.checkpoint();
  return finish_summary(r, wall, cores, fewest_threads);
}

nlohmann::json scene_info(const std::string& scene, const std::vector<std::string>& sets) {
  const SceneSpec spec = load_scene(scene, sets);
  return scene_info(spec, build(spec));
}

namespace {
nlohmann::json vec_json(const Vec3& v) {
  return {v.x(), v.y(), v.z()};
}

// What a renderer needs to draw the scene (render/ reads it from run.h5
// /scene/resolved): the walls, gravity, and a box that holds the scene.
nlohmann::json scene_geometry(const SceneSpec& spec, const Simulation& sim) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  auto grow = [&](const Vec3& p, double r) {
    lo = lo.cwiseMin(p - Vec3::Constant(r));
    hi = hi.cwiseMax(p + Vec3::Constant(r));
  };
  const ParticleStore& ps = sim.particles();
  for (std::size_t i = 0; i < ps.size(); ++i)
    grow(Vec3(ps.x[i], ps.y[i], ps.z[i]), ps.radius[i]);
  if (spec.channel) {
    grow(Vec3(0, 0, 0), 0);
    grow(Vec3(spec.channel->length, spec.channel->width, 0), 0);
  }
  if (spec.hopper) {
    grow(spec.hopper->region_min, 0);
    grow(spec.hopper->region_max + Vec3(0, 0, spec.hopper->max_rise), 0);
  }
  for (const auto& f : spec.fills) {
    grow(f.region_min, 0);
    grow(f.region_max, 0);
  }
  nlohmann::json walls = nlohmann::json::array();
  for (const auto& w : sim.walls())
    walls.push_back(
        {{"name", w.name}, {"point", vec_json(w.point)}, {"normal", vec_json(w.normal)}});
  nlohmann::json g = {{"gravity_m_per_s2", vec_json(spec.gravity)}, {"walls", walls}};
  if (std::isfinite(lo.x())) g["extent_m"] = {{"min", vec_json(lo)}, {"max", vec_json(hi)}};
  if (spec.outlet_x) g["outlet_x_m"] = *spec.outlet_x;
  if (spec.channel)
    g["channel"] = {{"length_m", spec.channel->length}, {"width_m", spec.channel->width}};
  return g;
}
// The chosen model of each role (contact/Registry.hpp).
nlohmann::json contact_models_json(const ContactChoice& c) {
  return {{"normal", c.normal},
          {"clip_normal", c.clip_normal},
          {"damping", c.damping},
          {"tangential", c.tangential},
          {"rolling", c.rolling}};
}

// The parameters the chosen models declare, with their units: [contact]
// keys by their name, material keys as "<material>.<key>".
nlohmann::json contact_parameters_json(const SceneSpec& spec) {
  const ContactChoice& c = spec.contact.choice;
  nlohmann::json out = nlohmann::json::array();
  std::set<std::string> seen; // a key two models share (poisson_ratio), once
  for (const ModelInfo* m : {find_contact_model(Role::normal, c.normal, c.clip_normal),
                             find_contact_model(Role::damping, c.damping),
                             find_contact_model(Role::tangential, c.tangential),
                             find_contact_model(Role::rolling, c.rolling)})
    for (const ParamDecl& p : m->params) {
      if (!seen.insert(p.key).second) continue;
      if (p.scope == Scope::contact) {
        out.push_back({{"key", p.key},
                       {"value", spec.contact.inputs.values.find(p.key)->second},
                       {"unit", p.unit}});
        continue;
      }
      for (const MaterialSpec& mat : spec.materials)
        out.push_back({{"key", mat.name + "." + p.key},
                       {"value", mat.values.find(p.key)->second},
                       {"unit", p.unit}});
    }
  return out;
}

} // namespace

nlohmann::json scene_info(const SceneSpec& spec, const BuiltScene& built) {
  const DerivedQuantities& d = built.derived;
  nlohmann::json j;
  j["scene"] = spec.name;
  j["particles"] = d.particles;
  j["frozen"] = d.frozen;
  j["radius_min_m"] = d.r_min;
  j["radius_max_m"] = d.r_max;
  j["walls"] = built.sim->walls().size();
  j["geometry"] = scene_geometry(spec, *built.sim);
  j["contact_law"] = built.sim->contact().law_name();
  j["contact_models"] = contact_models_json(spec.contact.choice);
  j["contact_parameters"] = contact_parameters_json(spec);
  for (const auto& [key, value] : built.sim->contact().derived_parameters())
    j["contact_derived"][key] = value;
  j["m_eff_pair_min_kg"] = d.m_eff_pair_min;
  j["m_eff_wall_min_kg"] = d.m_eff_wall_min;
  j["stiffest_contact"] = {
      {"m_eff_kg", d.m_eff_stiffest}, {"gamma_n_kg_per_s", d.c_n_stiffest}, {"t_c_s", d.t_c}};
  j["t_c_s"] = d.t_c;
  j["dt_s"] = d.dt;
  j["steps_per_collision"] = d.t_c / d.dt;
  j["steps"] = d.steps;
  j["simulated_time_s"] = static_cast<double>(d.steps) * d.dt;
  j["skin_m"] = d.skin;
  j["history_doubles_per_contact"] = built.sim->contact().history_per_contact();
  j["passes"] = built.sim->passes();
  j["pair_kernel"] = pair_kernel_name();
  std::vector<std::string> obs;
  if (spec.observe.pair_collision) obs.push_back("pair_collision");
  if (spec.observe.wall_collision) obs.push_back("wall_collision");
  if (spec.observe.speed_ratio) obs.push_back("speed_ratio");
  if (spec.observe.settle_box) obs.push_back("settle");
  if (spec.observe.outflow_every_s) obs.push_back("outflow");
  if (spec.observe.heap) obs.push_back("heap");
  j["observers"] = obs;
  return j;
}

std::string format_info(const nlohmann::json& j) {
  std::string out =
      fmt::format("scene {}: {} particles ({} frozen), radii {:.4g} to {:.4g} m, {} walls\n",
                  j["scene"].get<std::string>(), j["particles"].get<std::size_t>(),
                  j["frozen"].get<std::size_t>(), j["radius_min_m"].get<double>(),
                  j["radius_max_m"].get<double>(), j["walls"].get<std::size_t>());
  out += fmt::format("contact law: {}", j["contact_law"].get<std::string>());
  const char* sep = "; ";
  for (const auto& p : j["contact_parameters"]) {
    const std::string unit = p["unit"].get<std::string>();
    out += fmt::format("{}{} = {:.6g}{}", sep, p["key"].get<std::string>(),
                       p["value"].get<double>(), unit == "-" ? "" : " " + unit);
    sep = ", ";
  }
  if (j.contains("contact_derived"))
    for (const auto& [key, value] : j["contact_derived"].items())
      out += fmt::format(" -> {} {:.6g}", key, value.get<double>());
  out += "\n";
  const auto& sc = j["stiffest_contact"];
  out += fmt::format(
      "effective masses: smallest pair {:.6g} kg, smallest on a wall/frozen grain {:.6g} kg\n",
      j["m_eff_pair_min_kg"].get<double>(), j["m_eff_wall_min_kg"].get<double>());
  out += fmt::format("stiffest contact: m* = {:.6g} kg, gamma_n = {:.6g} kg/s, t_c = {:.6g} s\n",
                     sc["m_eff_kg"].get<double>(), sc["gamma_n_kg_per_s"].get<double>(),
                     sc["t_c_s"].get<double>());
  out +=
      fmt::format("time step: dt = {:.6g} s = t_c / {:.4g}; {} steps = {:.6g} s; skin {:.4g} m\n",
                  j["dt_s"].get<double>(), j["steps_per_collision"].get<double>(),
                  j["steps"].get<std::int64_t>(), j["simulated_time_s"].get<double>(),
                  j["skin_m"].get<double>());
  out += fmt::format("passes, in order, every step (pair kernel: {}):\n",
                     j["pair_kernel"].get<std::string>());
  int k = 1;
  for (const auto& p : j["passes"])
    out += fmt::format("  {}. {}\n", k++, p.get<std::string>());
  out += "observers:";
  for (const auto& o : j["observers"])
    out += " " + o.get<std::string>();
  if (j["observers"].empty()) out += " none";
  out += "\n";
  return out;
}

} // namespace hf
