// Every malformed scene in tests/scenes/bad/ stops with one line
// "error: FILE:LINE: key: message" and exit code 2, and none crashes. The
// first line of each file says what the message must contain: the key and
// the reason (the value and the range docs/scene-format.md gives it).
#include "support/TestSupport.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace hf {
namespace {

std::string dir() {
  return std::string(HEAPFLOW_SOURCE_DIR) + "/tests/scenes";
}

std::vector<std::string> bad_scenes() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir() + "/bad"))
    if (e.path().extension() == ".toml") out.push_back(e.path().stem().string());
  std::sort(out.begin(), out.end());
  return out;
}

} // namespace

TEST(BadScenes, TheTemplateItselfRuns) {
  const auto r = test::heapflow("run " + dir() + "/good_base.toml --quiet --out /tmp/hf_good_base");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(BadScenes, AtLeastTwelve) {
  EXPECT_GE(bad_scenes().size(), 12u);
}

class BadScene : public ::testing::TestWithParam<std::string> {};

TEST_P(BadScene, GivesOneLineErrorAndExitCode2) {
  const std::string file = dir() + "/bad/" + GetParam() + ".toml";
  std::ifstream in(file);
  std::string first;
  std::getline(in, first);
  ASSERT_EQ(first.rfind("# expect: ", 0), 0u) << "first line must say what to expect";
  const std::string expect = first.substr(10);
  // The key alone says where, not why: the reason must be checked too.
  ASSERT_FALSE(expect.ends_with(": ")) << "the first line must give the reason after the key";
  for (const char* cmd : {"run", "info"}) {
    const std::string extra = std::string(cmd) == "run" ? " --out /tmp/hf_bad_scene" : "";
    const auto r = test::heapflow(std::string(cmd) + " " + file + extra);
    EXPECT_EQ(r.exit_code, 2) << cmd << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("error: " + file + ":", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos)
        << "expected \"" << expect << "\" in " << r.err;
  }
}

INSTANTIATE_TEST_SUITE_P(Files, BadScene, ::testing::ValuesIn(bad_scenes()));

} // namespace hf
