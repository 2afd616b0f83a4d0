#include "ColorMap.hpp"

#include <vtkColorTransferFunction.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>

#include <array>
#include <stdexcept>

namespace hf::render {
namespace {
using Stop = std::array<double, 4>; // position in [0, 1], r, g, b

// Control points: viridis and inferno from matplotlib's published tables
// (van der Walt & Smith, 2015), sampled at 8 points; coolwarm from
// Moreland, "Diverging Color Maps for Scientific Visualization" (2009).
const std::vector<Stop>& stops(const std::string& name) {
  static const std::vector<Stop> viridis = {
      {0.0, 0.267, 0.005, 0.329},   {0.143, 0.275, 0.194, 0.497}, {0.286, 0.213, 0.359, 0.552},
      {0.429, 0.153, 0.498, 0.558}, {0.571, 0.122, 0.633, 0.531}, {0.714, 0.288, 0.758, 0.428},
      {0.857, 0.626, 0.854, 0.224}, {1.0, 0.993, 0.906, 0.144}};
  static const std::vector<Stop> inferno = {
      {0.0, 0.001, 0.000, 0.014},   {0.143, 0.159, 0.044, 0.329}, {0.286, 0.397, 0.083, 0.433},
      {0.429, 0.623, 0.165, 0.388}, {0.571, 0.830, 0.283, 0.258}, {0.714, 0.962, 0.489, 0.083},
      {0.857, 0.982, 0.735, 0.164}, {1.0, 0.988, 0.998, 0.645}};
  static const std::vector<Stop> coolwarm = {
      {0.0, 0.230, 0.299, 0.754}, {0.5, 0.865, 0.865, 0.865}, {1.0, 0.706, 0.016, 0.150}};
  static const std::vector<Stop> grey = {{0.0, 0.0, 0.0, 0.0}, {1.0, 1.0, 1.0, 1.0}};
  if (name == "viridis") return viridis;
  if (name == "inferno") return inferno;
  if (name == "coolwarm") return coolwarm;
  if (name == "grey") return grey;
  throw std::invalid_argument("unknown colour map '" + name +
                              "' (allowed: viridis, coolwarm, grey, inferno)");
}
} // namespace

std::vector<std::string> color_map_names() {
  return {"viridis", "coolwarm", "grey", "inferno"};
}

vtkSmartPointer<vtkLookupTable> make_color_map(const std::string& name, double lo, double hi) {
  const auto& s = stops(name);
  vtkNew<vtkColorTransferFunction> ctf;
  ctf->SetColorSpaceToRGB();
  for (const Stop& p : s)
    ctf->AddRGBPoint(p[0], p[1], p[2], p[3]);
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  lut->SetNumberOfTableValues(256);
  for (int i = 0; i < 256; ++i) {
    double rgb[3];
    ctf->GetColor(i / 255.0, rgb);
    lut->SetTableValue(i, rgb[0], rgb[1], rgb[2], 1.0);
  }
  lut->SetTableRange(lo, hi < lo ? lo : (hi == lo ? lo + 1e-12 : hi));
  lut->SetBelowRangeColor(lut->GetTableValue(0));
  lut->SetAboveRangeColor(lut->GetTableValue(255));
  lut->UseBelowRangeColorOn();
  lut->UseAboveRangeColorOn();
  return lut;
}

} // namespace hf::render
