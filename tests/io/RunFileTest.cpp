// DIR/run.h5 and DIR/run.xdmf: the layout of docs/data-format.md, the XDMF
// index matching the frames, and a file that survives SIGKILL.
#include "core/BinaryIO.hpp"
#include "io/Checkpoint.hpp"
#include "io/RunReader.hpp"
#include "io/RunWriter.hpp"
#include "support/TestSupport.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace hf {
namespace {

// Dimensions of a dataset, or empty if it cannot be opened.
std::vector<hsize_t> dims_of(hid_t file, const std::string& path) {
  const hid_t set = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  if (set < 0) return {};
  const hid_t space = H5Dget_space(set);
  std::vector<hsize_t> d(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
  H5Sget_simple_extent_dims(space, d.data(), nullptr);
  H5Sclose(space);
  H5Dclose(set);
  return d;
}

hsize_t frame_count(hid_t file) {
  const hid_t g = H5Gopen2(file, "/frames", H5P_DEFAULT);
  if (g < 0) return 0;
  H5G_info_t info;
  H5Gget_info(g, &info);
  H5Gclose(g);
  return info.nlinks;
}

struct XdmfItem {
  std::string dims, path;
};
// Plain string scanning (std::regex trips a false -Wmaybe-uninitialized in
// GCC 12 under the sanitizers).
std::vector<XdmfItem> xdmf_items(const std::string& xdmf) {
  std::vector<XdmfItem> out;
  const std::string open = "<DataItem Dimensions=\"", path = ">run.h5:", close = "</DataItem>";
  for (std::size_t at = xdmf.find(open); at != std::string::npos; at = xdmf.find(open, at + 1)) {
    const std::size_t dims_begin = at + open.size(), dims_end = xdmf.find('"', dims_begin);
    const std::size_t path_begin = xdmf.find(path, dims_end) + path.size();
    const std::size_t path_end = xdmf.find(close, path_begin);
    out.push_back({xdmf.substr(dims_begin, dims_end - dims_begin),
                   xdmf.substr(path_begin, path_end - path_begin)});
  }
  return out;
}
std::size_t xdmf_frames(const std::string& xdmf) {
  std::size_t n = 0;
  for (std::size_t at = xdmf.find("<Grid Name=\"frame_"); at != std::string::npos;
       at = xdmf.find("<Grid Name=\"frame_", at + 1))
    ++n;
  return n;
}

// Every DataItem of the XDMF names a dataset of run.h5 with those dimensions.
void expect_xdmf_matches(const std::string& dir, hid_t file) {
  const std::string xdmf = test::slurp(dir + "/run.xdmf");
  const auto items = xdmf_items(xdmf);
  // Per frame: the topology's cell list, the geometry and 7 attributes.
  EXPECT_EQ(items.size(), 9 * xdmf_frames(xdmf));
  for (const auto& it : items) {
    const auto d = dims_of(file, it.path);
    ASSERT_FALSE(d.empty()) << it.path << " is not in run.h5";
    std::istringstream want(it.dims);
    hsize_t n = 0, c = 1; // "N" (one column) or "N C"
    want >> n;
    if (!(want >> c)) c = 1;
    EXPECT_EQ(d[0], n) << it.path;
    EXPECT_EQ(d.size() == 2 ? d[1] : 1, c) << it.path;
  }
}

// Reads every value of a dataset, in its own type; false if any part fails.
bool reads_whole(hid_t file, const std::string& path) {
  const hid_t set = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  if (set < 0) return false;
  const hid_t type = H5Dget_type(set), space = H5Dget_space(set);
  const hid_t native = H5Tget_native_type(type, H5T_DIR_ASCEND);
  const auto points = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
  std::vector<unsigned char> buf(std::max<std::size_t>(points, 1) * H5Tget_size(native));
  const bool ok = H5Dread(set, native, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) >= 0;
  H5Tclose(native);
  H5Tclose(type);
  H5Sclose(space);
  H5Dclose(set);
  return ok;
}

// Runs ssh_quick with these --set values, killed by the shim at its K-th
// pwrite (never, for K = 0; then `count` receives the run's pwrites);
// returns the wait status.
int run_killed_at_write(const std::string& dir, long k, const std::vector<std::string>& sets,
                        const std::string& count = "") {
  std::vector<std::string> args = {HEAPFLOW_BINARY, "run",       test::scene_path("ssh_quick"),
                                   "--quiet",       "--threads", "1",
                                   "--out",         dir};
  for (const auto& set : sets)
    args.insert(args.end(), {"--set", set});
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string at = std::to_string(k);
    setenv("LD_PRELOAD", KILL_AT_WRITE_LIBRARY, 1);
    setenv("HEAPFLOW_KILL_AT_PWRITE", at.c_str(), 1);
    if (!count.empty()) setenv("HEAPFLOW_COUNT_PWRITES", count.c_str(), 1);
    setenv("ASAN_OPTIONS", "verify_asan_link_order=0", 1); // the shim comes first
    std::vector<char*> argv;
    for (auto& a : args)
      argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(HEAPFLOW_BINARY, argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

// A dataset's values as raw bytes (in its native type), or empty.
std::vector<unsigned char> raw_values(hid_t file, const std::string& path) {
  const hid_t set = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  if (set < 0) return {};
  const hid_t type = H5Dget_type(set), space = H5Dget_space(set);
  const hid_t native = H5Tget_native_type(type, H5T_DIR_ASCEND);
  const auto points = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
  std::vector<unsigned char> buf(points * H5Tget_size(native));
  if (points > 0 && H5Dread(set, native, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
    buf.clear();
  H5Tclose(native);
  H5Tclose(type);
  H5Sclose(space);
  H5Dclose(set);
  return buf;
}

} // namespace

// A kill inside a flush. HDF5 rewrites a file's metadata in place, in many
// writes; before the undo log (io/UndoLog.hpp), 39 of 96 kills placed this
// way left a run.h5 whose /frames group no longer opened ("bad heap free
// list"). 16 kill points spread over the first 80 frames (about 70 pwrites a
// frame): each run is killed, `heapflow recover` undoes the unfinished
// flush, and then every frame the XDMF indexes reads in full.
TEST(RunFile, AKillInsideAFlushIsUndoneAndEveryIndexedFrameReads) {
  for (long k = 37; k < 6000; k += 373) {
    const std::string dir = "/tmp/hf_kill_at_write";
    std::filesystem::remove_all(dir);
    const int status = run_killed_at_write(
        dir, k, {"time.duration=0.6", "output.frames_every_s=0.005", "output.flush_every_s=0.005"});
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
        << "pwrite " << k << ": the run was not killed (status " << status << ")";
    const auto recovered = test::heapflow("recover " + dir);
    ASSERT_EQ(recovered.exit_code, 0) << recovered.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/run.h5.undo")) << "pwrite " << k;
    if (!std::filesystem::exists(dir + "/run.xdmf")) continue; // killed before the first flush
    const hid_t file = H5Fopen((dir + "/run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(file, 0) << "pwrite " << k << ": run.h5 does not open";
    const auto items = xdmf_items(test::slurp(dir + "/run.xdmf"));
    std::size_t whole = 0;
    for (const auto& it : items)
      whole += reads_whole(file, it.path);
    EXPECT_EQ(whole, items.size()) << "pwrite " << k << ": datasets of indexed frames lost";
    EXPECT_LE(frame_count(file), xdmf_frames(test::slurp(dir + "/run.xdmf")) + 1);
    H5Fclose(file);
  }
}

// A run killed well after a checkpoint, then resumed, ends with the run.h5
// of a run never killed: the frames and series rows written after the
// checkpoint are dropped on resume and written again, none twice, every
// value bit for bit.
TEST(RunFile, AResumedRunHoldsTheFramesAndRowsOfARunNeverKilled) {
  // Each frame flushed as it is written, so that frames past a checkpoint
  // are in the file when the run is killed.
  const std::vector<std::string> sets = {"time.duration=0.3", "output.frames_every_s=0.01",
                                         "output.flush_every_s=0.01",
                                         "output.checkpoint_every_s=0.05"};
  const std::string whole = "/tmp/hf_resume_whole", killed = "/tmp/hf_resume_killed";
  std::filesystem::remove_all(whole);
  std::filesystem::remove_all(killed);
  // The run never killed, through the shim so it counts its pwrites; then
  // the same run killed at 95 % of them, past the checkpoint at 0.25 s.
  const std::string count = whole + "/pwrites.txt";
  ASSERT_EQ(run_killed_at_write(whole, 0, sets, count), 0);
  const long total = std::stol(test::slurp(count));
  const int status = run_killed_at_write(killed, total * 95 / 100, sets);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run was not killed (status " << status << ")";
  ASSERT_EQ(test::heapflow("recover " + killed).exit_code, 0);
  const hid_t partial = H5Fopen((killed + "/run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hsize_t before = partial >= 0 ? frame_count(partial) : 0;
  if (partial >= 0) H5Fclose(partial);
  const auto resumed = test::heapflow("run --resume " + killed + " --quiet --threads 1");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const auto ckpt = nlohmann::json::parse(test::slurp(killed + "/summary.json"));
  const hid_t a = H5Fopen((whole + "/run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t b = H5Fopen((killed + "/run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(a, 0);
  ASSERT_GE(b, 0);
  std::printf("killed with %llu frames written, resumed from step %d\n",
              static_cast<unsigned long long>(before), ckpt["resumed_from_step"].get<int>());
  // The last frame the kill left is later than the checkpoint resumed from.
  const double dt = ckpt["simulated_time_s"].get<double>() / ckpt["steps"].get<double>();
  EXPECT_GT(0.01 * static_cast<double>(before - 1), ckpt["resumed_from_step"].get<double>() * dt)
      << "the kill must come after frames past a checkpoint";
  ASSERT_EQ(frame_count(a), frame_count(b));
  for (hsize_t k = 0; k < frame_count(a); ++k)
    for (const char* set : {"position", "velocity", "id", "radius"}) {
      const std::string path = fmt::format("/frames/{:06d}/{}", k, set);
      const auto va = raw_values(a, path);
      ASSERT_FALSE(va.empty()) << path;
      EXPECT_TRUE(va == raw_values(b, path)) << path << " differs";
    }
  for (const char* path :
       {"/series/heap_area_m2/t", "/series/heap_area_m2/value", "/spacetime/h/h"})
    EXPECT_TRUE(raw_values(a, path) == raw_values(b, path)) << path << " differs";
  H5Fclose(a);
  H5Fclose(b);
}

// The indexes grow by appending in place, so a kill can tear one; `heapflow
// recover` makes both again from run.h5, and they come out byte for byte as
// the run wrote them.
TEST(RunFile, RecoverMakesATornIndexAgainAsTheRunWroteIt) {
  const std::string dir = "/tmp/hf_torn_index";
  std::filesystem::remove_all(dir);
  const auto r = test::heapflow(
      "run " + test::scene_path(std::string(HEAPFLOW_SOURCE_DIR) + "/tests/scenes/channel_fields") +
      " --quiet --threads 1 --out " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"/run.xdmf", "/fields.xdmf"}) {
    const std::string path = dir + name, whole = test::slurp(path);
    ASSERT_GE(xdmf_items(whole).size(), 3u) << name; // several frames' DataItems
    std::filesystem::resize_file(path, whole.size() / 2);
    const auto recovered = test::heapflow("recover " + dir);
    ASSERT_EQ(recovered.exit_code, 0) << recovered.err;
    EXPECT_EQ(test::slurp(path), whole) << name;
  }
}

TEST(RunFile, HoldsSceneFramesSeriesAndSpacetimeAndTheXdmfMatches) {
  const std::string dir = "/tmp/hf_run_file";
  std::filesystem::remove_all(dir);
  const auto r =
      test::heapflow("run " + test::scene_path("ssh_quick") + " --quiet --out " + dir +
                     " --threads 1 --set time.duration=0.3 --set output.frames_every_s=0.1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const hid_t file = H5Fopen((dir + "/run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  // Frames at 0, 0.1, 0.2 and 0.3 s, and the final state one step after.
  EXPECT_EQ(frame_count(file), 5u);
  EXPECT_EQ(xdmf_frames(test::slurp(dir + "/run.xdmf")), 5u);
  expect_xdmf_matches(dir, file);
  EXPECT_GE(H5Lexists(file, "/scene/text", H5P_DEFAULT), 1);
  EXPECT_GE(H5Lexists(file, "/scene/resolved", H5P_DEFAULT), 1);
  const auto area = dims_of(file, "/series/heap_area_m2/value");
  ASSERT_EQ(area.size(), 1u);
  EXPECT_EQ(area, dims_of(file, "/series/heap_area_m2/t"));
  EXPECT_GE(area[0], 15u); // every 0.02 s over 0.3 s
  const auto h = dims_of(file, "/spacetime/h/h");
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(h[0], area[0]);
  EXPECT_EQ(dims_of(file, "/spacetime/h/x")[0], h[1]);
  // The last frame holds every particle of the final state.
  const auto s = nlohmann::json::parse(test::slurp(dir + "/summary.json"));
  EXPECT_EQ(dims_of(file, "/frames/000004/position")[0], s["particles"].get<hsize_t>());
  H5Fclose(file);
}

// Killed at three moments after its first two frames are indexed (timed
// from then, not from the start: on a loaded machine the start alone took
// more than 0.7 s and the test failed for that).
TEST(RunFile, SigkillDuringARunLeavesAFileThatOpensWithEveryFlushedFrame) {
  for (int delay_ms : {0, 600, 1400}) {
    const std::string dir = "/tmp/hf_sigkill_" + std::to_string(delay_ms);
    std::filesystem::remove_all(dir);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      execl(HEAPFLOW_BINARY, HEAPFLOW_BINARY, "run", test::scene_path("ssh_quick").c_str(),
            "--quiet", "--threads", "1", "--out", dir.c_str(), "--set",
            "output.frames_every_s=0.005", "--set", "output.flush_every_s=0.005",
            static_cast<char*>(nullptr));
      _exit(127);
    }
    for (int waited = 0; waited < 60000; waited += 20) {
      if (std::filesystem::exists(dir + "/run.xdmf") &&
          xdmf_frames(test::slurp(dir + "/run.xdmf")) >= 2)
        break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    // The writer holds no lock: the file opens while the run is still writing
    // it. A reader that catches a flush half done fails and tries again.
    hid_t live = -1;
    for (int attempt = 0; attempt < 20 && live < 0; ++attempt) {
      H5E_BEGIN_TRY {
        live = H5Fopen((dir + "/run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
      }
      H5E_END_TRY;
      if (live < 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    EXPECT_GE(live, 0) << "run.h5 does not open while the run writes it";
    if (live >= 0) H5Fclose(live);
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it was killed";
    const auto recovered = test::heapflow("recover " + dir);
    ASSERT_EQ(recovered.exit_code, 0) << recovered.err;
    const hid_t file = H5Fopen((dir + "/run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(file, 0) << "run.h5 does not open after SIGKILL at " << delay_ms << " ms";
    const hsize_t frames = frame_count(file);
    const std::size_t indexed = xdmf_frames(test::slurp(dir + "/run.xdmf"));
    std::printf("killed %d ms after 2 frames: %llu frames in run.h5, %zu in run.xdmf\n", delay_ms,
                static_cast<unsigned long long>(frames), indexed);
    EXPECT_GE(indexed, 2u) << "killed before two frames were flushed";
    // The XDMF is replaced after each flush, so it may lag by the frame being written.
    EXPECT_GE(frames, indexed);
    EXPECT_LE(frames, indexed + 1);
    expect_xdmf_matches(dir, file);
    H5Fclose(file);
  }
}

// A scene and a writer's parameters for a fresh run folder.
struct WriterSetup {
  WriterSetup(const std::string& dir, const std::string& scene)
      : built((std::filesystem::remove_all(dir), test::build_scene(scene))), sim(*built.sim) {
    p.dir = dir;
  }
  BuiltScene built;
  Simulation& sim;
  SeriesStore series;
  RunWriterParams p;
};

// The worst moment for a kill, made deterministic: on_frame runs after a
// frame's data are written and before the flush that indexes it, so a copy
// of run.h5 taken then is what SIGKILL at that moment leaves. Every frame
// flushed before it must read. 120 frames from an empty channel cross the
// moments when the /frames group's name heap outgrows its block while the
// frames are still small (the run is 20 steps a frame); HDF5 gives the freed
// block to the next small dataset and writes its values there at once, while
// the file on disk still points at it (seen in CI as "bad heap free list").
TEST(RunFile, EveryFlushedFrameReadsAtTheMomentBeforeEachFlush) {
  const std::string dir = "/tmp/hf_before_flush", copy = dir + "/copy.h5";
  WriterSetup run(dir, "ssh_quick");
  Simulation& sim = run.sim;
  SeriesStore& series = run.series;
  RunWriterParams& p = run.p;
  p.frame_every_steps = 20;
  p.flush_every_steps = 20;
  std::size_t checked = 0, unreadable = 0;
  std::string first_bad;
  p.on_frame = [&](const FrameView&, std::size_t index) {
    std::filesystem::copy_file(dir + "/run.h5", copy,
                               std::filesystem::copy_options::overwrite_existing);
    hid_t f = -1;
    H5E_BEGIN_TRY {
      f = H5Fopen(copy.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    }
    H5E_END_TRY;
    for (std::size_t k = 0; k < index; ++k) {
      const std::string g = "/frames/" + fmt::format("{:06d}", k);
      bool ok = f >= 0;
      H5E_BEGIN_TRY {
        for (const char* set : {"position", "state", "vertex", "id"})
          ok = ok && !dims_of(f, g + "/" + set).empty();
      }
      H5E_END_TRY;
      if (!ok && unreadable++ == 0)
        first_bad = fmt::format("{} in the copy taken at frame {}", g, index);
    }
    checked += index;
    if (f >= 0) H5Fclose(f);
  };
  {
    RunWriter writer(p, series);
    for (int frame = 0; frame < 120; ++frame) {
      writer.observe(sim);
      sim.step(20);
    }
  }
  EXPECT_EQ(checked, 120u * 119u / 2u);
  EXPECT_EQ(unreadable, 0u) << "first: " << first_bad;
}

// Frames are flushed by time and by size, not one flush per frame (issue 25,
// item 6): with a flush interval longer than the run, 5,000 grains and a
// frame every step, the file is flushed each time three frames' bytes are
// unflushed; with no size bound only at its start. Before, every frame was
// flushed (31 flushes here), so the cost grew with the frame count.
TEST(RunFile, FramesAreFlushedByTimeAndBySizeNotOneFlushAFrame) {
  const std::string dir = "/tmp/hf_flush_by_size";
  for (const bool bounded : {true, false}) {
    std::filesystem::remove_all(dir);
    BuiltScene built = test::build_scene("settle_box");
    Simulation& sim = *built.sim;
    const std::size_t n = sim.particles().size();
    ASSERT_EQ(n, 5000u);
    SeriesStore series;
    RunWriterParams p;
    p.dir = dir;
    p.frame_every_steps = 1;
    p.flush_every_steps = 1'000'000;
    const std::size_t frame_bytes = 4096 + n * (11 * 8 + 8 + 1 + 4); // as RunWriter counts a frame
    p.flush_every_bytes = bounded ? 3 * frame_bytes : ~std::size_t(0);
    std::size_t flushes = 0;
    {
      RunWriter writer(p, series);
      for (int frame = 0; frame < 30; ++frame) {
        writer.observe(sim); // frame 0 is flushed as the first observation
        sim.step(1);
      }
      flushes = writer.flushes();
      EXPECT_EQ(writer.frames_written(), 30u);
    }
    // Opening, the first observation, then after frames 4, 7, ..., 28.
    EXPECT_EQ(flushes, bounded ? 11u : 2u) << (bounded ? "bounded" : "unbounded");
    const hid_t f = H5Fopen((dir + "/run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    EXPECT_EQ(frame_count(f), 30u); // the close wrote the rest
    H5Fclose(f);
  }
}

// Closing run.h5 and opening it again between flushes (frames_per_open)
// loses nothing: with a reopen every 2 frames and a flush every 3 frames'
// bytes, the file holds what one kept open holds, frame for frame and row
// for row, and its series go on growing after each reopen.
TEST(RunFile, ReopeningTheFileBetweenFlushesKeepsEveryFrameAndRow) {
  auto write = [](const std::string& dir, std::size_t frames_per_open) {
    WriterSetup run(dir, "settle_box");
    Simulation& sim = run.sim;
    SeriesStore& series = run.series;
    RunWriterParams& p = run.p;
    p.frame_every_steps = 1;
    p.flush_every_steps = 1'000'000;
    p.flush_every_bytes = 3 * (4096 + sim.particles().size() * (11 * 8 + 8 + 1 + 4));
    p.frames_per_open = frames_per_open;
    RunWriter writer(p, series);
    for (int step = 0; step < 20; ++step) {
      series.append("kinetic", sim.time(), double(step));
      series.append_row("profile", {0.0, 1.0}, sim.time(), {double(step), -double(step)});
      writer.observe(sim);
      sim.step(1);
    }
    writer.finish(sim);
    return writer.reopens();
  };
  EXPECT_EQ(write("/tmp/hf_reopen_kept", ~std::size_t(0)), 0u);
  EXPECT_GE(write("/tmp/hf_reopen_often", 2), 5u); // a flush every 3 frames
  {
    const RunReader kept("/tmp/hf_reopen_kept"), often("/tmp/hf_reopen_often");
    ASSERT_EQ(often.frame_count(), 21u); // 20 observed and the final state
    ASSERT_EQ(kept.frame_count(), often.frame_count());
    for (std::size_t k = 0; k < kept.frame_count(); ++k) {
      EXPECT_EQ(kept.frame(k).position, often.frame(k).position) << k;
      EXPECT_EQ(kept.frame(k).time, often.frame(k).time) << k;
    }
    const Series a = kept.series("kinetic"), b = often.series("kinetic");
    ASSERT_EQ(b.value.size(), 20u);
    EXPECT_EQ(a.t, b.t);
    EXPECT_EQ(a.value, b.value);
  } // the readers close the files
  // The profile's rows, appended to a dataset opened again after each reopen.
  const hid_t f = H5Fopen("/tmp/hf_reopen_often/run.h5", H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t d = H5Dopen2(f, "profiles/profile/value", H5P_DEFAULT);
  ASSERT_GE(d, 0);
  const hid_t space = H5Dget_space(d);
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  std::vector<double> rows(dims[0] * dims[1]);
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, rows.data());
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
  ASSERT_EQ(dims[0], 20u);
  ASSERT_EQ(dims[1], 2u);
  for (std::size_t k = 0; k < 20; ++k)
    EXPECT_EQ(rows[2 * k + 1], -double(k)) << k;
}

// A checkpoint from before the frame count alone (it listed every frame's
// time and grain count) still resumes: the frames after its count go, and
// the index is made again from run.h5 with the frames kept.
TEST(RunFile, ACheckpointWithTheOlderFrameListStillResumes) {
  const std::string dir = "/tmp/hf_older_frame_list";
  WriterSetup run(dir, "settle_box");
  Simulation& sim = run.sim;
  SeriesStore& series = run.series;
  RunWriterParams& p = run.p;
  p.frame_every_steps = 1;
  {
    RunWriter writer(p, series);
    for (int step = 0; step < 3; ++step) {
      writer.observe(sim);
      sim.step(1);
    }
  }
  std::stringstream older; // last frame step 1, then 2 frames: (time, count) each
  write_pod(older, std::int64_t(1));
  write_pod(older, std::uint64_t(2));
  for (int k = 0; k < 2; ++k) {
    write_pod(older, double(k));
    write_pod(older, std::uint64_t(sim.particles().size()));
  }
  {
    RunWriter resumed(p, series, true);
    resumed.read_state(older);
    EXPECT_EQ(resumed.frames_written(), 2u);
  }
  const RunReader r(dir);
  EXPECT_EQ(r.frame_count(), 2u);
  std::ifstream index(dir + "/run.xdmf");
  const std::string text((std::istreambuf_iterator<char>(index)), {});
  EXPECT_NE(text.find("frame_000001"), std::string::npos);
  EXPECT_EQ(text.find("frame_000002"), std::string::npos);
}

// What keeps memory flat for any number of frames (docs/data-format.md;
// bench/frames-memory measures it): the writer's checkpoint state is the
// same size after 3 frames as after 300 (it listed every frame before, 16 B
// each), and /frames is a 1.8 group (its link names in a fractal heap), not
// a symbol table whose name heap HDF5 loads whole.
TEST(RunFile, TheWritersStateAndItsGroupsDoNotGrowWithTheFrames) {
  WriterSetup run("/tmp/hf_flat_memory", "wall_bounce");
  run.p.frame_every_steps = 1;
  std::size_t after3 = 0, after300 = 0;
  {
    RunWriter writer(run.p, run.series);
    for (int frame = 1; frame <= 300; ++frame) {
      writer.observe(run.sim);
      run.sim.step(1);
      std::ostringstream state;
      writer.write_state(state);
      if (frame == 3) after3 = state.str().size();
      if (frame == 300) after300 = state.str().size();
    }
  }
  EXPECT_EQ(after300, after3);
  const hid_t f = H5Fopen("/tmp/hf_flat_memory/run.h5", H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  H5G_info_t info{};
  ASSERT_GE(H5Gget_info_by_name(f, "frames", &info, H5P_DEFAULT), 0);
  EXPECT_EQ(info.nlinks, 300u);
  EXPECT_NE(info.storage_type, H5G_STORAGE_TYPE_SYMBOL_TABLE);
  H5Fclose(f);
}

// A full disk, as a file-size limit: prlimit --fsize, with SIGXFSZ ignored so
// that a write past the limit fails with EFBIG, as one on a full disk fails
// with ENOSPC. Two limits: one the first checkpoints fit under and a later
// one does not (no frames, so run.h5 stays small), and one run.h5 outgrows
// (frames every 0.01 s). Either way the run stops with exit 3 and one line
// naming the file and the system's reason, and what it leaves reads as of
// its last good write: run.h5 opens and its index matches it, and the
// checkpoint left is whole (its SHA-256 checks), with no temporary file.
TEST(RunFile, AFullDiskStopsTheRunWithOneLineAndLeavesWhatWasWrittenReadable) {
  struct Case {
    const char* limit;
    const char* frames_every_s;
    const char* failing_file;
  };
  for (const Case& c :
       {Case{"900000", "0", "checkpoint.bin.tmp"}, Case{"4000000", "0.01", "run.h5"}}) {
    const std::string dir = std::string("/tmp/hf_disk_full_") + c.limit;
    std::filesystem::remove_all(dir);
    const auto r = test::command(std::string("trap '' XFSZ; exec prlimit --fsize=") + c.limit +
                                 " " HEAPFLOW_BINARY " run " + test::scene_path("ssh_quick") +
                                 " --quiet --threads 1 --out " + dir +
                                 " --set time.duration=0.5 --set output.checkpoint_every_s=0.05 "
                                 "--set output.frames_every_s=" +
                                 c.frames_every_s);
    EXPECT_EQ(r.exit_code, 3) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(c.failing_file), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
    const hid_t file = H5Fopen((dir + "/run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(file, 0) << "run.h5 does not open after the disk filled";
    expect_xdmf_matches(dir, file);
    H5Fclose(file);
    ASSERT_TRUE(std::filesystem::exists(dir + "/checkpoint.bin")) << "no checkpoint was kept";
    EXPECT_NO_THROW(read_checkpoint_header(dir));
    EXPECT_FALSE(std::filesystem::exists(dir + "/checkpoint.bin.tmp"));
  }
}

} // namespace hf

#include "core/Error.hpp"
#include "io/RunReader.hpp"
#include "observe/HeapSurfaces.hpp"

namespace hf {
namespace {

// The fields a frame holds are the coarse-graining of that frame's grains:
// recomputed here from the frame's positions, velocities and radii (density
// 2500 kg/m^3, w = d/2 = 2 mm, dx = 2 mm, dz = 2 x d/4) they must agree.
TEST(RunFile, FrameFieldsAreTheCoarseGrainingOfTheFrame) {
  const std::string dir = "/tmp/hf_run_fields";
  std::filesystem::remove_all(dir);
  const auto r = test::heapflow("run " + std::string(HEAPFLOW_SOURCE_DIR) +
                                "/tests/scenes/channel_fields.toml --quiet --out " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const RunReader run(dir);
  ASSERT_GE(run.frame_count(), 3u);
  const std::size_t k = run.frame_count() - 1;
  const auto f = run.frame_fields(k);
  ASSERT_TRUE(f.has_value());
  const FrameView v = run.frame(k);
  ParticleStore s;
  for (std::size_t i = 0; i < v.size(); ++i) {
    ParticleInit p;
    p.position = Vec3(v.position[3 * i], v.position[3 * i + 1], v.position[3 * i + 2]);
    p.velocity = Vec3(v.velocity[3 * i], v.velocity[3 * i + 1], v.velocity[3 * i + 2]);
    p.radius = v.radius[i];
    p.density = 2500;
    p.state = ParticleState(v.state[i]);
    s.add(p);
  }
  CgOptions o;
  o.gap = 0.02;
  o.kernel = LucyKernel2D::of_width(0.002);
  o.mirror_x = 0.0;
  CgGrid g;
  g.dx = 0.002;
  g.dz = 0.002;
  g.nx = 50;
  g.nz = 30;
  ASSERT_EQ(f->grid.nx, g.nx);
  ASSERT_EQ(f->grid.nz, g.nz);
  const CgFields c = coarse_grain(s, g, o);
  double top = 0;
  for (std::size_t n = 0; n < c.nu.size(); ++n) {
    EXPECT_NEAR(f->packing_fraction[n], c.nu[n], 1e-12) << "node " << n;
    EXPECT_NEAR(f->speed[n], c.speed(n), 1e-9) << "node " << n;
    top = std::max(top, c.nu[n]);
  }
  EXPECT_GT(top, 0.4); // a heap is there, not an empty channel
  const ColumnSurfaces cs = find_surfaces(c, 0.002, {0.1 * std::sqrt(9.81 * 0.004)});
  for (std::size_t b = 0; b < g.nx; ++b) {
    if (std::isnan(cs.free_surface[b])) {
      EXPECT_TRUE(std::isnan(f->free_surface[b]));
      continue;
    }
    EXPECT_NEAR(f->free_surface[b], cs.free_surface[b], 1e-9);
    EXPECT_NEAR(f->interface[b], cs.interface[0][b], 1e-9);
  }
}

} // namespace
} // namespace hf

namespace hf {
namespace {

// A frame whose arrays disagree on the number of grains (one row short in
// speed) is refused with one line naming the frame, not read out of bounds.
TEST(RunFile, AFrameWithArraysOfDifferentLengthsIsRefused) {
  const std::string dir = "/tmp/hf_run_bad_frame";
  std::filesystem::remove_all(dir);
  const auto r =
      test::heapflow("run " + test::scene_path("ssh_quick") + " --out " + dir +
                     " --steps 200 --quiet --threads 1 --set output.frames_every_s=0.001");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const hid_t file = H5Fopen((dir + "/run.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t frame = H5Gopen2(file, "/frames/000000", H5P_DEFAULT);
  ASSERT_GE(frame, 0);
  ASSERT_GE(H5Ldelete(frame, "speed", H5P_DEFAULT), 0);
  const hsize_t one = 1;
  const double v = 0;
  const hid_t space = H5Screate_simple(1, &one, nullptr);
  const hid_t set =
      H5Dcreate2(frame, "speed", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v), 0);
  H5Dclose(set);
  H5Sclose(space);
  H5Gclose(frame);
  H5Fclose(file);
  RunReader reader(dir);
  try {
    (void)reader.frame(0);
    ADD_FAILURE() << "a frame with a short speed array was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame 000000: its arrays disagree"), std::string::npos)
        << e.what();
  }
}

} // namespace
} // namespace hf
