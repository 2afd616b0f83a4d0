#include "app/ReproducePlan.hpp"

#include "core/Sha256.hpp"

#include "app/Ensemble.hpp"
#include "app/Summary.hpp"
#include "app/Verdicts.hpp"
#include "core/Error.hpp"
#include "io/AtomicFile.hpp"
#include "io/RunReader.hpp"

#include <fmt/core.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

namespace hf {
namespace {
namespace fs = std::filesystem;

nlohmann::json read_json_file(const fs::path& p) {
  std::ifstream in(p);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw RunError(fmt::format("{}: not JSON ({})", p.string(), e.what()));
  }
}

// A point of the channel scenes at width W and rate Q; the hopper's box must
// span the gap, so its y extent follows W.
ReproPoint channel_point(const std::string& name, const std::string& scene, double w, double q,
                         const std::string& box_max) {
  ReproPoint p;
  p.name = name;
  p.scene = scene;
  p.width_m = w;
  p.rate_per_mm = q;
  p.sets = {fmt::format("channel.width={}", w), fmt::format("hopper.rate_per_mm={}", q)};
  if (!box_max.empty()) p.sets.push_back("hopper.region_max=" + box_max);
  return p;
}

ReproPlan quick_plan() {
  ReproPlan p;
  p.mode = "quick";
  p.lever_reason = "ssh_quick is already half as long and ten times softer than the paper's "
                   "channel (scenes/ssh_quick.toml)";
  const std::string q = "ssh_quick";
  p.points = {channel_point("w10_q100", q, 0.04, 100, "[0.152, 0.04, 0.32]"),
              channel_point("w10_q150", q, 0.04, 150, "[0.152, 0.04, 0.32]"),
              channel_point("w15_q150", q, 0.06, 150, "[0.152, 0.06, 0.32]"),
              channel_point("w15_q200", q, 0.06, 200, "[0.152, 0.06, 0.32]")};
  for (auto& pt : p.points) {
    pt.first_seed = 11;
    pt.seeds = 2;
  }
  return p;
}

// A point that checks a lever or a choice of the full plan: `base` with one
// key set (after the levers, so it wins), judged against `base`.
ReproPoint check_point(const ReproPoint& base, const std::string& name, const std::string& set,
                       const std::string& role, double cost_s) {
  ReproPoint c = base;
  c.name = name;
  c.sets.push_back(set);
  c.role = role;
  c.against = base.name;
  c.cost_s = cost_s;
  return c;
}

// The points that check the full plan's levers and choices against the
// paper channel point they vary (docs/reproduction.md).
void add_check_points(ReproPlan& p, double per_grain_s) {
  const ReproPoint& w10_q225 = p.points[0];
  const ReproPoint& w10_q120 = p.points[3];
  // The stiffness check at the smallest channel (the paper's k_n): it takes
  // sqrt(10) times as many steps, so there it costs least (7e3 grains).
  const ReproPoint stiff = check_point(w10_q120, "w10_q120_kn4e4", "contact.k_n=4e4", "stiffness",
                                       w10_q120.cost_s * std::sqrt(10.0));
  ReproPoint theta = check_point(w10_q225, "w10_q225_theta40", "gravity.tilt_deg=40", "theta",
                                 per_grain_s * 13.1e3 * 20);
  ReproPoint length = check_point(w10_q225, "w10_q225_l150", "channel.length=0.6", // L = 150 R
                                  "length", per_grain_s * 9.3e3 * 20);
  for (ReproPoint* q : {&theta, &length}) {
    q->paper_channel = false;
    q->seeds = 2;
  }
  // The friction law: the paper's regularised Coulomb force has no spring;
  // a Cundall-Strack spring (linear_history, k_t = 2/7 k_n) at the cheapest
  // point says how much the results lean on that choice.
  const ReproPoint friction =
      check_point(w10_q120, "w10_q120_history", "contact.tangential=linear_history", "friction",
                  w10_q120.cost_s * 1.1);
  p.points.insert(p.points.begin() + 4, stiff); // right after the point it checks
  p.points.insert(p.points.end(), {theta, length, friction});
}

ReproPlan full_plan() {
  ReproPlan p;
  p.mode = "full";
  // docs/reproduction.md "Cost levers": k_n / 10 (as Silbert et al. 2001
  // soften k_n; the stiffness point checks it), t_c / dt = 20 (the accuracy
  // study: phi_inf within 0.1 % of t_c / dt = 100 on ssh_quick), and a skin of
  // 0.3 d: the flow leaves the channel at 3 m/s, so the lists were rebuilt
  // every 6 steps and the rebuild was 44 % of a step; with 0.3 d the W = 10 R
  // channel ran 1.19x faster (session 16).
  p.levers = {"contact.k_n=4e3", "time.steps_per_collision=20", "neighbor.skin=0.0024"};
  p.lever_reason = "k_n / 10 as Silbert et al. soften it, t_c/dt = 20, skin 0.3 d";
  const std::string w10 = "ssh_w10", w20 = "ssh_w20";
  const std::string box10 = "[0.152, 0.04, 0.55]", box15 = "[0.152, 0.06, 0.55]";
  // The paper's channels first (Figs. 2b and 5), then the rest of Figs. 4a
  // and 4b.
  p.points = {channel_point("w10_q225", w10, 0.04, 225, box10),
              channel_point("w20_q650", w20, 0.08, 650, ""),
              channel_point("w10_q160", w10, 0.04, 160, box10),
              channel_point("w10_q120", w10, 0.04, 120, box10),
              channel_point("w10_q300", w10, 0.04, 300, box10),
              channel_point("w15_q300", w10, 0.06, 300, box15)};
  p.points[0].paper_channel = true;
  p.points[1].paper_channel = true;
  // A run lasts t0 + 3 tau (the steady state's start, app/RunAnalysis) plus
  // max(3 tau, 5 s) of steady state, or the scenes' 20 s if that is shorter,
  // with tau and t0 (under 1 s) as the first full study measured them
  // (docs/reproduction.md, "Run lengths"): W = 20 R at 650 /s/mm, tau = 0.79 s,
  // holds 5e4 grains: 8 s; W = 10 R at 120, tau = 2.66 s: 17 s; at 300,
  // tau = 1.62 s: 11 s. The others (tau 3.0-3.7 s) keep 20 s.
  p.length_reason = "t0 + 3 tau (where the steady state starts) plus max(3 tau, 5 s) of steady "
                    "state, with tau and t0 as the first full study (2026-12-18) measured them, "
                    "or the scenes' 20 s where that is shorter";
  p.points[1].sets.push_back("time.duration=8");
  p.points[3].sets.push_back("time.duration=17");
  p.points[4].sets.push_back("time.duration=11");
  for (auto& pt : p.points)
    pt.first_seed = 1;
  // Expected wall time of a run on one thread, for the order of the runs
  // (plan_jobs): W10/225 and W20/650 as this plan's first study measured them
  // (2026-12-18: 776-931 s, 1,431 s); the others scaled from W10/225 by
  // grains x simulated time, with the grains the first full study ended with.
  const double per_grain_s = 830.0 / (15.8e3 * 20); // [s per grain and simulated second]
  const double grains[] = {15.8e3, 50.4e3, 10.4e3, 7.2e3, 18.5e3, 18.7e3};
  const double seconds[] = {20, 8, 20, 17, 11, 20};
  for (std::size_t k = 0; k < p.points.size(); ++k)
    p.points[k].cost_s = per_grain_s * grains[k] * seconds[k];
  p.points[1].cost_s = 1430;
  add_check_points(p, per_grain_s);
  return p;
}

std::string seed_folder(const ReproPoint& p, std::int64_t seed) {
  return p.name + "/seed_" + std::to_string(seed);
}

// A_t (fields and count) thinned to every 0.05 s: Fig. 2b from committed data.
void write_growth_series(const std::string& run_dir, const std::string& csv) {
  const RunReader r(run_dir);
  if (!r.has_series("heap_area_cg_m2")) return;
  const Series cg = r.series("heap_area_cg_m2");
  std::ostringstream out;
  out << "t_s,heap_area_cg_m2\n";
  double next = 0;
  for (std::size_t k = 0; k < cg.t.size(); ++k)
    if (cg.t[k] >= next - 1e-12) {
      out << fmt::format("{:.4f},{:.6g}\n", cg.t[k], cg.value[k]);
      next = cg.t[k] + 0.05;
    }
  write_file_atomically(csv, out.str(), "the A_t series");
}

} // namespace

