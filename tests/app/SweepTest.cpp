// heapflow sweep: the grid, its files, restarting, and 2 MPI ranks on loopback.
#include "app/SweepCommand.hpp"
#include "core/Error.hpp"
#include "support/TestSupport.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace {
namespace fs = std::filesystem;
const std::string kSweep = std::string(HEAPFLOW_SOURCE_DIR) + "/tests/scenes/sweep_tiny.toml";

// sweep_tiny on 2 MPI ranks over loopback into `out`, within `timeout` s.
// Under ASan, OpenMPI's components (dlopened and closed at exit) leave
// allocations LeakSanitizer reports with no frame it can name, so leak
// detection is off for the ranks (every other check stays on).
#if defined(__SANITIZE_ADDRESS__)
constexpr const char* kMpiEnv = "ASAN_OPTIONS=detect_leaks=0 ";
#else
constexpr const char* kMpiEnv = "";
#endif
std::string mpi_sweep(const std::string& out, int timeout = 300) {
  return "timeout " + std::to_string(timeout) + " env " + kMpiEnv +
         "mpirun --allow-run-as-root --oversubscribe -n 2 " + std::string(HEAPFLOW_BINARY) +
         " sweep " + kSweep + " --out " + out + " --threads 1";
}

TEST(Sweep, GridIsTheProductOfTheListsLastKeyFastest) {
  const auto spec = hf::load_sweep(kSweep);
  const auto runs = hf::sweep_runs(spec);
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[0], (std::vector<std::string>{"hopper.rate_per_mm=15", "channel.width=0.02"}));
  EXPECT_EQ(runs[1], (std::vector<std::string>{"hopper.rate_per_mm=15", "channel.width=0.03"}));
  EXPECT_EQ(runs[3], (std::vector<std::string>{"hopper.rate_per_mm=30", "channel.width=0.03"}));
}

TEST(Sweep, BadFileNamesTheLineAndKey) {
  const std::string bad = "/tmp/hf_sweep_bad.toml";
  std::ofstream(bad) << "[sweep]\nscene = \"" << HEAPFLOW_SOURCE_DIR
                     << "/tests/scenes/good_channel.toml\"\n[sweep.grid]\n\"contact.mu\" = []\n";
  try {
    hf::load_sweep(bad);
    FAIL() << "accepted an empty list";
  } catch (const hf::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(bad + ":4: sweep.grid.contact.mu"), std::string::npos)
        << e.what();
  }
}

TEST(Sweep, TwoMpiRanksShareTheRunsAndRank0CollectsThem) {
  const std::string out = "/tmp/hf_sweep_mpi";
  fs::remove_all(out);
  const std::string cmd = mpi_sweep(out);
  const auto r = hf::test::command(cmd);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("[rank 0]: run 1/4"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[rank 1]: run 2/4"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(hf::test::slurp(out + "/sweep.json"));
  EXPECT_EQ(j["ranks"], 2);
  ASSERT_EQ(j["runs"].size(), 4u);
  for (const auto& row : j["runs"]) {
    EXPECT_TRUE(fs::exists(row["dir"].get<std::string>() + "/summary.json")) << row.dump();
    EXPECT_TRUE(fs::exists(row["dir"].get<std::string>() + "/analysis.json")) << row.dump();
    EXPECT_EQ(row["width_m"].get<double>(),
              std::stod(row["set"]["channel.width"].get<std::string>()));
  }
  EXPECT_TRUE(fs::exists(out + "/sweep.csv"));
  // 4 runs and a header.
  const auto csv = hf::test::slurp(out + "/sweep.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);

  // Restarted: nothing runs again, and the results are the same.
  const auto again = hf::test::command(cmd);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.out.find("]: run 1/4:"), std::string::npos) << again.out;
  EXPECT_NE(again.out.find("done before"), std::string::npos) << again.out;
  const auto j2 = nlohmann::json::parse(hf::test::slurp(out + "/sweep.json"));
  EXPECT_EQ(j2["runs"], j["runs"]);
}

} // namespace

namespace {

// One run of four fails (its folder is taken by a file, so it cannot write
// there), on rank 1: the other three finish, sweep.json and sweep.csv record
// the failure with its reason, and the exit status is 3. Before, the failing
// rank skipped the gather and rank 0 waited in it for ever.
TEST(Sweep, AFailingRunIsRecordedAndTheOtherRanksFinish) {
  const std::string out = "/tmp/hf_sweep_mpi_fail";
  fs::remove_all(out);
  fs::create_directories(out);
  // Run 2 of 4 (index 1, rank 1 of 2): Q_in 15, W 0.03.
  const std::string taken = out + "/run_001_rate_per_mm=15_width=0.03";
  std::ofstream(taken) << "not a folder\n";
  const std::string cmd = mpi_sweep(out);
  const auto r = hf::test::command(cmd);
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("run 2/4 failed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1 of 4 runs failed"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(hf::test::slurp(out + "/sweep.json"));
  ASSERT_EQ(j["runs"].size(), 4u);
  EXPECT_EQ(j["failed_runs"], 1);
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& row = j["runs"][i];
    EXPECT_EQ(row.value("failed", false), i == 1) << row.dump();
    if (i == 1) {
      EXPECT_FALSE(row.value("error", std::string()).empty()) << row.dump();
    } else {
      EXPECT_TRUE(fs::exists(row["dir"].get<std::string>() + "/analysis.json"));
    }
  }
  const auto csv = hf::test::slurp(out + "/sweep.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5) << csv;
  EXPECT_NE(csv.find(taken + ",\""), std::string::npos) << csv; // the reason, quoted
}

} // namespace
