#pragma once
// Line and point plots drawn with VTK's charts (vtkChartXY) through the same
// offscreen canvas as the snapshots, with an optional inset chart.
#include "Canvas.hpp"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace hf::render {

struct Curve {
  std::vector<double> x, y;
  std::string label;
  std::array<unsigned char, 3> color{31, 119, 180};
  bool points = false; // markers instead of a line
  float width = 2.0f;  // line width or marker size [px]
};

struct ChartSpec {
  std::string title, x_label, y_label;
  std::vector<Curve> curves;
  bool log_y = false;
  bool legend = true;
  std::optional<std::array<double, 2>> x_range, y_range; // default: fit the data
};

struct InsetPlacement {
  double left = 0.55, bottom = 0.18, width = 0.38, height = 0.38; // fractions of the canvas
};

// Draws the chart (and the inset) on the canvas, replacing what was there.
void draw_chart(Canvas& canvas, const ChartSpec& chart,
                const std::optional<ChartSpec>& inset = std::nullopt,
                const InsetPlacement& place = {});

// An image plot: values(k, b) = values[k * x.size() + b] at (x[b], y[k]), grey
// scale from -limit (black) to +limit (white); the paper's Fig. 5.
struct ImageSpec {
  std::string title, x_label, y_label;
  std::vector<double> x, y, values;
  double limit = 0; // [units of values]; 0: 2.5 standard deviations
};
void draw_image_chart(Canvas& canvas, const ImageSpec& image);

} // namespace hf::render
