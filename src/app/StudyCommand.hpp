#pragma once
// `heapflow study accuracy [--quick]`: what accuracy costs in time. Sweeps
// the time-step ratio t_c/dt, the stiffness softening (k_n / 4, 16, 64 at
// fixed e) and the neighbour skin on three cases (the binary collision, the
// settle box, ssh_quick), and the precision (the pair law in float, against
// double at the same time step), measures the wall time and the error of each
// observable against the analytic value or the finest run, and writes
// docs/accuracy.md (generated) with a Pareto plot (error against wall time).
#include <nlohmann/json.hpp>

#include <string>

namespace hf {

struct StudyOptions {
  bool quick = false;
  std::string out = "study_accuracy";   // runs
  std::string doc = "docs/accuracy.md"; // the generated page; its plot goes beside it
  int threads = 0;
  std::string command_line; // written on the page's first line
};

nlohmann::json run_accuracy_study(const StudyOptions& options);

} // namespace hf
