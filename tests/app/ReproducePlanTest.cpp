// The reproduce study's bookkeeping and checks on hand-made results: the
// comparison of a check point with its sweep point (holding, failing, too few
// seeds), runs kept in the results folder not run again, rows taken from the
// sweep points only, and the wall time summed over sittings.
#include "app/ReproducePlan.hpp"
#include "app/Ensemble.hpp"
#include "app/Summary.hpp"
#include "app/Verdicts.hpp"
#include "core/Error.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>

namespace hf {
namespace {
namespace fs = std::filesystem;

nlohmann::json analysis(double tau, double phi, double h) {
  return {
      {"growth", {{"tau_s", tau}, {"gamma_per_s", 1 / tau}, {"r2", 0.99}}},
      {"steady",
       {{"phi_inf_deg", phi}, {"tan_phi_inf", std::tan(phi * M_PI / 180)}, {"flow_height_m", h}}}};
}

// A point document as collect_results makes it, from per-seed values.
nlohmann::json point(const std::string& name, const std::vector<double>& tau,
                     const std::vector<double>& phi, const std::vector<double>& h) {
  std::vector<nlohmann::json> a;
  std::vector<std::int64_t> seeds;
  for (std::size_t k = 0; k < tau.size(); ++k) {
    a.push_back(analysis(tau[k], phi[k], h[k]));
    seeds.push_back(std::int64_t(k) + 1);
  }
  return {{"name", name}, {"ensemble", ensemble_summary(a, seeds)}};
}

const std::vector<std::string> kQs = {"tau_s", "phi_inf_deg", "flow_height_m"};

TEST(ReproduceCheck, HoldsWhenTheMeansAgreeWithinTheirSpread) {
  const auto ref = point("ref", {3.0, 3.2, 3.1}, {53, 54, 53.5}, {0.20, 0.21, 0.205});
  const auto same = point("p", {3.1, 2.9, 3.3}, {53.6, 53.2, 54.1}, {0.203, 0.208, 0.20});
  const auto c = compare_points("no change", same, ref, kQs);
  EXPECT_EQ(c["verdict"], "holds") << c.dump(2);
}

TEST(ReproduceCheck, FailsAndSaysByHowMuchWhenAMeanMoves) {
  const auto ref = point("ref", {3.0, 3.2, 3.1}, {53, 54, 53.5}, {0.20, 0.21, 0.205});
  // phi_inf 5 degrees higher (about 10 standard errors); tau and h as before.
  const auto moved = point("p", {3.1, 2.9, 3.3}, {58.6, 58.2, 59.1}, {0.203, 0.208, 0.20});
  const auto c = compare_points("no change", moved, ref, kQs);
  const std::string v = c["verdict"];
  EXPECT_EQ(v.rfind("does not hold (phi_inf_deg +9.", 0), 0u) << v; // +5.1 / 53.5 = +9.5 %
  EXPECT_EQ(v.find("tau_s"), std::string::npos) << v;
}

TEST(ReproduceCheck, CannotTellWithOneSeedOrNone) {
  const auto ref = point("ref", {3.0, 3.2, 3.1}, {53, 54, 53.5}, {0.20, 0.21, 0.205});
  const auto one = point("p", {3.1}, {53.6}, {0.203});
  EXPECT_EQ(compare_points("x", one, ref, kQs)["verdict"].get<std::string>().rfind(
                "cannot tell (tau_s: fewer than 2 seeds", 0),
            0u);
  const auto none = point("p", {}, {}, {});
  EXPECT_EQ(
      compare_points("x", none, ref, kQs)["verdict"].get<std::string>().rfind("cannot tell", 0),
      0u);
}

TEST(ReproducePlan, KeptResultsAreNotRunAgainAndOnlySweepPointsGiveRows) {
  const std::string results = "/tmp/hf_reproduce_plan_test";
  fs::remove_all(results);
  ReproPlan plan;
  plan.levers = {"contact.k_n=4e3"};
  ReproPoint sweep;
  sweep.name = "w10_q150";
  sweep.scene = "s";
  sweep.width_m = 0.04;
  sweep.seeds = 2;
  ReproPoint check = sweep;
  check.name = "w10_q150_kn";
  check.role = "stiffness";
  check.against = "w10_q150";
  check.sets = {"contact.k_n=4e4"};
  plan.points = {sweep, check};
  fs::create_directories(results + "/w10_q150/seed_1");
  write_json_atomically(results + "/w10_q150/seed_1/analysis.json", analysis(3, 53, 0.2));
  const auto jobs = plan_jobs(plan, "/tmp/out", results, [](const std::string& s) { return s; });
  ASSERT_EQ(jobs.size(), 3u); // 4 planned, 1 kept
  EXPECT_EQ(jobs[0].dir, "/tmp/out/w10_q150/seed_2");
  // The levers come before the point's own sets, so the check's k_n wins.
  EXPECT_EQ(jobs[2].sets,
            (std::vector<std::string>{"scene.seed=2", "contact.k_n=4e3", "contact.k_n=4e4"}));
  const auto study = collect_results(plan, results);
  EXPECT_EQ(study["missing"].size(), 3u);
  ASSERT_EQ(study["rows"].size(), 1u);
  EXPECT_EQ(study["rows"][0]["width_m"], 0.04);
  EXPECT_DOUBLE_EQ(study["rows"][0]["tau_s"].get<double>(), 3.0);
  const auto claims = judge_study(study, 0.008);
  EXPECT_EQ(claims.back()["verdict"].get<std::string>().rfind("cannot tell", 0), 0u);
}

// Longest first: the sweep point's one seed (cost 10) before the check's two
// (cost 30), the check's seeds in their order.
TEST(ReproducePlan, CostliestRunsStartFirst) {
  ReproPlan plan;
  ReproPoint cheap;
  cheap.name = "cheap";
  cheap.seeds = 1;
  cheap.cost_s = 10;
  ReproPoint dear = cheap;
  dear.name = "dear";
  dear.seeds = 2;
  dear.cost_s = 30;
  plan.points = {cheap, dear};
  const auto jobs = plan_jobs(plan, "/tmp/out", "/tmp/hf_no_results_here",
                              [](const std::string& s) { return s; });
  ASSERT_EQ(jobs.size(), 3u);
  EXPECT_EQ(jobs[0].dir, "/tmp/out/dear/seed_1");
  EXPECT_EQ(jobs[1].dir, "/tmp/out/dear/seed_2");
  EXPECT_EQ(jobs[2].dir, "/tmp/out/cheap/seed_1");
}

// A results folder kept by another plan (another run length here) is refused,
// naming the file, rather than mixed into this plan's study.
TEST(ReproducePlan, AResultKeptWithOtherSettingsIsRefused) {
  const std::string results = "/tmp/hf_reproduce_other_plan_test";
  fs::remove_all(results);
  ReproPlan plan;
  ReproPoint p;
  p.name = "w10_q150";
  p.seeds = 1;
  p.sets = {"time.duration=11"};
  plan.points = {p};
  fs::create_directories(results + "/w10_q150/seed_1");
  write_json_atomically(results + "/w10_q150/seed_1/analysis.json", analysis(3, 53, 0.2));
  nlohmann::json run = {{"sets", {"scene.seed=1", "time.duration=20"}}};
  write_json_atomically(results + "/w10_q150/seed_1/run.json", run);
  auto jobs = [&] { return plan_jobs(plan, "/tmp/out", results, [](auto s) { return s; }); };
  try {
    jobs();
    FAIL() << "a result of another plan was taken";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("w10_q150/seed_1/run.json"), std::string::npos)
        << e.what();
  }
  run["sets"] = {"scene.seed=1", "time.duration=11"}; // the plan's own: kept, not run
  write_json_atomically(results + "/w10_q150/seed_1/run.json", run);
  EXPECT_TRUE(jobs().empty());
}

// The same settings on an edited scene are another run: a result kept with
// the scene text's SHA-256 is refused when the text has changed since.
TEST(ReproducePlan, AResultKeptFromAnEditedSceneIsRefused) {
  const std::string results = "/tmp/hf_reproduce_edited_scene_test";
  const std::string scene = results + "/scene.toml";
  fs::remove_all(results);
  ReproPlan plan;
  ReproPoint p;
  p.name = "w10_q150";
  p.seeds = 1;
  plan.points = {p};
  fs::create_directories(results + "/w10_q150/seed_1");
  std::ofstream(scene) << "[time]\nduration = 1.0\n";
  write_json_atomically(results + "/w10_q150/seed_1/analysis.json", analysis(3, 53, 0.2));
  // keep_results writes run.json from the run's summary and the job.
  PoolJob job;
  job.scene = scene;
  job.sets = {"scene.seed=1"};
  job.dir = "/tmp/out/w10_q150/seed_1";
  fs::create_directories(job.dir);
  write_json_atomically(job.dir + "/analysis.json", analysis(3, 53, 0.2));
  write_json_atomically(job.dir + "/summary.json", {{"scene", "ssh_w10"}});
  keep_results(job, "/tmp/out", results, false);
  auto jobs = [&] { return plan_jobs(plan, "/tmp/out", results, [&](auto) { return scene; }); };
  EXPECT_TRUE(jobs().empty()) << "the same text: kept";
  std::ofstream(scene) << "[time]\nduration = 2.0\n";
  try {
    jobs();
    FAIL() << "a result of another scene text was taken";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("another text of " + scene), std::string::npos)
        << e.what();
  }
}

