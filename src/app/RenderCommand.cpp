#include "app/RenderCommand.hpp"

#include "analysis/LinearFit.hpp"
#include "app/RunAnalysis.hpp"
#include "core/Error.hpp"
#include "io/RunReader.hpp"
#include "observe/FieldObserver.hpp"
#include "render/ColorMap.hpp"
#include "render/Figures.hpp"
#include "render/Movie.hpp"
#include "render/Snapshot.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>

#include <unistd.h>

namespace hf {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

render::SnapshotStyle style_of(const RenderOptions& o) {
  render::SnapshotStyle s;
  s.field = o.field;
  s.color_map = o.color_map;
  if (!o.range.empty()) {
    const auto colon = o.range.find(':');
    try {
      if (colon == std::string::npos) throw std::invalid_argument("no colon");
      s.range =
          std::pair{std::stod(o.range.substr(0, colon)), std::stod(o.range.substr(colon + 1))};
    } catch (const std::exception&) {
      throw InputError("render --range '" + o.range + "': expected LO:HI, e.g. 0:2.5");
    }
  }
  return s;
}

std::vector<std::size_t> frame_indices(const std::string& which, std::size_t count,
                                       const std::string& dir) {
  if (count == 0) return {};
  if (which == "last") return {count - 1};
  std::vector<std::size_t> all;
  if (which == "all") {
    for (std::size_t i = 0; i < count; ++i)
      all.push_back(i);
    return all;
  }
  std::size_t pos = 0;
  long n = -1;
  try {
    n = std::stol(which, &pos);
  } catch (const std::exception&) {
  }
  if (pos != which.size() || n < 0 || std::size_t(n) >= count)
    throw InputError(fmt::format("render {} --frames {}: expected all, last or a frame index "
                                 "0..{}",
                                 dir, which, count - 1));
  return {std::size_t(n)};
}

// The runs for the cross-run figures: the rows of DIR/sweep.json when DIR
// is a sweep, else this run alone.
std::vector<render::RunPoint> run_points(const std::string& dir, const nlohmann::json& a) {
  std::vector<render::RunPoint> pts;
  auto point = [](const nlohmann::json& j) {
    render::RunPoint p;
    p.tau_s = j.value("tau_s", NAN);
    p.tan_phi_inf = j.value("tan_phi_inf", NAN);
    p.gamma_per_s = j.value("gamma_per_s", NAN);
    p.flow_height_m = j.value("flow_height_m", NAN);
    return p;
  };
  const fs::path sweep = fs::path(dir) / "sweep.json";
  if (fs::exists(sweep)) {
    std::ifstream in(sweep);
    const auto j = nlohmann::json::parse(in);
    for (const auto& row : j.at("runs"))
      pts.push_back(point(row));
    return pts;
  }
  nlohmann::json row;
  if (a.contains("growth") && a["growth"].contains("tau_s")) {
    row["tau_s"] = a["growth"]["tau_s"];
    row["gamma_per_s"] = a["growth"]["gamma_per_s"];
  }
  if (a.contains("steady")) {
    if (a["steady"].contains("tan_phi_inf")) row["tan_phi_inf"] = a["steady"]["tan_phi_inf"];
    if (a["steady"].contains("flow_height_m")) row["flow_height_m"] = a["steady"]["flow_height_m"];
  }
  for (const char* k : {"tau_s", "gamma_per_s", "tan_phi_inf", "flow_height_m"})
    if (!row.contains(k) || row[k].is_null()) return pts;
  pts.push_back(point(row));
  return pts;
}

void add_file(nlohmann::json& files, const std::string& path) {
  files.push_back({{"path", path}, {"bytes", fs::file_size(path)}});
}

} // namespace

namespace {

// What a render call draws with, opened once.
struct RenderJob {
  const RenderOptions& o;
  const RunReader& run;
  std::string out;
  render::SceneGeometry geometry;
  render::SnapshotStyle style;
  render::Canvas& canvas;
  nlohmann::json& files;
  bool progress;
};

// The size and view, and the colour map (a bad name fails here, before any drawing).
render::SnapshotStyle checked_style(const RenderOptions& o) {
  if (o.width <= 0 || o.height <= 0 || o.width > 8192 || o.height > 8192)
    throw InputError("render --size: width and height must be 1..8192 pixels");
  if (o.view != "side" && o.view != "perspective" && o.view != "both")
    throw InputError("render --view '" + o.view + "': allowed side, perspective, both");
  try {
    render::SnapshotStyle style = style_of(o);
    render::make_color_map(style.color_map, 0, 1);
    return style;
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("render --color-map: ") + e.what());
  }
}

// The snapshots of the frames asked for, in each view; returns each one's drawing time [s].
std::vector<double> draw_snapshots(RenderJob& job) {
  const RunReader& run = job.run;
  if (run.frame_count() == 0 && !job.o.movie.empty())
    throw InputError("render " + job.o.dir +
                     " --movie: run.h5 has no frames (give the scene "
                     "[output] frames_every_s)");
  if (run.frame_count() == 0 && !job.o.quiet)
    fmt::print(stderr, "render: {} has no frames: no snapshots (scene [output] frames_every_s)\n",
               job.o.dir);
  const auto picks = frame_indices(job.o.frames, run.frame_count(), job.o.dir);
  std::vector<std::string> views;
  if (job.o.view != "perspective") views.push_back("side");
  if (job.o.view != "side") views.push_back("perspective");
  std::vector<double> frame_seconds;
  for (std::size_t n = 0; n < picks.size(); ++n) {
    const FrameView f = run.frame(picks[n]);
    for (const auto& v : views) {
      job.style.view = v;
      const auto t0 = Clock::now();
      try {
        render::draw_snapshot(job.canvas, job.geometry, f, job.style);
      } catch (const std::invalid_argument& e) {
        throw InputError(std::string("render: ") + e.what());
      }
      const std::string path = fmt::format("{}/snapshot_{}_{:06d}.png", job.out, v, picks[n]);
      job.canvas.write_png(path);
      frame_seconds.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
      add_file(job.files, path);
    }
    if (job.progress && picks.size() > 1)
      fmt::print(stderr, "\rrender: snapshot {}/{}", n + 1, picks.size());
  }
  if (job.progress && picks.size() > 1) fmt::print(stderr, "\n");
  return frame_seconds;
}

