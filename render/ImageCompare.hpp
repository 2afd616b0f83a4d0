#pragma once
// Image regression: a rendered image against a baseline PNG, the way VTK's
// own tests do it (vtkImageDifference: per-pixel colour error after allowing
// a one-pixel shift and 3x3 averaging, summed over pixels above a threshold,
// then averaged). llvmpipe differs by a few colour levels between CPU models,
// so a small tolerance is needed; a real change (another colour map, a moved
// grain) gives errors one or two orders larger (tests/render/RenderTest.cpp).
#include <vtkSmartPointer.h>

#include <string>

class vtkImageData;

namespace hf::render {

struct ImageComparison {
  bool same_size = false;
  double error = 0; // vtkImageDifference's thresholded error [colour levels per pixel]
  vtkSmartPointer<vtkImageData> difference;
};

vtkSmartPointer<vtkImageData> read_png(const std::string& path); // throws if unreadable
ImageComparison compare_images(vtkImageData* test, vtkImageData* baseline);

} // namespace hf::render
