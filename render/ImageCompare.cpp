#include "ImageCompare.hpp"

#include <vtkImageData.h>
#include <vtkImageDifference.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <filesystem>
#include <stdexcept>

namespace hf::render {

vtkSmartPointer<vtkImageData> read_png(const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error("no image " + path);
  vtkNew<vtkPNGReader> r;
  r->SetFileName(path.c_str());
  r->Update();
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->DeepCopy(r->GetOutput());
  return out;
}

ImageComparison compare_images(vtkImageData* test, vtkImageData* baseline) {
  ImageComparison c;
  int a[3], b[3];
  test->GetDimensions(a);
  baseline->GetDimensions(b);
  c.same_size = a[0] == b[0] && a[1] == b[1] &&
                test->GetNumberOfScalarComponents() == baseline->GetNumberOfScalarComponents();
  if (!c.same_size) return c;
  vtkNew<vtkImageDifference> diff;
  diff->SetInputData(test);
  diff->SetImageData(baseline);
  diff->SetThreshold(16); // colour levels per channel ignored as rasteriser noise
  diff->AllowShiftOn();
  diff->AveragingOn();
  diff->Update();
  c.error = diff->GetThresholdedError();
  c.difference = vtkSmartPointer<vtkImageData>::New();
  c.difference->DeepCopy(diff->GetOutput());
  return c;
}

} // namespace hf::render
