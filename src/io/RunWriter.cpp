#include "io/RunWriter.hpp"

#include "io/FrameView.hpp"

#include "core/BinaryIO.hpp"
#include "io/AtomicFile.hpp"
#include "io/UndoLog.hpp"
#include "io/XdmfIndex.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <numeric>

namespace hf {
namespace {
// Where a grid goes in run.h5: h(x, t) (by the grain count, `h_m`, or from the
// coarse-grained fields, `h_cg_m`) is a space-time diagram; other grids are
// velocity profiles.
struct GridPlace {
  std::string parent, group, rows, axis;
};
GridPlace grid_place(const std::string& name) {
  if (name == "h_m") return {"spacetime", "h", "h", "x"};
  if (name == "h_cg_m") return {"spacetime", "h_cg", "h", "x"};
  return {"profiles", name, "value", "axis"};
}

std::string frame_name(std::size_t n) {
  return fmt::format("{:06d}", n);
}

// /fields_grid/points: the nodes of the coarse-grained fields' grid as xyz
// rows in the fields' order (columns contiguous), in the channel's mid-plane
// y = W/2, where fields.xdmf places them. Written once: the grid is fixed.
void write_field_grid(hid_t file, const FieldParams& p) {
  if (H5Lexists(file, "fields_grid", H5P_DEFAULT) > 0) return;
  const CgGrid g = snapshot_grid(p);
  std::vector<double> xyz;
  xyz.reserve(g.nx * g.nz * 3);
  for (std::size_t b = 0; b < g.nx; ++b)
    for (std::size_t k = 0; k < g.nz; ++k)
      xyz.insert(xyz.end(), {g.x(b), 0.5 * p.width, g.z(k)});
  h5::Handle grid = h5::create_group(file, "fields_grid");
  h5::write_doubles(grid.get(), "points", xyz, {g.nx * g.nz, 3});
}

// frames/NNNNNN/vertex: 0 .. n-1, the XDMF topology's one-node elements.
void write_vertex_list(hid_t frame, std::size_t n) {
  std::vector<std::int32_t> v(n);
  std::iota(v.begin(), v.end(), 0);
  h5::write_int32(frame, "vertex", v);
}

// Every write goes through the undo-log driver, so what a kill interrupts,
// inside a flush or between two, `heapflow recover` undoes (io/UndoLog.hpp).
// That lets HDF5's metadata cache keep its default, adaptive size and evict:
// with evictions off it held every frame's metadata and walked all of it at
// each flush (1,000 frames of one grain: 326 MB resident and 36 s, against
// 113 MB and 6.8 s with evictions and the appended index). The format is
// 1.8's, no older: its groups keep link names in a fractal heap, where the
// older symbol table's name heap is loaded whole (16 B a frame, for as long
// as the run). And no newer: the 1.10 superblock (version 3) marks a file
// "open for writing" and then refuses to open it after a crash until
// `h5clear -s`.
h5::Handle file_access() {
  h5::Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "create a file access list");
  h5::use_undo_log(fapl.get()); // each flush all or nothing: io/UndoLog.hpp
  h5::check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18),
            "set the file format");
  // No file lock: h5dump or h5py may read the file while the run writes it
  // (they see it as of the last flush).
  h5::check(H5Pset_file_locking(fapl.get(), false, true), "turn off file locking");
  return fapl;
}
} // namespace

RunWriter::RunWriter(const RunWriterParams& p, const SeriesStore& series, bool resume)
    : m_p(p), m_series(series),
      m_run_index(p.dir + "/run.xdmf", index_head("frames"), "the XDMF index"),
      m_fields_index(p.dir + "/fields.xdmf", index_head("fields"), "the fields' XDMF index") {
  h5::quiet_errors();
  std::filesystem::create_directories(p.dir);
  const std::string path = p.dir + "/run.h5";
  h5::Handle fapl = file_access();
  if (resume) {
    m_file = h5::Handle(H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl.get()), H5Fclose,
                        ("open " + path + " to continue it").c_str());
    return;
  }
  m_file = h5::Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose,
                      ("create " + path).c_str());
  {
    h5::Handle scene = h5::create_group(m_file.get(), "scene");
    h5::write_string(scene.get(), "text", p.scene_text);
    h5::write_string(scene.get(), "resolved", p.resolved_json);
  }
  h5::create_group(m_file.get(), "frames");
  h5::create_group(m_file.get(), "series");
  h5::create_group(m_file.get(), "spacetime");
  h5::create_group(m_file.get(), "profiles");
  if (p.fields) write_field_grid(m_file.get(), *p.fields);
  flush();
}

