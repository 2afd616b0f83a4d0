#include "app/ReproduceCommand.hpp"

#include "app/DemoCommand.hpp"
#include "app/RenderCommand.hpp"
#include "app/SweepCommand.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

namespace hf {
namespace {
namespace fs = std::filesystem;

struct Case {
  std::string scene;
  double width_m, rate_per_mm;
  std::string region_max; // the hopper box must span the gap
};

std::vector<Case> cases(bool quick) {
  if (quick) {
    const std::string q = find_scene("ssh_quick");
    return {{q, 0.04, 100.0, "[0.152, 0.04, 0.32]"},
            {q, 0.04, 150.0, "[0.152, 0.04, 0.32]"},
            {q, 0.06, 150.0, "[0.152, 0.06, 0.32]"},
            {q, 0.06, 200.0, "[0.152, 0.06, 0.32]"}};
  }
  // The paper's Fig. 2b channels (L = 200 R, W = 10 R and 20 R at their Q_in)
  // and each at a lower rate, for Figs. 3 and 4.
  const std::string w10 = find_scene("ssh_w10"), w20 = find_scene("ssh_w20");
  return {{w10, 0.04, 160.0, ""},
          {w10, 0.04, 225.0, ""},
          {w20, 0.08, 450.0, ""},
          {w20, 0.08, 650.0, ""}};
}

std::string verdict(bool known, bool holds) {
  return !known ? "cannot tell" : holds ? "holds" : "does not hold";
}

} // namespace

nlohmann::json run_reproduce(const ReproduceOptions& o) {
  std::vector<SweepRun> runs;
  for (const Case& c : cases(o.quick)) {
    SweepRun r;
    r.scene = c.scene;
    r.swept = {fmt::format("channel.width={}", c.width_m),
               fmt::format("hopper.rate_per_mm={}", c.rate_per_mm)};
    r.sets = r.swept;
    if (!c.region_max.empty()) r.sets.push_back("hopper.region_max=" + c.region_max);
    runs.push_back(r);
  }
  SweepOptions so;
  so.threads = o.threads;
  auto sweep = run_sweep_runs(o.out, runs, {"channel.width", "hopper.rate_per_mm"}, so);
  if (sweep.empty()) return {}; // an MPI rank other than 0

  // Per-run figures (no movies) for the report.
  for (const auto& row : sweep["runs"]) {
    RenderOptions r;
    r.dir = row["dir"];
    r.view = "side";
    r.quiet = true;
    render_run(r);
  }
  nlohmann::json claims = nlohmann::json::array();
  // 1. A_t follows 1 - exp(-t/tau).
  double r2_min = 1;
  bool all_r2 = true;
  for (const auto& row : sweep["runs"]) {
    if (!row.contains("growth_r2") || !row["growth_r2"].is_number())
      all_r2 = false;
    else
      r2_min = std::min(r2_min, row["growth_r2"].get<double>());
  }
  claims.push_back({{"claim", "A_t follows A_inf (1 - exp(-t/tau)) (Fig. 2)"},
                    {"paper", "all data on the 1 - exp law; semi-log insets linear"},
                    {"measured", fmt::format("smallest R^2 of the growth fits: {:.4f}", r2_min)},
                    {"verdict", verdict(all_r2, r2_min > 0.98)},
                    {"criterion", "R^2 > 0.98 for every run"}});
  // 2. tan(phi_inf) = mu_i + mu_w h / W.
  const auto& tf = sweep["fits"]["tan_phi_vs_h_over_w"];
  const bool tf_ok = tf.contains("r2") && tf.value("runs", 0) >= 3;
  claims.push_back(
      {{"claim", "tan(phi_inf) is linear in h/W (Taberlet et al. 2003)"},
       {"paper", "mu_i = tan 23.3 deg = 0.431, mu_w = tan 33.7 deg = 0.667 (experiments)"},
       {"measured", tf.contains("r2")
                        ? fmt::format("mu_i = {:.3f}, mu_w = {:.3f}, R^2 = {:.3f} "
                                      "over {} runs",
                                      tf["mu_i"].get<double>(), tf["mu_w"].get<double>(),
                                      tf["r2"].get<double>(), tf["runs"].get<int>())
                        : tf.value("error", std::string("no fit"))},
       {"verdict", verdict(tf_ok, tf_ok && tf["r2"].get<double>() > 0.9)},
       {"criterion", "R^2 > 0.9 over 3 runs or more"}});
  // 3. gamma proportional to h.
  const auto& gf = sweep["fits"]["gamma_vs_h"];
  const bool gf_ok = gf.contains("r2") && gf.value("runs", 0) >= 3;
  claims.push_back(
      {{"claim", "gamma = 1/tau is proportional to h, no saturation (Fig. 4)"},
       {"paper", "gamma linear in h, through the origin within the scatter"},
       {"measured",
        gf.contains("r2")
            ? fmt::format("gamma = {:.3g} + {:.3g} h [1/s], R^2 = {:.3f} over {} runs",
                          gf["intercept_per_s"].get<double>(), gf["slope_per_m_s"].get<double>(),
                          gf["r2"].get<double>(), gf["runs"].get<int>())
            : gf.value("error", std::string("no fit"))},
       {"verdict", verdict(gf_ok, gf_ok && gf["r2"].get<double>() > 0.9 &&
                                      gf["slope_per_m_s"].get<double>() > 0)},
       {"criterion", "positive slope, R^2 > 0.9 over 3 runs or more"}});
  // 4. v_surface > v_up.
  std::string ratios;
  bool all_faster = true, any = false;
  for (const auto& row : sweep["runs"]) {
    if (!row.contains("v_surface_m_per_s") || !row["v_surface_m_per_s"].is_number() ||
        !row.contains("v_up_m_per_s") || !row["v_up_m_per_s"].is_number())
      continue;
    const double q = row["v_surface_m_per_s"].get<double>() / row["v_up_m_per_s"].get<double>();
    ratios += fmt::format("{}{:.2f}", any ? ", " : "", q);
    all_faster = all_faster && q > 1;
    any = true;
  }
  claims.push_back({{"claim", "v_surface > v_up (Fig. 5)"},
                    {"paper", "v_surface = 82 cm/s, v_up = 11.8 cm/s: ratio 6.9"},
                    {"measured", "v_surface / v_up per run (angular FFT): " + ratios},
                    {"verdict", verdict(any, all_faster)},
                    {"criterion", "ratio > 1 in every run"}});
  nlohmann::json out = {{"mode", o.quick ? "quick" : "full"}, {"claims", claims}, {"sweep", sweep}};
  std::ofstream(o.out + "/claims.json") << out.dump(2) << "\n";

  std::string rows, figs;
  for (const auto& c : claims)
    rows += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td><b>{}</b></td><td>{}</td></tr>\n",
                        c["claim"].get<std::string>(), c["paper"].get<std::string>(),
                        c["measured"].get<std::string>(), c["verdict"].get<std::string>(),
                        c["criterion"].get<std::string>());
  for (const char* f : {"tau_phi.png", "gamma_h.png"})
    if (fs::exists(fs::path(o.out) / f)) figs += fmt::format("<img src=\"{}\" width=\"560\">\n", f);
  for (const auto& row : sweep["runs"]) {
    const std::string rel = fs::relative(row["dir"].get<std::string>(), o.out).string();
    figs += fmt::format("<h3>{}</h3>\n", rel);
    for (const char* f : {"growth.png", "outflow.png", "spacetime.png"})
      if (fs::exists(fs::path(row["dir"].get<std::string>()) / "figures" / f))
        figs += fmt::format("<img src=\"{}/figures/{}\" width=\"420\">\n", rel, f);
  }
  std::ofstream(o.out + "/report.html")
      << "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>heapflow reproduce</title>"
         "<style>body{font-family:sans-serif;margin:2em} td,th{padding:3px 8px;text-align:left;"
         "vertical-align:top} tr:nth-child(even){background:#f3f3f3}</style></head><body>\n"
      << fmt::format("<h1>The paper's claims against heapflow ({} mode)</h1>\n",
                     o.quick ? "quick" : "full")
      << "<table><tr><th>claim</th><th>paper</th><th>measured</th><th>verdict</th>"
         "<th>criterion</th></tr>\n"
      << rows << "</table>\n<p>Runs: <code>sweep.csv</code>, <code>sweep.json</code>; "
      << "claims: <code>claims.json</code>.</p>\n"
      << figs << "</body></html>\n";
  return out;
}

} // namespace hf
