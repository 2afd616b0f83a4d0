#include "app/Progress.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <cstdio>

namespace hf {

Progress::Progress(std::int64_t total_steps, double dt, bool enabled, std::int64_t first_step)
    : m_total(total_steps), m_first(first_step), m_dt(dt), m_enabled(enabled),
      m_tty(isatty(STDERR_FILENO) != 0), m_start(std::chrono::steady_clock::now()),
      m_last(m_start) {}

void Progress::update(std::int64_t done) {
  if (!m_enabled) return;
  const auto now = std::chrono::steady_clock::now();
  if (m_tty) {
    if (now - m_last < std::chrono::milliseconds(500)) return;
    m_last = now;
    print(done, false);
  } else {
    const int decile = static_cast<int>(10 * done / std::max<std::int64_t>(m_total, 1));
    if (decile <= m_last_decile) return;
    m_last_decile = decile;
    print(done, false);
  }
}

void Progress::finish(std::int64_t done) {
  // Off a terminal the last decile line already said 100 %.
  if (m_enabled && (m_tty || m_last_decile < 10)) print(done, true);
}

void Progress::print(std::int64_t done, bool final_line) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
  const double rate = elapsed > 0 ? static_cast<double>(done - m_first) / elapsed : 0;
  const double eta = rate > 0 ? (m_total - done) / rate : 0;
  const int e = static_cast<int>(eta);
  const std::string line =
      fmt::format("t = {:.5g} / {:.5g} s  step {} / {}  {:.0f} steps/s  ETA {:02d}:{:02d}:{:02d}",
                  done * m_dt, m_total * m_dt, done, m_total, rate, e / 3600, e / 60 % 60, e % 60);
  if (m_tty)
    std::fprintf(stderr, "\r%s\033[K%s", line.c_str(), final_line ? "\n" : "");
  else
    std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
}

} // namespace hf