// The writer's state in a checkpoint: the last frame's step and the frame
// count, after a marker. Versions before it wrote the count and every frame's
// time and grain count, which grew the checkpoint (and the memory holding it)
// with the frames; read_state still reads that form.
constexpr std::uint64_t kFrameCountOnly = ~std::uint64_t(0);

void RunWriter::write_state(std::ostream& out) const {
  write_pod(out, m_last_frame_step);
  write_pod(out, kFrameCountOnly);
  write_pod(out, static_cast<std::uint64_t>(m_frame_count));
}

void RunWriter::read_state(std::istream& in) {
  read_pod(in, m_last_frame_step);
  std::uint64_t n = 0;
  read_pod(in, n);
  if (n == kFrameCountOnly) {
    read_pod(in, n);
  } else {
    for (std::uint64_t k = 0; k < n; ++k) { // the older form's frame list
      double time = 0;
      std::uint64_t count = 0;
      read_pod(in, time);
      read_pod(in, count);
    }
  }
  m_frame_count = m_frames_at_reopen = static_cast<std::size_t>(n);
  m_unindexed.clear();
  reconcile();
}

void RunWriter::reconcile() {
  // Frames written after the checkpoint go; the run writes them again.
  h5::Handle frames = h5::open_group(m_file.get(), "frames");
  // A file begun by a version without vertex lists gets them now, so the
  // index stays readable.
  for (std::size_t k = 0; k < m_frame_count; ++k) {
    h5::Handle g = h5::open_group(frames.get(), frame_name(k));
    if (H5Lexists(g.get(), "vertex", H5P_DEFAULT) <= 0)
      write_vertex_list(g.get(), h5::dims(g.get(), "radius").at(0));
  }
  for (std::size_t k = m_frame_count;; ++k) {
    const std::string name = frame_name(k);
    if (H5Lexists(frames.get(), name.c_str(), H5P_DEFAULT) <= 0) break;
    h5::check(H5Ldelete(frames.get(), name.c_str(), H5P_DEFAULT), "drop a later frame");
  }
  // Series: keep the rows the checkpoint's store holds; write_series() appends the rest.
  open_series_sets();
  if (m_p.fields) write_field_grid(m_file.get(), *m_p.fields);
  // Rows the file lacks (written to the store after the last flush) follow now.
  write_series();
  flush();
}

// Opens the series' datasets that the file holds, keeping as many rows as
// the store holds: after a checkpoint's store is read (reconcile), and after
// a flush (reopen_file), which always follows write_series(), so that the
// file then has exactly the store's rows.
void RunWriter::open_series_sets() {
  h5::Handle series = h5::open_group(m_file.get(), "series");
  for (const auto& [name, ser] : m_series.series()) {
    if (H5Lexists(series.get(), name.c_str(), H5P_DEFAULT) <= 0) continue;
    h5::Handle g = h5::open_group(series.get(), name);
    const hsize_t keep = ser.t.size();
    m_series_sets.emplace(name, SeriesSets{h5::AppendableDoubles::open(g.get(), "t", keep),
                                           h5::AppendableDoubles::open(g.get(), "value", keep)});
  }
  for (const auto& [name, grid] : m_series.grids()) {
    const hsize_t keep = grid.t.size();
    const GridPlace at = grid_place(name);
    h5::Handle parent = h5::open_group(m_file.get(), at.parent);
    if (H5Lexists(parent.get(), at.group.c_str(), H5P_DEFAULT) <= 0) continue;
    h5::Handle g = h5::open_group(parent.get(), at.group);
    m_grid_sets.emplace(name, GridSets{h5::AppendableDoubles::open(g.get(), "t", keep),
                                       h5::AppendableDoubles::open(g.get(), at.rows, keep)});
  }
}

