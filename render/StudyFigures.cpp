#include "StudyFigures.hpp"

#include "Chart.hpp"
#include "analysis/GrowthFit.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

namespace hf::render {
namespace {
// Tableau's first colours, one per group or curve.
constexpr std::array<std::array<unsigned char, 3>, 6> kColors{
    {{31, 119, 180}, {214, 39, 40}, {44, 160, 44}, {148, 103, 189}, {255, 127, 14}, {140, 86, 75}}};
constexpr std::array<unsigned char, 3> kGrey{90, 90, 90};

std::array<unsigned char, 3> color(std::size_t k) {
  return kColors[k % kColors.size()];
}

// The inset of Fig. 2b: each curve's (A_inf - A_t)/A_inf from t0 on.
ChartSpec semilog_inset(const std::vector<GrowthCurve>& curves) {
  ChartSpec semi{"", "t - t0 [s]", "(A_inf - A_t)/A_inf", {}, true, false, {}, {}};
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const GrowthCurve& g = curves[c];
    if (g.tau <= 0 || g.a_inf <= 0) continue;
    Curve d{{}, {}, "", color(c), true, 1.0f};
    for (std::size_t i = 0; i < g.t.size(); ++i)
      if (g.t[i] >= g.t0) {
        d.x.push_back(g.t[i] - g.t0);
        d.y.push_back((g.a_inf - g.area[i]) / g.a_inf);
      }
    semi.curves.push_back(d);
  }
  semi.y_range = std::array<double, 2>{1e-2, 1.0};
  return semi;
}
} // namespace

void growth_curves_figure(Canvas& canvas, const std::vector<GrowthCurve>& curves,
                          const std::string& png) {
  ChartSpec main{"Heap area in the paper's channels (Fig. 2b)",
                 "t [s]",
                 "A_t [cm^2]",
                 {},
                 false,
                 true,
                 {},
                 {}};
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const GrowthCurve& g = curves[c];
    Curve data{g.t, {}, g.label, color(c), false, 1.5f};
    for (double a : g.area)
      data.y.push_back(a * 1e4);
    main.curves.push_back(data);
    if (g.tau <= 0 || g.t.empty()) continue;
    Curve model{{}, {}, "", kGrey, false, 1.5f};
    for (int k = 0; k <= 100; ++k) {
      const double t = g.t0 + (g.t.back() - g.t0) * k / 100.0;
      model.x.push_back(t);
      model.y.push_back(growth_model(t, g.a_inf, g.tau, g.t0) * 1e4);
    }
    main.curves.push_back(model);
  }
  draw_chart(canvas, main, semilog_inset(curves), {0.52, 0.16, 0.40, 0.40});
  if (!png.empty()) canvas.write_png(png);
}

void study_figure(Canvas& canvas, const std::string& title, const std::string& x_label,
                  const std::string& y_label, const std::vector<StudyPoint>& points,
                  const std::optional<LinearFit>& line, const std::string& png) {
  ChartSpec c{title, x_label, y_label, {}, false, true, {}, {}};
  std::map<std::string, std::size_t> group_index;
  for (const auto& p : points)
    group_index.emplace(p.group, group_index.size());
  for (const auto& [name, k] : group_index) {
    Curve marks{{}, {}, name, color(k), true, 3.0f};
    for (const auto& p : points)
      if (p.group == name) {
        marks.x.push_back(p.x);
        marks.y.push_back(p.y);
        // The error bars: one short line each way (standard errors over seeds).
        c.curves.push_back({{p.x - p.x_err, p.x + p.x_err}, {p.y, p.y}, "", color(k), false, 1.5f});
        c.curves.push_back({{p.x, p.x}, {p.y - p.y_err, p.y + p.y_err}, "", color(k), false, 1.5f});
      }
    c.curves.push_back(marks);
  }
  if (line && !points.empty()) {
    double hi = 0;
    for (const auto& p : points)
      hi = std::max(hi, p.x + p.x_err);
    Curve l{
        {0.0, hi * 1.1},
        {line->intercept, line->intercept + line->slope * hi * 1.1},
        fmt::format("fit: {:.3g} + {:.3g} x, R^2 = {:.3f}", line->intercept, line->slope, line->r2),
        kGrey,
        false,
        1.5f};
    c.curves.push_back(l);
  }
  draw_chart(canvas, c);
  if (!png.empty()) canvas.write_png(png);
}

} // namespace hf::render
