#include "app/RunPool.hpp"

#include "core/Error.hpp"

#include <fmt/core.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

extern char** environ;

namespace hf {
namespace {
namespace fs = std::filesystem;

// The last line a failed step wrote (its one-line error).
std::string last_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

// The children's environment: this one with OMP_NUM_THREADS=1, so that the
// analysis of one job does not take both cores from the run beside it.
std::vector<char*> child_environment(std::vector<std::string>& keep) {
  keep.clear();
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "OMP_NUM_THREADS=", 16) != 0) keep.emplace_back(*e);
  keep.emplace_back("OMP_NUM_THREADS=1");
  std::vector<char*> env;
  for (auto& s : keep)
    env.push_back(s.data());
  env.push_back(nullptr);
  return env;
}

// One child: this executable with an argument vector (no shell), its output
// appended to `log`. Returns its pid.
pid_t spawn(const std::vector<std::string>& args, const std::string& log) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  std::vector<char*> argv;
  for (const auto& a : args)
    argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::vector<std::string> keep;
  auto env = child_environment(keep);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, "/proc/self/exe", &fa, nullptr, argv.data(), env.data());
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw RunError("cannot start a run for " + log + ": " + std::strerror(rc));
  return pid;
}

std::vector<std::string> run_args(const PoolJob& j) {
  std::vector<std::string> a{"heapflow", "run"};
  if (fs::exists(j.dir + "/checkpoint.bin") && !fs::exists(j.dir + "/summary.json")) {
    a.insert(a.end(), {"--resume", j.dir}); // the scene and --set come from the checkpoint
  } else {
    a.insert(a.end(), {j.scene, "--out", j.dir});
    for (const auto& s : j.sets)
      a.insert(a.end(), {"--set", s});
  }
  a.insert(a.end(), {"--threads", "1", "--quiet"});
  if (j.steps > 0) a.insert(a.end(), {"--steps", std::to_string(j.steps)});
  return a;
}

// waitpid for any child, calling tick() every 30 s while none has ended.
pid_t wait_for_child(int& status, const std::function<void()>& tick) {
  using Clock = std::chrono::steady_clock;
  auto last = Clock::now();
  for (;;) {
    const pid_t pid = waitpid(-1, &status, tick ? WNOHANG : 0);
    if (pid != 0) return pid;
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    if (Clock::now() - last >= std::chrono::seconds(30)) {
      tick();
      last = Clock::now();
    }
  }
}

struct Running {
  std::size_t job;
  bool analysing;
  std::chrono::steady_clock::time_point start;
};

} // namespace

std::string pool_job_result(const PoolJob& job) {
  return job.dir + (job.analyze ? "/analysis.json" : "/summary.json");
}

PoolReport run_pool(const std::vector<PoolJob>& jobs, int slots, const std::string& label,
                    const std::function<void(const PoolJob&, bool)>& done,
                    const std::function<void()>& tick) {
  std::vector<std::size_t> todo;
  for (std::size_t k = 0; k < jobs.size(); ++k)
    if (!fs::exists(pool_job_result(jobs[k]))) todo.push_back(k);
  slots = std::max(1, slots);
  fmt::print("{}: {} of {} runs to do, {} at a time, one thread each\n", label, todo.size(),
             jobs.size(), slots);
  std::fflush(stdout);
  PoolReport report;
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  auto log_of = [&](std::size_t k) { return jobs[k].dir + "/log.txt"; };
  auto finish = [&](std::size_t k, bool ok, const Running& r) {
    ++report.ran;
    if (!ok) report.failed[jobs[k].dir] = last_line(log_of(k));
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - r.start).count();
    fmt::print("{}: {} {} after {:.0f} s ({} of {})\n", label, jobs[k].dir, ok ? "done" : "FAILED",
               s, report.ran, todo.size());
    std::fflush(stdout);
    if (done) done(jobs[k], ok);
  };
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && int(running.size()) < slots) {
      const std::size_t k = todo[next++];
      fs::create_directories(jobs[k].dir);
      fmt::print("{}: starting {}\n", label, jobs[k].dir);
      std::fflush(stdout);
      running[spawn(run_args(jobs[k]), log_of(k))] = {k, false, std::chrono::steady_clock::now()};
    }
    int status = 0;
    const pid_t pid = wait_for_child(status, tick);
    if (pid < 0) throw RunError(std::string("waiting for the runs: ") + std::strerror(errno));
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const Running r = it->second;
    running.erase(it);
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (ok && jobs[r.job].analyze && !r.analysing) { // the same slot goes on to the analysis
      running[spawn({"heapflow", "analyze", jobs[r.job].dir}, log_of(r.job))] = {r.job, true,
                                                                                 r.start};
      continue;
    }
    finish(r.job, ok, r);
  }
  return report;
}

} // namespace hf
