#pragma once
// `heapflow sweep FILE`: a grid of independent runs over scene keys (Q_in and
// W for the paper's Figs. 3 and 4, or any other key), on one machine or
// across MPI ranks (docs/sweeps.md).
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace hf {

struct SweepSpec {
  std::string file;              // the sweep file
  std::string scene;             // scene file, resolved against the sweep file's folder
  std::string out;               // sweep directory
  std::vector<std::string> sets; // fixed overrides for every run
  std::vector<std::string> keys; // swept keys, in file order
  std::vector<std::vector<std::string>> values; // values[k]: the values of keys[k], as text
};

// Reads and checks a sweep file; throws InputError "file:line: key: message".
SweepSpec load_sweep(const std::string& file);

// The runs of the grid: each is the list of "key=value" overrides (last key fastest).
std::vector<std::vector<std::string>> sweep_runs(const SweepSpec& spec);

struct SweepOptions {
  std::string file;
  std::string out; // overrides the file's [sweep] out
  int threads = 0; // per rank; 0: OpenMP's default
  bool quiet = false;
};

// Runs what is not done yet (a run whose analysis.json exists is kept), on
// this rank's share under MPI, and on rank 0 writes sweep.csv, sweep.json and
// the figures. Returns sweep.json's content (on rank 0; other ranks: {}).
nlohmann::json run_sweep(const SweepOptions& options);

// One run of a sweep: its scene, every override, and the swept ones (which
// name its directory and fill its row).
struct SweepRun {
  std::string scene;
  std::vector<std::string> sets, swept;
};
// The work of run_sweep on an explicit list of runs (heapflow reproduce).
nlohmann::json run_sweep_runs(const std::string& out_dir, const std::vector<SweepRun>& runs,
                              const std::vector<std::string>& keys, const SweepOptions& options);

} // namespace hf
