#pragma once
// DIR/run.xdmf and DIR/fields.xdmf: the XDMF 3 indexes of run.h5's frames
// (docs/data-format.md). Each is a head, one entry per frame and a tail.
//
// A run adds frames at every flush, so rewriting the whole index each time
// costs the square of the frame count (1,000 frames of one grain: building
// and writing the index was about two thirds of a 27-s run, by perf). An XmlIndex therefore
// appends: one write of the new entries and the tail, over the old tail. A write is replaced whole
// (temporary file and rename) only at the start, or when frames were dropped
// (a resume). A kill in the middle of an append can leave the index torn;
// `heapflow recover` makes both indexes again from run.h5 (rebuild_indexes).
#include <cstddef>
#include <cstdint>
#include <string>

namespace hf {

// The frame k's entry in run.xdmf: `count` grains at `time` seconds.
std::string particle_frame_entry(std::size_t k, double time, std::size_t count);
// The frame k's entry in fields.xdmf: an nx x 1 x nz grid of the fields.
std::string field_frame_entry(std::size_t k, double time, std::size_t nx, std::size_t nz);
// "frames" or "fields": the temporal collection's opening lines.
std::string index_head(const std::string& collection);
extern const char* const kIndexTail;

class XmlIndex {
public:
  XmlIndex(std::string path, std::string head, std::string what);
  // Makes the file head + entries + tail, replacing it whole.
  void rewrite(const std::string& entries);
  // Adds entries before the tail, in place (after a rewrite()).
  void append(const std::string& entries);
  bool written() const { return m_written; }

private:
  std::string m_path, m_head, m_what;
  std::uint64_t m_tail_at = 0; // where the tail starts
  bool m_written = false;
};

// The index entries of an open run.h5's frames from `from` on, read from
// the file (each frame's time, grain count and field grid).
struct IndexEntries {
  std::string particles, fields;
  std::size_t frames = 0; // the file's frames, all of them
};
IndexEntries index_entries(std::int64_t file, std::size_t from = 0);

// Makes DIR/run.xdmf (and, when the frames hold fields, DIR/fields.xdmf)
// again from DIR/run.h5. Returns the number of frames indexed.
std::size_t rebuild_indexes(const std::string& dir);

} // namespace hf
