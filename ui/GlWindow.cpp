#include "GlWindow.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <cstdlib>
#include <stdexcept>

namespace hf::ui {
namespace {

// The few GL 1.1 entry points this file calls, from the window's own GL.
struct Gl {
  void (*GenTextures)(GLsizei, GLuint*) = nullptr;
  void (*DeleteTextures)(GLsizei, const GLuint*) = nullptr;
  void (*BindTexture)(GLenum, GLuint) = nullptr;
  void (*TexParameteri)(GLenum, GLenum, GLint) = nullptr;
  void (*TexImage2D)(GLenum, GLint, GLint, GLsizei, GLsizei, GLint, GLenum, GLenum,
                     const void*) = nullptr;
  void (*PixelStorei)(GLenum, GLint) = nullptr;
  void (*ReadPixels)(GLint, GLint, GLsizei, GLsizei, GLenum, GLenum, void*) = nullptr;
  void (*ReadBuffer)(GLenum) = nullptr;
  void (*Viewport)(GLint, GLint, GLsizei, GLsizei) = nullptr;
  void (*ClearColor)(GLfloat, GLfloat, GLfloat, GLfloat) = nullptr;
  void (*Clear)(GLbitfield) = nullptr;
};
Gl gl;

template <class F> void load(F& f, const char* name) {
  f = reinterpret_cast<F>(glfwGetProcAddress(name));
  if (!f) throw std::runtime_error(std::string("heapflow-ui: OpenGL has no ") + name);
}

void load_gl() {
  load(gl.GenTextures, "glGenTextures");
  load(gl.DeleteTextures, "glDeleteTextures");
  load(gl.BindTexture, "glBindTexture");
  load(gl.TexParameteri, "glTexParameteri");
  load(gl.TexImage2D, "glTexImage2D");
  load(gl.PixelStorei, "glPixelStorei");
  load(gl.ReadPixels, "glReadPixels");
  load(gl.ReadBuffer, "glReadBuffer");
  load(gl.Viewport, "glViewport");
  load(gl.ClearColor, "glClearColor");
  load(gl.Clear, "glClear");
}

} // namespace

std::string GlWindow::no_display_reason() {
  const char* d = std::getenv("DISPLAY");
  const char* w = std::getenv("WAYLAND_DISPLAY");
  if ((!d || !*d) && (!w || !*w)) return "no display (DISPLAY is not set)";
  return "";
}

GlWindow::GlWindow(int width, int height, const std::string& title) {
  if (!glfwInit()) throw std::runtime_error("no display: GLFW cannot connect to one");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE); // script mode compares fixed-size images
  m_window = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!m_window) {
    glfwTerminate();
    throw std::runtime_error("no OpenGL 3.3 core context on this display");
  }
  glfwMakeContextCurrent(m_window);
  glfwSwapInterval(0); // frame rate set by the simulation, not by vsync
  load_gl();
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr; // no imgui.ini: the layout is the program's
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(m_window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
}

GlWindow::~GlWindow() {
  make_current();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(m_window);
  glfwTerminate();
}

bool GlWindow::should_close() const {
  return glfwWindowShouldClose(m_window);
}
void GlWindow::make_current() {
  glfwMakeContextCurrent(m_window);
}
void GlWindow::release_current() {
  glfwMakeContextCurrent(nullptr);
}

void GlWindow::begin_frame() {
  glfwPollEvents();
  make_current();
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

void GlWindow::end_frame() {
  ImGui::Render();
  int w = 0, h = 0;
  glfwGetFramebufferSize(m_window, &w, &h);
  gl.Viewport(0, 0, w, h);
  gl.ClearColor(0.12f, 0.12f, 0.14f, 1.0f);
  gl.Clear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

void GlWindow::present() {
  glfwSwapBuffers(m_window);
}

std::vector<std::uint8_t> GlWindow::read_back(int& width, int& height) {
  glfwGetFramebufferSize(m_window, &width, &height);
  std::vector<std::uint8_t> rgb(std::size_t(width) * std::size_t(height) * 3);
  gl.ReadBuffer(GL_BACK);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.ReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  return rgb;
}

void GlWindow::upload(Texture& t, const std::vector<std::uint8_t>& rgb, int width, int height) {
  make_current();
  if (t.id == 0) {
    GLuint id = 0;
    gl.GenTextures(1, &id);
    t.id = id;
    gl.BindTexture(GL_TEXTURE_2D, id);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  }
  gl.BindTexture(GL_TEXTURE_2D, t.id);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGB, width, height, 0, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  t.width = width;
  t.height = height;
}

} // namespace hf::ui
