#include "support/TestSupport.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace hf {

TEST(CommandLine, HelpListsTheCommands) {
  const auto r = test::heapflow("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("run"), std::string::npos);
  EXPECT_NE(r.out.find("info"), std::string::npos);
  EXPECT_EQ(test::heapflow("run --help").exit_code, 0);
}

TEST(CommandLine, InfoListsExactlyThePassesThatRun) {
  const auto pair = test::heapflow("info " + test::scene_path("binary_collision"));
  EXPECT_EQ(pair.exit_code, 0) << pair.err;
  EXPECT_NE(pair.out.find("pair contacts [hooke + restitution + none]"), std::string::npos)
      << pair.out;
  EXPECT_EQ(pair.out.find("wall contacts"), std::string::npos) << "no walls in this scene";
  EXPECT_EQ(pair.out.find("torques"), std::string::npos) << "frictionless: no torque";
  EXPECT_NE(pair.out.find("translation)"), std::string::npos);

  const auto wall = test::heapflow("info " + test::scene_path("slide_to_roll"));
  EXPECT_NE(wall.out.find("wall contacts [hooke + restitution + linear_history]"),
            std::string::npos);
  EXPECT_NE(wall.out.find("translation + rotation"), std::string::npos);
}

TEST(CommandLine, InfoJsonGivesCollisionTime) {
  const auto r = test::heapflow("info --json " + test::scene_path("binary_collision"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // ../shared/peers/RESULTS.md: t_c = 2.6475e-5 s for this pair (k_n = 1e4, e = 0.4, d = 1 mm).
  EXPECT_NEAR(j["t_c_s"].get<double>(), 2.6475e-5, 1e-9);
  EXPECT_NEAR(j["dt_s"].get<double>(), j["t_c_s"].get<double>() / 1000, 1e-15);
  EXPECT_EQ(j["history_doubles_per_contact"].get<int>(), 0);
}

TEST(CommandLine, RunWritesTheSummaryContract) {
  const std::string out = "/tmp/hf_cli_run";
  std::filesystem::remove_all(out);
  const auto r = test::heapflow("run " + test::scene_path("wall_bounce") + " --out " + out +
                                " --threads 1 --set contact.restitution=0.5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(out + "/summary.json");
  const auto j = nlohmann::json::parse(in);
  for (const char* key : {"scene", "particles", "steps", "dt_s", "wall_seconds",
                          "particle_steps_per_second", "threads", "state_sha256", "observables"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["threads"].get<int>(), 1);
  EXPECT_EQ(j["state_sha256"].get<std::string>().size(), 64u);
  EXPECT_NEAR(j["observables"]["restitution"].get<double>(), 0.5, 0.0025);
}

TEST(CommandLine, BadOverrideIsAOneLineError) {
  const auto r = test::heapflow("run " + test::scene_path("wall_bounce") +
                                " --out /tmp/hf_cli_bad --set contact.restitution=2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(
      r.err.find("error: --set contact.restitution=2: contact.restitution: 2 is out of range"),
      std::string::npos)
      << r.err;
}

} // namespace hf