ReproPlan reproduce_plan(bool quick) {
  return quick ? quick_plan() : full_plan();
}

namespace {
// SHA-256 of a scene file's text: the same --set on an edited scene is
// another run.
std::string scene_sha256(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  return sha256_hex(
      std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()));
}

// A kept result must come from the job the plan would run now: the same
// settings, and (when it was kept with one) the same scene text. `hashes`
// holds each scene file's hash once it is read (a plan keeps many seeds of
// one scene).
void check_kept(const fs::path& kept, const PoolJob& job,
                std::map<std::string, std::string>& hashes) {
  const fs::path run = kept / "run.json";
  if (!fs::exists(run)) return; // results of a version that did not keep run.json
  const auto j = read_json_file(run);
  if (j.contains("sets") && j["sets"] != nlohmann::json(job.sets))
    throw RunError(fmt::format("{}: kept with the settings {}, but this plan runs it with {}; "
                               "give --results another folder for this plan",
                               run.string(), j["sets"].dump(), nlohmann::json(job.sets).dump()));
  if (!j.contains("scene_sha256")) return;
  auto [it, fresh] = hashes.try_emplace(job.scene);
  if (fresh) it->second = scene_sha256(job.scene);
  if (j["scene_sha256"] != it->second)
    throw RunError(fmt::format("{}: kept from another text of {}; give --results another folder "
                               "for this scene",
                               run.string(), job.scene));
}
} // namespace

