#include "App.hpp"

#include "Controls.hpp"
#include "GlWindow.hpp"
#include "SceneView.hpp"
#include "core/Error.hpp"
#include "render/ImageCompare.hpp"

#include <imgui.h>
#include <vtkImageData.h>

#include <fmt/core.h>

#include <chrono>
#include <filesystem>

namespace hf::ui {
namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

class App {
public:
  explicit App(const AppOptions& o)
      : m_o(o), m_session(o.scene, o.sets), m_window(o.width, o.height, "heapflow-ui"),
        m_view(o.width - 360, (o.width - 360) * 9 / 16, 480, 300) {
    m_session.set_steps_per_frame(o.steps_per_frame);
    sync(m_session, m_state);
  }

  // One frame: the session advances, the views are redrawn, the widgets run.
  void frame(bool advance = true) {
    const auto t0 = Clock::now();
    if (advance) m_session.advance();
    m_window.release_current(); // render/ draws in its own OSMesa context
    const Image& scene = m_view.draw_scene(m_session);
    const Image* chart = nullptr;
    if (m_state.growth_changed) chart = &m_view.draw_growth(m_session);
    m_window.make_current();
    m_window.upload(m_state.scene, scene.rgb, scene.width, scene.height);
    if (chart) m_window.upload(m_state.chart, chart->rgb, chart->width, chart->height);
    m_state.growth_changed = false;
    if (m_state.save_snapshot) save_snapshot(scene);
    m_window.begin_frame();
    if (!m_o.scripted)
      m_state.rate_text =
          fmt::format("{:.1f} frames/s, {} steps/frame", m_fps, m_session.steps_per_frame());
    draw_controls(m_session, m_state);
    m_window.end_frame();
    if (m_capture) {
      m_capture = false;
      const auto rgb = m_window.read_back(m_shot_w, m_shot_h);
      m_last_shot = render::image_from_rgb(rgb.data(), m_shot_w, m_shot_h);
    }
    m_window.present();
    ++m_frames;
    const double dt = seconds(t0, Clock::now());
    m_fps = m_fps == 0 ? 1.0 / dt : 0.9 * m_fps + 0.1 / dt;
  }

  int interactive() {
    while (!m_window.should_close())
      frame();
    return 0;
  }

  // --frames N [--screenshot F]
  int frames_then_screenshot(std::int64_t n, const std::string& shot) {
    const auto start = Clock::now();
    m_session.apply(steer::Resume{});
    for (std::int64_t k = 0; k < n; ++k)
      frame();
    if (!shot.empty()) screenshot(shot);
    report(seconds(start, Clock::now()));
    return 0;
  }

  void report(double wall) const {
    fmt::print("heapflow-ui: {} frames in {:.2f} s: {:.2f} frames/s ({} steps/frame, {} grains at "
               "the end)\n",
               m_frames, wall, m_frames / wall, m_session.steps_per_frame(),
               m_session.sim().particles().count_free());
  }

  int scripted() {
    const auto start = Clock::now();
    int status = 0;
    for (const auto& line : m_o.script) {
      if (const auto* c = std::get_if<steer::Command>(&line.action)) {
        apply_line(*c, line.line); // a refused command stops the script
        if (std::holds_alternative<steer::AnalyseGrowth>(*c)) m_state.growth_changed = true;
        if (std::holds_alternative<steer::Reset>(*c)) sync(m_session, m_state);
        sync_widgets_to(*c);
        continue;
      }
      const auto& a = std::get<steer::WindowAction>(line.action);
      if (std::holds_alternative<steer::Quit>(a)) break;
      if (const auto* f = std::get_if<steer::Frames>(&a)) {
        for (std::int64_t k = 0; k < f->count; ++k)
          frame();
      } else if (std::holds_alternative<steer::WaitWall>(a)) {
        wait_wall();
      } else if (const auto* s = std::get_if<steer::Screenshot>(&a)) {
        screenshot(s->path);
      } else if (const auto* e = std::get_if<steer::ExpectImage>(&a)) {
        if (!expect_image(*e, line.line)) status = 1;
      } else if (std::holds_alternative<steer::Print>(a)) {
        print();
      }
    }
    report(seconds(start, Clock::now()));
    return status;
  }

  // A refused command stops the script with InputError "FILE:LINE: why".
  void apply_line(const steer::Command& c, int line) {
    try {
      m_session.apply(c);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}:{}: {}", m_o.script_file, line, e.what()));
    }
  }

