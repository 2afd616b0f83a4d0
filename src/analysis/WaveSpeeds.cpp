#include "analysis/WaveSpeeds.hpp"

#include "analysis/LinearFit.hpp"
#include "analysis/Spectrum.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <memory>
#include <numbers>
#include <stdexcept>

namespace hf {
namespace {
using namespace spectral;

// Inverse of a filtered spectrum, cropped to the diagram's size.
std::vector<double> inverse(Spectrum s, const SpaceTimeDiagram& d) {
  std::vector<double> out(s.nt2 * s.nx2);
  fftw_plan plan =
      fftw_plan_dft_c2r_2d(int(s.nt2), int(s.nx2), reinterpret_cast<fftw_complex*>(s.f.data()),
                           out.data(), FFTW_ESTIMATE);
  fftw_execute(plan);
  fftw_destroy_plan(plan);
  std::vector<double> crop(d.nx * d.nt);
  for (std::size_t k = 0; k < d.nt; ++k)
    for (std::size_t b = 0; b < d.nx; ++b)
      crop[k * d.nx + b] = out[k * s.nx2 + b];
  return crop;
}

double cell_speed(const Spectrum& s, const SpaceTimeDiagram& d, std::size_t i, std::size_t j) {
  const double f_t = double(s.signed_i(i)) / (double(s.nt2) * d.dt); // [1/s]
  const double f_x = double(j) / (double(s.nx2) * d.dx);             // [1/m]
  return -f_t / f_x;
}

// Mean of g along the line x = u + v (t - t_mid) over the rows where the line
// lies inside the diagram and g is defined (valid), linearly interpolated in x;
// `n` receives the number of rows used.
double line_mean(const std::vector<double>& g, const std::vector<char>& valid,
                 const SpaceTimeDiagram& d, double u, double v, std::size_t& n) {
  const double span_t = double(d.nt - 1) * d.dt; // [s]
  const double t_mid = 0.5 * span_t;
  double sum = 0;
  n = 0;
  for (std::size_t k = 0; k < d.nt; ++k) {
    const double xb = (u + v * (double(k) * d.dt - t_mid)) / d.dx; // [bins]
    if (xb < 0 || xb > double(d.nx - 1)) continue;
    const auto b0 = std::min(std::size_t(xb), d.nx - 2);
    const double f = xb - double(b0);
    const std::size_t c = k * d.nx + b0;
    if (!valid[c] || !valid[c + 1]) continue;
    sum += (1 - f) * g[c] + f * g[c + 1];
    ++n;
  }
  return n ? sum / double(n) : 0.0;
}

// The Hough scan at the guide's speed v0: the mean of g along the line of
// offset u, for u over the diagram in steps of d.dx / 4. Lines shorter than
// half the longest are left out (-inf): their mean is noisy.
struct HoughScan {
  std::vector<double> u, mean;
  std::size_t min_rows = 0;
  double du = 0;
};
HoughScan hough_scan(const std::vector<double>& g, const std::vector<char>& valid,
                     const SpaceTimeDiagram& d, double v0) {
  const double span_t = double(d.nt - 1) * d.dt; // [s]
  const double span_x = double(d.nx - 1) * d.dx; // [m]
  HoughScan h;
  h.du = 0.25 * d.dx;
  const double u_lo = -0.5 * std::abs(v0) * span_t, u_hi = span_x + 0.5 * std::abs(v0) * span_t;
  std::vector<std::size_t> rows;
  for (double u = u_lo; u <= u_hi; u += h.du) {
    std::size_t n = 0;
    h.mean.push_back(line_mean(g, valid, d, u, v0, n));
    h.u.push_back(u);
    rows.push_back(n);
  }
  h.min_rows = std::max<std::size_t>(8, *std::max_element(rows.begin(), rows.end()) / 2);
  for (std::size_t q = 0; q < h.mean.size(); ++q)
    if (rows[q] < h.min_rows) h.mean[q] = -std::numeric_limits<double>::infinity();
  return h;
}

// The Hough line of a ridge refined over (u, v) on 17 x 17 grids that shrink
// by 4 three times, starting from (u, v) with mean `best`.
void refine_line(const std::vector<double>& g, const std::vector<char>& valid,
                 const SpaceTimeDiagram& d, int sign, std::size_t min_rows, double best, double& u,
                 double& v) {
  double half_u = 2 * d.dx, half_v = 0.25 * std::abs(v);
  for (int round = 0; round < 4; ++round) {
    const double u_c = u, v_c = v;
    for (int a = -8; a <= 8; ++a)
      for (int b = -8; b <= 8; ++b) {
        const double uu = u_c + half_u * a / 8.0, vv = v_c + half_v * b / 8.0;
        if (vv * sign <= 0) continue;
        std::size_t n = 0;
        const double s = line_mean(g, valid, d, uu, vv, n);
        if (n >= min_rows && s > best) {
          best = s;
          u = uu;
          v = vv;
        }
      }
    half_u /= 4;
    half_v /= 4;
  }
}

// g at column b of row k averaged over 61 rows along the direction v: the
// family is constant along it and keeps its crest, row noise averages out.
double along_line(const std::vector<double>& g, const std::vector<char>& valid,
                  const SpaceTimeDiagram& d, double v, std::size_t k, long b) {
  double sum_g = 0;
  int n_g = 0;
  for (long j = -30; j <= 30; ++j) {
    const long kk = long(k) + j;
    const double xb = double(b) + v * double(j) * d.dt / d.dx;
    if (kk < 0 || kk >= long(d.nt) || xb < 0 || xb > double(d.nx - 1)) continue;
    const auto b0 = std::min(std::size_t(xb), d.nx - 2);
    const double f = xb - double(b0);
    const std::size_t c = std::size_t(kk) * d.nx + b0;
    if (!valid[c] || !valid[c + 1]) continue;
    sum_g += (1 - f) * g[c] + f * g[c + 1];
    ++n_g;
  }
  return n_g ? sum_g / n_g : -std::numeric_limits<double>::infinity();
}

// Least-squares line through the ridge's crest in each row: the largest g
// within `band` of the line (u at mid-time, slope v), refined by a
// parabola; twice, the band re-centred on the new line. Returns the rows
// the last fit used.
std::size_t crest_line(const std::vector<double>& g, const std::vector<char>& valid,
                       const SpaceTimeDiagram& d, double band, std::size_t min_rows, double& u,
                       double& v) {
  const double span_t = double(d.nt - 1) * d.dt; // [s]
  const double t_mid = 0.5 * span_t;
  std::size_t rows = 0;
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<double> ts, xs;
    for (std::size_t k = 0; k < d.nt; ++k) {
      const double t = double(k) * d.dt, xc = u + v * (t - t_mid);
      const long b_lo = std::max(1L, long(std::ceil((xc - band) / d.dx)));
      const long b_hi = std::min(long(d.nx) - 2, long(std::floor((xc + band) / d.dx)));
      if (b_hi - b_lo < 2) continue;
      std::vector<double> row(std::size_t(b_hi - b_lo + 1));
      for (long b = b_lo; b <= b_hi; ++b)
        row[std::size_t(b - b_lo)] = valid[k * d.nx + std::size_t(b)]
                                         ? along_line(g, valid, d, v, k, b)
                                         : -std::numeric_limits<double>::infinity();
      const auto p = std::size_t(std::max_element(row.begin(), row.end()) - row.begin());
      if (p == 0 || p + 1 == row.size() || !std::isfinite(row[p - 1]) || !std::isfinite(row[p + 1]))
        continue; // the crest is not inside the band
      const double l = row[p - 1], m = row[p], r = row[p + 1], den = l - 2 * m + r;
      ts.push_back(t);
      xs.push_back((double(b_lo) + double(p) + (den < 0 ? 0.5 * (l - r) / den : 0.0)) * d.dx);
    }
    rows = ts.size();
    if (rows < min_rows / 2) break;
    const LinearFit f = fit_line(ts, xs);
    v = f.slope;
    u = f.intercept + f.slope * t_mid;
  }
  return rows;
}

// Fits a line to every ridge of one family in its fan-filtered diagram g by
// the Hough transform: a family is constant along its lines, so the line
// through a ridge is the one along which the mean of g is largest. The
// ridges are the maxima of that mean over the offset u at the guide's speed;
// each is refined over (u, v) (refine_line), then fitted through its crest
// (crest_line). Returns the mean of the ridges' slopes weighted by their
// length^3 (the variance of a fitted slope goes as 1 / length^3) and the
// number of ridges.
std::pair<double, std::size_t> ridge_speed(const std::vector<double>& g,
                                           const std::vector<char>& valid,
                                           const SpaceTimeDiagram& d, int sign, double guide) {
  const double v0 = sign * guide; // [m/s]
  const HoughScan h = hough_scan(g, valid, d, v0);
  const std::vector<double>& s_grid = h.mean;
  const double s_max = *std::max_element(s_grid.begin(), s_grid.end());
  double sum = 0, weight = 0;
  std::size_t ridges = 0;
  for (std::size_t q = 1; q + 1 < s_grid.size(); ++q) {
    // strong maxima only: noise lines average out to well below a ridge
    if (!(s_grid[q] > 0.5 * s_max && s_grid[q] >= s_grid[q - 1] && s_grid[q] > s_grid[q + 1]))
      continue;
    double u = h.u[q], v = v0;
    refine_line(g, valid, d, sign, h.min_rows, s_grid[q], u, v);
    // The band: the ridge's half width at half maximum of the Hough line.
    std::size_t lo = q, hi = q;
    while (lo > 0 && s_grid[lo - 1] > 0.5 * s_grid[q])
      --lo;
    while (hi + 1 < s_grid.size() && s_grid[hi + 1] > 0.5 * s_grid[q])
      ++hi;
    const double band = std::max(2 * d.dx, 0.5 * double(hi - lo) * h.du); // [m]
    const std::size_t rows = crest_line(g, valid, d, band, h.min_rows, u, v);
    if (rows < h.min_rows / 2 || v * sign <= 0) continue;
    const double w = std::pow(double(rows), 3);
    sum += v * w;
    weight += w;
    ++ridges;
  }
  return {weight > 0 ? std::abs(sum / weight) : std::numeric_limits<double>::quiet_NaN(), ridges};
}

} // namespace

