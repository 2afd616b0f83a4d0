// Time to render one frame of 1e4, 1e5 and 1e6 grains at 1280x720 and write
// it as PNG (issue: target 1 s or less for 1e6). The grains fill a thin
// channel like ssh_w20's (W = 20 R, R = 4 mm +-20 %), tilted 36 degrees,
// length growing with N, in a dense random packing; speeds vary with depth.
// Prints, per N and view: grains drawn after culling, render+read-back time,
// PNG time, total.
#include "render/Snapshot.hpp"

#include <vtkImageData.h>

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

namespace {
using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

hf::FrameView channel_frame(std::size_t n, hf::render::SceneGeometry& g) {
  const double r = 0.004, width = 0.08, height = 0.12, spacing = 2.0 * r;
  const std::size_t ny = std::size_t(width / spacing), nz = std::size_t(height / spacing);
  const std::size_t nx = (n + ny * nz - 1) / (ny * nz);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  hf::FrameView f;
  for (std::size_t i = 0; i < nx && f.size() < n; ++i)
    for (std::size_t j = 0; j < ny && f.size() < n; ++j)
      for (std::size_t k = 0; k < nz && f.size() < n; ++k) {
        const double z = (double(k) + 0.5) * spacing;
        f.position.insert(f.position.end(), {(double(i) + 0.5) * spacing + 0.1 * r * u(rng),
                                             (double(j) + 0.5) * spacing, z});
        const double v = 2.0 * z / height;
        f.velocity.insert(f.velocity.end(), {v, 0, 0});
        f.angular_velocity.insert(f.angular_velocity.end(), {0, 0, 0});
        f.speed.push_back(v);
        f.radius.push_back(r * (1 + 0.2 * u(rng)) * 0.95);
        f.id.push_back(std::int64_t(f.size()));
        f.state.push_back(k == 0 ? 1 : 0);
      }
  const double length = double(nx) * spacing;
  const double th = 36.0 * M_PI / 180.0;
  g.gravity = {9.81 * std::sin(th), 0, -9.81 * std::cos(th)};
  g.walls = {{"base", {0, 0, 0}, {0, 0, 1}},
             {"side_y0", {0, 0, 0}, {0, 1, 0}},
             {"side_yW", {0, width, 0}, {0, -1, 0}}};
  g.lo = {0, 0, 0};
  g.hi = {length, width, height + 0.02};
  g.has_extent = true;
  return f;
}
} // namespace

int main() {
  hf::render::Canvas canvas(1280, 720);
  std::printf("bench_render: %s\n", canvas.gl_description().c_str());
  std::printf("%9s %12s %10s %10s %8s %8s\n", "grains", "view", "drawn", "render_s", "png_s",
              "total_s");
  for (std::size_t n : {std::size_t(10000), std::size_t(100000), std::size_t(1000000)}) {
    hf::render::SceneGeometry g;
    const hf::FrameView f = channel_frame(n, g);
    struct Case {
      const char* name;
      const char* view;
      bool cull;
    };
    for (const Case c : {Case{"side", "side", true}, Case{"side-nocull", "side", false},
                         Case{"perspective", "perspective", false}}) {
      hf::render::SnapshotStyle s;
      s.view = c.view;
      s.cull_hidden = c.cull;
      s.range = std::pair{0.0, 2.0};
      // One warm-up frame (shader compilation), then the timed one.
      hf::render::draw_snapshot(canvas, g, f, s);
      canvas.capture();
      const auto t0 = Clock::now();
      const std::size_t drawn = hf::render::draw_snapshot(canvas, g, f, s);
      auto image = canvas.capture();
      const auto t1 = Clock::now();
      hf::render::write_png(image, "/tmp/bench_render.png");
      const auto t2 = Clock::now();
      std::printf("%9zu %12s %10zu %10.3f %8.3f %8.3f\n", f.size(), c.name, drawn, seconds(t0, t1),
                  seconds(t1, t2), seconds(t0, t2));
      std::fflush(stdout);
    }
  }
}
