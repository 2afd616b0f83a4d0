#pragma once
// `heapflow render DIR`: snapshots, the space-time diagram, the paper's
// plots and a movie from a run directory, with no display (render/).
#include "io/FrameView.hpp"

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace hf {

struct RunAnalysis;

struct RenderOptions {
  std::string dir;             // run directory
  std::string frames = "last"; // all | last | a frame index
  std::string out;             // figure directory; default DIR/figures
  std::string movie;           // movie file (.mp4, or .ogv); empty: none
  std::string view = "both";   // side | perspective | both (the movie: side unless perspective)
  std::string field = "speed";
  std::string color_map = "viridis";
  std::string range; // "lo:hi"; empty: 0 to the largest value of each frame
  int width = 1280, height = 720;
  double fps = 20;
  bool plots = true;
  bool quiet = false;
  // The run's analysis when the caller has it (heapflow demo), so it is not
  // computed a second time; null: analyse here.
  const RunAnalysis* analysis = nullptr;
};

// Writes the files and returns {files: [{path, bytes}], frame_seconds: ...}.
nlohmann::json render_run(const RenderOptions& options);

// For `heapflow run --render-every N`: a callback that writes the side view
// of each frame it is given to DIR/frames/frame_NNNNNN.png.
std::function<void(const FrameView&, std::size_t)> snapshot_writer(const std::string& dir,
                                                                   const std::string& scene_json);

} // namespace hf