// tau against phi, and gamma against h with its line when two points or more fit one.
void draw_point_figures(RenderJob& job, const std::vector<render::RunPoint>& pts) {
  render::tau_phi_figure(job.canvas, pts, job.out + "/tau_phi.png");
  add_file(job.files, job.out + "/tau_phi.png");
  std::optional<LinearFit> line;
  if (pts.size() >= 2) {
    std::vector<double> hs, gs;
    for (const auto& p : pts) {
      hs.push_back(p.flow_height_m);
      gs.push_back(p.gamma_per_s);
    }
    try {
      line = fit_line(hs, gs);
    } catch (const std::invalid_argument&) {
    }
  }
  render::gamma_h_figure(job.canvas, pts, line, job.out + "/gamma_h.png");
  add_file(job.files, job.out + "/gamma_h.png");
}

// The plots of the series, the space-time diagram, the last fields and the paper's figures.
void draw_plots(RenderJob& job) {
  const RunReader& run = job.run;
  const std::string& out = job.out;
  const RunAnalysis a = job.o.analysis ? *job.o.analysis : analyze_run(run);
  // The series the growth fit used: the coarse-grained A_t when there is one.
  const char* area = heap_area_series(run.has_series("heap_area_cg_m2"));
  if (run.has_series(area)) {
    render::growth_figure(job.canvas, run.series(area), a.growth, out + "/growth.png");
    add_file(job.files, out + "/growth.png");
  }
  if (run.has_series("m_out_kg") && run.has_series("q_out_kg_per_s")) {
    render::outflow_figure(job.canvas, run.series("m_out_kg"), run.series("q_out_kg_per_s"),
                           out + "/outflow.png");
    add_file(job.files, out + "/outflow.png");
  }
  if (run.has_spacetime()) {
    render::spacetime_figure(job.canvas, run.spacetime(), a.steady_from_s, out + "/spacetime.png");
    add_file(job.files, out + "/spacetime.png");
  }
  // The coarse-grained fields of the last frame that has them.
  if (run.frame_count() > 0)
    if (const auto f = run.frame_fields(run.frame_count() - 1)) {
      const double t = run.frame(run.frame_count() - 1).time;
      for (const char* which : {"packing_fraction", "speed"}) {
        const std::string path = out + "/fields_" + which + ".png";
        render::field_figure(job.canvas, *f, which, t, path);
        add_file(job.files, path);
      }
    }
  const auto pts = run_points(job.o.dir, a.json);
  if (!pts.empty()) draw_point_figures(job, pts);
}

// Every frame into the movie; returns its path, encoder and frame count.
nlohmann::json write_movie(RenderJob& job) {
  const RenderOptions& o = job.o;
  render::MovieWriter movie(o.movie, o.width, o.height, o.fps);
  job.style.view = o.view == "perspective" ? "perspective" : "side";
  const std::size_t count = job.run.frame_count();
  for (std::size_t i = 0; i < count; ++i) {
    render::draw_snapshot(job.canvas, job.geometry, job.run.frame(i), job.style);
    movie.add_frame(job.canvas);
    if (job.progress) fmt::print(stderr, "\rrender: movie frame {}/{}", i + 1, count);
  }
  if (job.progress && count) fmt::print(stderr, "\n");
  movie.close();
  if (movie.frames() > 0) add_file(job.files, movie.path());
  return {{"path", movie.path()}, {"encoder", movie.encoder()}, {"frames", movie.frames()}};
}

} // namespace

nlohmann::json render_run(const RenderOptions& o) {
  render::SnapshotStyle style = checked_style(o);
  const RunReader run(o.dir);
  const std::string out = o.out.empty() ? o.dir + "/figures" : o.out;
  fs::create_directories(out);
  render::Canvas canvas(o.width, o.height);
  nlohmann::json report, files = nlohmann::json::array();
  RenderJob job{o,     run,    out,   render::parse_scene_geometry(run.scene_resolved()),
                style, canvas, files, !o.quiet && isatty(fileno(stderr))};
  const std::vector<double> frame_seconds = draw_snapshots(job);
  if (o.plots) draw_plots(job);
  if (!o.movie.empty()) report["movie"] = write_movie(job);
  report["files"] = files;
  report["frame_seconds"] = frame_seconds;
  report["gl"] = canvas.gl_description();
  return report;
}

std::function<void(const FrameView&, std::size_t)> snapshot_writer(const std::string& dir,
                                                                   const std::string& scene_json) {
  auto geometry = std::make_shared<render::SceneGeometry>(render::parse_scene_geometry(scene_json));
  auto canvas = std::make_shared<render::Canvas>(1280, 720);
  return [dir, geometry, canvas](const FrameView& f, std::size_t index) {
    render::SnapshotStyle s;
    render::draw_snapshot(*canvas, *geometry, f, s);
    canvas->write_png(fmt::format("{}/frames/frame_{:06d}.png", dir, index));
  };
}

} // namespace hf
