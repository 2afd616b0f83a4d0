#pragma once
// DIR/checkpoint.bin: everything a run needs to continue bit for bit
// (docs/data-format.md). Written atomically (temporary file, then rename) and
// sealed with a SHA-256 of its content, so a truncated or corrupted file stops
// the resume with a clear error instead of a wrong run.
#include "observe/Observer.hpp"
#include "observe/SeriesStore.hpp"

#include <memory>
#include <string>
#include <vector>

namespace hf {

struct CheckpointHeader {
  std::string scene;             // scene file of the run (absolute path)
  std::string scene_text;        // its text when the run started (empty in version 1 files)
  std::vector<std::string> sets; // its --set overrides
  std::int64_t total_steps = 0;  // the run's target
  std::int64_t step = 0;         // the step the checkpoint holds
};

std::string checkpoint_path(const std::string& dir);

// The whole checkpoint file's bytes, and writing such bytes atomically: a run
// keeps the bytes of its last good state to write them if the state breaks.
std::string checkpoint_bytes(const CheckpointHeader& header, const Simulation& sim,
                             const SeriesStore& series,
                             const std::vector<std::unique_ptr<Observer>>& observers);
void write_checkpoint_bytes(const std::string& dir, const std::string& bytes);

inline void write_checkpoint(const std::string& dir, const CheckpointHeader& header,
                             const Simulation& sim, const SeriesStore& series,
                             const std::vector<std::unique_ptr<Observer>>& observers) {
  write_checkpoint_bytes(dir, checkpoint_bytes(header, sim, series, observers));
}

// Reads and checks the whole file, returns its header. Throws RunError.
CheckpointHeader read_checkpoint_header(const std::string& dir);

// Restores the state into a simulation built from the header's scene and
// observers made for it. Throws RunError.
void read_checkpoint(const std::string& dir, Simulation& sim, SeriesStore& series,
                     const std::vector<std::unique_ptr<Observer>>& observers);

} // namespace hf
