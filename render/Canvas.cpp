#include "Canvas.hpp"

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace hf::render {

Canvas::Canvas(int width, int height)
    : m_width(width), m_height(height), m_context(make_osmesa_context(width, height)) {
  m_window = vtkGenericOpenGLRenderWindow::New();
  m_window->SetSize(width, height);
  m_window->SetOffScreenRendering(1);
  m_window->SetMultiSamples(0);
  m_window->SetReadyForRendering(true);
  m_window->SetIsCurrent(true);
  m_window->SetForceMaximumHardwareLineWidth(1);
}

Canvas::~Canvas() {
  m_context->make_current();
  m_window->Finalize();
  m_window->Delete();
}

vtkRenderer* Canvas::fresh_renderer() {
  m_window->GetRenderers()->RemoveAllItems();
  vtkNew<vtkRenderer> r;
  r->SetBackground(1, 1, 1);
  m_window->AddRenderer(r);
  return r; // the window holds the reference
}

vtkSmartPointer<vtkImageData> Canvas::capture() {
  m_context->make_current();
  m_window->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(m_window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->ShouldRerenderOff(); // just rendered: a second render would double the cost
  grab->Update();
  vtkSmartPointer<vtkImageData> out = vtkSmartPointer<vtkImageData>::New();
  out->DeepCopy(grab->GetOutput());
  return out;
}

void Canvas::write_png(const std::string& path) {
  render::write_png(capture(), path);
}

void Canvas::write_grey_png(const std::string& path) {
  auto rgb = capture();
  auto grey = vtkSmartPointer<vtkImageData>::New();
  grey->SetDimensions(m_width, m_height, 1);
  grey->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  const auto* px = static_cast<const std::uint8_t*>(rgb->GetScalarPointer());
  auto* g = static_cast<std::uint8_t*>(grey->GetScalarPointer());
  for (std::size_t k = 0; k < std::size_t(m_width) * std::size_t(m_height); ++k)
    g[k] = std::uint8_t(
        std::lround(0.299 * px[3 * k] + 0.587 * px[3 * k + 1] + 0.114 * px[3 * k + 2]));
  render::write_png(grey, path);
}

std::vector<std::uint8_t> Canvas::rgb_top_down() {
  auto image = capture();
  auto* px = static_cast<const std::uint8_t*>(image->GetScalarPointer());
  const std::size_t row = std::size_t(m_width) * 3;
  std::vector<std::uint8_t> out(row * std::size_t(m_height));
  for (int y = 0; y < m_height; ++y)
    std::memcpy(out.data() + row * std::size_t(y), px + row * std::size_t(m_height - 1 - y), row);
  return out;
}

vtkSmartPointer<vtkImageData> image_from_rgb(const std::uint8_t* rgb, int width, int height) {
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(width, height, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  std::memcpy(image->GetScalarPointer(), rgb, std::size_t(width) * std::size_t(height) * 3);
  return image;
}

void write_png(vtkImageData* image, const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  vtkNew<vtkPNGWriter> w;
  w->SetFileName(path.c_str());
  w->SetInputData(image);
  w->SetCompressionLevel(4); // level 9 costs 3x the time for a few % smaller files
  w->Write();
  if (w->GetErrorCode() != 0) throw std::runtime_error("cannot write " + path);
}

} // namespace hf::render
