#pragma once
// The heap-area growth law of the paper (Taberlet et al., eq. for A_t):
//   A(t) = A_inf (1 - exp(-(t - t0) / tau))    [m^2], t >= t0,
// fitted by nonlinear least squares (Levenberg-Marquardt, Eigen unsupported).
// t0 is the heap's onset, a free parameter: the hopper's grains need time to
// reach the channel and the first grains to stop, so the heap does not start at
// t = 0 of the run.
#include <cstddef>
#include <vector>

namespace hf {

struct GrowthFitOptions {
  // Fit window start: the first sample at which A reaches this fraction of the
  // plateau (the median of the last quarter of the samples). Samples before
  // it are the filling transient, where no heap grows yet.
  double start_fraction = 0.05;
};

struct GrowthFit {
  double a_inf_m2 = 0, a_inf_stderr_m2 = 0; // plateau area [m^2]
  double tau_s = 0, tau_stderr_s = 0;       // time constant [s]
  double t0_s = 0, t0_stderr_s = 0;         // onset [s]
  double r2 = 0;                            // of A over the window [-]
  double rmse_m2 = 0;                       // root mean square residual [m^2]
  double window_start_s = 0;                // first sample fitted [s]
  std::size_t n = 0;                        // samples fitted
  // Semi-log check: ln((A_inf - A)/A_inf) against t should be a line of slope
  // -1/tau while A_inf - A is well above the noise: from t0 until A first
  // reaches 0.9 A_inf.
  double semilog_slope_per_s = 0; // [1/s]
  double semilog_r2 = 0;          // [-]
  std::size_t semilog_n = 0;
  int iterations = 0;
  bool converged = false;
};

// Throws std::invalid_argument when the series is too short (< 8 samples in the
// window) or never grows.
GrowthFit fit_growth(const std::vector<double>& t, const std::vector<double>& area,
                     const GrowthFitOptions& options = {});

double growth_model(double t, double a_inf, double tau, double t0); // [m^2]

} // namespace hf
