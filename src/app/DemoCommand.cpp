#include "app/DemoCommand.hpp"

#include "app/RenderCommand.hpp"
#include "app/RunAnalysis.hpp"
#include "app/RunCommand.hpp"
#include "core/Error.hpp"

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

} // namespace

std::string find_scene(const std::string& name) {
  for (const fs::path& dir : {fs::path("scenes"), fs::path(HEAPFLOW_SOURCE_DIR) / "scenes"}) {
    const fs::path p = dir / (name + ".toml");
    if (fs::exists(p)) return p.string();
  }
  throw InputError("scene " + name + ": not found in ./scenes or " HEAPFLOW_SOURCE_DIR "/scenes");
}

void write_report(const std::string& dir, const nlohmann::json& render_report) {
  const auto summary = read_json(fs::path(dir) / "summary.json");
  const auto a = read_json(fs::path(dir) / "analysis.json");
  std::string rows;
  auto row = [&](const std::string& what, const std::string& value, const std::string& note) {
    rows += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td></tr>\n", what, value, note);
  };
  const auto& g = a.contains("growth") ? a["growth"] : nlohmann::json();
  row("tau (growth time)",
      num(at(a, "growth", "tau_s"), "{:.3f}") + " &plusmn; " +
          num(at(a, "growth", "tau_stderr_s"), "{:.3f}") + " s",
      "fit of A_t = A_inf (1 - exp(-(t - t0)/tau))");
  row("A_inf", num(at(a, "growth", "a_inf_m2"), "{:.1f}", 1e4) + " cm&sup2;", "");
  row("t0 (heap onset)", num(at(a, "growth", "t0_s"), "{:.3f}") + " s", "");
  row("R&sup2; of the growth fit", num(at(a, "growth", "r2"), "{:.4f}"),
      fmt::format("{} samples from t = {} s", g.value("samples", 0),
                  num(at(a, "growth", "window_start_s"), "{:.2f}")));
  row("semi-log linearity (R&sup2;)", num(at(a, "growth", "semilog_r2"), "{:.3f}"),
      "ln((A_inf - A_t)/A_inf) against t while A_t &lt; 0.9 A_inf");
  row("gamma = 1/tau", num(at(a, "growth", "gamma_per_s"), "{:.3f}") + " 1/s", "");
  row("Gamma = L&sup2;/(2 tau)",
      num(at(a, "growth", "big_gamma_m2_per_s"), "{:.4g}") + " m&sup2;/s", "");
  row("phi_inf", num(at(a, "steady", "phi_inf_deg"), "{:.1f}") + "&deg;",
      "steady window from t = " + num(at(a, "steady", "from_s"), "{:.2f}") + " s");
  row("h (flow height)", num(at(a, "steady", "flow_height_m"), "{:.1f}", 1e3) + " mm", "");
  row("Q_out (steady)", num(at(a, "steady", "q_out_kg_per_s"), "{:.2f}") + " kg/s", "");
  const auto& waves = a.contains("waves") ? a["waves"] : nlohmann::json();
  for (const char* key : {"v_surface_m_per_s", "v_up_m_per_s"})
    row(std::string(key).substr(0, std::string(key).find("_m_per_s")),
        num(at(a, "waves", key), "{:.3f}") + " m/s",
        "angular FFT; line fit: " + num(at(waves, "line_fit", key), "{:.3f}") + " m/s");
  std::string images;
  for (const auto& f : render_report.value("files", nlohmann::json::array())) {
    const fs::path p = f["path"].get<std::string>();
    const std::string rel = fs::relative(p, dir).string();
    if (p.extension() == ".png")
      images += fmt::format(
          "<figure><img src=\"{0}\" width=\"640\"><figcaption>{0}</figcaption></figure>\n", rel);
    else
      images += fmt::format("<p>Movie: <a href=\"{0}\">{0}</a></p>\n<video src=\"{0}\" "
                            "width=\"640\" controls></video>\n",
                            rel);
  }
  const std::string html = fmt::format(
      R"(<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>heapflow: {scene}</title>
<style>body{{font-family:sans-serif;max-width:1400px;margin:2em}} td{{padding:2px 10px}}
table{{border-collapse:collapse}} tr:nth-child(even){{background:#f3f3f3}} figure{{display:inline-block}}</style>
</head><body>
<h1>Super Stable Heap growth: {scene}</h1>
<p>{particles} particles, {steps} steps ({sim:.2f} s simulated) in {wall:.0f} s on {threads} threads
({rate:.3g} particle-steps/s). Scene: <code>{file}</code>. Numbers: <code>analysis.json</code>, <code>summary.json</code>.</p>
<table><tr><th>quantity</th><th>measured</th><th>how</th></tr>
{rows}</table>
<h2>Figures</h2>
{images}
</body></html>
)",
      fmt::arg("scene", summary.value("scene", std::string("?"))),
      fmt::arg("particles", summary.value("particles", 0)),
      fmt::arg("steps", summary.value("steps", 0)),
      fmt::arg("sim", summary.value("simulated_time_s", 0.0)),
      fmt::arg("wall", summary.value("wall_seconds", 0.0)),
      fmt::arg("threads", summary.value("threads", 0)),
      fmt::arg("rate", summary.value("particle_steps_per_second", 0.0)),
      fmt::arg("file", summary.value("scene_file", std::string())), fmt::arg("rows", rows),
      fmt::arg("images", images));
  const fs::path tmp = fs::path(dir) / "report.html.tmp";
  std::ofstream(tmp) << html;
  fs::rename(tmp, fs::path(dir) / "report.html");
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
  write_report(o.out, rendered);
  nlohmann::json j;
  j["analysis"] = a.json;
  j["render"] = rendered;
  j["report"] = o.out + "/report.html";
  return j;
}

} // namespace hf
