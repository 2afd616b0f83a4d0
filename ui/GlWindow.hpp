#pragma once
// The on-screen window: GLFW, an OpenGL 3.3 core context and Dear ImGui
// (its GLFW and OpenGL 3 backends, compiled from Debian's libimgui-dev
// examples). Images drawn offscreen by render/ (VTK through OSMesa) are
// shown as textures.
//
// Why the GL calls here go through pointers from glfwGetProcAddress: the
// executable links libOSMesa ahead of libGL (render/CMakeLists.txt), so a
// plain glTexImage2D would land in OSMesa, not in this window's context.
#include <cstdint>
#include <string>
#include <vector>

struct GLFWwindow;

namespace hf::ui {

class GlWindow {
public:
  // Throws std::runtime_error when there is no display or no GL 3.3 context.
  GlWindow(int width, int height, const std::string& title);
  ~GlWindow();
  GlWindow(const GlWindow&) = delete;
  GlWindow& operator=(const GlWindow&) = delete;

  bool should_close() const;
  void begin_frame();  // polls events, starts an ImGui frame
  void end_frame();    // renders ImGui into the back buffer
  void present();      // swaps buffers
  void make_current(); // this window's context (after an OSMesa render)
  void release_current();
  // The back buffer as RGB, bottom row first, after end_frame().
  std::vector<std::uint8_t> read_back(int& width, int& height);

  // A texture this window owns, replaced by each upload of RGB rows (top row first).
  struct Texture {
    unsigned id = 0;
    int width = 0, height = 0;
  };
  void upload(Texture& t, const std::vector<std::uint8_t>& rgb_top_down, int width, int height);

  static std::string no_display_reason(); // "" when a display is there to open

private:
  GLFWwindow* m_window = nullptr;
};

} // namespace hf::ui
