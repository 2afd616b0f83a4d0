// LD_PRELOAD shim for the fault-injection test: the process kills itself
// with SIGKILL just before its K-th pwrite (K from HEAPFLOW_KILL_AT_PWRITE),
// so a kill lands at a chosen point inside HDF5's flushes, where a timed
// kill from outside almost never falls. Every pwrite of run.h5 and of its
// undo log goes through here. With HEAPFLOW_COUNT_PWRITES=FILE, a process
// that exits writes its pwrite count to FILE (to place kills in a run).
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <dlfcn.h>
#include <sys/types.h>
#include <unistd.h>

namespace {
long g_count = 0, g_kill_at = -1;
using Pwrite = ssize_t (*)(int, const void*, size_t, off_t);

struct CountAtExit {
  ~CountAtExit() {
    if (const char* path = std::getenv("HEAPFLOW_COUNT_PWRITES"))
      if (std::FILE* f = std::fopen(path, "w")) {
        std::fprintf(f, "%ld\n", g_count);
        std::fclose(f);
      }
  }
} g_count_at_exit;
} // namespace

extern "C" ssize_t pwrite64(int fd, const void* buf, size_t n, off_t at) {
  static const auto real = reinterpret_cast<Pwrite>(dlsym(RTLD_NEXT, "pwrite64"));
  if (g_kill_at < 0) {
    const char* k = std::getenv("HEAPFLOW_KILL_AT_PWRITE");
    g_kill_at = k ? std::atol(k) : 0;
  }
  if (++g_count == g_kill_at) raise(SIGKILL);
  return real(fd, buf, n, at);
}
extern "C" ssize_t pwrite(int fd, const void* buf, size_t n, off_t at) {
  return pwrite64(fd, buf, n, at);
}
