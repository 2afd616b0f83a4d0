// The thread count of a run sharing the machine (core/CoreShare), on CPU
// times given by hand: over each period the other processes' busy cores are
// the machine's CPU time less this process's, over the wall time.
#include "core/CoreShare.hpp"

#include <gtest/gtest.h>

namespace hf {
namespace {

using namespace std::chrono_literals;

struct FakeMachine {
  CpuTimes now;
  // `period_s` of wall time in which this process used `own` cores and the
  // others `others` cores.
  void pass(double period_s, double own, double others) {
    now.own_s += own * period_s;
    now.machine_busy_s += (own + others) * period_s;
  }
};

TEST(CoreShare, UsesTheCoresTheOthersLeaveIdle) {
  FakeMachine m;
  CoreShare share(
      2, [&] { return std::optional<CpuTimes>(m.now); }, 1s);
  const auto t0 = CoreShare::Clock::now();
  EXPECT_EQ(share.threads(t0), 2); // nothing measured yet: all cores
  m.pass(1.2, 2.0, 0.0);
  EXPECT_EQ(share.threads(t0 + 1200ms), 2); // alone
  m.pass(1.0, 1.6, 1.0);                    // a busy loop starts
  EXPECT_EQ(share.threads(t0 + 2200ms), 1);
  EXPECT_NEAR(share.others_busy(), 1.0, 1e-9);
  m.pass(0.5, 1.0, 0.0); // before a period has passed, no new decision
  EXPECT_EQ(share.threads(t0 + 2700ms), 1);
  m.pass(0.5, 1.0, 0.0); // the busy loop ended: back to both
  EXPECT_EQ(share.threads(t0 + 3200ms), 2);
  m.pass(1.0, 2.0, 0.4); // a light load (under half a core) takes none
  EXPECT_EQ(share.threads(t0 + 4200ms), 2);
  m.pass(1.0, 1.0, 3.0); // more busy than there are cores: still one thread
  EXPECT_EQ(share.threads(t0 + 5200ms), 1);
}

TEST(CoreShare, WithoutProcStatItKeepsAllCores) {
  CoreShare share(
      2, [] { return std::optional<CpuTimes>(); }, 1s);
  EXPECT_EQ(share.threads(CoreShare::Clock::now() + 5s), 2);
}

TEST(CoreShare, ReadsThisMachinesCpuTimes) {
  const auto t = read_cpu_times();
  ASSERT_TRUE(t.has_value()) << "/proc/stat unreadable";
  volatile double x = 0;
  for (int i = 0; i < 20000000; ++i)
    x = x + 1e-9 * i; // some CPU time of our own
  const auto u = read_cpu_times();
  EXPECT_GT(u->own_s, t->own_s);
  EXPECT_GE(u->machine_busy_s, t->machine_busy_s);
}

} // namespace
} // namespace hf
