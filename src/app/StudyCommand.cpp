#include "app/StudyCommand.hpp"

#include "app/DemoCommand.hpp"
#include "app/RunAnalysis.hpp"
#include "app/RunCommand.hpp"
#include "app/Summary.hpp"
#include "io/AtomicFile.hpp"
#include "render/Chart.hpp"

#include <fmt/core.h>

#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

namespace hf {
namespace {
namespace fs = std::filesystem;

struct Setting {
  std::string label;             // e.g. "t_c/dt = 20"
  std::vector<std::string> sets; // overrides
  bool reference = false;        // the finest run of its case
  // The setting this one is compared with instead of the analytic value or
  // the reference (its label): the same run in double, for a mixed-precision row.
  std::string against;
};

struct Observable {
  std::string name, unit;
  // Reads the value from a run directory's summary.json and analysis.json.
  std::function<double(const nlohmann::json& summary, const nlohmann::json& analysis)> read;
  double analytic = NAN; // NaN: compare with the case's reference run
};

struct Case {
  std::string name, scene;
  std::vector<std::string> base; // overrides for every setting
  std::vector<Setting> settings;
  std::vector<Observable> observables;
  bool analyze = false;
};

double obs(const nlohmann::json& s, const char* k) {
  const auto& o = s.at("observables");
  return o.contains(k) && o[k].is_number() ? o[k].get<double>() : NAN;
}
double group(const nlohmann::json& a, const char* g, const char* k) {
  return a.contains(g) && a[g].contains(k) && a[g][k].is_number() ? a[g][k].get<double>() : NAN;
}

// k_n softened by each factor (e fixed: the damping follows k_n), and the
// skin halved and doubled, for a case whose scene has this k_n [N/m] and skin [m].
void add_softening_and_skin(std::vector<Setting>& out, double k_n, double skin,
                            const std::vector<int>& factors) {
  for (int f : factors)
    out.push_back(
        {fmt::format("k_n / {}", f), {fmt::format("contact.k_n={}", k_n / f)}, false, ""});
  for (double x : {0.5, 2.0})
    out.push_back(
        {fmt::format("skin x {}", x), {fmt::format("neighbor.skin={}", skin * x)}, false, ""});
}

// The pair law in float ([numerics] precision = "mixed", docs/precision.md)
// at the time-step ratio of the double setting `against`, compared with it.
Setting mixed_at(const Setting& against) {
  Setting m{"mixed precision, " + against.label, against.sets, false, against.label};
  m.sets.push_back("numerics.precision=mixed");
  return m;
}

// The reference run again with another seed (grains placed otherwise): its
// error is the spread between trajectories, which a setting's error must
// exceed to be told from it.
Setting another_seed(const Setting& reference) {
  Setting s{"another seed, " + reference.label, reference.sets, false, ""};
  s.sets.push_back("scene.seed=1001");
  return s;
}

std::vector<Setting> dt_settings(const std::vector<int>& ratios, int reference) {
  std::vector<Setting> out;
  for (int r : ratios) {
    Setting s{fmt::format("t_c/dt = {}", r),
              {fmt::format("time.steps_per_collision={}", r)},
              r == reference,
              ""};
    if (r < 10) s.sets.push_back("time.allow_coarse_dt=true");
    out.push_back(s);
  }
  return out;
}

std::vector<Case> cases(bool quick) {
  std::vector<Case> c;
  // 1. Binary collision against the analytic e and t_c (e = 0.4), and an
  //    elastic one (e = 1) whose lost energy 1 - e^2 is the integrator's.
  {
    Case b{"binary_collision", find_scene("binary_collision"), {}, {}, {}, false};
    b.settings = dt_settings({10, 20, 50, 100, 200}, 0);
    b.settings.push_back(mixed_at(b.settings[2])); // t_c/dt = 50
    b.settings.push_back(mixed_at(b.settings[4])); // t_c/dt = 200
    b.observables = {
        {"restitution e", "", [](auto& s, auto&) { return obs(s, "restitution"); }, 0.4},
        {"contact time t_c", "s", [](auto& s, auto&) { return obs(s, "contact_duration_s"); },
         2.6475e-5}};
    c.push_back(b);
    Case e = b;
    e.name = "elastic_collision";
    e.base = {"contact.restitution=1.0"};
    e.observables = {{"energy kept e^2", "",
                      [](auto& s, auto&) {
                        const double r = obs(s, "restitution");
                        return r * r;
                      },
                      1.0}};
    c.push_back(e);
  }
  // 2. The settle box: bed height and kinetic energy left, against the
  //    finest run. Softening keeps e and the time-step ratio.
  {
    Case sb{"settle_box", find_scene("settle_box"), {}, {}, {}, false};
    sb.base = {quick ? "time.duration=0.4" : "time.duration=1.0"};
    sb.settings = dt_settings(quick ? std::vector<int>{10, 20, 50, 100}
                                    : std::vector<int>{10, 20, 50, 100, 200},
                              quick ? 100 : 200);
    add_softening_and_skin(sb.settings, 1e4, 0.00015, {4, 16, 64});
    sb.settings.push_back(mixed_at(sb.settings[quick ? 3 : 4])); // the reference's t_c/dt
    sb.settings.push_back(another_seed(sb.settings[quick ? 3 : 4]));
    // The bed's height only: its residual largest speed (1e-5 to 1e-3 m/s)
    // measures how far it has come to rest, not an error of the method.
    sb.observables = {
        {"bed top", "m", [](auto& s, auto&) { return obs(s, "packing_top_m"); }, NAN}};
    c.push_back(sb);
  }
  // 3. ssh_quick: the heap's observables against the finest run.
  {
    Case q{"ssh_quick", find_scene("ssh_quick"), {}, {}, {}, true};
    // About 3 tau (tau ~ 1.7 s after a 0.7 s onset) in quick mode: tau needs
    // the plateau in the window; the full mode runs the scene's 10 s.
    q.base = {quick ? "time.duration=6.0" : "time.duration=10.0"};
    q.settings =
        dt_settings(quick ? std::vector<int>{20, 50, 100} : std::vector<int>{10, 20, 50, 100, 200},
                    quick ? 100 : 200);
    add_softening_and_skin(q.settings, 4e3, 0.0012,
                           quick ? std::vector<int>{4, 16} : std::vector<int>{4, 16, 64});
    q.settings.push_back(mixed_at(q.settings[quick ? 2 : 4])); // the reference's t_c/dt
    q.settings.push_back(another_seed(q.settings[quick ? 2 : 4]));
    q.observables = {
        {"phi_inf", "deg", [](auto&, auto& a) { return group(a, "steady", "phi_inf_deg"); }, NAN},
        {"tau", "s", [](auto&, auto& a) { return group(a, "growth", "tau_s"); }, NAN},
        {"m_out", "kg", [](auto& s, auto&) { return obs(s, "m_out_kg"); }, NAN}};
    c.push_back(q);
  }
  return c;
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return in ? nlohmann::json::parse(in, nullptr, false) : nlohmann::json();
}

} // namespace

namespace {

// One setting of a case as run: its wall time [s] and observables.
struct Done {
  const Setting* s;
  double wall;
  std::vector<double> values;
};

// Every setting of the case, run unless its folder has a summary already.
std::vector<Done> run_case(const Case& c, const StudyOptions& o) {
  std::vector<Done> done;
  for (const Setting& s : c.settings) {
    std::string tag = s.label;
    for (char& ch : tag)
      if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    const std::string dir = (fs::path(o.out) / c.name / tag).string();
    if (!fs::exists(fs::path(dir) / "summary.json")) {
      fmt::print("study accuracy: {} at {}\n", c.name, s.label);
      std::fflush(stdout);
      RunOptions ro;
      ro.scene = c.scene;
      ro.out = dir;
      ro.sets = c.base;
      ro.sets.insert(ro.sets.end(), s.sets.begin(), s.sets.end());
      ro.threads = o.threads;
      ro.progress = false;
      run_scene(ro);
      if (c.analyze) analyze_dir(dir);
    }
    const auto summary = read_json(fs::path(dir) / "summary.json");
    const auto analysis = read_json(fs::path(dir) / "analysis.json");
    Done d{&s, summary.value("wall_seconds", NAN), {}};
    for (const auto& ob : c.observables)
      d.values.push_back(ob.read(summary, analysis));
    done.push_back(d);
  }
  return done;
}

// The case's table on the page and its rows in accuracy.json; its curves
// (relative error against log10 wall time) for the Pareto plot.
void report_case(const Case& c, const std::vector<Done>& done, std::string& md,
                 nlohmann::json& result, std::vector<render::Curve>& curves, std::size_t& color) {
  static const std::array<std::array<unsigned char, 3>, 6> colors{{{31, 119, 180},
                                                                   {214, 39, 40},
                                                                   {44, 160, 44},
                                                                   {148, 103, 189},
                                                                   {255, 127, 14},
                                                                   {23, 190, 207}}};
  const Done* ref = nullptr;
  for (const auto& d : done)
    if (d.s->reference) ref = &d;
  const auto named = [&](const std::string& label) -> const Done* {
    for (const auto& d : done)
      if (d.s->label == label) return &d;
    return nullptr;
  };
  md += fmt::format("\n## {}\n\n| setting | wall s | speed-up |", c.name);
  for (const auto& ob : c.observables)
    md += fmt::format(" {} | error |", ob.name + (ob.unit.empty() ? "" : " [" + ob.unit + "]"));
  md += "\n|---|---|---|";
  for (std::size_t k = 0; k < c.observables.size(); ++k)
    md += "---|---|";
  md += "\n";
  std::vector<render::Curve> case_curves(c.observables.size());
  for (std::size_t k = 0; k < c.observables.size(); ++k)
    case_curves[k] = {
        {}, {}, c.name + ": " + c.observables[k].name, colors[color++ % colors.size()], true, 2.0f};
  for (const auto& d : done) {
    const Done* base = d.s->against.empty() ? ref : named(d.s->against);
    // Below a second of wall time the start-up dominates: no speed-up then.
    const double speedup = base && base->wall >= 1.0 ? base->wall / d.wall : NAN;
    md += fmt::format("| {}{} | {:.3g} | {} |", d.s->label, d.s->reference ? " *" : "", d.wall,
                      std::isfinite(speedup) ? fmt::format("{:.2f}", speedup) : "-");
    nlohmann::json row{{"case", c.name}, {"setting", d.s->label}, {"wall_s", d.wall}};
    for (std::size_t k = 0; k < c.observables.size(); ++k) {
      const auto& ob = c.observables[k];
      const double truth = !d.s->against.empty()        ? (base ? base->values[k] : NAN)
                           : std::isfinite(ob.analytic) ? ob.analytic
                           : ref                        ? ref->values[k]
                                                        : NAN;
      const double err = std::abs(d.values[k] - truth) / std::abs(truth);
      const bool is_ref = d.s->reference && !std::isfinite(ob.analytic);
      md += fmt::format(" {:.6g} | {} |", d.values[k],
                        is_ref               ? "-"
                        : std::isfinite(err) ? fmt::format("{:.2e}", err)
                                             : "n/a");
      row[ob.name] = {
          {"value", std::isfinite(d.values[k]) ? nlohmann::json(d.values[k]) : nlohmann::json()},
          {"error", std::isfinite(err) && !is_ref ? nlohmann::json(err) : nlohmann::json()}};
      if (!is_ref && std::isfinite(err) && err > 0 && std::isfinite(d.wall)) {
        case_curves[k].x.push_back(std::log10(d.wall));
        case_curves[k].y.push_back(err);
      }
    }
    md += "\n";
    result.push_back(row);
  }
  for (auto& cc : case_curves)
    if (!cc.x.empty()) curves.push_back(cc);
}

// The Pareto plot: relative error (log) against log10 of the wall time.
void draw_pareto(const std::vector<render::Curve>& curves, const std::string& png) {
  render::Canvas canvas(1100, 700);
  render::ChartSpec chart{"Error against wall time, every case and setting",
                          "log10(wall time [s])",
                          "relative error",
                          curves,
                          true,
                          true,
                          {},
                          {}};
  // A log axis needs its range given (VTK autoscales it in log space wrongly).
  double lo = 1e300, hi = 0;
  for (const auto& c : curves)
    for (double e : c.y) {
      lo = std::min(lo, e);
      hi = std::max(hi, e);
    }
  // Three decades above the data hold the legend, which VTK draws opaque in
  // the top right corner: over the data it hid every point it covered.
  if (hi > 0)
    chart.y_range = std::array<double, 2>{std::pow(10.0, std::floor(std::log10(lo))),
                                          std::pow(10.0, std::ceil(std::log10(hi)) + 3)};
  // And the x axis spans all the points, with half a decade to spare.
  double left = 1e300, right = -1e300;
  for (const auto& c : curves)
    for (double x : c.x) {
      left = std::min(left, x);
      right = std::max(right, x);
    }
  if (left <= right)
    chart.x_range =
        std::array<double, 2>{std::floor(2 * left) / 2 - 0.5, std::ceil(2 * right) / 2 + 0.5};
  render::draw_chart(canvas, chart);
  canvas.write_png(png);
}

} // namespace

nlohmann::json run_accuracy_study(const StudyOptions& o) {
  nlohmann::json result = nlohmann::json::array();
  std::string md = fmt::format("<!-- generated by `{}`: do not edit by hand -->\n", o.command_line);
  md += "# What accuracy costs in time\n\n";
  md += fmt::format("Generated by `{}` ({} mode, {} threads).\n", o.command_line,
                    o.quick ? "quick" : "full", o.threads > 0 ? std::to_string(o.threads) : "all");
  md += "Each case is run at every setting; the error is relative, against the analytic value "
        "where there is one and against the finest run of the case (marked *) otherwise. "
        "Speed-up is the reference run's wall time over the setting's (not given under a second, "
        "where start-up dominates). A \"mixed "
        "precision\" row runs the pair contacts' law in float ([numerics] precision = "
        "\"mixed\", docs/precision.md): its error and speed-up are against the double run it "
        "names, at the same time step, so they are what the precision alone costs and buys. "
        "An \"another seed\" row is the reference run with its grains placed otherwise: its "
        "error is the spread between two trajectories of the same method, and an error below "
        "it is not one the case can resolve. Wall times of one run vary by about 10 % between "
        "repeats on a 2-core machine (ssh_quick for 6 s at t_c/dt = 50, alternated: double 48.8 "
        "and 52.0 s, mixed 53.6 and 48.1 s), so a speed-up between 0.9 and 1.1 is no measured "
        "difference.\n";
  std::vector<render::Curve> curves;
  std::size_t color = 0;
  for (const Case& c : cases(o.quick))
    report_case(c, run_case(c, o), md, result, curves, color);
  const fs::path doc(o.doc);
  const std::string png = (doc.parent_path() / "accuracy_pareto.png").string();
  draw_pareto(curves, png);
  md += fmt::format("\n![error against wall time]({})\n",
                    doc.parent_path().empty() ? png : fs::path(png).filename().string());
  fs::create_directories(doc.parent_path().empty() ? fs::path(".") : doc.parent_path());
  write_file_atomically(o.doc, md, "the accuracy page");
  write_json_atomically(o.out + "/accuracy.json", result);
  return result;
}

} // namespace hf
