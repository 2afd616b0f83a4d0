#pragma once
// How many OpenMP threads a run should use on a machine it may share.
//
// libgomp's threads spin at every barrier before they sleep. A run with as
// many threads as cores, beside another busy process, then waits for a
// thread that has lost its core while its partner spins on the other one.
// Measured on this 2-core machine (ssh_quick resumed at t = 10 s, 4453
// grains, 2e4 steps; docs/threads.md, bench/shared-machine):
// - 2 threads alone 5,083 steps/s; beside a busy loop 1,382 (3.7x slower);
// - OMP_WAIT_POLICY=passive: 3,625 alone (-29 %), 3,236 beside a busy loop;
// - 1 thread: 3,770 alone, and about as fast beside a busy loop.
// So a run left to choose its threads re-reads the machine's load every
// period and uses the cores the other processes leave idle, at least one.
// Results are bit-identical for any thread count (ARCHITECTURE.md), so a
// change between steps changes nothing but the time.
#include <chrono>
#include <functional>
#include <optional>

namespace hf {

// CPU time since boot, in seconds: all processes' and this one's.
struct CpuTimes {
  double machine_busy_s = 0; // /proc/stat: user + nice + system + irq + softirq + steal
  double own_s = 0;          // this process, all its threads (getrusage)
};
// From /proc/stat and getrusage; nothing where /proc/stat cannot be read.
std::optional<CpuTimes> read_cpu_times();

class CoreShare {
public:
  using Clock = std::chrono::steady_clock;
  using Sampler = std::function<std::optional<CpuTimes>()>;
  // `cores`: the most threads to use (OpenMP's default, all cores).
  explicit CoreShare(int cores, Sampler sample = read_cpu_times,
                     Clock::duration period = std::chrono::seconds(1));
  // The threads to use from now on: re-decided when a period has passed
  // since the last decision, from the cores the others kept busy meanwhile.
  int threads(Clock::time_point now = Clock::now());
  // The others' busy cores over the last period [cores] (tests, diagnostics).
  double others_busy() const { return m_others; }

private:
  int m_cores, m_threads;
  Sampler m_sample;
  Clock::duration m_period;
  Clock::time_point m_last;
  std::optional<CpuTimes> m_last_times;
  double m_others = 0;
};

} // namespace hf
