#include "app/RunAnalysis.hpp"

#include "analysis/Bootstrap.hpp"
#include "analysis/Steady.hpp"
#include "analysis/WaveSpeeds.hpp"
#include "app/Summary.hpp"
#include "core/Error.hpp"
#include "observe/FieldObserver.hpp"

#include <fmt/core.h>

#include <cmath>
#include <numbers>

namespace hf {
namespace {

nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

// L from the run's resolved scene; a resolved scene that is not what heapflow
// writes (a damaged run.h5: found by run_file_fuzz) is the run's error.
double channel_length(const RunReader& run) {
  try {
    const auto j = nlohmann::json::parse(run.scene_resolved());
    if (j.contains("geometry") && j["geometry"].contains("channel"))
      return j["geometry"]["channel"].value("length_m", 0.0);
    return 0.0;
  } catch (const nlohmann::json::exception& e) {
    throw RunError(fmt::format("{}: /scene/resolved is not the JSON heapflow writes ({}): not a "
                               "heapflow run, or a damaged one",
                               run.path(), e.what()));
  }
}

} // namespace

namespace {

// The growth fit of one A_t series, with the fit's own errors under their
// own names and the single-run block bootstrap beside them.
nlohmann::json growth_json(const Series& a, const GrowthFit& g, double length) {
  nlohmann::json j = {{"a_inf_m2", number(g.a_inf_m2)},
                      {"a_inf_fit_stderr_m2", number(g.a_inf_stderr_m2)},
                      {"tau_s", number(g.tau_s)},
                      {"tau_fit_stderr_s", number(g.tau_stderr_s)},
                      {"t0_s", number(g.t0_s)},
                      {"t0_fit_stderr_s", number(g.t0_stderr_s)},
                      {"r2", number(g.r2)},
                      {"rmse_m2", number(g.rmse_m2)},
                      {"samples", g.n},
                      {"window_start_s", g.window_start_s},
                      {"converged", g.converged},
                      {"gamma_per_s", number(1.0 / g.tau_s)},
                      {"semilog_slope_per_s", number(g.semilog_slope_per_s)},
                      {"semilog_r2", number(g.semilog_r2)},
                      {"semilog_samples", g.semilog_n}};
  // Gamma = L^2 / (2 tau) [m^2/s] (paper, eq. for tau).
  if (length > 0) j["big_gamma_m2_per_s"] = number(length * length / (2 * g.tau_s));
  try {
    const GrowthBootstrap b = bootstrap_growth(a.t, a.value, g);
    j["bootstrap"] = {{"what", "moving-block bootstrap of the fit's residuals, one run"},
                      {"tau_stderr_s", number(b.tau.stderr_)},
                      {"a_inf_stderr_m2", number(b.a_inf.stderr_)},
                      {"t0_stderr_s", number(b.t0.stderr_)},
                      {"block_samples", b.tau.block},
                      {"resamples", b.tau.resamples},
                      {"failed_refits", b.failed}};
  } catch (const std::invalid_argument& e) {
    j["bootstrap"] = {{"error", e.what()}};
  }
  return j;
}

// Mean, standard deviation and block-bootstrap error over the steady window.
void steady_json(const RunReader& run, nlohmann::json& j, double from, const char* series,
                 const std::string& key) {
  if (!run.has_series(series)) return;
  const Series s = run.series(series);
  try {
    const WindowMean w = window_mean(s.t, s.value, from);
    j[key] = number(w.mean);
    j[key + "_stddev"] = number(w.stddev);
    std::vector<double> v;
    for (std::size_t i = 0; i < s.t.size(); ++i)
      if (s.t[i] >= from && std::isfinite(s.value[i])) v.push_back(s.value[i]);
    const BootstrapError b = block_bootstrap_mean(v);
    j[key + "_bootstrap_stderr"] = number(b.stderr_);
    j[key + "_block_samples"] = b.block;
  } catch (const std::invalid_argument&) {
  }
}

// Speeds the sampling can follow: a feature must move at most one column per
// sample (dx / dt), and at least two columns over the window.
nlohmann::json family_json(const Detection& det, double v_fft, double v_line,
                           const SpaceTimeDiagram& d) {
  const double v_max = d.dx / d.dt, v_min = 2.0 * d.dx / (double(d.nt) * d.dt); // [m/s]
  nlohmann::json j = {{"detected", det.detected},
                      {"p_value", number(det.p_value)},
                      {"peak_over_p99", number(det.ratio)},
                      {"no_interior_peak", det.at_edge},
                      {"v_peak_m_per_s", number(det.speed)},
                      {"v_fft_m_per_s", number(v_fft)},
                      {"v_line_fit_m_per_s", number(v_line)},
                      {"resolvable_m_per_s", {v_min, v_max}}};
  const bool resolved = std::isfinite(v_fft) && v_fft <= v_max && v_fft >= v_min;
  j["resolved"] = resolved;
  if (!det.detected)
    j["verdict"] = "not detected";
  else if (!resolved)
    j["verdict"] = fmt::format("detected, but its speed {:.3g} m/s is outside what the sampling "
                               "resolves ({:.3g} to {:.3g} m/s: dx = {:.3g} m, dt = {:.3g} s)",
                               v_fft, v_min, v_max, d.dx, d.dt);
  else
    j["verdict"] = "detected";
  return j;
}

nlohmann::json waves_json(const RunReader& run, double from) {
  const SpaceTime st = run.spacetime();
  const SpaceTimeDiagram d = steady_diagram(st.x, st.t, st.h, from);
  nlohmann::json j = {{"from_s", from}, {"samples", d.nt}, {"bins", d.nx},
                      {"dx_m", d.dx},   {"dt_s", d.dt},    {"diagram", st.method}};
  try {
    const Detections det = detect_families(d);
    SpeedPair near; // each detected family's speed is sought near its detection peak
    if (det.down.detected) near.v_down = det.down.speed;
    if (det.up.detected) near.v_up = det.up.speed;
    const WaveSpeeds w = wave_speeds(d, near);
    j["surrogates"] = det.surrogates;
    j["alpha"] = det.alpha;
    j["surface"] = family_json(det.down, w.fft.v_down, w.lines.v_down, d);
    j["upstream"] = family_json(det.up, w.fft.v_up, w.lines.v_up, d);
    // The headline speeds only where detected and resolved.
    auto headline = [&](const nlohmann::json& f) {
      return f["detected"].get<bool>() && f["resolved"].get<bool>() ? f["v_fft_m_per_s"]
                                                                    : nlohmann::json();
    };
    j["v_surface_m_per_s"] = headline(j["surface"]);
    j["v_up_m_per_s"] = headline(j["upstream"]);
  } catch (const std::invalid_argument& e) {
    j["error"] = e.what();
  }
  return j;
}

} // namespace

RunAnalysis analyze_run(const RunReader& run) {
  RunAnalysis out;
  nlohmann::json& j = out.json;
  double t_end = 0;
  for (const auto& name : run.series_names()) {
    const Series s = run.series(name);
    if (!s.t.empty()) t_end = std::max(t_end, s.t.back());
  }
  out.steady_from_s = 0.75 * t_end;
  // A_t from the coarse-grained fields when the run has them; the grain count
  // is then the second method (growth_count).
  const bool cg = run.has_series("heap_area_cg_m2");
  const double length = channel_length(run);
  for (const char* name : {"heap_area_cg_m2", "heap_area_m2"}) {
    if (!run.has_series(name)) continue;
    const bool primary = std::string(name) == heap_area_series(cg);
    const char* key = primary ? "growth" : "growth_count";
    const Series a = run.series(name);
    try {
      const GrowthFit g = fit_growth(a.t, a.value);
      j[key] = growth_json(a, g, length);
      j[key]["series"] = name;
      if (!primary) continue;
      out.growth = g;
      const double from = g.t0_s + 3.0 * g.tau_s;
      std::size_t n_after = 0;
      for (double t : a.t)
        n_after += t >= from;
      if (n_after >= 10) out.steady_from_s = from;
    } catch (const std::invalid_argument& e) {
      j[key] = {{"error", e.what()}, {"series", name}};
    }
  }
  nlohmann::json& st = j["steady"];
  st["from_s"] = out.steady_from_s;
  st["method"] = cg ? "coarse_grained" : "grain_count";
  steady_json(run, st, out.steady_from_s, cg ? "phi_cg_deg" : "phi_deg", "phi_inf_deg");
  steady_json(run, st, out.steady_from_s, cg ? "flow_height_cg_m" : "flow_height_m",
              "flow_height_m");
  steady_json(run, st, out.steady_from_s, "q_out_kg_per_s", "q_out_kg_per_s");
  steady_json(run, st, out.steady_from_s, heap_area_series(cg), "heap_area_m2");
  if (cg) {
    steady_json(run, st, out.steady_from_s, "phi_cg_residual_m", "surface_fit_residual_m");
    steady_json(run, st, out.steady_from_s, "heap_area_m2", "heap_area_count_m2");
    steady_json(run, st, out.steady_from_s, "heap_area_cg_half_m2", "heap_area_half_threshold_m2");
    steady_json(run, st, out.steady_from_s, "heap_area_cg_double_m2",
                "heap_area_double_threshold_m2");
  }
  if (st.contains("phi_inf_deg") && st["phi_inf_deg"].is_number())
    st["tan_phi_inf"] = std::tan(st["phi_inf_deg"].get<double>() * std::numbers::pi / 180.0);
  if (run.has_spacetime()) j["waves"] = waves_json(run, out.steady_from_s);
  return out;
}

RunAnalysis analyze_dir(const std::string& dir) {
  const RunReader run(dir);
  RunAnalysis a = analyze_run(run);
  write_json_atomically(dir + "/analysis.json", a.json);
  return a;
}

} // namespace hf
