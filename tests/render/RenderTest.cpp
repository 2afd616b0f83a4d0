// Offscreen rendering with no display, and image regression against small
// baselines in tests/render/baselines/ (fixed size, camera, colour map and
// range, no anti-aliasing). Run with --update-baselines to rewrite them, on
// purpose only; a failing comparison writes the test and diff images to
// <build>/tests/render_failures/.
#include "core/Error.hpp"
#include "render/Figures.hpp"
#include "render/ImageCompare.hpp"
#include "render/Movie.hpp"
#include "render/Snapshot.hpp"

#include <vtkImageData.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace {

bool g_update = false;
const std::string kBaselines = std::string(HEAPFLOW_SOURCE_DIR) + "/tests/render/baselines/";
const std::string kFailures = "render_failures/";
// Above every difference llvmpipe makes between runs and machines, and far
// below a real change: measured errors are printed by each test.
constexpr double kTolerance = 2.0;

// A small tilted channel with 40 grains in two layers, speeds rising with height.
hf::FrameView small_channel(double shift_first = 0) {
  hf::FrameView f;
  for (int k = 0; k < 40; ++k) {
    const int i = k % 10, layer = (k / 10) % 2, row = k / 20;
    const double r = 0.004 * (1.0 + 0.15 * std::sin(1.7 * k));
    f.position.insert(f.position.end(),
                      {0.006 + 0.0085 * i + 0.004 * layer + (k == 0 ? shift_first : 0.0),
                       0.005 + 0.012 * row, 0.0045 + 0.0075 * layer});
    const double v = 0.2 + 0.08 * i + 0.3 * layer;
    f.velocity.insert(f.velocity.end(), {v, 0, 0});
    f.angular_velocity.insert(f.angular_velocity.end(), {0, 0, 0});
    f.speed.push_back(v);
    f.radius.push_back(r);
    f.id.push_back(k);
    f.state.push_back(k < 5 ? 1 : 0);
  }
  f.time = 1.25;
  return f;
}

hf::render::SceneGeometry small_geometry() {
  hf::render::SceneGeometry g;
  const double th = 30.0 * M_PI / 180.0;
  g.gravity = {9.81 * std::sin(th), 0, -9.81 * std::cos(th)};
  g.walls = {{"base", {0, 0, 0}, {0, 0, 1}},
             {"side_y0", {0, 0, 0}, {0, 1, 0}},
             {"side_yW", {0, 0.03, 0}, {0, -1, 0}},
             {"end", {0, 0, 0}, {1, 0, 0}}};
  g.lo = {0, 0, 0};
  g.hi = {0.1, 0.03, 0.03};
  g.has_extent = true;
  return g;
}

hf::render::SnapshotStyle fixed_style(const std::string& view, const std::string& map) {
  hf::render::SnapshotStyle s;
  s.view = view;
  s.color_map = map;
  s.range = std::pair{0.0, 1.4};
  s.annotate = false; // text would make baselines depend on font rasterisation
  return s;
}

// Compares the canvas with a baseline (or rewrites it); returns the error.
double check_against(hf::render::Canvas& canvas, const std::string& name) {
  auto image = canvas.capture();
  const std::string baseline = kBaselines + name + ".png";
  if (g_update) {
    hf::render::write_png(image, baseline);
    return 0;
  }
  auto reference = hf::render::read_png(baseline);
  const auto c = hf::render::compare_images(image, reference);
  EXPECT_TRUE(c.same_size) << name;
  if (!c.same_size || c.error > kTolerance) {
    std::filesystem::create_directories(kFailures);
    hf::render::write_png(image, kFailures + name + ".png");
    if (c.difference) hf::render::write_png(c.difference, kFailures + name + ".diff.png");
  }
  return c.error;
}

TEST(Render, DrawsWithNoDisplay) {
  unsetenv("DISPLAY");
  unsetenv("WAYLAND_DISPLAY");
  hf::render::Canvas canvas(64, 48);
  EXPECT_NE(canvas.gl_description().find("Mesa"), std::string::npos) << canvas.gl_description();
  hf::render::draw_snapshot(canvas, small_geometry(), small_channel(),
                            fixed_style("side", "viridis"));
  auto image = canvas.capture();
  // Not blank: some pixels differ from the white background, some are white.
  const auto* px = static_cast<const unsigned char*>(image->GetScalarPointer());
  int coloured = 0, white = 0;
  for (int i = 0; i < 64 * 48; ++i) {
    const bool w = px[3 * i] == 255 && px[3 * i + 1] == 255 && px[3 * i + 2] == 255;
    white += w;
    coloured += !w && !(px[3 * i] == px[3 * i + 1] && px[3 * i + 1] == px[3 * i + 2]);
  }
  EXPECT_GT(coloured, 50);
  EXPECT_GT(white, 50);
}