// Closes run.h5 and opens it again, just after a flush. HDF5 keeps, for as
// long as a file is open, structures that grow with the objects written to
// it (free-space sections, skip lists of its cache; heaptrack, one-grain
// frames: 27 MB at 3e4 frames, 48 MB at 2e5): a close drops them.
void RunWriter::reopen_file() {
  m_series_sets.clear();
  m_grid_sets.clear();
  const std::string path = m_p.dir + "/run.h5";
  h5::check(H5Fclose(m_file.release()), ("close " + path).c_str());
  H5garbage_collect();
  h5::Handle fapl = file_access();
  m_file = h5::Handle(H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl.get()), H5Fclose,
                      ("open " + path + " again").c_str());
  open_series_sets();
  m_frames_at_reopen = m_frame_count;
  ++m_reopens;
}

// A close at the end of a run leaves the file whole: the frames written since
// the last flush are indexed and the undo log can go. A run stopping on an
// error (a full disk, found by a write or a flush) may have left part of what
// came after the last flush in the file, frames that HDF5's cache evicted
// between two flushes among it, and HDF5 may then close "successfully" a
// file it could not finish writing (measured: a flush failed with EFBIG,
// the close returned 0, and /frames no longer opened). So then the log
// undoes everything since the last flush, whatever the close returned:
// run.h5 is as the last flush left it, which is what the indexes list.
RunWriter::~RunWriter() {
  if (!m_file) return;
  const std::string path = m_p.dir + "/run.h5";
  const bool stopping = std::uncaught_exceptions() > 0;
  // The series' datasets first: HDF5 closes the file (and the driver its
  // log's lock) only when nothing in it is open any more.
  m_series_sets.clear();
  m_grid_sets.clear();
  if (H5Fclose(m_file.release()) >= 0 && !stopping) {
    try {
      write_xdmf();
    } catch (const std::exception&) {
      // The index stays as the last flush left it: it lists fewer frames.
    }
    std::error_code ignored;
    std::filesystem::remove(h5::undo_log_path(path), ignored);
    return;
  }
  try {
    h5::roll_back(path);
  } catch (const std::exception&) {
    // The log stays; `heapflow recover`, or the next reader, undoes it.
  }
}

std::int64_t RunWriter::interval() const {
  if (m_p.frame_every_steps > 0) return std::min(m_p.frame_every_steps, m_p.flush_every_steps);
  return m_p.flush_every_steps;
}

void RunWriter::observe(const Simulation& sim) {
  const std::int64_t step = sim.step_count();
  if (m_p.frame_every_steps > 0 &&
      (m_last_frame_step < 0 || step - m_last_frame_step >= m_p.frame_every_steps))
    write_frame(sim);
  if (m_last_sync_step < 0 || step - m_last_sync_step >= m_p.flush_every_steps ||
      m_unflushed_bytes >= m_p.flush_every_bytes)
    sync(step);
}

void RunWriter::sync(std::int64_t step) {
  write_series();
  flush();
  m_last_sync_step = step;
}

void RunWriter::finish(const Simulation& sim) {
  if (m_p.frame_every_steps > 0 && sim.step_count() != m_last_frame_step) write_frame(sim);
  write_series();
  flush();
}

void RunWriter::write_frame(const Simulation& sim) {
  const FrameView f = frame_view(sim);
  const std::size_t n = f.size();
  h5::Handle frames = h5::open_group(m_file.get(), "frames");
  h5::Handle g = h5::create_group(frames.get(), frame_name(m_frame_count));
  h5::write_attribute(g.get(), "time", f.time);
  h5::write_attribute(g.get(), "step", f.step);
  h5::write_doubles(g.get(), "position", f.position, {n, 3});
  h5::write_doubles(g.get(), "velocity", f.velocity, {n, 3});
  h5::write_doubles(g.get(), "angular_velocity", f.angular_velocity, {n, 3});
  h5::write_doubles(g.get(), "speed", f.speed, {n});
  h5::write_doubles(g.get(), "radius", f.radius, {n});
  h5::write_int64(g.get(), "id", f.id);
  h5::write_uint8(g.get(), "state", f.state);
  write_vertex_list(g.get(), n);
  if (m_p.fields) write_fields(g.get(), field_snapshot(sim, *m_p.fields));
  m_unindexed.push_back({sim.time(), n});
  ++m_frame_count;
  m_last_frame_step = sim.step_count();
  m_unflushed_bytes += kFrameBytesFixed + n * kFrameBytesPerGrain;

  if (m_p.on_frame) m_p.on_frame(f, m_frame_count - 1);
}

