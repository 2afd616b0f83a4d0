#include "Movie.hpp"

#include <vtkImageData.h>
#include <vtkOggTheoraWriter.h>

#include <fmt/core.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace hf::render {

bool ffmpeg_available() {
  return std::system("ffmpeg -version > /dev/null 2>&1") == 0;
}

MovieWriter::MovieWriter(const std::string& path, int width, int height, double fps)
    : m_path(path), m_width(width), m_height(height) {
  if (width % 2 || height % 2)
    throw std::invalid_argument("movie: width and height must be even (H.264 4:2:0)");
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  const bool want_mp4 = std::filesystem::path(path).extension() == ".mp4";
  if (want_mp4 && ffmpeg_available()) {
    // Raw RGB on stdin; yuv420p so every player opens it; crf 20 is visually lossless here.
    const std::string cmd =
        fmt::format("ffmpeg -loglevel error -y -f rawvideo -pix_fmt rgb24 -s {}x{} -r {} -i - "
                    "-c:v libx264 -pix_fmt yuv420p -crf 20 -movflags +faststart '{}'",
                    width, height, fps, path);
    m_pipe = popen(cmd.c_str(), "w");
    if (!m_pipe) throw std::runtime_error("movie: cannot start ffmpeg");
    m_encoder = "ffmpeg (libx264)";
    return;
  }
  if (want_mp4) m_path = std::filesystem::path(path).replace_extension(".ogv").string();
  m_ogg = vtkOggTheoraWriter::New();
  m_ogg->SetFileName(m_path.c_str());
  m_ogg->SetRate(int(fps + 0.5));
  m_ogg->SetQuality(2);
  m_encoder = "vtkOggTheoraWriter (ffmpeg not found)";
}

MovieWriter::~MovieWriter() {
  try {
    close();
  } catch (...) {
  }
}

void MovieWriter::add_frame(Canvas& canvas) {
  if (canvas.width() != m_width || canvas.height() != m_height)
    throw std::invalid_argument("movie: frame size differs from the movie's");
  if (m_pipe) {
    const auto rgb = canvas.rgb_top_down();
    if (std::fwrite(rgb.data(), 1, rgb.size(), m_pipe) != rgb.size())
      throw std::runtime_error("movie: ffmpeg stopped reading frames");
  } else if (m_ogg) {
    auto image = canvas.capture();
    m_ogg->SetInputData(image);
    if (m_frames == 0) m_ogg->Start();
    m_ogg->Write();
  }
  ++m_frames;
}

void MovieWriter::close() {
  if (m_pipe) {
    const int status = pclose(m_pipe);
    m_pipe = nullptr;
    if (status != 0) throw std::runtime_error("movie: ffmpeg failed writing " + m_path);
  }
  if (m_ogg) {
    if (m_frames > 0) m_ogg->End();
    m_ogg->Delete();
    m_ogg = nullptr;
  }
}

} // namespace hf::render