std::vector<PoolJob> plan_jobs(const ReproPlan& plan, const std::string& out,
                               const std::string& results,
                               const std::function<std::string(const std::string&)>& scene_file) {
  std::vector<std::pair<double, PoolJob>> jobs;
  std::map<std::string, std::string> scene_hashes;
  for (const auto& p : plan.points)
    for (int k = 0; k < p.seeds; ++k) {
      const std::int64_t seed = p.first_seed + k;
      PoolJob j;
      j.scene = scene_file(p.scene);
      j.sets = {"scene.seed=" + std::to_string(seed)};
      j.sets.insert(j.sets.end(), plan.levers.begin(), plan.levers.end());
      j.sets.insert(j.sets.end(), p.sets.begin(), p.sets.end());
      j.dir = (fs::path(out) / seed_folder(p, seed)).string();
      j.analyze = true;
      const fs::path kept = fs::path(results) / seed_folder(p, seed);
      if (fs::exists(kept / "analysis.json")) {
        check_kept(kept, j, scene_hashes);
        continue;
      }
      jobs.emplace_back(p.cost_s, j);
    }
  std::stable_sort(jobs.begin(), jobs.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<PoolJob> sorted;
  for (auto& [cost, j] : jobs)
    sorted.push_back(std::move(j));
  return sorted;
}

void keep_results(const PoolJob& job, const std::string& out, const std::string& results,
                  bool paper_channel) {
  const fs::path rel = fs::relative(job.dir, out);
  const fs::path to = fs::path(results) / rel;
  fs::create_directories(to);
  fs::copy_file(job.dir + "/analysis.json", to / "analysis.json.tmp",
                fs::copy_options::overwrite_existing);
  if (fs::exists(job.dir + "/summary.json")) {
    // The run's cost and identity beside its analysis (no series, no frames).
    std::ifstream in(job.dir + "/summary.json");
    const auto s = nlohmann::json::parse(in);
    nlohmann::json keep;
    for (const char* k : {"scene", "steps", "simulated_time_s", "wall_seconds", "particles",
                          "state_sha256", "dt_s", "t_c_s", "neighbor_rebuilds", "threads"})
      if (s.contains(k)) keep[k] = s[k];
    keep["sets"] = job.sets;
    keep["scene_sha256"] = scene_sha256(job.scene);
    write_json_atomically((to / "run.json").string(), keep);
  }
  if (paper_channel) write_growth_series(job.dir, (to / "growth.csv").string());
  fs::rename(to / "analysis.json.tmp", to / "analysis.json"); // last: it marks the run done
}

} // namespace hf

