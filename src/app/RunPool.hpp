#pragma once
// Independent runs side by side (ensembles, `heapflow reproduce`): each job is
// a child process of this executable, one thread each, `slots` at a time.
// A job runs `heapflow run` (or `run --resume` when its folder holds a
// checkpoint from a run that stopped early), then, if asked, `heapflow
// analyze` of its folder. A job whose folder already has the file it would
// make (summary.json, or analysis.json when analysed) is not run again, so a
// pool that was stopped picks up where it was.
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace hf {

struct PoolJob {
  std::string scene;             // scene file
  std::vector<std::string> sets; // --set key=value
  std::string dir;               // the run's folder
  std::int64_t steps = 0;        // 0: the scene's duration
  bool analyze = false;          // then `heapflow analyze dir`
};

struct PoolReport {
  std::map<std::string, std::string> failed; // dir -> the failed step's last line
  std::size_t ran = 0;                       // jobs run (not done before)
};

// Runs the jobs not done yet; `done(job, ok)` is called in this process as
// each ends (to collect its results before the next starts), and `tick()`
// about every 30 s while they run (to record progress that a stop must not
// lose). `label` leads the progress lines.
PoolReport run_pool(const std::vector<PoolJob>& jobs, int slots, const std::string& label,
                    const std::function<void(const PoolJob&, bool)>& done = {},
                    const std::function<void()>& tick = {});

// The file a finished job leaves: DIR/analysis.json or DIR/summary.json.
std::string pool_job_result(const PoolJob& job);

} // namespace hf
