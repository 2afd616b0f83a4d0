// The OSMesa implementation of OffscreenContext.
#include "OffscreenContext.hpp"

#include <GL/osmesa.h>

#include <stdexcept>
#include <vector>

namespace hf::render {
namespace {

class OsMesaContext final : public OffscreenContext {
public:
  OsMesaContext(int w, int h) : m_width(w), m_height(h), m_buffer(std::size_t(w) * h * 4) {
    // Core profile 3.2: what VTK 9's OpenGL2 backend needs (llvmpipe gives 4.5).
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_STENCIL_BITS,
                           0,
                           OSMESA_ACCUM_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           3,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           2,
                           0};
    m_context = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!m_context) throw std::runtime_error("OSMesa: cannot create a GL 3.2 core context");
    make_current();
  }
  ~OsMesaContext() override { OSMesaDestroyContext(m_context); }
  void make_current() override {
    if (!OSMesaMakeCurrent(m_context, m_buffer.data(), GL_UNSIGNED_BYTE, m_width, m_height))
      throw std::runtime_error("OSMesa: cannot make the context current");
  }
  int width() const override { return m_width; }
  int height() const override { return m_height; }
  std::string description() const override {
    auto str = [](GLenum e) {
      const auto* s = reinterpret_cast<const char*>(glGetString(e));
      return std::string(s ? s : "?");
    };
    return str(GL_VENDOR) + ", " + str(GL_RENDERER) + ", " + str(GL_VERSION);
  }

private:
  int m_width, m_height;
  std::vector<unsigned char> m_buffer;
  OSMesaContext m_context = nullptr;
};

} // namespace

std::unique_ptr<OffscreenContext> make_osmesa_context(int width, int height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("OSMesa: image size must be > 0");
  return std::make_unique<OsMesaContext>(width, height);
}

} // namespace hf::render
