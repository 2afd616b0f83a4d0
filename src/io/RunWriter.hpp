#pragma once
// DIR/run.h5 and DIR/run.xdmf (docs/data-format.md): the scene, frames of the
// particle state at an interval, every observer's series and the space-time
// grid h(x, t). It is an observer placed after the others, so it writes the
// rows they have just appended. The file is flushed, and the XDMF indexes
// extended, every flush_every_steps and whenever the frames written since the
// last flush reach flush_every_bytes (so the work per frame, and what HDF5
// holds unflushed, stay bounded for any number of frames), and before every
// checkpoint (so a checkpoint never names a frame the file may lose). A run
// killed with SIGKILL leaves a file that opens and holds everything up to the
// last flush.
#include "io/FrameView.hpp"
#include "io/H5Handle.hpp"
#include "io/XdmfIndex.hpp"
#include "observe/FieldObserver.hpp"
#include "observe/Observer.hpp"
#include "observe/SeriesStore.hpp"

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace hf {

// A frame's bytes per grain as written, before compression: position,
// velocity and angular velocity (3 doubles each), speed and radius, id
// (int64), state (uint8) and the vertex list (int32).
inline constexpr std::size_t kFrameBytesPerGrain = 11 * 8 + 8 + 1 + 4;
// ... and its group, nine datasets' headers and attributes: a frame of one
// grain takes 3.0 kB of run.h5 (10,000 frames, 30 MB).
inline constexpr std::size_t kFrameBytesFixed = 4096;

struct RunWriterParams {
  std::string dir;
  std::int64_t frame_every_steps = 0; // 0: no frames
  std::int64_t flush_every_steps = 1; // series are written at least this often
  // ... and frames flushed once this many bytes of them are unflushed: a
  // flush is a fixed cost (about 1 ms); HDF5 holds what is unflushed in
  // memory (1e5 one-grain frames: 197 MB resident with 64 MiB, 162 MB with
  // 16 MiB; 95 MB without frames; docs/data-format.md).
  std::size_t flush_every_bytes = std::size_t(16) << 20;
  // run.h5 is closed and opened again at the first flush after this many
  // frames: HDF5 keeps, while a file is open, structures that grow with the
  // objects written. With it, 1e5 and 3e5 one-grain frames both hold 149 MB
  // (docs/data-format.md).
  std::size_t frames_per_open = 2000;
  std::string scene_text;    // the scene file as read
  std::string resolved_json; // `heapflow info --json` of the scene
  // Called after each frame is written, with the frame and its index
  // (`heapflow run --render-every`).
  std::function<void(const FrameView&, std::size_t)> on_frame;
  // With the scene's [observe.fields]: each frame also holds the
  // coarse-grained fields and both surfaces (frames/NNNNNN/fields).
  std::optional<FieldParams> fields;
};

class RunWriter final : public Observer {
public:
  // resume: open DIR/run.h5 as left by an earlier run; read_state() then
  // drops what was written after the checkpoint.
  RunWriter(const RunWriterParams& p, const SeriesStore& series, bool resume = false);
  ~RunWriter() override;
  std::int64_t interval() const override;
  void observe(const Simulation& sim) override;
  void results(const Simulation&, Results&) const override {}
  std::string name() const override { return "hdf5"; }
  bool resumable() const override { return true; }
  void write_state(std::ostream& out) const override;
  void read_state(std::istream& in) override;
  // Writes the final state as a frame (when frames are on) and flushes.
  void finish(const Simulation& sim);
  // Writes the series' new rows and flushes: what a checkpoint at `step`
  // refers to is then in the file.
  void sync(std::int64_t step);
  std::size_t frames_written() const { return m_frame_count; }
  std::size_t flushes() const { return m_flushes; } // since this writer opened the file
  std::size_t reopens() const { return m_reopens; } // closes and opens since then

private:
  void write_frame(const Simulation& sim);
  void write_fields(hid_t frame, const FieldSnapshot& f);
  void write_series();
  void write_xdmf();
  void flush();
  // After a resume: drop frames and series rows written after the checkpoint.
  void reconcile();
  void open_series_sets();
  void reopen_file();
  std::size_t m_frames_at_reopen = 0, m_reopens = 0;

  struct FrameInfo {
    double time;
    std::size_t count;
  };
  RunWriterParams m_p;
  const SeriesStore& m_series;
  h5::Handle m_file;
  std::size_t m_frame_count = 0;        // frames in run.h5, flushed or not
  std::vector<FrameInfo> m_unindexed;   // the last of them, not in the indexes yet
  XmlIndex m_run_index, m_fields_index; // run.xdmf, fields.xdmf
  std::int64_t m_last_frame_step = -1;
  std::int64_t m_last_sync_step = -1; // -1: at the first observation
  std::size_t m_unflushed_bytes = 0;  // of frames written since the last flush
  std::size_t m_flushes = 0;
  struct SeriesSets {
    h5::AppendableDoubles t, value;
  };
  std::map<std::string, SeriesSets> m_series_sets;
  struct GridSets {
    h5::AppendableDoubles t, rows;
  };
  std::map<std::string, GridSets> m_grid_sets;
};

} // namespace hf
