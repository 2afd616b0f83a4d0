#include "app/DemoCommand.hpp"

#include "app/HtmlReport.hpp"
#include "app/RenderCommand.hpp"
#include "app/RunAnalysis.hpp"
#include "app/RunCommand.hpp"
#include "app/Summary.hpp"
#include "core/Error.hpp"
#include "io/AtomicFile.hpp"
#include "io/RunReader.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

namespace hf {
namespace {
namespace fs = std::filesystem;

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return {};
  return nlohmann::json::parse(in, nullptr, false);
}

std::string num(const nlohmann::json& j, const char* fmt_spec, double scale = 1.0) {
  if (!j.is_number()) return "n/a";
  return fmt::format(fmt::runtime(fmt_spec), j.get<double>() * scale);
}

const nlohmann::json& at(const nlohmann::json& j, const char* a, const char* b) {
  static const nlohmann::json none;
  if (!j.contains(a) || !j[a].is_object() || !j[a].contains(b)) return none;
  return j[a][b];
}

// The page around the table: what ran and how, the scene as it ran, and the
// figures embedded (the movie is linked beside the page).
void write_report_page(const std::string& dir, const nlohmann::json& summary,
                       const std::string& rows, const nlohmann::json& render_report,
                       const std::string& command) {
  std::string figures;
  // A run without frames renders nothing: render_report is then null.
  const auto files = render_report.is_object()
                         ? render_report.value("files", nlohmann::json::array())
                         : nlohmann::json::array();
  for (const auto& f : files) {
    const fs::path p = f["path"].get<std::string>();
    const std::string rel = html_escape(fs::relative(p, dir).string());
    if (p.extension() == ".png")
      figures += html_figure(p.string(), fs::relative(p, dir).string());
    else
      figures += fmt::format("<p>Movie (beside this page): <a href=\"{0}\">{0}</a></p>\n"
                             "<video src=\"{0}\" width=\"640\" controls></video>\n",
                             rel);
  }
  std::string scene_text;
  try {
    scene_text = RunReader(dir).scene_text();
  } catch (const std::exception&) {
    scene_text = "(run.h5 unreadable)";
  }
  const std::string scene = summary.value("scene", std::string("?"));
  const std::string html =
      html_page_start("heapflow: " + scene) +
      fmt::format("<h1>Super Stable Heap growth: {}</h1>\n"
                  "<p>{} particles, {} steps ({:.2f} s simulated) in {:.0f} s on {} threads "
                  "({:.3g} particle-steps/s). Made by <code>{}</code>; numbers in "
                  "<code>analysis.json</code> and <code>summary.json</code> beside this page."
                  "</p>\n<table><tr><th>quantity</th><th>measured</th><th>how</th></tr>\n{}"
                  "</table>\n<h2>Figures</h2>\n{}<h2>The scene as it ran</h2>\n"
                  "<p><code>{}</code></p>\n<pre>{}</pre>\n",
                  html_escape(scene), summary.value("particles", 0), summary.value("steps", 0),
                  summary.value("simulated_time_s", 0.0), summary.value("wall_seconds", 0.0),
                  threads_used(summary), summary.value("particle_steps_per_second", 0.0),
                  html_escape(command), rows, figures,
                  html_escape(summary.value("scene_file", std::string())),
                  html_escape(scene_text)) +
      html_page_end();
  write_file_atomically((fs::path(dir) / "report.html").string(), html, "the report");
}

} // namespace

std::string find_scene(const std::string& name) {
  for (const fs::path& dir : {fs::path("scenes"), fs::path(HEAPFLOW_SOURCE_DIR) / "scenes"}) {
    const fs::path p = dir / (name + ".toml");
    if (fs::exists(p)) return p.string();
  }
  throw InputError("scene " + name + ": not found in ./scenes or " HEAPFLOW_SOURCE_DIR "/scenes");
}

