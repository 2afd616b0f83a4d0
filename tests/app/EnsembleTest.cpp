// Ensembles of seeds: the statistics on hand-made analyses with known
// answers, and `heapflow run --seeds` end to end (restart, a failing seed).
#include "app/Ensemble.hpp"
#include "support/TestSupport.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace hf {
namespace {

nlohmann::json analysis(double tau, double phi, std::optional<double> v_up) {
  nlohmann::json a;
  a["growth"]["tau_s"] = tau;
  a["growth"]["bootstrap"]["tau_stderr_s"] = 0.1 * tau;
  a["steady"]["phi_inf_deg"] = phi;
  a["waves"]["v_up_m_per_s"] = v_up ? nlohmann::json(*v_up) : nlohmann::json();
  return a;
}

TEST(Ensemble, StudentQuantilesFromTheTable) {
  EXPECT_DOUBLE_EQ(student_t_975(1), 12.706);
  EXPECT_DOUBLE_EQ(student_t_975(2), 4.303);
  EXPECT_DOUBLE_EQ(student_t_975(30), 2.042);
  EXPECT_DOUBLE_EQ(student_t_975(200), 1.960);
  EXPECT_TRUE(std::isnan(student_t_975(0)));
}

TEST(Ensemble, MeanStandardErrorAndIntervalOverSeeds) {
  const auto j = ensemble_summary(
      {analysis(1.0, 60, {}), analysis(2.0, 62, 0.1), analysis(3.0, 61, {})}, {7, 8, 9});
  const auto& tau = j["quantities"]["tau_s"];
  EXPECT_EQ(tau["n"], 3);
  EXPECT_DOUBLE_EQ(tau["mean"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(tau["stddev"].get<double>(), 1.0);
  EXPECT_NEAR(tau["stderr"].get<double>(), 1.0 / std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(tau["ci95_half_width"].get<double>(), 4.303 / std::sqrt(3.0), 1e-12);
  EXPECT_EQ(tau["per_seed"], nlohmann::json({1.0, 2.0, 3.0}));
  EXPECT_DOUBLE_EQ(j["quantities"]["phi_inf_deg"]["mean"].get<double>(), 61.0);
  // A wave speed missing (not detected) in two seeds: the mean is over one.
  const auto& v = j["quantities"]["v_up_m_per_s"];
  EXPECT_EQ(v["n"], 1);
  EXPECT_DOUBLE_EQ(v["mean"].get<double>(), 0.1);
  EXPECT_FALSE(v.contains("stderr"));
  EXPECT_TRUE(v["per_seed"][0].is_null());
  // Absent everywhere: no mean at all.
  EXPECT_EQ(j["quantities"]["flow_height_m"]["n"], 0);
  EXPECT_FALSE(j["quantities"]["flow_height_m"].contains("mean"));
  EXPECT_DOUBLE_EQ(j["single_run_tau_bootstrap_stderr_s"]["mean"].get<double>(), 0.2);
  EXPECT_EQ(j["seeds"], nlohmann::json({7, 8, 9}));
}

TEST(Ensemble, RunsSeedsSideBySideKeepsFinishedOnesAndReportsAFailingOne) {
  namespace fs = std::filesystem;
  const std::string dir = "/tmp/hf_ensemble_test";
  fs::remove_all(dir);
  const std::string scene = std::string(HEAPFLOW_SOURCE_DIR) + "/tests/scenes/good_channel.toml";
  const auto first = test::heapflow("run " + scene + " --seeds 2 --out " + dir);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const auto j = nlohmann::json::parse(test::slurp(dir + "/ensemble.json"));
  EXPECT_EQ(j["seeds"], nlohmann::json({1, 2})); // good_channel's seed is the default, 1
  const auto s1 = nlohmann::json::parse(test::slurp(dir + "/seed_1/summary.json"));
  const auto s2 = nlohmann::json::parse(test::slurp(dir + "/seed_2/summary.json"));
  EXPECT_NE(s1["state_sha256"], s2["state_sha256"]); // different seeds, different runs
  EXPECT_EQ(s1["threads"], 1);
  // Run again: nothing left to run, the same runs.
  const auto again = test::heapflow("run " + scene + " --seeds 2 --out " + dir);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("0 of 2 runs to do"), std::string::npos) << again.out;
  // A seed that cannot resume fails alone: exit 3, the other is kept.
  fs::remove(dir + "/seed_2/summary.json");
  std::ofstream(dir + "/seed_2/checkpoint.bin") << "not a checkpoint";
  const auto broken = test::heapflow("run " + scene + " --seeds 2 --out " + dir);
  EXPECT_EQ(broken.exit_code, 3) << broken.err;
  EXPECT_NE(broken.err.find("1 of 2 seeds failed (seed 2: error: "), std::string::npos)
      << broken.err;
  const auto k = nlohmann::json::parse(test::slurp(dir + "/ensemble.json"));
  EXPECT_EQ(k["seeds"], nlohmann::json({1}));
  EXPECT_TRUE(k["failed"].contains("2"));
}

} // namespace
} // namespace hf
