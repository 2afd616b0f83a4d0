#pragma once
// From a run directory to the paper's numbers (`heapflow analyze`): the
// growth fit, the steady state and the wave speeds, as analysis.json.
#include "analysis/GrowthFit.hpp"
#include "io/RunReader.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace hf {

struct RunAnalysis {
  std::optional<GrowthFit> growth; // when the run has heap_area_m2
  double steady_from_s = 0;        // steady window start [s]
  nlohmann::json json;             // everything, as written to analysis.json
};

// Rules (docs/analysis.md): the growth fit starts where A_t reaches 5 % of its
// plateau; the steady window starts at t0 + 3 tau (95 % grown), or at 3/4 of
// the run when that leaves fewer than 10 samples or there is no fit.
RunAnalysis analyze_run(const RunReader& run);

// Runs analyze_run and writes DIR/analysis.json atomically.
RunAnalysis analyze_dir(const std::string& dir);

} // namespace hf