// Three seeds of one point give no line, whatever their R^2: the fit of
// tan(phi_inf) against h/W "held" on such rows (mu_i = 4.5 +- 9.8).
TEST(ReproducePlan, SeedsOfOnePointGiveNoLine) {
  nlohmann::json rows = nlohmann::json::array();
  const double h[] = {0.2043, 0.2050, 0.2055}, phi[] = {52.84, 52.55, 52.45};
  for (int k = 0; k < 3; ++k) {
    nlohmann::json r = claim_row(analysis(3.0 + 0.1 * k, phi[k], h[k]));
    r["point"] = "w10_q225";
    r["width_m"] = 0.04;
    rows.push_back(r);
  }
  const auto claims = judge_claims(rows, 0.008);
  for (std::size_t k : {2u, 3u, 5u})
    EXPECT_EQ(claims[k]["verdict"], "cannot tell (3 runs of 1 point, 3 points needed for a line)")
        << claims[k].dump(2);
}

TEST(ReproducePlan, SittingsAddUpAndASittingIsUpdatedInPlace) {
  const std::string results = "/tmp/hf_reproduce_sittings_test";
  fs::remove_all(results);
  record_sitting(results, "2026-01-01T00:00:00Z", 100, 1, 2);
  record_sitting(results, "2026-01-01T00:00:00Z", 600, 3, 2); // the same sitting, later
  const auto j = record_sitting(results, "2026-01-02T00:00:00Z", 50, 1, 2);
  EXPECT_EQ(j["sittings"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["total_elapsed_s"].get<double>(), 650.0);
}

TEST(ReproducePlan, FullPlanHasThePapersChannelsAndEnoughPoints) {
  const ReproPlan p = reproduce_plan(false);
  int sweep = 0;
  bool w10_225 = false, w20_650 = false;
  for (const auto& pt : p.points) {
    if (pt.role != "sweep") continue;
    ++sweep;
    EXPECT_GE(pt.seeds, 3) << pt.name;
    w10_225 |= pt.width_m == 0.04 && pt.rate_per_mm == 225 && pt.paper_channel;
    w20_650 |= pt.width_m == 0.08 && pt.rate_per_mm == 650 && pt.paper_channel;
  }
  EXPECT_GE(sweep, 6);
  EXPECT_TRUE(w10_225);
  EXPECT_TRUE(w20_650);
  // Each check runs against a sweep point and changes one thing there.
  std::set<std::string> checks;
  for (const auto& pt : p.points) {
    if (pt.role == "sweep") continue;
    checks.insert(pt.role);
    const auto against = std::find_if(p.points.begin(), p.points.end(),
                                      [&](const ReproPoint& q) { return q.name == pt.against; });
    ASSERT_NE(against, p.points.end()) << pt.name;
    EXPECT_EQ(against->role, "sweep") << pt.name;
    EXPECT_EQ(pt.sets.size(), against->sets.size() + 1) << pt.name;
  }
  EXPECT_EQ(checks, (std::set<std::string>{"stiffness", "friction", "theta", "length"}));
}

} // namespace
} // namespace hf