TEST(Render, SideViewMatchesBaseline) {
  hf::render::Canvas canvas(200, 120);
  hf::render::draw_snapshot(canvas, small_geometry(), small_channel(),
                            fixed_style("side", "viridis"));
  const double e = check_against(canvas, "side_viridis");
  RecordProperty("error", std::to_string(e));
  std::printf("side view error %.4f\n", e);
  EXPECT_LE(e, kTolerance);
}

TEST(Render, PerspectiveViewMatchesBaseline) {
  hf::render::Canvas canvas(200, 120);
  hf::render::draw_snapshot(canvas, small_geometry(), small_channel(),
                            fixed_style("perspective", "viridis"));
  const double e = check_against(canvas, "perspective_viridis");
  std::printf("perspective view error %.4f\n", e);
  EXPECT_LE(e, kTolerance);
}

TEST(Render, SpaceTimeDiagramMatchesBaseline) {
  hf::render::Canvas canvas(200, 120);
  hf::SpaceTime st;
  for (int b = 0; b < 20; ++b)
    st.x.push_back(0.01 * b);
  for (int k = 0; k < 30; ++k) {
    st.t.push_back(0.1 * k);
    for (int b = 0; b < 20; ++b)
      st.h.push_back(0.05 + 0.01 * std::sin(2 * M_PI * (0.01 * b - 0.03 * k) / 0.08));
  }
  const std::string path = kFailures + "spacetime_tmp.png";
  std::filesystem::create_directories(kFailures);
  hf::render::spacetime_figure(canvas, st, 0.0, path);
  const double e = check_against(canvas, "spacetime");
  std::printf("space-time error %.4f\n", e);
  EXPECT_LE(e, kTolerance);
}

// The comparison must catch real changes, or the tests above prove nothing.
TEST(Render, AnotherColourMapFailsTheComparison) {
  if (g_update) GTEST_SKIP() << "updating baselines";
  hf::render::Canvas canvas(200, 120);
  hf::render::draw_snapshot(canvas, small_geometry(), small_channel(),
                            fixed_style("side", "coolwarm"));
  auto image = canvas.capture();
  const auto c =
      hf::render::compare_images(image, hf::render::read_png(kBaselines + "side_viridis.png"));
  std::printf("coolwarm against viridis baseline: error %.4f\n", c.error);
  EXPECT_GT(c.error, 10 * kTolerance);
}

TEST(Render, OneMovedGrainFailsTheComparison) {
  if (g_update) GTEST_SKIP() << "updating baselines";
  hf::render::Canvas canvas(200, 120);
  hf::render::draw_snapshot(canvas, small_geometry(), small_channel(0.012),
                            fixed_style("side", "viridis"));
  auto image = canvas.capture();
  const auto c =
      hf::render::compare_images(image, hf::render::read_png(kBaselines + "side_viridis.png"));
  std::printf("one grain moved by 1.5 d: error %.4f\n", c.error);
  EXPECT_GT(c.error, kTolerance);
}

TEST(Render, SideViewCullingKeepsTheFrontLayers) {
  // A column of grains one behind the other along y: only the front ones
  // (within 2 r_max of the nearest front) are kept.
  hf::FrameView f;
  for (int j = 0; j < 6; ++j) {
    f.position.insert(f.position.end(), {0.0, 0.004 + 0.008 * j, 0.0});
    f.radius.push_back(0.004);
    f.speed.push_back(0);
    f.state.push_back(0);
  }
  const auto keep = hf::render::visible_from_front(f);
  // fronts at y - r = 0, 0.008, 0.016, ...: within 0.008 of 0 are the first two
  EXPECT_EQ(keep, (std::vector<std::size_t>{0, 1}));
}

} // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--update-baselines") == 0) g_update = true;
  return RUN_ALL_TESTS();
}

// A movie path with quotes and a space reaches ffmpeg as one argument (no
// shell: it was pasted into one in single quotes), and an odd frame size is
// an input error, not an internal one.
TEST(Render, MovieTakesAnyPathAndRefusesAnOddSize) {
  namespace fs = std::filesystem;
  const std::string dir = "/tmp/hf_movie_test";
  fs::remove_all(dir);
  const std::string path = dir + "/it's a \"movie\"; touch " + dir + "/pwned.mp4";
  hf::render::Canvas canvas(64, 48);
  hf::render::draw_snapshot(canvas, small_geometry(), small_channel(),
                            fixed_style("side", "viridis"));
  {
    hf::render::MovieWriter movie(path, 64, 48, 10);
    for (int k = 0; k < 3; ++k)
      movie.add_frame(canvas);
    movie.close();
    ASSERT_TRUE(fs::exists(movie.path())) << movie.path();
    EXPECT_GT(fs::file_size(movie.path()), 100u);
  }
  EXPECT_FALSE(fs::exists(dir + "/pwned.mp4"));
  EXPECT_THROW(hf::render::MovieWriter(dir + "/odd.mp4", 65, 48, 10), hf::InputError);
}
