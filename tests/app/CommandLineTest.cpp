#include "support/TestSupport.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace hf {

TEST(CommandLine, HelpListsTheCommands) {
  const auto r = test::heapflow("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("run"), std::string::npos);
  EXPECT_NE(r.out.find("info"), std::string::npos);
  EXPECT_NE(r.out.find("series"), std::string::npos);
  const auto run = test::heapflow("run --help");
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_NE(run.out.find("--resume"), std::string::npos);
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
  // docs/references.md: t_c = pi / sqrt(omega_0^2 - eta^2) = 2.6475e-5 s for this pair (k_n = 1e4,
  // e = 0.4, d = 1 mm).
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

namespace hf {

TEST(CommandLine, SeriesPrintsTheRecordedSeriesAsATable) {
  const std::string dir = "/tmp/hf_cli_series";
  const std::string channel = std::string(HEAPFLOW_SOURCE_DIR) + "/tests/scenes/good_channel.toml";
  ASSERT_EQ(test::heapflow("run " + channel + " --quiet --out " + dir).exit_code, 0);
  const auto r = test::heapflow("series " + dir + " heap_area_m2 m_out_kg");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("       t_s", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("heap_area_m2"), std::string::npos);
  // good_channel observes every 0.01 s up to 0.05 s (6 samples), then the
  // final state a few steps later (0.05 s is not a whole number of steps),
  // under the header.
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 8) << r.out;
  const auto bad = test::heapflow("series " + dir + " no_such_series");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("no series \"no_such_series\" (recorded: "), std::string::npos) << bad.err;
}

// A scene whose grains would need more memory than allowed is refused before
// anything is allocated, naming the key that asks for most of them:
// good_channel's rough base, 166 grains at 600 bytes, against 1e-5 GB.
TEST(CommandLine, MaxMemoryRefusesABiggerSceneNamingItsKey) {
  const std::string scene = std::string(HEAPFLOW_SOURCE_DIR) + "/tests/scenes/good_channel.toml";
  const auto r = test::heapflow("run " + scene + " --max-memory 1e-5 --out /tmp/hf_cli_max_memory");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("rough_base.radius: the scene's"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("more than the 1e-05 GB allowed"), std::string::npos) << r.err;
  const auto ok = test::heapflow("run " + scene + " --max-memory 1 --steps 10 --quiet --out " +
                                 "/tmp/hf_cli_max_memory");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

// The estimate counts what a hopper will insert, not only the grains a
// scene starts with: ssh_quick starts with its rough base alone (about 1e3
// grains, under 1 MB) but its hopper fills the channel below the hopper's
// top, at most 2.8e4 grains (17 MB). Over 1 s it inserts 6e3 (4 MB).
TEST(CommandLine, MaxMemoryCountsTheGrainsAHopperWillInsert) {
  const std::string scene = test::scene_path("ssh_quick");
  const auto r =
      test::heapflow("run " + scene + " --max-memory 0.005 --out /tmp/hf_cli_hopper_mem");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("hopper.region_max: the scene's 2.78e+04 grains (at most"),
            std::string::npos)
      << r.err;
  const auto short_run =
      test::heapflow("run " + scene + " --max-memory 0.005 --set time.duration=1" +
                     " --steps 10 --quiet --out /tmp/hf_cli_hopper_mem");
  EXPECT_EQ(short_run.exit_code, 0) << short_run.err;
  const auto refused = test::heapflow("run " + scene + " --max-memory 0.003 --set time.duration=1" +
                                      " --out /tmp/hf_cli_hopper_mem");
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("hopper.rate_per_mm: the scene's 6.17e+03 grains"), std::string::npos)
      << refused.err;
}

