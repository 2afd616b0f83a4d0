#pragma once
#include <chrono>
#include <cstdint>

namespace hf {

// One progress line on stderr: simulated time, steps/s, ETA. Rewritten in
// place on a terminal; elsewhere (CI logs) a new line every 10 % of the run.
class Progress {
public:
  // first_step: where the run starts (a resumed run), for the steps/s and ETA.
  Progress(std::int64_t total_steps, double dt, bool enabled, std::int64_t first_step = 0);
  void update(std::int64_t done);
  void finish(std::int64_t done);

private:
  void print(std::int64_t done, bool final_line);
  std::int64_t m_total, m_first;
  double m_dt;
  bool m_enabled, m_tty;
  std::chrono::steady_clock::time_point m_start, m_last;
  int m_last_decile = 0;
};

} // namespace hf
