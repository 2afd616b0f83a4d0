// Checkpoints: N steps, resume, N steps give the state of 2N steps in one go,
// bit for bit; a damaged checkpoint stops the resume with a clear error.
#include "support/TestSupport.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

namespace hf {
namespace {

nlohmann::json summary(const std::string& dir) {
  return nlohmann::json::parse(test::slurp(dir + "/summary.json"));
}

void run_ok(const std::string& args) {
  const auto r = test::heapflow(args + " --quiet --threads 1");
  ASSERT_EQ(r.exit_code, 0) << args << "\n" << r.err;
}

// Runs 2N steps in one go and N + resume + N, and compares the final states.
// `sets`: --set options for both runs (the resume takes them from the checkpoint).
void expect_resume_is_exact(const std::string& scene, int n, const std::string& sets = "",
                            const std::string& tag = "") {
  const std::string whole = "/tmp/hf_ckpt_whole_" + scene + tag,
                    split = "/tmp/hf_ckpt_split_" + scene + tag;
  std::filesystem::remove_all(whole);
  std::filesystem::remove_all(split);
  const std::string file = test::scene_path(scene);
  run_ok("run " + file + " --out " + whole + " --steps " + std::to_string(2 * n) + sets);
  run_ok("run " + file + " --out " + split + " --steps " + std::to_string(n) + sets);
  const std::string half = summary(split)["state_sha256"];
  run_ok("run --resume " + split + " --steps " + std::to_string(2 * n));
  const auto a = summary(whole), b = summary(split);
  EXPECT_EQ(b["resumed_from_step"].get<int>(), n);
  EXPECT_EQ(b["steps"].get<int>(), 2 * n);
  EXPECT_NE(half, a["state_sha256"]) << "the state must have changed after the checkpoint";
  EXPECT_EQ(a["state_sha256"], b["state_sha256"]);
  EXPECT_EQ(a["particles"], b["particles"]);
}

// One directory per test: ctest -j runs these tests side by side.
std::string fresh_checkpoint() {
  const std::string dir = std::string("/tmp/hf_ckpt_damaged_") +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::remove_all(dir);
  run_ok("run " + test::scene_path("ssh_quick") + " --out " + dir + " --steps 3000");
  return dir;
}

void expect_resume_fails(const std::string& dir, const std::string& message) {
  const auto r = test::heapflow("run --resume " + dir + " --steps 6000 --quiet");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

} // namespace

TEST(Checkpoint, ResumeIsBitIdenticalWithHopperOutletAndRoughBase) {
  expect_resume_is_exact("ssh_quick", 12000);
}

TEST(Checkpoint, ResumeIsBitIdenticalWithTangentialAndRollingHistory) {
  // settle_box: Cundall-Strack springs on pairs and walls, mid-pour.
  expect_resume_is_exact("settle_box", 6000);
}

TEST(Checkpoint, ResumeIsBitIdenticalInMixedPrecision) {
  // The float history goes to the checkpoint in double and comes back exactly
  // (docs/precision.md): the springs on pairs and walls, and rolling springs.
  expect_resume_is_exact("settle_box", 6000,
                         " --set numerics.precision=mixed --set contact.rolling=spring_dashpot",
                         "_mixed");
}

TEST(Checkpoint, TruncatedFileIsRefused) {
  const std::string dir = fresh_checkpoint();
  const auto path = dir + "/checkpoint.bin";
  std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
  expect_resume_fails(dir, "truncated");
}

TEST(Checkpoint, CorruptedByteIsRefused) {
  const std::string dir = fresh_checkpoint();
  std::fstream f(dir + "/checkpoint.bin", std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(1000);
  char c = 0;
  f.read(&c, 1);
  c = static_cast<char>(c ^ 0x10);
  f.seekp(1000);
  f.write(&c, 1);
  f.close();
  expect_resume_fails(dir, "corrupted");
}

TEST(Checkpoint, NotACheckpointIsRefused) {
  const std::string dir = fresh_checkpoint();
  std::ofstream(dir + "/checkpoint.bin") << "hello";
  expect_resume_fails(dir, "not a heapflow checkpoint");
}

TEST(Checkpoint, ObserverWithoutResumableStateIsRefused) {
  const std::string dir = "/tmp/hf_ckpt_collision";
  std::filesystem::remove_all(dir);
  run_ok("run " + test::scene_path("binary_collision") + " --out " + dir + " --steps 100");
  expect_resume_fails(dir, "observer \"pair_collision\" cannot resume");
}

} // namespace hf

namespace hf {

TEST(Checkpoint, ResumeCarriesTheFieldAveragesAndTheirSeries) {
  // ssh_quick averages the velocity of its coarse-grained fields over 0.05 s:
  // the averages are observer state, and a resume that lost them would
  // change A_t after it. Its first 0.8 s: the heap has started.
  const std::string file = test::scene_path("ssh_quick");
  const std::string whole = "/tmp/hf_ckpt_fields_whole", split = "/tmp/hf_ckpt_fields_split";
  std::filesystem::remove_all(whole);
  std::filesystem::remove_all(split);
  run_ok("run " + file + " --out " + whole + " --steps 60000");
  run_ok("run " + file + " --out " + split + " --steps 30000");
  run_ok("run --resume " + split + " --steps 60000");
  const auto a = nlohmann::json::parse(test::slurp(whole + "/series.json"))["heap_area_cg_m2"];
  const auto b = nlohmann::json::parse(test::slurp(split + "/series.json"))["heap_area_cg_m2"];
  ASSERT_GT(a["value"].back().get<double>(), 0.0); // a heap to measure
  // The split run has one sample more, at its first run's last step.
  std::map<double, double> at;
  for (std::size_t k = 0; k < b["t_s"].size(); ++k)
    at[b["t_s"][k].get<double>()] = b["value"][k].get<double>();
  std::size_t after = 0;
  for (std::size_t k = 0; k < a["t_s"].size(); ++k) {
    const double t = a["t_s"][k].get<double>();
    ASSERT_TRUE(at.count(t)) << "t = " << t;
    EXPECT_EQ(at[t], a["value"][k].get<double>()) << "t = " << t;
    after += t > 0.41 && a["value"][k].get<double>() > 0;
  }
  EXPECT_GT(after, 100u); // samples after the checkpoint (t = 0.41 s) with a heap
}

} // namespace hf

namespace hf {
namespace {

// A scene file edited between a run and its resume (k_n ten times stiffer)
// must not change the resumed run: it goes on from the text it started with,
// warns, and ends in the state of the run made in one go; from another
// folder, with the run started from a relative path.
TEST(Checkpoint, ResumeUsesTheSceneTextItStartedWithAndWarnsOfAnEdit) {
  namespace fs = std::filesystem;
  const std::string root = "/tmp/hf_ckpt_edited", whole = root + "/whole", split = root + "/split";
  fs::remove_all(root);
  fs::create_directories(root);
  fs::copy_file(test::scene_path("ssh_quick"), root + "/scene.toml");
  run_ok("run " + root + "/scene.toml --out " + whole + " --steps 6000");
  const auto r0 = test::command("cd " + root + " && " + std::string(HEAPFLOW_BINARY) +
                                " run scene.toml --out split --steps 3000 --quiet --threads 1");
  ASSERT_EQ(r0.exit_code, 0) << r0.err;
  std::string text = test::slurp(root + "/scene.toml");
  const auto at = text.find("k_n = 4.0e3");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 11, "k_n = 4.0e4");
  std::ofstream(root + "/scene.toml") << text;
  const auto r = test::heapflow("run --resume " + split + " --steps 6000 --quiet --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("has changed since the run started"), std::string::npos) << r.err;
  EXPECT_EQ(summary(whole)["state_sha256"], summary(split)["state_sha256"]);
}

} // namespace
} // namespace hf
