#include "core/CoreShare.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <unistd.h>

namespace hf {

std::optional<CpuTimes> read_cpu_times() {
  // proc(5): the first line of /proc/stat is "cpu user nice system idle
  // iowait irq softirq steal ...", summed over CPUs, in clock ticks.
  std::ifstream in("/proc/stat");
  std::string line, label;
  if (!std::getline(in, line)) return std::nullopt;
  std::istringstream words(line);
  double v[8] = {};
  words >> label;
  for (double& x : v)
    words >> x;
  if (label != "cpu" || !words) return std::nullopt;
  const double tick = 1.0 / double(sysconf(_SC_CLK_TCK)); // [s]
  CpuTimes t;
  t.machine_busy_s = (v[0] + v[1] + v[2] + v[5] + v[6] + v[7]) * tick; // not idle, iowait
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  t.own_s = double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
            1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  return t;
}

CoreShare::CoreShare(int cores, Sampler sample, Clock::duration period)
    : m_cores(std::max(1, cores)), m_threads(m_cores), m_sample(std::move(sample)),
      m_period(period), m_last(Clock::now()), m_last_times(m_sample()) {}

int CoreShare::threads(Clock::time_point now) {
  if (m_cores == 1 || now - m_last < m_period) return m_threads;
  const std::optional<CpuTimes> t = m_sample();
  const double wall = std::chrono::duration<double>(now - m_last).count();
  if (t && m_last_times && wall > 0) {
    // The others' CPU time over the period, in cores; a process that uses
    // half a core or more takes one from this run.
    const double others =
        ((t->machine_busy_s - m_last_times->machine_busy_s) - (t->own_s - m_last_times->own_s)) /
        wall;
    m_others = std::max(0.0, others);
    m_threads = std::clamp(m_cores - int(std::lround(m_others)), 1, m_cores);
  }
  m_last = now;
  m_last_times = t;
  return m_threads;
}

} // namespace hf