SpaceTimeDiagram steady_diagram(const std::vector<double>& x, const std::vector<double>& t,
                                const std::vector<double>& h, double t_from) {
  SpaceTimeDiagram d;
  d.nx = x.size();
  if (d.nx == 0) return d;
  std::size_t k0 = 0;
  while (k0 < t.size() && t[k0] < t_from)
    ++k0;
  const std::size_t rows = std::min(t.size(), h.size() / d.nx);
  d.nt = rows > k0 ? rows - k0 : 0;
  d.dx = d.nx > 1 ? (x.back() - x.front()) / double(d.nx - 1) : 0.0;
  d.dt = d.nt > 1 ? (t[rows - 1] - t[k0]) / double(d.nt - 1) : 0.0;
  d.d.resize(d.nx * d.nt);
  std::vector<double> mean(d.nx, 0.0);
  for (std::size_t k = 0; k < d.nt; ++k)
    for (std::size_t b = 0; b < d.nx; ++b) {
      double v = h[(k0 + k) * d.nx + b];
      d.d[k * d.nx + b] = std::isfinite(v) ? v : 0.0;
      mean[b] += d.d[k * d.nx + b] / double(d.nt);
    }
  for (std::size_t k = 0; k < d.nt; ++k)
    for (std::size_t b = 0; b < d.nx; ++b)
      d.d[k * d.nx + b] -= mean[b];
  return d;
}

