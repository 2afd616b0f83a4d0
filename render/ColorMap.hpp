#pragma once
// Named colour maps as VTK lookup tables (256 entries, linear in the value).
#include <vtkSmartPointer.h>

#include <string>
#include <vector>

class vtkLookupTable;

namespace hf::render {

// viridis (default), coolwarm, grey, inferno. Throws std::invalid_argument
// naming the allowed maps for another name.
vtkSmartPointer<vtkLookupTable> make_color_map(const std::string& name, double lo, double hi);
std::vector<std::string> color_map_names();

} // namespace hf::render
