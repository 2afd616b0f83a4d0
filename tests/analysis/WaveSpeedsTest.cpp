// Wave speeds from synthetic space-time diagrams with known speeds: two
// superposed families (narrow lines downstream, wide stripes upstream, as in
// the paper's Fig. 5) plus noise. Both methods must recover both within 2 %.
#include "analysis/WaveSpeeds.hpp"
#include "core/Random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

double gaussian(hf::Random& rng) { // Box-Muller
  const double u = 1.0 - rng.uniform(), v = rng.uniform();
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2 * std::numbers::pi * v);
}

// Narrow Gaussian lines at speed v_down, spaced `gap_down` apart, and wide
// sinusoidal stripes of wavelength `lambda_up` at speed -v_up; noise of
// standard deviation `noise` (units of the line amplitude 1).
hf::SpaceTimeDiagram two_families(double v_down, double v_up, double noise, std::uint64_t seed) {
  hf::SpaceTimeDiagram d;
  d.nx = 96;    // bins of 16 mm: a 1.5 m channel
  d.nt = 600;   // samples every 0.02 s: 12 s, 3.1 periods of the slow stripes
  d.dx = 0.016; // [m]
  d.dt = 0.02;  // [s]
  d.d.resize(d.nx * d.nt);
  const double gap_down = 0.37, width_down = 0.012; // [m]
  const double lambda_up = 0.45;                    // [m]
  hf::Random rng(seed);
  for (std::size_t k = 0; k < d.nt; ++k)
    for (std::size_t b = 0; b < d.nx; ++b) {
      const double x = double(b) * d.dx, t = double(k) * d.dt;
      // distance to the nearest line centre x_c = v_down t + n gap
      double s = std::fmod(x - v_down * t, gap_down);
      if (s < 0) s += gap_down;
      s = std::min(s, gap_down - s);
      const double lines = std::exp(-0.5 * s * s / (width_down * width_down));
      const double stripes = 0.6 * std::sin(2 * std::numbers::pi * (x + v_up * t) / lambda_up);
      d.d[k * d.nx + b] = lines + stripes + noise * gaussian(rng);
    }
  return d;
}

void expect_within(double measured, double truth, double rel, const char* what) {
  EXPECT_NEAR(measured, truth, rel * truth) << what << ": " << measured << " vs " << truth;
}

TEST(WaveSpeeds, BothMethodsRecoverBothFamiliesWithin2Percent) {
  // The paper's figure: v_surface = 0.82 m/s, v_up = 0.118 m/s.
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const auto d = two_families(0.82, 0.118, 0.3, seed);
    const auto w = hf::wave_speeds(d);
    expect_within(w.fft.v_down, 0.82, 0.02, "angular FFT, downstream");
    expect_within(w.fft.v_up, 0.118, 0.02, "angular FFT, upstream");
    expect_within(w.lines.v_down, 0.82, 0.02, "line fit, downstream");
    expect_within(w.lines.v_up, 0.118, 0.02, "line fit, upstream");
    EXPECT_GE(w.lines.ridges_down, 3u);
    EXPECT_GE(w.lines.ridges_up, 2u);
  }
}

TEST(WaveSpeeds, LineFitRecoversSlowStripesWithoutNoise) {
  const auto d = two_families(0.82, 0.118, 0.0, 1);
  const auto w = hf::wave_speeds(d);
  expect_within(w.lines.v_down, 0.82, 0.02, "line fit, downstream");
  expect_within(w.lines.v_up, 0.118, 0.02, "line fit, upstream");
  EXPECT_GE(w.lines.ridges_up, 3u);
}

TEST(WaveSpeeds, OtherSpeedsToo) {
  const auto d = two_families(0.5, 0.2, 0.2, 7);
  const auto w = hf::wave_speeds(d);
  expect_within(w.fft.v_down, 0.5, 0.02, "angular FFT, downstream");
  expect_within(w.fft.v_up, 0.2, 0.02, "angular FFT, upstream");
  expect_within(w.lines.v_down, 0.5, 0.02, "line fit, downstream");
  expect_within(w.lines.v_up, 0.2, 0.02, "line fit, upstream");
}

TEST(WaveSpeeds, SteadyDiagramRemovesEachBinsMeanAndDropsEarlySamples) {
  const std::vector<double> x{0.0, 0.1}, t{0.0, 1.0, 2.0, 3.0};
  const std::vector<double> h{9, 9, 1, 5, 3, 5, 2, 8}; // rows of 2 bins
  const auto d = hf::steady_diagram(x, t, h, 1.0);
  ASSERT_EQ(d.nt, 3u);
  EXPECT_DOUBLE_EQ(d.dt, 1.0);
  EXPECT_DOUBLE_EQ(d.dx, 0.1);
  EXPECT_DOUBLE_EQ(d.d[0], 1.0 - 2.0); // bin 0 mean over t >= 1: (1 + 3 + 2) / 3 = 2
  EXPECT_DOUBLE_EQ(d.d[1], 5.0 - 6.0); // bin 1 mean: (5 + 5 + 8) / 3 = 6
}

TEST(WaveSpeeds, RefusesTinyDiagram) {
  hf::SpaceTimeDiagram d;
  d.nx = 4;
  d.nt = 4;
  d.dx = d.dt = 1;
  d.d.assign(16, 0.0);
  EXPECT_THROW(hf::wave_speeds(d), std::invalid_argument);
}

} // namespace
