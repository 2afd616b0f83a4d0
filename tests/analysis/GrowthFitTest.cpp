// The growth-law fit against curves with known parameters.
#include "analysis/GrowthFit.hpp"
#include "analysis/LinearFit.hpp"
#include "core/Random.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

TEST(LinearFit, HandWorkedLine) {
  // y = 1 + 2x through (0,1), (1,3), (2,5) exactly; then one point off.
  auto f = hf::fit_line({0, 1, 2}, {1, 3, 5});
  EXPECT_DOUBLE_EQ(f.slope, 2.0);
  EXPECT_DOUBLE_EQ(f.intercept, 1.0);
  EXPECT_DOUBLE_EQ(f.r2, 1.0);
  // (0,0), (1,1), (2,1), (3,2): mean x 1.5, mean y 1; sxx = 5, sxy = 3, syy = 2.
  // slope = 3/5 = 0.6, intercept = 1 - 0.6 * 1.5 = 0.1, SSR = 2 - 0.6 * 3 = 0.2, R^2 = 0.9.
  f = hf::fit_line({0, 1, 2, 3}, {0, 1, 1, 2});
  EXPECT_NEAR(f.slope, 0.6, 1e-12);
  EXPECT_NEAR(f.intercept, 0.1, 1e-12);
  EXPECT_NEAR(f.r2, 0.9, 1e-12);
  // slope stderr = sqrt(SSR / (n - 2) / sxx) = sqrt(0.1 / 5)
  EXPECT_NEAR(f.slope_stderr, std::sqrt(0.02), 1e-12);
}

TEST(GrowthFit, RecoversKnownParametersFromNoisyCurve) {
  // A_inf = 0.05 m^2, tau = 3 s, onset 1.2 s, noise 1 % of A_inf; 20 s every 0.05 s.
  hf::Random rng(5);
  std::vector<double> t, a;
  for (int k = 0; k <= 400; ++k) {
    t.push_back(0.05 * k);
    const double clean = hf::growth_model(t.back(), 0.05, 3.0, 1.2);
    a.push_back(clean + 0.0005 * (rng.uniform() - 0.5) * std::sqrt(12.0));
  }
  const auto g = hf::fit_growth(t, a);
  EXPECT_TRUE(g.converged);
  EXPECT_NEAR(g.a_inf_m2, 0.05, 3 * g.a_inf_stderr_m2 + 1e-12);
  EXPECT_NEAR(g.tau_s, 3.0, 3 * g.tau_stderr_s);
  EXPECT_NEAR(g.t0_s, 1.2, 3 * g.t0_stderr_s);
  EXPECT_LT(g.tau_stderr_s, 0.05); // the noise is small: tau to better than 2 %
  EXPECT_GT(g.r2, 0.99);
  EXPECT_GT(g.semilog_r2, 0.95);
  EXPECT_NEAR(g.semilog_slope_per_s, -1.0 / 3.0, 0.03);
}

// The semi-log line stops where A_t first reaches 0.9 A_inf: a dip below it
// once the heap is steady (here 0.85 A_inf from 15 to 15.5 s, as steady
// heaps' A_t dips) is not growth and stays out.
TEST(GrowthFit, SemilogLineEndsWhereTheHeapFirstReachesNineTenths) {
  std::vector<double> t, a;
  for (int k = 0; k <= 400; ++k) {
    t.push_back(0.05 * k);
    const bool dip = t.back() >= 15.0 && t.back() <= 15.5;
    a.push_back(dip ? 0.85 * 0.05 : hf::growth_model(t.back(), 0.05, 3.0, 1.2));
  }
  const auto g = hf::fit_growth(t, a);
  // Samples from the fit window's start (and t0) until A_t >= 0.9 A_inf,
  // counted here.
  std::size_t growth = 0;
  for (std::size_t i = 0; i < t.size() && a[i] < 0.9 * g.a_inf_m2; ++i)
    growth += t[i] >= g.t0_s && t[i] >= g.window_start_s;
  EXPECT_EQ(g.semilog_n, growth);
  EXPECT_GT(g.semilog_r2, 0.999);
  EXPECT_NEAR(g.semilog_slope_per_s, -1.0 / g.tau_s, 0.01 / g.tau_s);
}

TEST(GrowthFit, ExactCurveIsFittedExactly) {
  std::vector<double> t, a;
  for (int k = 0; k <= 200; ++k) {
    t.push_back(0.1 * k);
    a.push_back(hf::growth_model(t.back(), 0.02, 4.0, 0.5));
  }
  const auto g = hf::fit_growth(t, a);
  EXPECT_NEAR(g.a_inf_m2, 0.02, 1e-9);
  EXPECT_NEAR(g.tau_s, 4.0, 1e-6);
  EXPECT_NEAR(g.t0_s, 0.5, 1e-6);
  EXPECT_NEAR(g.r2, 1.0, 1e-12);
}

TEST(GrowthFit, RefusesFlatOrShortSeries) {
  EXPECT_THROW(hf::fit_growth({0, 1, 2}, {0, 1, 2}), std::invalid_argument);
  std::vector<double> t(50), a(50, 0.0);
  for (int k = 0; k < 50; ++k)
    t[std::size_t(k)] = k;
  EXPECT_THROW(hf::fit_growth(t, a), std::invalid_argument);
}

} // namespace
