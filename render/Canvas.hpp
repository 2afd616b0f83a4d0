#pragma once
// A fixed-size offscreen VTK render window on an OffscreenContext: every
// image heapflow draws (snapshots, diagrams, plots, movie frames) is rendered
// here and read back as RGB.
#include "OffscreenContext.hpp"

#include <vtkSmartPointer.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

class vtkGenericOpenGLRenderWindow;
class vtkImageData;
class vtkRenderer;

namespace hf::render {

class Canvas {
public:
  // Anti-aliasing stays off (no multisampling) so images are repeatable.
  Canvas(int width, int height);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  int width() const { return m_width; }
  int height() const { return m_height; }
  vtkGenericOpenGLRenderWindow* window() const { return m_window; }
  // Removes every renderer, then adds a new full-window one with a white background.
  vtkRenderer* fresh_renderer();
  // Renders and reads the colour buffer back: RGB rows, bottom row first.
  vtkSmartPointer<vtkImageData> capture();
  // Renders and writes a PNG file (throws std::runtime_error on failure).
  void write_png(const std::string& path);
  // One grey channel (the luminance, Rec. 601): a third of the file for a
  // grey figure such as the space-time diagram.
  void write_grey_png(const std::string& path);
  // Renders and returns the RGB bytes, top row first (as video encoders expect).
  std::vector<std::uint8_t> rgb_top_down();
  std::string gl_description() const { return m_context->description(); }

private:
  int m_width, m_height;
  std::unique_ptr<OffscreenContext> m_context;
  vtkGenericOpenGLRenderWindow* m_window = nullptr;
};

void write_png(vtkImageData* image, const std::string& path);
// An RGB image of width x height from bytes in OpenGL's order (bottom row first).
vtkSmartPointer<vtkImageData> image_from_rgb(const std::uint8_t* rgb, int width, int height);

} // namespace hf::render
