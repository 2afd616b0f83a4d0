#include "app/ReproduceCommand.hpp"

#include "analysis/LinearFit.hpp"
#include "app/DemoCommand.hpp"
#include "app/ReproducePlan.hpp"
#include "app/ReproduceReport.hpp"
#include "app/Verdicts.hpp"
#include "core/Error.hpp"
#include "io/RunReader.hpp"
#include "render/Canvas.hpp"
#include "render/Figures.hpp"
#include "render/StudyFigures.hpp"
#include "scene/SceneSpec.hpp"

#include <fmt/core.h>

#include <omp.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>

namespace hf {
namespace {
namespace fs = std::filesystem;

std::string iso_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

const ReproPoint* point_of(const ReproPlan& plan, const std::string& out, const PoolJob& job) {
  const std::string name = fs::relative(job.dir, out).begin()->string();
  for (const auto& p : plan.points)
    if (p.name == name) return &p;
  return nullptr;
}

// Fig. 5 of a finished run of a paper channel: h(x, t) - <h>(x) over the
// first 2 s of its steady window (the paper's figure spans a few seconds; over
// the whole window a feature at 2 m/s is a horizontal streak), drawn from
// run.h5 before the run folder may be dropped.
void keep_spacetime_figure(const std::string& run_dir, const std::string& png) {
  if (!fs::exists(run_dir + "/run.h5") || !fs::exists(run_dir + "/analysis.json")) return;
  const RunReader r(run_dir);
  if (!r.has_spacetime()) return;
  std::ifstream in(run_dir + "/analysis.json");
  const auto a = nlohmann::json::parse(in);
  const double from = a.contains("steady") ? a["steady"].value("from_s", 0.0) : 0.0;
  SpaceTime h = r.spacetime(), window = h;
  window.t.clear();
  window.h.clear();
  for (std::size_t k = 0; k < h.t.size(); ++k)
    if (h.t[k] >= from && h.t[k] <= from + 2.0) {
      window.t.push_back(h.t[k]);
      window.h.insert(window.h.end(), h.h.begin() + std::ptrdiff_t(k * h.x.size()),
                      h.h.begin() + std::ptrdiff_t((k + 1) * h.x.size()));
    }
  render::Canvas canvas(800, 500);
  render::spacetime_figure(canvas, window, from, "");
  canvas.write_grey_png(png);
}

// Fig. 5 for each paper channel whose first seed's run is still on disk.
void spacetime_figures(const ReproPlan& plan, const std::string& out, const std::string& results) {
  for (const auto& p : plan.points)
    if (p.paper_channel)
      keep_spacetime_figure(
          (fs::path(out) / p.name / ("seed_" + std::to_string(p.first_seed))).string(),
          (fs::path(results) / ("fig5_" + p.name + ".png")).string());
}

// Runs what the results folder does not hold yet; returns the failures.
std::map<std::string, std::string> run_plan(const ReproPlan& plan, const ReproduceOptions& o,
                                            const std::string& results) {
  const auto jobs = plan_jobs(plan, o.out, results, find_scene);
  const int slots = o.jobs > 0 ? o.jobs : std::max(1, omp_get_num_procs());
  const std::string started = iso_now();
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t finished = 0;
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  if (!jobs.empty()) record_sitting(results, started, 0, 0, slots);
  auto keep = [&](const PoolJob& j) {
    const ReproPoint* p = point_of(plan, o.out, j);
    const bool paper = p && p->paper_channel;
    keep_results(j, o.out, results, paper);
    if (paper && j.dir.ends_with("seed_" + std::to_string(p->first_seed)))
      keep_spacetime_figure(j.dir, (fs::path(results) / ("fig5_" + p->name + ".png")).string());
  };
  // Runs that finished after an earlier sitting stopped before keeping them.
  for (const auto& j : jobs)
    if (fs::exists(pool_job_result(j))) keep(j);
  const PoolReport report = run_pool(
      jobs, slots, "reproduce",
      [&](const PoolJob& j, bool ok) {
        if (!ok) return;
        keep(j);
        record_sitting(results, started, elapsed(), ++finished, slots);
      },
      [&] { record_sitting(results, started, elapsed(), finished, slots); });
  if (!jobs.empty()) record_sitting(results, started, elapsed(), finished, slots);
  return report.failed;
}

} // namespace

nlohmann::json run_reproduce(const ReproduceOptions& o) {
  const ReproPlan plan = reproduce_plan(o.quick);
  const std::string results = o.results.empty() ? o.out + "/results" : o.results;
  fs::create_directories(results);
  fs::create_directories(o.out);
  const auto failed =
      o.only_report ? std::map<std::string, std::string>{} : run_plan(plan, o, results);
  spacetime_figures(plan, o.out, results);
  const SceneSpec first = load_scene(find_scene(plan.points.front().scene));
  const double d = first.hopper ? 2.0 * first.hopper->radius : 0.008;
  nlohmann::json study = collect_results(plan, results);
  study["claims"] = judge_study(study, d);
  study["failed"] = failed;
  write_reproduce_outputs(plan, study, results, o);
  if (!failed.empty())
    throw RunError(fmt::format("{} run(s) failed (first: {}: {}); the verdicts use the others",
                               failed.size(), failed.begin()->first, failed.begin()->second));
  return study;
}

} // namespace hf
