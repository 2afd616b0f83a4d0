#include "Movie.hpp"

#include <vtkImageData.h>
#include <vtkOggTheoraWriter.h>

#include "core/Error.hpp"

#include <fmt/core.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace hf::render {
namespace {
// Starts `args` (found on PATH) with no shell, so no path or character in
// them is ever interpreted; stdin from `stdin_fd` (or /dev/null), stdout and
// stderr to /dev/null unless `keep_stderr`. Returns the pid, or -1.
pid_t spawn_quiet(const std::vector<std::string>& args, int stdin_fd, bool keep_stderr) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (stdin_fd >= 0)
    posix_spawn_file_actions_adddup2(&fa, stdin_fd, 0);
  else
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  if (!keep_stderr) posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  std::vector<char*> argv;
  for (const auto& a : args)
    argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

int wait_exit(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
} // namespace

bool ffmpeg_available() {
  const pid_t pid = spawn_quiet({"ffmpeg", "-version"}, -1, false);
  return pid > 0 && wait_exit(pid) == 0;
}

MovieWriter::MovieWriter(const std::string& path, int width, int height, double fps)
    : m_path(path), m_width(width), m_height(height) {
  if (width % 2 || height % 2)
    throw InputError(fmt::format("--size {}x{}: a movie's width and height must be even (H.264 "
                                 "4:2:0)",
                                 width, height));
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  const bool want_mp4 = std::filesystem::path(path).extension() == ".mp4";
  if (want_mp4 && ffmpeg_available()) {
    // Raw RGB on stdin; yuv420p so every player opens it; crf 20 is visually lossless here.
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0)
      throw RunError(std::string("movie: cannot make a pipe: ") + std::strerror(errno));
    m_ffmpeg = spawn_quiet({"ffmpeg",    "-loglevel",
                            "error",     "-y",
                            "-f",        "rawvideo",
                            "-pix_fmt",  "rgb24",
                            "-s",        fmt::format("{}x{}", width, height),
                            "-r",        fmt::format("{}", fps),
                            "-i",        "-",
                            "-c:v",      "libx264",
                            "-pix_fmt",  "yuv420p",
                            "-crf",      "20",
                            "-movflags", "+faststart",
                            path},
                           fds[0], true);
    ::close(fds[0]);
    if (m_ffmpeg < 0) {
      ::close(fds[1]);
      throw RunError("movie: cannot start ffmpeg");
    }
    m_pipe = fdopen(fds[1], "w");
    if (!m_pipe) throw RunError("movie: cannot write to ffmpeg");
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
      throw RunError("movie: ffmpeg stopped reading frames");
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
    std::fclose(m_pipe); // ffmpeg sees the end of its input
    m_pipe = nullptr;
    const int status = wait_exit(m_ffmpeg);
    m_ffmpeg = -1;
    if (status != 0) throw RunError("movie: ffmpeg failed writing " + m_path);
  }
  if (m_ogg) {
    if (m_frames > 0) m_ogg->End();
    m_ogg->Delete();
    m_ogg = nullptr;
  }
}

} // namespace hf::render
