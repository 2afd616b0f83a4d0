// The reproduce verdicts on hand-made tables of runs: one where every claim
// holds, one where each fails, an empty one and a degenerate one.
#include "app/Verdicts.hpp"

#include <gtest/gtest.h>

namespace hf {
namespace {

constexpr double d = 0.008; // grain diameter [m]

std::string verdict(const nlohmann::json& claims, std::size_t k) {
  return claims.at(k).at("verdict").get<std::string>();
}
bool starts(const std::string& s, const std::string& with) {
  return s.rfind(with, 0) == 0;
}

// Four runs on the paper's law, with a small scatter.
nlohmann::json holding_runs() {
  const PaperNumbers p;
  nlohmann::json runs = nlohmann::json::array();
  const double h[] = {0.05, 0.08, 0.10, 0.13}, w[] = {0.04, 0.04, 0.08, 0.08};
  for (int k = 0; k < 4; ++k) {
    // Scatter on runs 0 and 2 only, which share h/W = 1.25: it sums to zero
    // and is orthogonal to h/W, so the fitted line is the law itself.
    const double e = k == 0 ? 0.005 : (k == 2 ? -0.005 : 0.0);
    runs.push_back({{"growth_r2", 0.99},
                    {"semilog_r2", 0.95},
                    {"growth_count_r2", 0.98},
                    {"growth_count_semilog_r2", 0.97},
                    {"surface_fit_residual_m", 0.3 * d},
                    {"tan_phi_inf", p.mu_i + p.mu_w * h[k] / w[k] + e},
                    {"flow_height_m", h[k]},
                    {"width_m", w[k]},
                    {"gamma_per_s", 6.0 * h[k] + 0.01 * e},
                    {"v_surface_m_per_s", 0.8},
                    {"v_up_m_per_s", 0.12}});
  }
  return runs;
}

TEST(Verdicts, EveryClaimHoldsOnThePapersLaw) {
  const auto c = judge_claims(holding_runs(), d);
  ASSERT_EQ(c.size(), 7u);
  for (std::size_t k = 0; k < c.size(); ++k)
    EXPECT_EQ(verdict(c, k), "holds") << c[k].dump();
}

TEST(Verdicts, EachClaimFailsWithHowMuch) {
  auto runs = holding_runs();
  for (auto& r : runs) {
    r["growth_r2"] = 0.80;
    r["growth_count_semilog_r2"] = 0.85;
    r["surface_fit_residual_m"] = 2.5 * d;
    r["tan_phi_inf"] = r["tan_phi_inf"].get<double>() + 0.5;         // mu_i too large by 0.5
    r["gamma_per_s"] = 0.3 + 6.0 * r["flow_height_m"].get<double>(); // an intercept
    r["v_up_m_per_s"] = 1.0;                                         // faster than the surface
  }
  runs[1]["gamma_per_s"] = runs[1]["gamma_per_s"].get<double>() + 0.001;
  const auto c = judge_claims(runs, d);
  EXPECT_EQ(verdict(c, 0), "does not hold (R^2 down to 0.800, semi-log R^2 down to 0.950)");
  EXPECT_EQ(verdict(c, 1), "does not hold (2.50 d)");
  EXPECT_EQ(verdict(c, 2), "does not hold (mu_i off by +0.500)");
  EXPECT_TRUE(starts(verdict(c, 3), "does not hold (intercept 0.3")) << verdict(c, 3);
  EXPECT_EQ(verdict(c, 4), "does not hold (v_surface <= v_up in 4 of 4 runs)");
  EXPECT_EQ(verdict(c, 6), "does not hold (R^2 down to 0.980, semi-log R^2 down to 0.850)");
}

// The paper counts A_t in grains: claim 6 judges the static-grain count's
// fit on its own, so the fields' fit failing leaves it holding, and a run
// with only the fields' fit is not counted in it.
TEST(Verdicts, TheGrainCountsGrowthIsJudgedApartFromTheFields) {
  auto runs = holding_runs();
  for (auto& r : runs)
    r["growth_r2"] = 0.92;
  runs[3].erase("growth_count_r2");
  runs[3].erase("growth_count_semilog_r2");
  const auto c = judge_claims(runs, d);
  EXPECT_TRUE(starts(verdict(c, 0), "does not hold (R^2 down to 0.920")) << verdict(c, 0);
  EXPECT_EQ(verdict(c, 6), "holds") << c[6].dump();
  EXPECT_NE(c[6]["measured"].get<std::string>().find("over 3 runs"), std::string::npos)
      << c[6].dump();
}

// Claim 5 reads h as the paper computes it from tan(phi_inf), not the
// measured h: gamma proportional to the paper's h, while the measured h is
// 40 % higher plus 5 mm, holds there and fails on the measured h. The lines
// are exact: a fitted intercept of round-off size counts as 0.
TEST(Verdicts, ThePapersHFromPhiIsJudgedApartFromTheMeasuredH) {
  const PaperNumbers p;
  auto runs = holding_runs();
  for (auto& r : runs) {
    const double h_paper =
        r["width_m"].get<double>() * (r["tan_phi_inf"].get<double>() - p.mu_i) / p.mu_w;
    r["gamma_per_s"] = 6.0 * h_paper;
    r["flow_height_m"] = 1.4 * h_paper + 0.005;
  }
  const auto c = judge_claims(runs, d);
  EXPECT_TRUE(starts(verdict(c, 3), "does not hold (intercept")) << verdict(c, 3);
  EXPECT_EQ(verdict(c, 5), "holds") << c[5].dump();
}

TEST(Verdicts, AnEmptyTableTellsNothing) {
  const auto c = judge_claims(nlohmann::json::array(), d);
  for (std::size_t k = 0; k < c.size(); ++k)
    EXPECT_TRUE(starts(verdict(c, k), "cannot tell (")) << c[k].dump();
}

TEST(Verdicts, ADegenerateTableCannotTellTheLines) {
  // Three runs at the same h/W and h, and no upstream wave detected: no line
  // can be fitted, and no speed ratio exists; the per-run claims still judge.
  auto runs = holding_runs();
  runs.erase(runs.begin() + 3);
  for (auto& r : runs) {
    r["flow_height_m"] = 0.05;
    r["width_m"] = 0.04;
    r["tan_phi_inf"] = 1.0;
    r["v_up_m_per_s"] = nullptr;
  }
  const auto c = judge_claims(runs, d);
  EXPECT_EQ(verdict(c, 0), "holds");
  EXPECT_EQ(verdict(c, 1), "holds");
  EXPECT_EQ(verdict(c, 6), "holds");
  EXPECT_EQ(verdict(c, 2), "cannot tell (every run has the same abscissa: no slope to fit)");
  EXPECT_EQ(verdict(c, 3), "cannot tell (every run has the same abscissa: no slope to fit)");
  EXPECT_EQ(verdict(c, 4), "cannot tell (no run in which both families are detected)");
  EXPECT_EQ(verdict(c, 5), "cannot tell (every run has the same abscissa: no slope to fit)");
  // Two runs are too few for a line with an interval.
  runs.erase(runs.begin());
  EXPECT_EQ(verdict(judge_claims(runs, d), 2),
            "cannot tell (2 runs with the quantities, 3 needed)");
}

} // namespace
} // namespace hf