  void screenshot(const std::string& path) {
    // One more frame without advancing, read back before it is swapped.
    m_capture = true;
    frame(false);
    render::write_png(m_last_shot, path);
    fmt::print("heapflow-ui: wrote {} ({}x{})\n", path, m_shot_w, m_shot_h);
  }

private:
  void sync_widgets_to(const steer::Command& c) {
    // Script values show in the widgets as if typed there.
    if (std::holds_alternative<steer::SetHopperRate>(c) ||
        std::holds_alternative<steer::SetWallGap>(c) || std::holds_alternative<steer::SetTilt>(c) ||
        std::holds_alternative<steer::SetColorRange>(c))
      sync(m_session, m_state);
  }

  void wait_wall() {
    const double t0 = m_session.sim().time();
    const auto c0 = Clock::now();
    const double from = m_session.wall_position();
    const bool was_running = m_session.running();
    m_session.apply(steer::Resume{});
    std::int64_t frames = 0;
    while (m_session.sim().walls_moving()) {
      frame();
      ++frames;
    }
    if (!was_running) m_session.apply(steer::Pause{});
    fmt::print("heapflow-ui: side wall {:.2f} -> {:.2f} mm in {:.4f} s simulated, {} frames, "
               "{:.2f} s of wall-clock time\n",
               from * 1e3, m_session.wall_position() * 1e3, m_session.sim().time() - t0, frames,
               seconds(c0, Clock::now()));
  }

  bool expect_image(const steer::ExpectImage& e, int line) {
    if (!m_last_shot) {
      fmt::print(stderr, "script line {}: expect_image needs a screenshot first\n", line);
      return false;
    }
    if (m_o.update_baselines) {
      render::write_png(m_last_shot, e.baseline);
      fmt::print("heapflow-ui: baseline {} updated\n", e.baseline);
      return true;
    }
    const auto c = render::compare_images(m_last_shot, render::read_png(e.baseline));
    const bool ok = c.same_size && c.error <= e.tolerance;
    fmt::print("heapflow-ui: screenshot against {}: error {:.3f} (tolerance {:.3f}){}\n",
               e.baseline, c.error, e.tolerance,
               ok            ? ""
               : c.same_size ? ": DIFFERENT"
                             : ": sizes differ");
    return ok;
  }

  void print() {
    const auto& s = m_session;
    fmt::print(
        "t = {:.4f} s, step {}, {} grains, Q_in {:.4g} /s/mm, W {:.4g} m (wall at {:.4g} m), "
        "tilt {:.4g} deg{}\n",
        s.sim().time(), s.sim().step_count(), s.sim().particles().count_free(), s.hopper_rate(),
        s.wall_gap(), s.wall_position(), s.tilt_deg(),
        s.growth().fit
            ? fmt::format(", tau {:.4g} s, A_inf {:.4g} m^2, R^2 {:.4f}", s.growth().fit->tau_s,
                          s.growth().fit->a_inf_m2, s.growth().fit->r2)
            : std::string());
  }

  void save_snapshot(const Image& scene) {
    m_state.save_snapshot = false;
    std::vector<std::uint8_t> bottom_up(scene.rgb.size());
    const std::size_t row = std::size_t(scene.width) * 3;
    for (int y = 0; y < scene.height; ++y)
      std::copy_n(scene.rgb.begin() + std::ptrdiff_t(row * std::size_t(y)), row,
                  bottom_up.begin() + std::ptrdiff_t(row * std::size_t(scene.height - 1 - y)));
    const std::string path = fmt::format("snapshot_{:06d}.png", m_session.sim().step_count());
    render::write_png(render::image_from_rgb(bottom_up.data(), scene.width, scene.height), path);
    m_state.status = "saved " + std::filesystem::absolute(path).string();
  }

  AppOptions m_o;
  steer::Session m_session;
  GlWindow m_window;
  SceneView m_view;
  ControlState m_state;
  vtkSmartPointer<vtkImageData> m_last_shot;
  bool m_capture = false; // read the next frame's back buffer into m_last_shot
  int m_shot_w = 0, m_shot_h = 0;
  std::int64_t m_frames = 0;
  double m_fps = 0;
};

} // namespace

int run_app(const AppOptions& o) {
  App app(o);
  if (o.frames) return app.frames_then_screenshot(*o.frames, o.screenshot);
  return o.scripted ? app.scripted() : app.interactive();
}

} // namespace hf::ui
