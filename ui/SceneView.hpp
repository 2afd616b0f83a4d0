#pragma once
// What the window shows of the session, drawn offscreen by render/ with the
// same code as `heapflow render` (Snapshot, Figures) and read back as RGB.
#include "app/SteerSession.hpp"
#include "render/Canvas.hpp"
#include "render/SceneGeometry.hpp"

#include <cstdint>
#include <vector>

namespace hf::ui {

struct Image {
  std::vector<std::uint8_t> rgb; // top row first
  int width = 0, height = 0;
};

class SceneView {
public:
  SceneView(int width, int height, int chart_width, int chart_height);
  // The grains coloured by the session's field, side view, lab frame.
  const Image& draw_scene(const steer::Session& s);
  // A_t so far (the series `analyse` fits) with the last growth fit (Fig. 2a's layout).
  const Image& draw_growth(const steer::Session& s);

private:
  render::Canvas m_scene_canvas, m_chart_canvas;
  Image m_scene, m_chart;
};

// The scene's walls as they are now, its gravity and its extent.
render::SceneGeometry geometry_of(const steer::Session& s);

} // namespace hf::ui
