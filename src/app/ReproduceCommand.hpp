#pragma once
// `heapflow reproduce [--quick]` (docs/reproduction.md): runs the plan of
// app/ReproducePlan.hpp (points of the paper's study, each an ensemble of
// seeds, side by side one thread each), keeps each finished run's small
// results in the results folder, and from those writes the verdicts
// (claims.json), the table of points (points.csv), the paper's Figs. 2b, 4a,
// 4b and 5, and report.html; with --doc, the Markdown page beside them.
// Stopped, it picks up where it was: from the results folder (which may be
// committed and moved to another machine) and from the runs' checkpoints.
#include <nlohmann/json.hpp>

#include <string>

namespace hf {

struct ReproduceOptions {
  bool quick = false; // ssh_quick variants (about 20 min) instead of the paper's channels
  std::string out = "reproduce"; // run folders (run.h5, checkpoints) and report.html
  std::string results;           // small results, figures, verdicts; default OUT/results
  std::string doc;               // a Markdown page to write (docs/reproduction.md); empty: none
  int jobs = 0;                  // runs at a time; 0: one per core
  bool only_report = false;      // no runs: the verdicts and figures from the results
  std::string command;           // the command line, for the report
};

nlohmann::json run_reproduce(const ReproduceOptions& options);

} // namespace hf
