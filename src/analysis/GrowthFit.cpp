#include "analysis/GrowthFit.hpp"

#include "analysis/LinearFit.hpp"

#include <Eigen/Dense>
#include <unsupported/Eigen/NonLinearOptimization>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hf {

double growth_model(double t, double a_inf, double tau, double t0) {
  return t < t0 ? 0.0 : a_inf * (1.0 - std::exp(-(t - t0) / tau));
}

namespace {

// Residuals r_i = model(t_i) - A_i for parameters p = (A_inf, tau, t0), with
// the analytic Jacobian (Eigen's LevenbergMarquardt functor interface).
struct GrowthResiduals {
  using Scalar = double;
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  const std::vector<double>& t;
  const std::vector<double>& a;
  int inputs() const { return 3; }
  int values() const { return static_cast<int>(t.size()); }
  int operator()(const Eigen::VectorXd& p, Eigen::VectorXd& r) const {
    for (std::size_t i = 0; i < t.size(); ++i)
      r[static_cast<Eigen::Index>(i)] = growth_model(t[i], p[0], p[1], p[2]) - a[i];
    return 0;
  }
  int df(const Eigen::VectorXd& p, Eigen::MatrixXd& j) const {
    for (std::size_t i = 0; i < t.size(); ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      const double s = t[i] - p[2];
      if (s < 0) {
        j.row(k).setZero();
        continue;
      }
      const double e = std::exp(-s / p[1]);
      j(k, 0) = 1.0 - e;
      j(k, 1) = -p[0] * e * s / (p[1] * p[1]);
      j(k, 2) = -p[0] * e / p[1];
    }
    return 0;
  }
};

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

} // namespace

GrowthFit fit_growth(const std::vector<double>& t_all, const std::vector<double>& a_all,
                     const GrowthFitOptions& options) {
  const std::size_t n_all = std::min(t_all.size(), a_all.size());
  if (n_all < 8) throw std::invalid_argument("growth fit: fewer than 8 samples");
  const std::vector<double> tail(a_all.begin() + static_cast<std::ptrdiff_t>(3 * n_all / 4),
                                 a_all.begin() + static_cast<std::ptrdiff_t>(n_all));
  const double plateau = median(tail);
  if (!(plateau > 0)) throw std::invalid_argument("growth fit: the area never grows");
  std::size_t first = 0;
  while (first < n_all && a_all[first] < options.start_fraction * plateau)
    ++first;
  std::vector<double> t(t_all.begin() + static_cast<std::ptrdiff_t>(first),
                        t_all.begin() + static_cast<std::ptrdiff_t>(n_all));
  std::vector<double> a(a_all.begin() + static_cast<std::ptrdiff_t>(first),
                        a_all.begin() + static_cast<std::ptrdiff_t>(n_all));
  if (t.size() < 8) throw std::invalid_argument("growth fit: fewer than 8 samples after onset");

  // Start: A_inf = plateau; tau from the time to reach 63 % of it; t0 at the
  // window start shifted back by what the model says 5 % growth takes.
  std::size_t k63 = 0;
  while (k63 + 1 < a.size() && a[k63] < (1.0 - std::exp(-1.0)) * plateau)
    ++k63;
  const double tau0 = std::max(t[k63] - t[0], (t.back() - t[0]) / static_cast<double>(t.size()));
  Eigen::VectorXd p(3);
  p << plateau, tau0, t[0] - tau0 * -std::log(1.0 - std::min(0.9, a[0] / plateau));
  GrowthResiduals f{t, a};
  Eigen::LevenbergMarquardt<GrowthResiduals> lm(f);
  const auto status = lm.minimize(p);

  GrowthFit g;
  g.a_inf_m2 = p[0];
  g.tau_s = p[1];
  g.t0_s = p[2];
  g.iterations = static_cast<int>(lm.iter);
  g.converged = status == Eigen::LevenbergMarquardtSpace::RelativeReductionTooSmall ||
                status == Eigen::LevenbergMarquardtSpace::RelativeErrorTooSmall ||
                status == Eigen::LevenbergMarquardtSpace::RelativeErrorAndReductionTooSmall ||
                status == Eigen::LevenbergMarquardtSpace::CosinusTooSmall;
  g.n = t.size();
  g.window_start_s = t[0];
  Eigen::VectorXd r(static_cast<Eigen::Index>(t.size()));
  f(p, r);
  const double ssr = r.squaredNorm();
  double mean = 0;
  for (double v : a)
    mean += v;
  mean /= static_cast<double>(a.size());
  double sst = 0;
  for (double v : a)
    sst += (v - mean) * (v - mean);
  g.r2 = sst > 0 ? 1.0 - ssr / sst : 0.0;
  g.rmse_m2 = std::sqrt(ssr / static_cast<double>(t.size()));
  // Standard errors: covariance s^2 (J^T J)^-1, s^2 = SSR / (n - 3).
  Eigen::MatrixXd j(static_cast<Eigen::Index>(t.size()), 3);
  f.df(p, j);
  const Eigen::MatrixXd cov =
      (j.transpose() * j).inverse() * (ssr / static_cast<double>(t.size() - 3));
  g.a_inf_stderr_m2 = std::sqrt(std::max(0.0, cov(0, 0)));
  g.tau_stderr_s = std::sqrt(std::max(0.0, cov(1, 1)));
  g.t0_stderr_s = std::sqrt(std::max(0.0, cov(2, 2)));

  // The semi-log line covers the growth only: over the fit's window, from t0
  // until A_t first reaches 0.9 A_inf. A steady heap fluctuates by about 4 % of A_inf
  // (W = 10 R, Q_in = 225 /s/mm), so a later dip below 0.9 A_inf is noise on
  // a logarithm near its floor, not growth; taking such dips in gave semi-log
  // R^2 of 0.72 on runs whose growth fit has R^2 0.97.
  std::vector<double> st, sy;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < g.t0_s) continue;
    if (a[i] >= 0.9 * g.a_inf_m2) break;
    st.push_back(t[i]);
    sy.push_back(std::log((g.a_inf_m2 - a[i]) / g.a_inf_m2));
  }
  g.semilog_n = st.size();
  if (st.size() >= 3) {
    const LinearFit lf = fit_line(st, sy);
    g.semilog_slope_per_s = lf.slope;
    g.semilog_r2 = lf.r2;
  }
  return g;
}

} // namespace hf
