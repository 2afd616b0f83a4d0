#pragma once
// What both fuzzers share (SceneFuzz.cpp, RunFileFuzz.cpp): their command
// line, and one mutant judged in a forked child that ends as heapflow does.
#include "core/Error.hpp"

#include <fmt/core.h>
#include <omp.h>

#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace hf::fuzz {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAsan = true;
#else
constexpr bool kAsan = false;
#endif

struct Args {
  double seconds = 60;
  std::uint64_t seed = 1;
  std::int64_t steps = 0;
  std::string keep = "fuzz-failures";
  std::vector<std::string> paths; // the rest
};

// --seconds S --seed N --steps K --keep DIR, and paths.
inline Args parse_args(int argc, char** argv, std::int64_t steps) {
  Args a;
  a.steps = steps;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    const bool value = i + 1 < argc;
    if (s == "--seconds" && value)
      a.seconds = std::stod(argv[++i]);
    else if (s == "--seed" && value)
      a.seed = std::stoull(argv[++i]);
    else if (s == "--steps" && value)
      a.steps = std::stoll(argv[++i]);
    else if (s == "--keep" && value)
      a.keep = argv[++i];
    else
      a.paths.push_back(s);
  }
  return a;
}

// The fuzzing time left: true while under `seconds` since it was made.
struct Budget {
  double seconds;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  bool left() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() <
           seconds;
  }
};

// How children ended: exits 0, 2 and 3 (the rest are failures).
struct Tally {
  std::size_t done = 0, input = 0, run = 0;
};

// Runs `body` in a forked child on one thread, limited to 4 GiB of address
// space (not under ASan, which reserves more) and `timeout_s` seconds, and
// ending as heapflow's main does: 0 done, 2 InputError, 3 RunError, 4 any
// other exception. Returns "" if it exited 0, 2 or 3, else why not (4, a
// sanitizer's exit, a signal or a hang).
inline std::string judge(const std::function<void()>& body, unsigned timeout_s, Tally& tally) {
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    if (!kAsan) {
      const rlim_t cap = rlim_t(4) << 30; // [bytes]
      rlimit r{cap, cap};
      setrlimit(RLIMIT_AS, &r);
    }
    alarm(timeout_s);
    omp_set_num_threads(1);
    int code = 0;
    try {
      body();
    } catch (const InputError&) {
      code = 2;
    } catch (const RunError&) {
      code = 3;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "internal error: %s\n", e.what());
      code = 4;
    }
    std::fflush(stderr);
    _exit(code);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    return sig == SIGALRM ? fmt::format("hang: over {} s", timeout_s)
                          : fmt::format("signal {} ({})", sig, strsignal(sig));
  }
  const int code = WEXITSTATUS(status);
  if (code == 0) ++tally.done;
  if (code == 2) ++tally.input;
  if (code == 3) ++tally.run;
  if (code == 0 || code == 2 || code == 3) return "";
  return code == 4 ? "exit 4: an internal error" : fmt::format("exit {} (a sanitizer?)", code);
}

} // namespace hf::fuzz
