#include "io/AtomicFile.hpp"

#include "core/Error.hpp"

#include <fmt/core.h>

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <unistd.h>

namespace hf {

void write_file_atomically(const std::string& path, std::string_view bytes, const std::string& what,
                           bool durable) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw RunError(fmt::format("{}: cannot write {}: {}", tmp, what, std::strerror(errno)));
  std::size_t done = 0;
  int err = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      err = n < 0 ? errno : ENOSPC;
      break;
    }
    done += std::size_t(n);
  }
  if (err == 0 && durable && ::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err != 0) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw RunError(fmt::format("{}: cannot write {} ({} of {} bytes): {}", tmp, what, done,
                               bytes.size(), std::strerror(err)));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw RunError(fmt::format("{}: cannot replace {}: {}", path, what, ec.message()));
}

} // namespace hf
