#pragma once
// Reads a run directory's run.h5 (docs/data-format.md) into plain arrays:
// the frames, the series, the h(x,t) diagram and the scene. render/ and
// analysis consumers use this and never the simulation (ARCHITECTURE.md, io/).
#include "io/FrameView.hpp"
#include "io/H5Handle.hpp"
#include "observe/FieldObserver.hpp"
#include "observe/SeriesStore.hpp" // hf::Series: t and value

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace hf {

// h(x, t): h[k * x.size() + b] is the flow height in bin b at time t[k] [m].
struct SpaceTime {
  std::vector<double> x, t, h; // columns [m], samples [s], h[k * x.size() + b] [m]
  std::string method;          // "coarse_grained" (/spacetime/h_cg) or "grain_count" (/spacetime/h)
};

class RunReader {
public:
  // Opens DIR/run.h5 read-only; throws hf::InputError naming the file.
  explicit RunReader(const std::string& dir);
  std::size_t frame_count() const { return m_frames.size(); }
  FrameView frame(std::size_t index) const;
  // The coarse-grained fields of a frame, when the run has [observe.fields];
  // the shapes are checked against the grid's axes.
  std::optional<FieldSnapshot> frame_fields(std::size_t index) const;
  std::vector<std::string> series_names() const;
  bool has_series(const std::string& name) const;
  Series series(const std::string& name) const;
  bool has_spacetime() const;
  SpaceTime spacetime() const;
  std::string scene_text() const;
  std::string scene_resolved() const;                // JSON text (heapflow info --json)
  const std::string& path() const { return m_path; } // run.h5

private:
  std::string m_path;
  h5::Handle m_file;
  std::vector<std::string> m_frames; // group names, in order
};

} // namespace hf