// Coherence of the diagram along lines x - v t = u: the mean over samples of
// (mean along their line)^2, lines binned in u by dx, over well-sampled lines
// (at least half the most samples). A family moving at v is constant along
// its lines, so by Cauchy-Schwarz this is largest at its v, whatever the
// window; the power spectrum along a line through the origin is not (a
// family of few wavelengths is a wide blob there, and the scan leans
// towards the origin: -6 % on the test's slow stripes).
double coherence(const SpaceTimeDiagram& d, double v) {
  const double shear = v * d.dt / d.dx; // bins per sample
  const double u_min = std::min(0.0, -shear * double(d.nt - 1));
  const std::size_t nu = d.nx + std::size_t(std::ceil(std::abs(shear) * double(d.nt))) + 2;
  std::vector<double> sum(nu, 0.0);
  std::vector<std::size_t> count(nu, 0);
  for (std::size_t k = 0; k < d.nt; ++k)
    for (std::size_t b = 0; b < d.nx; ++b) {
      const auto u = std::size_t(std::lround(double(b) - shear * double(k) - u_min));
      if (u >= nu) continue;
      sum[u] += d.d[k * d.nx + b];
      ++count[u];
    }
  const std::size_t most = *std::max_element(count.begin(), count.end());
  double e = 0, n = 0;
  for (std::size_t u = 0; u < nu; ++u)
    if (2 * count[u] >= most && count[u] > 0) {
      e += sum[u] * sum[u] / double(count[u]);
      n += double(count[u]);
    }
  return n > 0 ? e / n : 0.0;
}

