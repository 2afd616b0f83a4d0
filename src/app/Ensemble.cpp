#include "app/Ensemble.hpp"

#include "app/RunAnalysis.hpp"
#include "app/RunPool.hpp"
#include "app/Summary.hpp"
#include "core/Error.hpp"
#include "scene/SceneSpec.hpp"

#include <fmt/core.h>

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

namespace hf {
namespace {
namespace fs = std::filesystem;

std::string seed_dir(const std::string& out, std::int64_t seed) {
  return out + "/seed_" + std::to_string(seed);
}

// Runs the seeds that have no summary.json yet, `jobs` at a time
// (app/RunPool.hpp); returns the failed seeds with their messages.
std::map<std::int64_t, std::string> run_seeds(const EnsembleOptions& o,
                                              const std::vector<std::int64_t>& seeds) {
  std::vector<PoolJob> jobs;
  for (auto s : seeds) {
    PoolJob j{o.scene, {"scene.seed=" + std::to_string(s)}, seed_dir(o.out, s), o.steps, false};
    j.sets.insert(j.sets.end(), o.sets.begin(), o.sets.end());
    jobs.push_back(j);
  }
  const int slots = o.jobs > 0 ? o.jobs : std::max(1, omp_get_num_procs());
  const PoolReport report = run_pool(jobs, slots, "ensemble");
  std::map<std::int64_t, std::string> failed;
  for (std::size_t k = 0; k < seeds.size(); ++k)
    if (report.failed.count(jobs[k].dir)) failed[seeds[k]] = report.failed.at(jobs[k].dir);
  return failed;
}

struct Quantity {
  const char* name; // in ensemble.json
  const char* group;
  const char* key;
};
// What is averaged over the seeds. A wave speed is null in a seed where its
// family was not detected and resolved: such seeds are left out of its mean,
// and `n` says how many remain.
constexpr std::array<Quantity, 12> kQuantities{{
    {"tau_s", "growth", "tau_s"},
    {"gamma_per_s", "growth", "gamma_per_s"},
    {"a_inf_m2", "growth", "a_inf_m2"},
    {"t0_s", "growth", "t0_s"},
    {"growth_r2", "growth", "r2"},
    {"tau_count_s", "growth_count", "tau_s"},
    {"phi_inf_deg", "steady", "phi_inf_deg"},
    {"tan_phi_inf", "steady", "tan_phi_inf"},
    {"flow_height_m", "steady", "flow_height_m"},
    {"q_out_kg_per_s", "steady", "q_out_kg_per_s"},
    {"v_surface_m_per_s", "waves", "v_surface_m_per_s"},
    {"v_up_m_per_s", "waves", "v_up_m_per_s"},
}};

nlohmann::json statistics(const std::vector<double>& v) {
  nlohmann::json j = {{"n", v.size()}};
  if (v.empty()) return j;
  double mean = 0;
  for (double x : v)
    mean += x / double(v.size());
  j["mean"] = mean;
  if (v.size() < 2) return j;
  double ss = 0;
  for (double x : v)
    ss += (x - mean) * (x - mean);
  const double sd = std::sqrt(ss / double(v.size() - 1));
  const double se = sd / std::sqrt(double(v.size()));
  j["stddev"] = sd;
  j["stderr"] = se;
  j["ci95_half_width"] = student_t_975(int(v.size()) - 1) * se;
  return j;
}

} // namespace

double student_t_975(int df) {
  // Abramowitz & Stegun, Table 26.10 (P = 0.975).
  static constexpr std::array<double, 30> t{12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306,
                                            2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120,
                                            2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
                                            2.060,  2.056, 2.052, 2.048, 2.045, 2.042};
  if (df < 1) return std::numeric_limits<double>::quiet_NaN();
  return df <= 30 ? t[std::size_t(df - 1)] : 1.960;
}

nlohmann::json ensemble_summary(const std::vector<nlohmann::json>& analyses,
                                const std::vector<std::int64_t>& seeds) {
  nlohmann::json out = {{"seeds", seeds}};
  for (const Quantity& q : kQuantities) {
    std::vector<double> v;
    nlohmann::json per_seed = nlohmann::json::array();
    for (const auto& a : analyses) {
      const bool has = a.contains(q.group) && a[q.group].is_object() &&
                       a[q.group].contains(q.key) && a[q.group][q.key].is_number();
      per_seed.push_back(has ? a[q.group][q.key] : nlohmann::json());
      if (has) v.push_back(a[q.group][q.key].get<double>());
    }
    nlohmann::json s = statistics(v);
    s["per_seed"] = per_seed;
    out["quantities"][q.name] = s;
  }
  // The single-run bootstrap errors of tau beside the ensemble's spread: how
  // much one run's error bar understates the seed-to-seed spread.
  std::vector<double> boot;
  for (const auto& a : analyses)
    if (a.contains("growth") && a["growth"].contains("bootstrap") &&
        a["growth"]["bootstrap"].contains("tau_stderr_s") &&
        a["growth"]["bootstrap"]["tau_stderr_s"].is_number())
      boot.push_back(a["growth"]["bootstrap"]["tau_stderr_s"].get<double>());
  out["single_run_tau_bootstrap_stderr_s"] = statistics(boot);
  return out;
}

bool is_ensemble_dir(const std::string& dir) {
  if (fs::exists(dir + "/run.h5") || !fs::is_directory(dir)) return false;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory() && e.path().filename().string().rfind("seed_", 0) == 0) return true;
  return false;
}

nlohmann::json analyze_ensemble(const std::string& dir) {
  std::vector<std::pair<std::int64_t, std::string>> found;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (!e.is_directory() || name.rfind("seed_", 0) != 0) continue;
    try {
      found.emplace_back(std::stoll(name.substr(5)), e.path().string());
    } catch (const std::exception&) {
    }
  }
  std::sort(found.begin(), found.end());
  std::vector<nlohmann::json> analyses;
  std::vector<std::int64_t> seeds;
  nlohmann::json skipped = nlohmann::json::object();
  for (const auto& [seed, path] : found) {
    if (!fs::exists(path + "/summary.json")) {
      skipped[std::to_string(seed)] = "no summary.json: the run did not finish";
      continue;
    }
    fmt::print("ensemble: analysing seed {}\n", seed);
    std::fflush(stdout);
    analyses.push_back(analyze_dir(path).json);
    seeds.push_back(seed);
  }
  nlohmann::json j = ensemble_summary(analyses, seeds);
  j["dir"] = dir;
  j["not_analysed"] = skipped;
  write_json_atomically(dir + "/ensemble.json", j);
  return j;
}

nlohmann::json run_ensemble(const EnsembleOptions& o) {
  if (o.seeds < 2) throw InputError("--seeds: an ensemble needs at least 2 seeds");
  const SceneSpec spec = load_scene(o.scene, o.sets);
  std::vector<std::int64_t> seeds;
  for (int k = 0; k < o.seeds; ++k)
    seeds.push_back(std::int64_t(spec.seed) + k);
  fs::create_directories(o.out);
  const auto failed = run_seeds(o, seeds);
  nlohmann::json j = analyze_ensemble(o.out);
  if (!failed.empty()) {
    std::string what;
    for (const auto& [seed, msg] : failed) {
      j["failed"][std::to_string(seed)] = msg;
      what += fmt::format("{}seed {}: {}", what.empty() ? "" : "; ", seed, msg);
    }
    write_json_atomically(o.out + "/ensemble.json", j);
    throw RunError(fmt::format("{} of {} seeds failed ({}); the others are in {}/ensemble.json",
                               failed.size(), seeds.size(), what, o.out));
  }
  return j;
}

} // namespace hf