// The seed-to-seed spread measured for this scene by an ensemble whose
// ensemble.json is committed under docs/ensembles/<scene>.json (made by
// `heapflow run scenes/<scene>.toml --seeds N`): one run cannot measure it.
template <class Row> void ensemble_rows(Row& row, const std::string& scene) {
  const fs::path p = fs::path(HEAPFLOW_SOURCE_DIR) / "docs" / "ensembles" / (scene + ".json");
  const auto e = read_json(p);
  if (!e.is_object() || !e.contains("quantities")) return;
  const auto& q = e["quantities"];
  const auto spread = [&](const char* key, const char* spec, double scale, const char* unit) {
    if (!q.contains(key)) return std::string("n/a");
    return num(q[key].value("mean", nlohmann::json()), spec, scale) + " &plusmn; " +
           num(q[key].value("stderr", nlohmann::json()), spec, scale) + unit +
           " (standard deviation " + num(q[key].value("stddev", nlohmann::json()), spec, scale) +
           unit + ")";
  };
  const std::string where = fmt::format(
      "ensemble of {} seeds of this scene, docs/ensembles/{}.json", e["seeds"].size(), scene);
  row("tau over seeds", spread("tau_s", "{:.3f}", 1.0, " s"),
      "mean &plusmn; standard error, " + where);
  row("phi_inf over seeds", spread("phi_inf_deg", "{:.2f}", 1.0, "&deg;"), where);
  row("h over seeds", spread("flow_height_m", "{:.1f}", 1e3, " mm"), where);
}

// The growth fit's rows. A fit is reported only when it resolves the law:
// converged, R^2 >= 0.9, and enough samples (16) for the block bootstrap's
// error bar; otherwise its numbers (a tau of a few samples with an error of
// 1e27 s) would be noise dressed as a result.
template <class Row> void growth_rows(Row& row, const nlohmann::json& a, const std::string& scene) {
  const auto& g = a.contains("growth") ? a["growth"] : nlohmann::json();
  const auto& boot = g.contains("bootstrap") ? g["bootstrap"] : nlohmann::json();
  const std::string method = g.value("series", std::string("heap_area_m2")) == "heap_area_cg_m2"
                                 ? "A_t from the coarse-grained fields"
                                 : "A_t from the static-grain count";
  const bool resolved =
      g.value("converged", false) && g.value("r2", 0.0) >= 0.9 && boot.contains("tau_stderr_s");
  if (!resolved) {
    row("tau (growth time)", "not resolved",
        fmt::format("the fit of A_t = A_inf (1 - exp(-(t - t0)/tau)) ({}) has R&sup2; = {} over {} "
                    "samples; a result needs R&sup2; &ge; 0.9 and 16 samples for its error bar. "
                    "The run is too short, or its heap did not grow.",
                    method, num(at(a, "growth", "r2"), "{:.3f}"), g.value("samples", 0)));
    return;
  }
  row("tau (growth time)",
      num(at(a, "growth", "tau_s"), "{:.3f}") + " &plusmn; " +
          num(at(g, "bootstrap", "tau_stderr_s"), "{:.3f}") + " s",
      "fit of A_t = A_inf (1 - exp(-(t - t0)/tau)), " + method +
          ". One run: the &plusmn; is a block bootstrap of its residuals (blocks of " +
          num(boot.contains("block_samples") ? boot["block_samples"] : nlohmann::json(), "{:.0f}") +
          " samples), which understates the seed-to-seed spread (docs/analysis.md); the fit's "
          "own error, " +
          num(at(a, "growth", "tau_fit_stderr_s"), "{:.3f}") +
          " s, assumes independent samples and is no error bar. This tau is one sample.");
  ensemble_rows(row, scene);
  row("A_inf",
      num(at(a, "growth", "a_inf_m2"), "{:.1f}", 1e4) + " &plusmn; " +
          num(at(g, "bootstrap", "a_inf_stderr_m2"), "{:.1f}", 1e4) + " cm&sup2;",
      "block bootstrap");
  if (a.contains("growth_count"))
    row("tau by the grain count",
        num(at(a, "growth_count", "tau_s"), "{:.3f}") + " &plusmn; " +
            num(at(a["growth_count"], "bootstrap", "tau_stderr_s"), "{:.3f}") + " s",
        "the second method: static grains' volume / (0.6 W)");
  row("t0 (heap onset)", num(at(a, "growth", "t0_s"), "{:.3f}") + " s", "");
  row("R&sup2; of the growth fit", num(at(a, "growth", "r2"), "{:.4f}"),
      fmt::format("{} samples from t = {} s", g.value("samples", 0),
                  num(at(a, "growth", "window_start_s"), "{:.2f}")));
  row("semi-log linearity (R&sup2;)", num(at(a, "growth", "semilog_r2"), "{:.3f}"),
      "ln((A_inf - A_t)/A_inf) against t from t0 until A_t first reaches 0.9 A_inf");
  row("gamma = 1/tau", num(at(a, "growth", "gamma_per_s"), "{:.3f}") + " 1/s", "");
  row("Gamma = L&sup2;/(2 tau)",
      num(at(a, "growth", "big_gamma_m2_per_s"), "{:.4g}") + " m&sup2;/s", "");
}