namespace hf {
namespace {

// The statistics of one quantity in an ensemble summary, or nullopt.
struct Stat {
  double mean, se;
  int n;
};
std::optional<Stat> stat_of(const nlohmann::json& summary, const std::string& q) {
  if (!summary.contains("quantities") || !summary["quantities"].contains(q)) return std::nullopt;
  const auto& s = summary["quantities"][q];
  if (!s.contains("stderr") || !s["stderr"].is_number()) return std::nullopt;
  return Stat{s["mean"].get<double>(), s["stderr"].get<double>(), s["n"].get<int>()};
}

} // namespace

nlohmann::json collect_results(const ReproPlan& plan, const std::string& results) {
  nlohmann::json out = {{"mode", plan.mode},
                        {"levers", plan.levers},
                        {"points", nlohmann::json::array()},
                        {"rows", nlohmann::json::array()},
                        {"missing", nlohmann::json::array()}};
  for (const auto& p : plan.points) {
    std::vector<nlohmann::json> analyses;
    std::vector<std::int64_t> seeds;
    for (int k = 0; k < p.seeds; ++k) {
      const std::int64_t seed = p.first_seed + k;
      const fs::path f = fs::path(results) / seed_folder(p, seed) / "analysis.json";
      if (!fs::exists(f)) {
        out["missing"].push_back(seed_folder(p, seed));
        continue;
      }
      analyses.push_back(read_json_file(f));
      seeds.push_back(seed);
      if (p.role != "sweep") continue;
      nlohmann::json row = claim_row(analyses.back());
      row["point"] = p.name;
      row["seed"] = seed;
      row["width_m"] = p.width_m;
      row["rate_per_mm"] = p.rate_per_mm;
      out["rows"].push_back(row);
    }
    nlohmann::json point = {{"name", p.name},
                            {"role", p.role},
                            {"against", p.against},
                            {"width_m", p.width_m},
                            {"rate_per_mm", p.rate_per_mm},
                            {"sets", p.sets},
                            {"seeds_planned", p.seeds},
                            {"paper_channel", p.paper_channel}};
    point["ensemble"] = ensemble_summary(analyses, seeds);
    out["points"].push_back(point);
  }
  return out;
}

nlohmann::json compare_points(const std::string& what, const nlohmann::json& point,
                              const nlohmann::json& against,
                              const std::vector<std::string>& quantities) {
  const std::string crit =
      "every difference's 95 % Welch interval contains 0 (2 seeds or more each)";
  const std::string paper_says = what;
  std::string measured, by, why;
  for (const auto& q : quantities) {
    const auto a = stat_of(point["ensemble"], q), b = stat_of(against["ensemble"], q);
    if (!a || !b || a->n < 2 || b->n < 2) {
      why += fmt::format("{}{}: fewer than 2 seeds with it", why.empty() ? "" : "; ", q);
      continue;
    }
    const double va = a->se * a->se, vb = b->se * b->se, se = std::sqrt(va + vb);
    // Welch-Satterthwaite degrees of freedom.
    const double df = se > 0 ? (va + vb) * (va + vb) / (va * va / (a->n - 1) + vb * vb / (b->n - 1))
                             : double(a->n + b->n - 2);
    const double half = student_t_975(std::max(1, int(std::floor(df)))) * se;
    const double diff = a->mean - b->mean;
    measured += fmt::format("{}{}: {:.4g} against {:.4g} ({:+.1f} %, interval +-{:.2g})",
                            measured.empty() ? "" : "; ", q, a->mean, b->mean,
                            b->mean != 0 ? 100 * diff / b->mean : NAN, half);
    if (std::abs(diff) > half)
      by += fmt::format("{}{} {:+.1f} %", by.empty() ? "" : ", ", q,
                        b->mean != 0 ? 100 * diff / b->mean : NAN);
  }
  nlohmann::json c = {{"claim", what},
                      {"paper", paper_says},
                      {"measured", measured.empty() ? why : measured},
                      {"criterion", crit},
                      {"point", point["name"]},
                      {"against", against["name"]}};
  if (!why.empty() && by.empty())
    c["verdict"] = "cannot tell (" + why + ")";
  else if (!by.empty())
    c["verdict"] = "does not hold (" + by + ")";
  else
    c["verdict"] = "holds";
  return c;
}

nlohmann::json record_sitting(const std::string& results, const std::string& started,
                              double elapsed_s, std::size_t runs, int slots) {
  const fs::path file = fs::path(results) / "sittings.json";
  nlohmann::json j = fs::exists(file) ? read_json_file(file) : nlohmann::json::object();
  if (!j.contains("sittings")) j["sittings"] = nlohmann::json::array();
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  nlohmann::json entry = {{"started", started},
                          {"elapsed_s", elapsed_s},
                          {"runs_finished", runs},
                          {"slots", slots},
                          {"host", host}};
  bool found = false;
  for (auto& s : j["sittings"])
    if (s["started"] == started) {
      s = entry;
      found = true;
    }
  if (!found) j["sittings"].push_back(entry);
  double total = 0;
  for (const auto& s : j["sittings"])
    total += s["elapsed_s"].get<double>();
  j["total_elapsed_s"] = total;
  fs::create_directories(results);
  write_json_atomically(file.string(), j);
  return j;
}

} // namespace hf

