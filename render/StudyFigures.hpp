#pragma once
// The paper's figures over a study's points (`heapflow reproduce`): each
// point is an ensemble of seeds, drawn at its mean with its standard error
// over the seeds as error bars in both directions.
#include "Canvas.hpp"
#include "analysis/LinearFit.hpp"

#include <optional>
#include <string>
#include <vector>

namespace hf::render {

struct StudyPoint {
  std::string group; // e.g. "W = 10 R": one colour per group
  double x = 0, x_err = 0, y = 0, y_err = 0;
};

// One growth curve of Fig. 2b: A_t [m^2] against t [s] with its fit.
struct GrowthCurve {
  std::string label;
  std::vector<double> t, area;
  double a_inf = 0, tau = 0, t0 = 0; // the fit; tau <= 0: none
};

// Fig. 2b: A_t against t for each curve with its fit; inset: (A_inf - A_t)/A_inf
// against t - t0 on a log axis.
void growth_curves_figure(Canvas& canvas, const std::vector<GrowthCurve>& curves,
                          const std::string& png);

// Figs. 4a and 4b: points with error bars, one colour per group, and an
// optional fitted line y = intercept + slope x.
void study_figure(Canvas& canvas, const std::string& title, const std::string& x_label,
                  const std::string& y_label, const std::vector<StudyPoint>& points,
                  const std::optional<LinearFit>& line, const std::string& png);

} // namespace hf::render
