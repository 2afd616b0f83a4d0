#include "app/RunCommand.hpp"

#include "app/EnergyGuard.hpp"
#include "app/ObserverFactory.hpp"
#include "app/Progress.hpp"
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

// The first multiple of `every` after `done`, at most `total`; past the end
// (total + 1) once done has reached total.
std::int64_t next_multiple(std::int64_t done, std::int64_t every, std::int64_t total) {
  if (done >= total) return total + 1;
  return std::min(total, (done / every + 1) * every);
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

nlohmann::json run_scene(const RunOptions& options) {
  RunOptions o = options;
  std::optional<CheckpointHeader> resume;
  if (!o.resume.empty()) {
    resume = read_checkpoint_header(o.resume);
    o.scene = resume->scene;
    o.sets = resume->sets;
    o.out = o.resume;
    if (o.steps == 0) o.steps = resume->total_steps;
  }
  if (o.threads > 0) omp_set_num_threads(o.threads);
  // Left to choose (no --threads, no OMP_NUM_THREADS), the run uses the
  // cores other processes leave idle, re-read every second (core/CoreShare).
  const int cores = omp_get_max_threads();
  std::optional<CoreShare> share;
  if (o.threads == 0 && !std::getenv("OMP_NUM_THREADS")) share.emplace(cores);
  int fewest_threads = cores;
  const SceneSpec spec = resume ? resumed_scene(*resume) : load_scene(o.scene, o.sets);
  BuiltScene built = build(spec);
  Simulation& sim = *built.sim;
  const std::int64_t total = o.steps > 0 ? o.steps : built.derived.steps;
  if (!o.out.empty()) std::filesystem::create_directories(o.out);
  const auto steps_of = [&](double s) { return steps_in(s, sim.dt()); };

  if (!o.out.empty() && spec.frames_every_s > 0)
    check_frames_fit(spec, total - sim.step_count(), steps_of(spec.frames_every_s), o.out);

  SeriesStore series;
  auto observers = make_observers(spec, sim, series);
  // The HDF5 writer goes last, so it writes the rows the others just appended.
  RunWriter* writer = nullptr;
  if (!o.out.empty()) {
    RunWriterParams wp;
    wp.dir = o.out;
    wp.frame_every_steps = spec.frames_every_s > 0 ? steps_of(spec.frames_every_s) : 0;
    wp.flush_every_steps = steps_of(spec.flush_every_s);
    wp.scene_text = spec.text;
    wp.resolved_json = json_text(scene_info(spec, built));
    if (spec.observe.fields) wp.fields = field_params(spec, sim);
    if (o.on_frame && o.render_every > 0)
      wp.on_frame = [&o](const FrameView& f, std::size_t index) {
        if (index % static_cast<std::size_t>(o.render_every) == 0) o.on_frame(f, index);
      };
    auto w = std::make_unique<RunWriter>(wp, series, resume.has_value());
    writer = w.get();
    observers.push_back(std::move(w));
  }
  if (resume) {
    read_checkpoint(o.out, sim, series, observers);
    if (sim.step_count() >= total)
      throw InputError(fmt::format("--resume {}: the checkpoint is at step {}, the run's end is "
                                   "step {}: ask for more with --steps",
                                   o.out, sim.step_count(), total));
  } else {
    for (auto& ob : observers)
      ob->observe(sim);
  }
  std::int64_t done = sim.step_count();
  const std::int64_t start_step = done;
  std::vector<std::int64_t> next_due;
  for (auto& ob : observers)
    next_due.push_back(next_multiple(done, ob->interval(), total));
  // Checkpoints every checkpoint_every_s (default a tenth of the run) and at the end.
  const std::int64_t checkpoint_every = spec.checkpoint_every_s > 0
                                            ? steps_of(spec.checkpoint_every_s)
                                            : std::max<std::int64_t>(1, total / 10);
  std::int64_t next_checkpoint =
      o.out.empty() ? total + 1 : next_multiple(done, checkpoint_every, total);
  const CheckpointHeader header{std::filesystem::absolute(spec.file).string(), spec.text, o.sets,
                                total, 0};
  auto checkpoint = [&] {
    CheckpointHeader h = header;
    h.step = sim.step_count();
    if (writer) writer->sync(h.step); // every frame the checkpoint counts is in run.h5
    write_checkpoint(o.out, h, sim, series, observers);
  };
  // The last state found finite, kept to be written if a later one is not.
  std::string last_good;
  std::int64_t last_good_step = done;
  // The copy holds the whole series store, so it grows with the run: it is
  // refreshed at most every 5 s of wall time, and never sooner than 100 times
  // what the last copy took, so it costs at most 1 % of the run. (With
  // observations every 184 steps, a copy after every chunk took a third of a
  // channel run; every 5 s, the paper's channel at t = 20 s, 41 MB, still
  // spent 7 % of its time here: perf, session 20.)
  auto last_kept = std::chrono::steady_clock::now();
  std::chrono::duration<double> keep_gap{5.0};
  auto keep_good = [&](bool force = false) {
    if (o.out.empty()) return;
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - last_kept < keep_gap) return;
    CheckpointHeader h = header;
    h.step = sim.step_count();
    last_good = checkpoint_bytes(h, sim, series, observers);
    last_good_step = h.step;
    last_kept = std::chrono::steady_clock::now();
    keep_gap = std::max(std::chrono::duration<double>(5.0),
                        std::chrono::duration<double>(100.0 * (last_kept - now)));
  };
  keep_good(true);
  // When a run must stop: writes the last good state and says where it is.
  auto save_last_good = [&](const std::string& what) -> std::string {
    if (last_good.empty()) return "no --out, so nothing was saved";
    write_checkpoint_bytes(o.out, last_good);
    return fmt::format("{} is in {}", what, checkpoint_path(o.out));
  };

  // The divergence guard, for scenes that only dissipate (EnergyGuard.hpp).
  std::optional<EnergyGuard> guard;
  if ((spec.time_step.allow_coarse_dt || spec.energy_guard) && sim.boundaries().empty())
    guard.emplace(spec.contact.k_n, 1e-3);

  Progress progress(total, sim.dt(), o.progress, start_step);
  const auto start = std::chrono::steady_clock::now();
  constexpr std::int64_t progress_chunk = 500;
  while (done < total) {
    std::int64_t until = std::min({total, done + progress_chunk, next_checkpoint});
    for (auto d : next_due)
      until = std::min(until, std::max(d, done + 1));
    if (share) {
      const int t = share->threads();
      omp_set_num_threads(t);
      fewest_threads = std::min(fewest_threads, t);
    }
    sim.step(until - done);
    done = until;
    if (const std::int64_t bad = sim.first_nonfinite(); bad >= 0) {
      const ParticleStore& p = sim.particles();
      const std::string saved = save_last_good("that state");
      throw RunError(fmt::format(
          "non-finite state at step {} (t = {:.6g} s): particle {} is at ({:.6g}, {:.6g}, {:.6g}) "
          "m with velocity ({:.6g}, {:.6g}, {:.6g}) m/s; every grain was finite at step {} and {}",
          done, sim.time(), p.id[bad], p.x[bad], p.y[bad], p.z[bad], p.vx[bad], p.vy[bad],
          p.vz[bad], last_good_step, saved));
    }
    if (guard)
      if (const auto rise = guard->check(sim)) {
        throw RunError(*rise + "; " +
                       save_last_good(fmt::format("the state of step {}", last_good_step)));
      }
    for (std::size_t k = 0; k < observers.size(); ++k)
      if (done >= next_due[k]) {
        observers[k]->observe(sim);
        next_due[k] = next_multiple(done, observers[k]->interval(), total);
      }
    if (done >= next_checkpoint) {
      if (done < total) checkpoint(); // the final one follows the writer's last frame
      next_checkpoint = next_multiple(done, checkpoint_every, total);
    }
    keep_good();
    progress.update(done);
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.finish(done);
  if (writer) writer->finish(sim);
  if (!o.out.empty()) checkpoint();

  nlohmann::json observables = nlohmann::json::object();
  Results results;
  for (auto& ob : observers)
    ob->results(sim, results);
  // Hopper and outlet totals: inserted, removed, m_out_kg, insertion_shortfall.
  if (!sim.boundaries().empty()) {
    for (const auto& c : sim.boundary_counters())
      results.push_back(c);
    results.emplace_back("present", static_cast<double>(sim.particles().count_free()));
  }
  for (const auto& [k, v] : results)
    observables[k] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();

  nlohmann::json j;
  j["scene"] = spec.name;
  j["scene_file"] = spec.file;
  j["overrides"] = o.sets;
  j["particles"] = sim.particles().size();
  j["steps"] = done;
  if (resume) j["resumed_from_step"] = start_step;
  j["dt_s"] = sim.dt();
  j["t_c_s"] = built.derived.t_c;
  j["simulated_time_s"] = sim.time();
  j["wall_seconds"] = wall;
  j["particle_steps_per_second"] = wall > 0 ? static_cast<double>(sim.particles().size()) *
                                                  static_cast<double>(done - start_step) / wall
                                            : 0.0;
  j["threads"] = cores;
  // Below `threads` when other processes kept cores busy (core/CoreShare).
  j["threads_fewest"] = fewest_threads;
  j["neighbor_rebuilds"] = sim.rebuild_count();
  j["contact_law"] = sim.contact().law_name();
  j["memory_bytes"] = sim.memory_bytes();
  j["state_sha256"] = sim.state_sha256();
  j["observables"] = observables;
  if (!o.out.empty()) write_json_atomically(o.out + "/summary.json", j);
  if (!o.out.empty() && !series.series().empty()) {
    nlohmann::json sj;
    for (const auto& [name, ser] : series.series())
      sj[name] = {{"t_s", ser.t}, {"value", ser.value}};
    write_json_atomically(o.out + "/series.json", sj);
  }
  return j;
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
  j["k_n_n_per_m"] = spec.contact.k_n;
  if (spec.contact.restitution) {
    j["restitution"] = *spec.contact.restitution;
    j["damping_ratio"] = d.zeta;
  } else {
    j["gamma_n_per_s"] = d.gamma_n;
  }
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
  out += fmt::format("contact law: {}; k_n = {:.6g} N/m", j["contact_law"].get<std::string>(),
                     j["k_n_n_per_m"].get<double>());
  if (j.contains("restitution"))
    out += fmt::format(", e = {:.6g} -> damping ratio {:.6g}\n", j["restitution"].get<double>(),
                       j["damping_ratio"].get<double>());
  else
    out += fmt::format(", gamma_n = {:.6g} 1/s (c_n = gamma_n m*)\n",
                       j["gamma_n_per_s"].get<double>());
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