void write_report(const std::string& dir, const nlohmann::json& render_report,
                  const std::string& command) {
  const auto summary = read_json(fs::path(dir) / "summary.json");
  const auto a = read_json(fs::path(dir) / "analysis.json");
  std::string rows;
  auto row = [&](const std::string& what, const std::string& value, const std::string& note) {
    rows += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td></tr>\n", what, value, note);
  };
  growth_rows(row, a, summary.value("scene", std::string()));
  const auto steady_row = [&](const char* what, const char* key, const char* spec, double scale,
                              const char* unit) {
    const std::string se = std::string(key) + "_bootstrap_stderr";
    row(what,
        num(at(a, "steady", key), spec, scale) + " &plusmn; " +
            num(at(a, "steady", se.c_str()), spec, scale) + unit,
        "mean over the steady window from t = " + num(at(a, "steady", "from_s"), "{:.2f}") +
            " s; &plusmn; block bootstrap of the mean (one run)");
  };
  steady_row("phi_inf", "phi_inf_deg", "{:.2f}", 1.0, "&deg;");
  steady_row("h (flow height)", "flow_height_m", "{:.1f}", 1e3, " mm");
  steady_row("Q_out (steady)", "q_out_kg_per_s", "{:.2f}", 1.0, " kg/s");
  if (a.contains("steady") && a["steady"].contains("heap_area_half_threshold_m2"))
    row("A_t at half / twice the static threshold",
        num(at(a, "steady", "heap_area_half_threshold_m2"), "{:.1f}", 1e4) + " / " +
            num(at(a, "steady", "heap_area_double_threshold_m2"), "{:.1f}", 1e4) + " cm&sup2;",
        "against " + num(at(a, "steady", "heap_area_m2"), "{:.1f}", 1e4) +
            " cm&sup2;: the heap creeps, so where it ends depends on the threshold");
  const auto& waves = a.contains("waves") ? a["waves"] : nlohmann::json();
  for (const char* fam : {"surface", "upstream"}) {
    const auto& f = waves.contains(fam) ? waves[fam] : nlohmann::json();
    const std::string name = std::string(fam) == "surface" ? "v_surface" : "v_up";
    const bool shown = f.value("detected", false) && f.value("resolved", false);
    const std::string none = std::string(fam) == "surface" ? "no surface features detected"
                                                           : "no upstream waves detected";
    row(name,
        shown ? num(f.contains("v_fft_m_per_s") ? f["v_fft_m_per_s"] : nlohmann::json(), "{:.3f}") +
                    " m/s"
              : none,
        f.value("verdict", std::string("no space-time diagram")) +
            "; p = " + num(f.contains("p_value") ? f["p_value"] : nlohmann::json(), "{:.2g}") +
            " against " + std::to_string(waves.value("surrogates", 0)) +
            " phase-randomised surrogates (detected below " +
            num(waves.contains("alpha") ? waves["alpha"] : nlohmann::json(), "{:.0e}") +
            "); peak / 99th percentile of the surrogates " +
            num(f.contains("peak_over_p99") ? f["peak_over_p99"] : nlohmann::json(), "{:.2f}") +
            (shown ? "; line fit " + num(f["v_line_fit_m_per_s"], "{:.3f}") + " m/s" : ""));
  }
  write_report_page(dir, summary, rows, render_report, command);
}

nlohmann::json run_demo(const DemoOptions& o) {
  RunOptions run;
  run.scene = o.scene.empty() ? find_scene("ssh_quick") : o.scene;
  run.out = o.out;
  run.threads = o.threads;
  fmt::print("demo 1/3: simulating {} into {}\n", run.scene, o.out);
  std::fflush(stdout);
  const auto summary = run_scene(run);
  fmt::print("demo: {} particles, {} steps in {:.0f} s\n", summary["particles"].get<std::size_t>(),
             summary["steps"].get<std::int64_t>(), summary["wall_seconds"].get<double>());
  fmt::print("demo 2/3: analysing\n");
  const RunAnalysis a = analyze_dir(o.out);
  fmt::print("demo 3/3: rendering\n");
  std::fflush(stdout);
  RenderOptions r;
  r.dir = o.out;
  r.out = o.out + "/figures";
  r.analysis = &a;
  if (o.movie) r.movie = o.out + "/figures/movie.mp4";
  const auto rendered = render_run(r);
  write_report(o.out, rendered, o.command);
  nlohmann::json j;
  j["analysis"] = a.json;
  j["render"] = rendered;
  j["report"] = o.out + "/report.html";
  return j;
}

} // namespace hf
