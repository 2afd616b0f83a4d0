#include "Chart.hpp"

#include <vtkAxis.h>
#include <vtkBrush.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkColorTransferFunction.h>
#include <vtkContextActor.h>
#include <vtkContextScene.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotHistogram2D.h>
#include <vtkPlotPoints.h>
#include <vtkPointData.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>

namespace hf::render {
namespace {

void style_axis(vtkAxis* axis, const std::string& title, int font) {
  axis->SetTitle(title);
  axis->GetTitleProperties()->SetFontSize(font);
  axis->GetTitleProperties()->SetColor(0, 0, 0);
  axis->GetTitleProperties()->BoldOff();
  axis->GetLabelProperties()->SetFontSize(font - 2);
  axis->GetLabelProperties()->SetColor(0, 0, 0);
  axis->GetPen()->SetColor(0, 0, 0);
  axis->GetGridPen()->SetColor(225, 225, 225);
}

vtkSmartPointer<vtkChartXY> make_chart(const ChartSpec& spec, int font) {
  auto chart = vtkSmartPointer<vtkChartXY>::New();
  chart->SetTitle(spec.title);
  chart->GetTitleProperties()->SetFontSize(font + 2);
  chart->GetTitleProperties()->SetColor(0, 0, 0);
  style_axis(chart->GetAxis(vtkAxis::BOTTOM), spec.x_label, font);
  style_axis(chart->GetAxis(vtkAxis::LEFT), spec.y_label, font);
  for (const Curve& c : spec.curves) {
    const std::size_t n = std::min(c.x.size(), c.y.size());
    vtkNew<vtkTable> table;
    vtkNew<vtkDoubleArray> xs, ys;
    xs->SetName("x");
    ys->SetName(c.label.empty() ? " " : c.label.c_str());
    for (std::size_t i = 0; i < n; ++i) {
      if (spec.log_y && !(c.y[i] > 0)) continue; // a log axis cannot show y <= 0
      xs->InsertNextValue(c.x[i]);
      ys->InsertNextValue(c.y[i]);
    }
    table->AddColumn(xs);
    table->AddColumn(ys);
    vtkPlot* plot = chart->AddPlot(c.points ? vtkChart::POINTS : vtkChart::LINE);
    plot->SetInputData(table, 0, 1);
    plot->SetColor(c.color[0], c.color[1], c.color[2], 255);
    plot->SetWidth(c.width);
    plot->SetLabel(c.label);
    plot->SetLegendVisibility(!c.label.empty()); // error bars and guides stay out of the legend
    if (c.points)
      if (auto* pp = vtkPlotPoints::SafeDownCast(plot)) pp->SetMarkerSize(c.width * 3);
  }
  if (spec.log_y) chart->GetAxis(vtkAxis::LEFT)->SetLogScale(true);
  if (spec.x_range) {
    chart->GetAxis(vtkAxis::BOTTOM)->SetBehavior(vtkAxis::FIXED);
    chart->GetAxis(vtkAxis::BOTTOM)->SetRange((*spec.x_range)[0], (*spec.x_range)[1]);
  }
  if (spec.y_range) {
    chart->GetAxis(vtkAxis::LEFT)->SetBehavior(vtkAxis::FIXED);
    // In data units: a log axis keeps its range as log10 internally.
    chart->GetAxis(vtkAxis::LEFT)->SetUnscaledRange((*spec.y_range)[0], (*spec.y_range)[1]);
  }
  const auto labelled = std::count_if(spec.curves.begin(), spec.curves.end(),
                                      [](const Curve& c) { return !c.label.empty(); });
  chart->SetShowLegend(spec.legend && labelled > 1);
  if (chart->GetShowLegend()) chart->GetLegend()->GetLabelProperties()->SetFontSize(font - 2);
  return chart;
}

vtkContextScene* fresh_scene(Canvas& canvas) {
  vtkRenderer* renderer = canvas.fresh_renderer();
  vtkNew<vtkContextActor> actor;
  vtkContextScene* scene = actor->GetScene();
  scene->SetRenderer(renderer);
  renderer->AddActor(actor);
  return scene;
}

} // namespace

void draw_chart(Canvas& canvas, const ChartSpec& chart, const std::optional<ChartSpec>& inset,
                const InsetPlacement& place) {
  const int font = std::max(10, canvas.height() / 36);
  vtkContextScene* scene = fresh_scene(canvas);
  scene->AddItem(make_chart(chart, font));
  if (inset) {
    auto small = make_chart(*inset, std::max(9, font - 4));
    small->SetAutoSize(false);
    small->SetSize(
        vtkRectf(float(place.left * canvas.width()), float(place.bottom * canvas.height()),
                 float(place.width * canvas.width()), float(place.height * canvas.height())));
    small->SetShowLegend(false);
    small->GetBackgroundBrush()->SetColor(255, 255, 255, 255);
    scene->AddItem(small);
  }
}

void draw_image_chart(Canvas& canvas, const ImageSpec& spec) {
  const int font = std::max(10, canvas.height() / 36);
  vtkContextScene* scene = fresh_scene(canvas);
  const auto nx = static_cast<int>(spec.x.size()), ny = static_cast<int>(spec.y.size());
  vtkNew<vtkImageData> image;
  image->SetDimensions(std::max(nx, 1), std::max(ny, 1), 1);
  const double dx = nx > 1 ? (spec.x.back() - spec.x.front()) / (nx - 1) : 1.0;
  const double dy = ny > 1 ? (spec.y.back() - spec.y.front()) / (ny - 1) : 1.0;
  image->SetOrigin(nx ? spec.x.front() : 0.0, ny ? spec.y.front() : 0.0, 0.0);
  image->SetSpacing(dx, dy, 1.0);
  image->AllocateScalars(VTK_DOUBLE, 1);
  auto* px = static_cast<double*>(image->GetScalarPointer());
  const std::size_t total = std::size_t(std::max(nx, 1)) * std::size_t(std::max(ny, 1));
  double sum2 = 0;
  for (std::size_t i = 0; i < total; ++i) {
    px[i] = i < spec.values.size() && std::isfinite(spec.values[i]) ? spec.values[i] : 0.0;
    sum2 += px[i] * px[i];
  }
  double limit = spec.limit;
  if (!(limit > 0)) limit = 2.5 * std::sqrt(sum2 / double(total));
  if (!(limit > 0)) limit = 1.0;
  vtkNew<vtkColorTransferFunction> grey;
  grey->AddRGBPoint(-limit, 0, 0, 0);
  grey->AddRGBPoint(limit, 1, 1, 1);
  grey->ClampingOn();

  vtkNew<vtkChartXY> chart;
  chart->SetTitle(spec.title);
  chart->GetTitleProperties()->SetFontSize(font + 2);
  chart->GetTitleProperties()->SetColor(0, 0, 0);
  style_axis(chart->GetAxis(vtkAxis::BOTTOM), spec.x_label, font);
  style_axis(chart->GetAxis(vtkAxis::LEFT), spec.y_label, font);
  chart->GetAxis(vtkAxis::BOTTOM)->SetGridVisible(false);
  chart->GetAxis(vtkAxis::LEFT)->SetGridVisible(false);
  vtkNew<vtkPlotHistogram2D> plot;
  plot->SetInputData(image);
  plot->SetTransferFunction(grey);
  chart->AddPlot(plot);
  // Axes to the image's extent (a cell is centred on its sample).
  chart->GetAxis(vtkAxis::BOTTOM)->SetBehavior(vtkAxis::FIXED);
  chart->GetAxis(vtkAxis::BOTTOM)
      ->SetRange(image->GetOrigin()[0], image->GetOrigin()[0] + dx * std::max(nx, 1));
  chart->GetAxis(vtkAxis::LEFT)->SetBehavior(vtkAxis::FIXED);
  chart->GetAxis(vtkAxis::LEFT)
      ->SetRange(image->GetOrigin()[1], image->GetOrigin()[1] + dy * std::max(ny, 1));
  scene->AddItem(chart);
}

} // namespace hf::render
