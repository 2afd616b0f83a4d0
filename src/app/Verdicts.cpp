#include "app/Verdicts.hpp"

#include "analysis/LinearFit.hpp"
#include "app/Ensemble.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <set>
#include <stdexcept>

namespace hf {
namespace {

std::optional<double> num(const nlohmann::json& row, const char* key) {
  if (!row.contains(key) || !row[key].is_number()) return std::nullopt;
  return row[key].get<double>();
}

nlohmann::json claim(const std::string& what, const std::string& paper, const std::string& measured,
                     const std::string& verdict, const std::string& criterion) {
  return {{"claim", what},
          {"paper", paper},
          {"measured", measured},
          {"verdict", verdict},
          {"criterion", criterion}};
}

// A line through (x, y) with 95 % half-widths of both coefficients; nullopt
// (and `why`) with fewer than 3 points or fewer than 2 distinct x.
struct Line {
  LinearFit fit;
  double intercept_ci = 0, slope_ci = 0;
};
std::optional<Line> line_with_intervals(const std::vector<double>& x, const std::vector<double>& y,
                                        std::string& why, std::size_t points = 0) {
  // points: how many study points the rows come from (0: rows that do not say).
  // Seeds of one point scatter around one abscissa: their line is noise
  // (it once "held" with mu_i = 4.5 +- 9.8 from 3 seeds of one point).
  if (points > 0 && points < 3) {
    why = fmt::format("{} runs of {} point{}, 3 points needed for a line", x.size(), points,
                      points == 1 ? "" : "s");
    return std::nullopt;
  }
  if (x.size() < 3) {
    why = fmt::format("{} run{} with the quantities, 3 needed", x.size(), x.size() == 1 ? "" : "s");
    return std::nullopt;
  }
  if (std::set<double>(x.begin(), x.end()).size() < 2) {
    why = "every run has the same abscissa: no slope to fit";
    return std::nullopt;
  }
  Line l;
  l.fit = fit_line(x, y);
  const double t = student_t_975(int(x.size()) - 2);
  l.intercept_ci = t * l.fit.intercept_stderr;
  l.slope_ci = t * l.fit.slope_stderr;
  return l;
}

// The growth law judged on one A_t series: `r2_key` and `semilog_key` name
// its fit's R^2 and its semi-log line's in the rows.
nlohmann::json growth_claim(const nlohmann::json& runs, const char* r2_key, const char* semilog_key,
                            const std::string& what) {
  double r2 = 1, semilog = 1;
  std::size_t n = 0;
  for (const auto& r : runs) {
    const auto a = num(r, r2_key), b = num(r, semilog_key);
    if (!a || !b) continue;
    r2 = std::min(r2, *a);
    semilog = std::min(semilog, *b);
    ++n;
  }
  const std::string crit = "R^2 >= 0.95 of the fit and >= 0.9 of the semi-log line, every run";
  const std::string paper = "every run on the law; semi-log insets straight";
  if (n == 0)
    return claim(what, paper, "no run has a growth fit", "cannot tell (no growth fit)", crit);
  const std::string m = fmt::format(
      "over {} runs: smallest R^2 {:.4f}, smallest semi-log R^2 {:.3f}", n, r2, semilog);
  if (r2 >= 0.95 && semilog >= 0.9) return claim(what, paper, m, "holds", crit);
  return claim(
      what, paper, m,
      fmt::format("does not hold (R^2 down to {:.3f}, semi-log R^2 down to {:.3f})", r2, semilog),
      crit);
}

nlohmann::json flat_surface_claim(const nlohmann::json& runs, double d) {
  double worst = 0;
  std::size_t n = 0;
  for (const auto& r : runs)
    if (const auto res = num(r, "surface_fit_residual_m")) {
      worst = std::max(worst, *res / d);
      ++n;
    }
  const std::string what = "the heap's surface stays flat (section 2)";
  const std::string crit =
      "rms residual of the line fitted to the heap's surface below d, every run";
  if (n == 0)
    return claim(what, "flat during growth", "no run has the surface fit",
                 "cannot tell (no surface fit)", crit);
  const std::string m = fmt::format("largest mean rms residual {:.2f} d over {} runs", worst, n);
  return claim(what, "flat during growth", m,
               worst < 1 ? "holds" : fmt::format("does not hold ({:.2f} d)", worst), crit);
}

nlohmann::json tan_phi_claim(const nlohmann::json& runs, const PaperNumbers& p) {
  std::vector<double> x, y;
  std::set<std::string> names;
  for (const auto& r : runs) {
    const auto t = num(r, "tan_phi_inf"), h = num(r, "flow_height_m"), w = num(r, "width_m");
    if (t && h && w && *w > 0) {
      x.push_back(*h / *w);
      y.push_back(*t);
      if (r.contains("point")) names.insert(r["point"].get<std::string>());
    }
  }
  const std::string what = "tan(phi_inf) = mu_i + mu_w h/W with the paper's mu_i, mu_w";
  const std::string paper =
      fmt::format("mu_i = {:.3f} (tan 23.3 deg), mu_w = {:.3f} (tan 33.7 deg)", p.mu_i, p.mu_w);
  const std::string crit = "R^2 >= 0.9, and both of the paper's values inside the 95 % intervals";
  std::string why;
  const auto l = line_with_intervals(x, y, why, names.size());
  if (!l) return claim(what, paper, why, "cannot tell (" + why + ")", crit);
  const LinearFit& f = l->fit;
  const std::string m = fmt::format("mu_i = {:.3f} +- {:.3f}, mu_w = {:.3f} +- {:.3f} (95 %), "
                                    "R^2 = {:.3f}, {} runs",
                                    f.intercept, l->intercept_ci, f.slope, l->slope_ci, f.r2, f.n);
  const bool in_i = std::abs(f.intercept - p.mu_i) <= l->intercept_ci;
  const bool in_w = std::abs(f.slope - p.mu_w) <= l->slope_ci;
  if (f.r2 >= 0.9 && in_i && in_w) return claim(what, paper, m, "holds", crit);
  std::string by;
  if (f.r2 < 0.9) by += fmt::format("R^2 {:.3f}", f.r2);
  if (!in_i)
    by += fmt::format("{}mu_i off by {:+.3f}", by.empty() ? "" : "; ", f.intercept - p.mu_i);
  if (!in_w) by += fmt::format("{}mu_w off by {:+.3f}", by.empty() ? "" : "; ", f.slope - p.mu_w);
  return claim(what, paper, m, "does not hold (" + by + ")", crit);
}

// gamma against a flow height per run: `h_of(row)` gives it, or nullopt.
nlohmann::json
gamma_line_claim(const nlohmann::json& runs, const std::string& what,
                 const std::function<std::optional<double>(const nlohmann::json&)>& h_of) {
  std::vector<double> x, y;
  std::set<std::string> names;
  for (const auto& r : runs) {
    const auto g = num(r, "gamma_per_s"), h = h_of(r);
    if (g && h) {
      x.push_back(*h);
      y.push_back(*g);
      if (r.contains("point")) names.insert(r["point"].get<std::string>());
    }
  }
  const std::string paper = "gamma linear in h through the origin";
  const std::string crit = "slope's 95 % interval above 0, intercept's containing 0, R^2 >= 0.9";
  std::string why;
  const auto l = line_with_intervals(x, y, why, names.size());
  if (!l) return claim(what, paper, why, "cannot tell (" + why + ")", crit);
  const LinearFit& f = l->fit;
  const std::string m = fmt::format("gamma = ({:.3g} +- {:.2g}) + ({:.3g} +- {:.2g}) h [1/s, h in "
                                    "m] (95 %), R^2 = {:.3f}, {} runs",
                                    f.intercept, l->intercept_ci, f.slope, l->slope_ci, f.r2, f.n);
  const bool slope_pos = f.slope - l->slope_ci > 0;
  // An exact line has no interval: an intercept of the fit's round-off is 0.
  double y_max = 0;
  for (double v : y)
    y_max = std::max(y_max, std::abs(v));
  const bool through_0 = std::abs(f.intercept) <= l->intercept_ci + 1e-12 * y_max;
  if (slope_pos && through_0 && f.r2 >= 0.9) return claim(what, paper, m, "holds", crit);
  std::string by;
  if (!slope_pos) by += "slope not above 0";
  if (!through_0)
    by += fmt::format("{}intercept {:.3g} 1/s, {:.1f} half-widths from 0", by.empty() ? "" : "; ",
                      f.intercept,
                      l->intercept_ci > 0 ? std::abs(f.intercept) / l->intercept_ci : INFINITY);
  if (f.r2 < 0.9) by += fmt::format("{}R^2 {:.3f}", by.empty() ? "" : "; ", f.r2);
  return claim(what, paper, m, "does not hold (" + by + ")", crit);
}

nlohmann::json gamma_claim(const nlohmann::json& runs) {
  return gamma_line_claim(runs, "gamma = 1/tau is proportional to h, no saturation (Fig. 4b)",
                          [](const nlohmann::json& r) { return num(r, "flow_height_m"); });
}

// The paper does not measure h: it computes it from phi_inf by its Eq. (1),
// h = W (tan(phi_inf) - mu_i) / mu_w, with the experiments' mu_i and mu_w
// (its section 4), and plots gamma against that h (Fig. 4b). The same claim
// on the same h, so that the paper's own procedure is judged as well.
nlohmann::json gamma_paper_h_claim(const nlohmann::json& runs, const PaperNumbers& p) {
  return gamma_line_claim(
      runs,
      "gamma proportional to h, with h from tan(phi_inf) by the paper's Eq. (1) (Fig. 4b as "
      "plotted)",
      [&](const nlohmann::json& r) -> std::optional<double> {
        const auto t = num(r, "tan_phi_inf"), w = num(r, "width_m");
        if (!t || !w || !(*w > 0)) return std::nullopt;
        return *w * (*t - p.mu_i) / p.mu_w;
      });
}

nlohmann::json speeds_claim(const nlohmann::json& runs, const PaperNumbers& p) {
  std::string ratios;
  std::size_t with_surface = 0, with_both = 0, faster = 0;
  for (const auto& r : runs) {
    const auto s = num(r, "v_surface_m_per_s"), u = num(r, "v_up_m_per_s");
    with_surface += bool(s);
    if (!s || !u) continue;
    ratios += fmt::format("{}{:.2f}", with_both ? ", " : "", *s / *u);
    ++with_both;
    faster += *s > *u;
  }
  const std::string what = "v_surface > v_up (Fig. 5)";
  const std::string paper =
      fmt::format("v_surface = {:.0f} cm/s, v_up = {:.1f} cm/s", 100 * p.v_surface, 100 * p.v_up);
  const std::string crit =
      "both families detected and resolved; v_surface > v_up in every such run";
  if (with_both == 0)
    return claim(what, paper,
                 fmt::format("v_surface detected in {} of {} runs, v_up with it in none",
                             with_surface, runs.size()),
                 "cannot tell (no run in which both families are detected)", crit);
  const std::string m =
      fmt::format("v_surface / v_up in the {} runs with both: {}", with_both, ratios);
  if (faster == with_both) return claim(what, paper, m, "holds", crit);
  return claim(what, paper, m,
               fmt::format("does not hold (v_surface <= v_up in {} of {} runs)", with_both - faster,
                           with_both),
               crit);
}

} // namespace

nlohmann::json claim_row(const nlohmann::json& a) {
  nlohmann::json row = nlohmann::json::object();
  auto copy = [&](const char* group, const char* key, const char* as) {
    if (a.contains(group) && a[group].is_object() && a[group].contains(key))
      row[as] = a[group][key];
  };
  copy("growth", "tau_s", "tau_s");
  copy("growth", "tau_fit_stderr_s", "tau_fit_stderr_s"); // the fit's own: no error bar
  if (a.contains("growth") && a["growth"].contains("bootstrap") &&
      a["growth"]["bootstrap"].contains("tau_stderr_s"))
    row["tau_bootstrap_stderr_s"] = a["growth"]["bootstrap"]["tau_stderr_s"];
  copy("steady", "phi_inf_deg_bootstrap_stderr", "phi_inf_bootstrap_stderr_deg");
  copy("growth", "r2", "growth_r2");
  copy("growth", "semilog_r2", "semilog_r2");
  copy("growth_count", "r2", "growth_count_r2");
  copy("growth_count", "semilog_r2", "growth_count_semilog_r2");
  copy("steady", "surface_fit_residual_m", "surface_fit_residual_m");
  copy("growth", "gamma_per_s", "gamma_per_s");
  copy("steady", "phi_inf_deg", "phi_inf_deg");
  copy("steady", "tan_phi_inf", "tan_phi_inf");
  copy("steady", "flow_height_m", "flow_height_m");
  copy("waves", "v_surface_m_per_s", "v_surface_m_per_s");
  copy("waves", "v_up_m_per_s", "v_up_m_per_s");
  return row;
}

nlohmann::json judge_claims(const nlohmann::json& runs, double diameter,
                            const PaperNumbers& paper) {
  nlohmann::json claims = nlohmann::json::array();
  claims.push_back(growth_claim(runs, "growth_r2", "semilog_r2",
                                "A_t follows A_inf (1 - exp(-(t - t0)/tau)) (Fig. 2b)"));
  claims.push_back(flat_surface_claim(runs, diameter));
  claims.push_back(tan_phi_claim(runs, paper));
  claims.push_back(gamma_claim(runs));
  claims.push_back(speeds_claim(runs, paper));
  claims.push_back(gamma_paper_h_claim(runs, paper)); // appended: earlier indices stay
  // The paper computes A_t "from the number of grains belonging to the SSH"
  // (its section 3): the static-grain count's fit, beside the fields' above.
  claims.push_back(growth_claim(runs, "growth_count_r2", "growth_count_semilog_r2",
                                "A_t counted as the paper counts it (static grains) follows "
                                "A_inf (1 - exp(-(t - t0)/tau)) (Fig. 2b)"));
  return claims;
}

} // namespace hf