namespace hf {

nlohmann::json judge_study(const nlohmann::json& study, double diameter) {
  nlohmann::json claims = judge_claims(study["rows"], diameter);
  auto find = [&](const std::string& name) -> const nlohmann::json* {
    for (const auto& p : study["points"])
      if (p["name"] == name) return &p;
    return nullptr;
  };
  for (const auto& p : study["points"]) {
    const std::string role = p["role"];
    if (role == "sweep") continue;
    const nlohmann::json* against = find(p["against"].get<std::string>());
    if (!against)
      throw InputError("reproduce plan: point " + p["name"].get<std::string>() +
                       " is checked against no point");
    nlohmann::json c;
    if (role == "stiffness") {
      c = compare_points("the paper's k_n = 4e4 N/m gives the softened run's tau, phi_inf and h", p,
                         *against, {"tau_s", "phi_inf_deg", "flow_height_m"});
      c["paper"] = "k_n = 4e4 N/m; the study runs k_n softened (cost lever)";
    } else if (role == "friction") {
      c = compare_points("a tangential spring (linear_history) gives the paper's law's tau, "
                         "phi_inf and h",
                         p, *against, {"tau_s", "phi_inf_deg", "flow_height_m"});
      c["paper"] = "F_t = min(mu F_n, gamma_t V_s), no spring; the paper does not vary it";
    } else {
      c = compare_points("phi_inf and h do not depend on " +
                             std::string(role == "theta" ? "theta" : "L"),
                         p, *against, {"phi_inf_deg", "flow_height_m"});
      c["paper"] = "phi_inf and h independent of theta and L (section 3)";
    }
    claims.push_back(c);
  }
  return claims;
}

} // namespace hf
