#include "app/RunAnalysis.hpp"

#include "analysis/Steady.hpp"
#include "analysis/WaveSpeeds.hpp"
#include "app/Summary.hpp"

#include <cmath>
#include <numbers>

namespace hf {
namespace {

nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

double channel_length(const RunReader& run) {
  const auto j = nlohmann::json::parse(run.scene_resolved());
  if (j.contains("geometry") && j["geometry"].contains("channel"))
    return j["geometry"]["channel"].value("length_m", 0.0);
  return 0.0;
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
  if (run.has_series("heap_area_m2")) {
    const Series a = run.series("heap_area_m2");
    try {
      const GrowthFit g = fit_growth(a.t, a.value);
      out.growth = g;
      const double length = channel_length(run);
      j["growth"] = {{"a_inf_m2", number(g.a_inf_m2)},
                     {"a_inf_stderr_m2", number(g.a_inf_stderr_m2)},
                     {"tau_s", number(g.tau_s)},
                     {"tau_stderr_s", number(g.tau_stderr_s)},
                     {"t0_s", number(g.t0_s)},
                     {"t0_stderr_s", number(g.t0_stderr_s)},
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
      if (length > 0) j["growth"]["big_gamma_m2_per_s"] = number(length * length / (2 * g.tau_s));
      const double from = g.t0_s + 3.0 * g.tau_s;
      std::size_t n_after = 0;
      for (double t : a.t)
        n_after += t >= from;
      if (n_after >= 10) out.steady_from_s = from;
    } catch (const std::invalid_argument& e) {
      j["growth"] = {{"error", e.what()}};
    }
  }
  j["steady"]["from_s"] = out.steady_from_s;
  auto steady = [&](const char* series, const char* key, double scale) {
    if (!run.has_series(series)) return;
    const Series s = run.series(series);
    try {
      const WindowMean w = window_mean(s.t, s.value, out.steady_from_s);
      j["steady"][key] = number(w.mean * scale);
      j["steady"][std::string(key) + "_stddev"] = number(w.stddev * scale);
    } catch (const std::invalid_argument&) {
    }
  };
  steady("phi_deg", "phi_inf_deg", 1.0);
  steady("flow_height_m", "flow_height_m", 1.0);
  steady("q_out_kg_per_s", "q_out_kg_per_s", 1.0);
  steady("heap_area_m2", "heap_area_m2", 1.0);
  if (j["steady"].contains("phi_inf_deg") && !j["steady"]["phi_inf_deg"].is_null())
    j["steady"]["tan_phi_inf"] =
        std::tan(j["steady"]["phi_inf_deg"].get<double>() * std::numbers::pi / 180.0);

  if (run.has_spacetime()) {
    const SpaceTime st = run.spacetime();
    SpaceTimeDiagram d = steady_diagram(st.x, st.t, st.h, out.steady_from_s);
    try {
      const WaveSpeeds w = wave_speeds(d);
      j["waves"] = {
          {"v_surface_m_per_s", number(w.fft.v_down)},
          {"v_up_m_per_s", number(w.fft.v_up)},
          {"fft",
           {{"v_surface_m_per_s", number(w.fft.v_down)}, {"v_up_m_per_s", number(w.fft.v_up)}}},
          {"line_fit",
           {{"v_surface_m_per_s", number(w.lines.v_down)},
            {"v_up_m_per_s", number(w.lines.v_up)},
            {"ridges_down", w.lines.ridges_down},
            {"ridges_up", w.lines.ridges_up}}},
          {"from_s", out.steady_from_s},
          {"samples", d.nt},
          {"bins", d.nx}};
    } catch (const std::invalid_argument& e) {
      j["waves"] = {{"error", e.what()}};
    }
  }
  return out;
}

RunAnalysis analyze_dir(const std::string& dir) {
  const RunReader run(dir);
  RunAnalysis a = analyze_run(run);
  write_json_atomically(dir + "/analysis.json", a.json);
  return a;
}

} // namespace hf
