#pragma once
// Movies from canvas frames: MP4 (H.264) through Debian's ffmpeg, fed raw RGB
// frames on a pipe; OGV (Theora) through vtkOggTheoraWriter when ffmpeg is
// not installed. VTK 9.1 in Debian has no FFMPEG writer.
#include "Canvas.hpp"

#include <cstdio>
#include <memory>
#include <string>

class vtkOggTheoraWriter;

namespace hf::render {

bool ffmpeg_available();

class MovieWriter {
public:
  // path ending in .mp4 uses ffmpeg when available (started with no shell:
  // any character may be in the path); otherwise, or for .ogv,
  // writes OGV (a .mp4 path then becomes .ogv, and path() says so).
  // An odd width or height throws InputError.
  MovieWriter(const std::string& path, int width, int height, double fps);
  ~MovieWriter();
  MovieWriter(const MovieWriter&) = delete;
  MovieWriter& operator=(const MovieWriter&) = delete;
  void add_frame(Canvas& canvas); // renders the canvas and appends the image
  void close();                   // throws RunError if the encoder failed
  const std::string& path() const { return m_path; }
  const std::string& encoder() const { return m_encoder; }
  int frames() const { return m_frames; }

private:
  std::string m_path, m_encoder;
  int m_width, m_height, m_frames = 0;
  FILE* m_pipe = nullptr; // ffmpeg's stdin
  int m_ffmpeg = -1;      // its pid
  vtkOggTheoraWriter* m_ogg = nullptr;
};

} // namespace hf::render
