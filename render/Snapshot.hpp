#pragma once
// Particles as shaded spheres of their true radii, coloured by a field, with
// a colour bar, the simulated time, and the walls: the paper's Fig. 1a (side
// view) or a perspective view.
#include "Canvas.hpp"
#include "SceneGeometry.hpp"
#include "io/RunReader.hpp"

#include <optional>
#include <string>
#include <utility>

namespace hf::render {

struct SnapshotStyle {
  std::string view = "side";   // side (orthographic, along +y) | perspective
  std::string field = "speed"; // FrameView::field names
  std::string color_map = "viridis";
  std::optional<std::pair<double, double>> range; // colour range; default 0..max of the frame
  bool lab_frame = true;   // rotate the scene so gravity points down the image
  bool cull_hidden = true; // side view: skip grains hidden behind the front layers
  bool frozen_grey = true; // frozen grains in grey, not by the field
  bool annotate = true;    // colour bar and time
};

// Draws one frame on the canvas (replacing what was there) and returns the
// number of grains sent to the GPU after culling.
std::size_t draw_snapshot(Canvas& canvas, const SceneGeometry& geometry, const FrameView& frame,
                          const SnapshotStyle& style);

// The indices of grains that can be seen in a side view along +y: for each
// (x, z) cell of the smallest radius, grains whose front (y - r) lies within
// 2 r_max of the nearest front in that cell or its 8 neighbours. Grains
// further back are covered by at least one full layer of grains in front.
std::vector<std::size_t> visible_from_front(const FrameView& frame);

} // namespace hf::render