void RunWriter::write_fields(hid_t frame, const FieldSnapshot& f) {
  h5::Handle g = h5::create_group(frame, "fields");
  const CgGrid& grid = f.grid;
  std::vector<double> x(grid.nx), z(grid.nz);
  for (std::size_t b = 0; b < grid.nx; ++b)
    x[b] = grid.x(b);
  for (std::size_t k = 0; k < grid.nz; ++k)
    z[k] = grid.z(k);
  h5::write_doubles(g.get(), "x", x, {grid.nx});
  h5::write_doubles(g.get(), "z", z, {grid.nz});
  h5::write_doubles(g.get(), "packing_fraction", f.packing_fraction, {grid.nx, grid.nz});
  h5::write_doubles(g.get(), "speed", f.speed, {grid.nx, grid.nz});
  h5::write_doubles(g.get(), "free_surface", f.free_surface, {grid.nx});
  h5::write_doubles(g.get(), "interface", f.interface, {grid.nx});
  m_unflushed_bytes += 2 * sizeof(double) * grid.nx * grid.nz;
}

void RunWriter::write_series() {
  for (const auto& [name, ser] : m_series.series()) {
    auto it = m_series_sets.find(name);
    if (it == m_series_sets.end()) {
      h5::Handle parent = h5::open_group(m_file.get(), "series");
      h5::Handle g = h5::create_group(parent.get(), name);
      it = m_series_sets
               .emplace(name, SeriesSets{h5::AppendableDoubles(g.get(), "t", 0),
                                         h5::AppendableDoubles(g.get(), "value", 0)})
               .first;
    }
    const hsize_t done = it->second.t.rows(), total = ser.t.size();
    it->second.t.append(ser.t.data() + done, total - done);
    it->second.value.append(ser.value.data() + done, total - done);
  }
  for (const auto& [name, grid] : m_series.grids()) {
    auto it = m_grid_sets.find(name);
    if (it == m_grid_sets.end()) {
      const GridPlace at = grid_place(name);
      h5::Handle parent = h5::open_group(m_file.get(), at.parent);
      h5::Handle g = h5::create_group(parent.get(), at.group);
      h5::write_doubles(g.get(), at.axis, grid.x, {grid.x.size()});
      it = m_grid_sets
               .emplace(name, GridSets{h5::AppendableDoubles(g.get(), "t", 0),
                                       h5::AppendableDoubles(g.get(), at.rows, grid.x.size())})
               .first;
    }
    const hsize_t done = it->second.t.rows(), total = grid.t.size();
    std::vector<double> flat;
    for (hsize_t k = done; k < total; ++k)
      flat.insert(flat.end(), grid.rows[k].begin(), grid.rows[k].end());
    it->second.t.append(grid.t.data() + done, total - done);
    it->second.rows.append(flat.data(), total - done);
  }
}

void RunWriter::flush() {
  h5::check(H5Fflush(m_file.get(), H5F_SCOPE_GLOBAL), ("flush " + m_p.dir + "/run.h5").c_str());
  h5::commit(m_file.get());
  write_xdmf();
  m_unflushed_bytes = 0;
  ++m_flushes;
  if (m_frame_count - m_frames_at_reopen >= m_p.frames_per_open) reopen_file();
}

// Only the frames since the last flush are added to the indexes, from
// memory; the whole index is made from run.h5 when it was never written by
// this writer (a resume: the frames before it are in the file only).
void RunWriter::write_xdmf() {
  std::string particles, fields;
  if (!m_run_index.written()) {
    if (!m_file) return; // closed: the index stays as the last flush left it
    IndexEntries e = index_entries(m_file.get());
    m_run_index.rewrite(e.particles);
    if (m_p.fields) m_fields_index.rewrite(e.fields);
  } else {
    const CgGrid grid = m_p.fields ? snapshot_grid(*m_p.fields) : CgGrid{};
    for (std::size_t k = 0; k < m_unindexed.size(); ++k) {
      const std::size_t index = m_frame_count - m_unindexed.size() + k;
      particles += particle_frame_entry(index, m_unindexed[k].time, m_unindexed[k].count);
      if (m_p.fields) fields += field_frame_entry(index, m_unindexed[k].time, grid.nx, grid.nz);
    }
    m_run_index.append(particles);
    if (m_p.fields) m_fields_index.append(fields);
  }
  m_unindexed.clear();
}

} // namespace hf