// Frames times grains against the disk, before the run: ssh_quick with a
// frame every step (3e5 frames of up to 2.8e4 grains, about 800 GB) is
// refused naming output.frames_every_s; a frame every 0.1 s (101 frames,
// 0.3 GB) runs.
TEST(CommandLine, FramesThatWouldFillTheDiskAreRefusedNamingTheKey) {
  const std::string scene = test::scene_path("ssh_quick");
  const auto r =
      test::heapflow("run " + scene + " --set output.frames_every_s=1e-6 --out /tmp/hf_cli_disk");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("output.frames_every_s: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("GB free on the disk of /tmp/hf_cli_disk"), std::string::npos) << r.err;
  const auto ok = test::heapflow("run " + scene + " --steps 10 --quiet --out /tmp/hf_cli_disk");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

TEST(CommandLine, ResumeWithoutACheckpointIsAOneLineError) {
  std::filesystem::create_directories("/tmp/hf_cli_empty_dir");
  std::filesystem::remove("/tmp/hf_cli_empty_dir/checkpoint.bin");
  const auto r = test::heapflow("run --resume /tmp/hf_cli_empty_dir");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("no checkpoint to resume from"), std::string::npos) << r.err;
  const auto both =
      test::heapflow("run " + test::scene_path("wall_bounce") + " --resume /tmp/hf_cli_empty_dir");
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_NE(both.err.find("not both"), std::string::npos) << both.err;
}

} // namespace hf

namespace hf {

TEST(CommandLine, NonFiniteStateStopsTheRunNamingStepAndGrainAndSavesTheLastGoodState) {
  const std::string dir = "/tmp/hf_cli_nan";
  std::filesystem::remove_all(dir);
  const auto r = test::heapflow("run " + std::string(HEAPFLOW_SOURCE_DIR) +
                                "/tests/scenes/hard/coincident_grains.toml --quiet --out " + dir);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  // The state is checked between chunks of steps (here every 200).
  EXPECT_NE(r.err.find("error: non-finite state at step 200 "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("particle 0 is at ("), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nan"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("every grain was finite at step 0 and that state is in " + dir +
                       "/checkpoint.bin"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/checkpoint.bin"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/summary.json"));
}

} // namespace hf

namespace hf {
// The divergence guard: the elastic gas (e = 1, no gravity) at dt = t_c/8
// with allow_coarse_dt gains 0.1-0.3 % of its kinetic energy over the run
// (measured); at t_c/50 it drifts by < 0.01 %. The guard (1e-3 of the
// largest kinetic energy) stops the first and lets the second finish.
TEST(CommandLine, EnergyGuardStopsACoarseStepRunThatGainsEnergy) {
  const std::string dir = "/tmp/hf_cli_guard";
  std::filesystem::remove_all(dir);
  const auto r = test::heapflow("run " + test::scene_path("elastic_gas") + " --out " + dir +
                                " --quiet --set time.steps_per_collision=8"
                                " --set time.allow_coarse_dt=true");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("energy guard: the total energy rose by"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("steps_per_collision"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/checkpoint.bin"));

  const auto fine = test::heapflow("run " + test::scene_path("elastic_gas") + " --out " + dir +
                                   "_fine --quiet --set time.energy_guard=true");
  EXPECT_EQ(fine.exit_code, 0) << fine.err;
}
// A damaged run.h5 gives one line naming the file and HDF5's reason, exit
// 2, and no HDF5 error stack (HDF5's own printing is off).
TEST(CommandLine, TruncatedRunFileIsAOneLineError) {
  namespace fs = std::filesystem;
  const std::string dir = "/tmp/hf_truncated_run";
  fs::remove_all(dir);
  const auto r0 = test::heapflow("run " + test::scene_path("ssh_quick") + " --out " + dir +
                                 " --steps 500 --quiet --threads 1");
  ASSERT_EQ(r0.exit_code, 0) << r0.err;
  fs::resize_file(dir + "/run.h5", fs::file_size(dir + "/run.h5") / 2);
  const auto r = test::heapflow("analyze " + dir);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(dir + "/run.h5: cannot open as HDF5 (truncated file"), std::string::npos)
      << r.err;
}

} // namespace hf