SpeedPair angular_fft_speeds(const SpaceTimeDiagram& d, const SpeedPair& near) {
  check_size(d);
  const Spectrum s = spectrum(d);
  auto peak_speed = [&](int sign) {
    // Scan 0.5 to 89.5 degrees on the family's side in 0.01 degree steps,
    // then refine the best by a parabola through it and its neighbours.
    const double step = 0.01 * std::numbers::pi / 180.0;
    double best_a = 0, best_p = -1, prev = 0, next = 0;
    std::vector<double> p = scan_side(s, sign, 0.01);
    const int n = int(p.size());
    // Near a given speed: only directions within a factor 1.5 of it.
    const double v_near = sign > 0 ? near.v_down : near.v_up;
    if (std::isfinite(v_near) && v_near > 0)
      for (int k = 0; k < n; ++k) {
        const double v = std::tan(0.5 * std::numbers::pi / 180.0 + k * step) * d.dx / d.dt;
        if (v < v_near / 1.5 || v > 1.5 * v_near) p[std::size_t(k)] = -1;
      }
    int kb = 0;
    for (int k = 0; k < n; ++k)
      if (p[std::size_t(k)] > best_p) {
        best_p = p[std::size_t(k)];
        kb = k;
      }
    double offset = 0;
    if (kb > 0 && kb + 1 < n) {
      prev = p[std::size_t(kb - 1)];
      next = p[std::size_t(kb + 1)];
      const double den = prev - 2 * best_p + next;
      if (den < 0) offset = 0.5 * (prev - next) / den;
    }
    best_a = 0.5 * std::numbers::pi / 180.0 + (kb + offset) * step;
    const double v0 = std::tan(best_a) * d.dx / d.dt;
    // Refine within 0.7 to 1.4 times the spectral peak by the coherence
    // along lines (steps of 0.25 %, then a parabola through the best).
    double best_v = v0, best_c = -1;
    std::vector<double> vs, cs;
    for (double f = 0.7; f <= 1.4; f += 0.0025) {
      vs.push_back(sign * f * v0);
      cs.push_back(coherence(d, vs.back()));
    }
    std::size_t kc = 0;
    for (std::size_t k = 0; k < cs.size(); ++k)
      if (cs[k] > best_c) {
        best_c = cs[k];
        kc = k;
      }
    best_v = std::abs(vs[kc]);
    if (kc > 0 && kc + 1 < cs.size()) {
      const double den = cs[kc - 1] - 2 * cs[kc] + cs[kc + 1];
      if (den < 0) best_v += 0.5 * (cs[kc - 1] - cs[kc + 1]) / den * 0.0025 * v0;
    }
    return best_v;
  };
  SpeedPair out;
  out.v_down = peak_speed(+1);
  out.v_up = peak_speed(-1);
  return out;
}

SpeedPair line_fit_speeds(const SpaceTimeDiagram& d, const SpeedPair& guide) {
  check_size(d);
  // Windowed like the FFT method: without it, the diagram's hard edges
  // spread each family's power over all directions.
  const Spectrum raw = spectrum(d, tukey);
  SpeedPair out;
  for (int sign : {+1, -1}) {
    // The fan keeps speeds within a factor 2 of the family's FFT speed.
    // A wider fan lets in the other family's aliases: narrow lines that move
    // about a bin per sample put power beyond the temporal Nyquist
    // frequency, which folds over to the other sign of omega.
    const double v = sign > 0 ? guide.v_down : guide.v_up;
    if (!std::isfinite(v) || !(v > 0)) continue;
    Spectrum f = raw;
    for (std::size_t i = 0; i < f.nt2; ++i)
      for (std::size_t j = 0; j < f.nk; ++j) {
        const double c = j > 0 ? cell_speed(f, d, i, j) * sign : 0.0;
        if (!(c >= v / 2.0 && c <= 2.0 * v)) f.f[i * f.nk + j] = 0.0;
      }
    // Undo the window where it is above 1/4 (zero elsewhere): the window's
    // slope would pull a wide stripe's maxima towards the centre.
    std::vector<double> g = inverse(f, d);
    std::vector<char> valid(g.size(), 0);
    for (std::size_t k = 0; k < d.nt; ++k)
      for (std::size_t b = 0; b < d.nx; ++b) {
        const double w = tukey(k, d.nt) * tukey(b, d.nx);
        valid[k * d.nx + b] = w > 0.25;
        g[k * d.nx + b] = w > 0.25 ? g[k * d.nx + b] / w : 0.0;
      }
    const auto [speed, n] = ridge_speed(g, valid, d, sign, v);
    (sign > 0 ? out.v_down : out.v_up) = speed;
    (sign > 0 ? out.ridges_down : out.ridges_up) = n;
  }
  return out;
}

WaveSpeeds wave_speeds(const SpaceTimeDiagram& d, const SpeedPair& near) {
  check_size(d);
  const SpeedPair fft = angular_fft_speeds(d, near);
  return {fft, line_fit_speeds(d, fft)};
}

} // namespace hf
