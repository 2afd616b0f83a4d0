#include "analysis/WaveSpeeds.hpp"

#include "analysis/LinearFit.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <memory>
#include <numbers>
#include <stdexcept>

namespace hf {
namespace {

std::size_t padded(std::size_t n) {
  std::size_t p = 8;
  while (p < 2 * n)
    p *= 2;
  return p;
}

// The r2c spectrum of the diagram: rows = padded t (nt2), columns = nx2/2 + 1.
struct Spectrum {
  std::size_t nt2 = 0, nx2 = 0, nk = 0;
  std::vector<std::complex<double>> f; // f[i * nk + j]
  // Signed temporal index and the speed of cell (i, j), j >= 1 [m/s]:
  // FFTW's forward transform puts f(x - v t) at omega_i = -v k_j.
  long signed_i(std::size_t i) const { return i < nt2 / 2 ? long(i) : long(i) - long(nt2); }
};

void check_size(const SpaceTimeDiagram& d) {
  if (d.nx < 8 || d.nt < 8 || d.d.size() < d.nx * d.nt || !(d.dx > 0) || !(d.dt > 0))
    throw std::invalid_argument("wave speeds: the space-time diagram must be 8 x 8 or larger");
}

double hann(std::size_t i, std::size_t n) {
  return 0.5 - 0.5 * std::cos(2 * std::numbers::pi * (double(i) + 0.5) / double(n));
}

Spectrum spectrum(const SpaceTimeDiagram& d) {
  Spectrum s;
  s.nt2 = padded(d.nt);
  s.nx2 = padded(d.nx);
  s.nk = s.nx2 / 2 + 1;
  std::vector<double> in(s.nt2 * s.nx2, 0.0);
  for (std::size_t k = 0; k < d.nt; ++k) {
    const double wt = hann(k, d.nt);
    for (std::size_t b = 0; b < d.nx; ++b) {
      const double wx = hann(b, d.nx);
      in[k * s.nx2 + b] = d.d[k * d.nx + b] * wt * wx;
    }
  }
  s.f.resize(s.nt2 * s.nk);
  // FFTW's planner is not thread-safe; analysis runs on one thread.
  fftw_plan plan = fftw_plan_dft_r2c_2d(int(s.nt2), int(s.nx2), in.data(),
                                        reinterpret_cast<fftw_complex*>(s.f.data()), FFTW_ESTIMATE);
  fftw_execute(plan);
  fftw_destroy_plan(plan);
  return s;
}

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

struct Ridge {
  std::vector<double> t, x; // [s], [m]
  bool open = true;
};

// Traces the ridges of one family in its fan-filtered diagram g (sign = +1
// downstream) and returns the length-weighted mean slope and the ridge count.
std::pair<double, std::size_t> ridge_speed(const std::vector<double>& g, const SpaceTimeDiagram& d,
                                           int sign, double guide) {
  // Where a ridge goes next: the peak of the cross-correlation between rows
  // `lag` apart, searched on the family's side only and refined to a
  // fraction of a bin by a parabola. The lag is chosen (from the speed
  // `guide` gives) so that the family moves about 3 bins in it: a slow family
  // hardly moves in one row, and its lag-1 peak would sit at shift 0.
  const double guide_per_row = std::abs(guide) * d.dt / d.dx; // [bins]
  const long lag =
      std::clamp(long(std::ceil(3.0 / std::max(guide_per_row, 1e-3))), 1L, long(d.nt / 4));
  const long max_shift = long(d.nx / 4);
  std::vector<double> corr(std::size_t(max_shift + 1), 0.0);
  for (long s = 0; s <= max_shift; ++s)
    for (std::size_t k = 0; k + std::size_t(lag) < d.nt; ++k)
      for (std::size_t b = 0; b < d.nx; ++b) {
        const long bb = long(b) + sign * s;
        if (bb < 0 || bb >= long(d.nx)) continue;
        corr[std::size_t(s)] +=
            g[k * d.nx + b] * g[(k + std::size_t(lag)) * d.nx + std::size_t(bb)];
      }
  const long sb = long(std::max_element(corr.begin(), corr.end()) - corr.begin());
  double shift = double(sb);
  if (sb > 0 && sb < max_shift) {
    const double l = corr[std::size_t(sb - 1)], c = corr[std::size_t(sb)],
                 r = corr[std::size_t(sb + 1)];
    const double den = l - 2 * c + r;
    if (den < 0) shift += 0.5 * (l - r) / den;
  }
  shift /= double(lag);                              // [bins per row]
  const double v_guess = sign * shift * d.dx / d.dt; // [m/s]
  // Directional smoothing: the mean over 2m + 1 rows along the family's
  // displacement per row. The family is constant along its lines and keeps
  // its maxima; noise that the fan let through, whose speeds spread over the
  // fan and lean fast, averages out instead of bending the ridges.
  const long m = 6;
  const double per_row = sign * shift; // [bins]
  std::vector<double> smooth(g.size(), 0.0);
  for (std::size_t k = 0; k < d.nt; ++k)
    for (std::size_t b = 0; b < d.nx; ++b) {
      double sum = 0;
      int n = 0;
      for (long j = -m; j <= m; ++j) {
        const long kk = long(k) + j;
        const double bb = double(b) + per_row * double(j);
        if (kk < 0 || kk >= long(d.nt) || bb < 0 || bb > double(d.nx - 1)) continue;
        const auto b0 = std::size_t(bb);
        const double f = bb - double(b0);
        const std::size_t b1 = std::min(b0 + 1, d.nx - 1);
        sum += (1 - f) * g[std::size_t(kk) * d.nx + b0] + f * g[std::size_t(kk) * d.nx + b1];
        ++n;
      }
      smooth[k * d.nx + b] = n ? sum / n : 0.0;
    }
  double var = 0;
  for (double v : smooth)
    var += v * v;
  const double threshold = 1.5 * std::sqrt(var / double(smooth.size())); // strong maxima only
  const double reach = 1.0 * d.dx; // a ridge moves on by <= 1 bin off prediction
  std::vector<Ridge> ridges;
  for (std::size_t k = 0; k < d.nt; ++k) {
    const double t = double(k) * d.dt;
    std::vector<double> peaks; // local maxima, refined by a parabola [m]
    for (std::size_t b = 1; b + 1 < d.nx; ++b) {
      const double l = smooth[k * d.nx + b - 1], c = smooth[k * d.nx + b],
                   r = smooth[k * d.nx + b + 1];
      if (c > threshold && c >= l && c > r) {
        const double den = l - 2 * c + r;
        peaks.push_back((double(b) + (den < 0 ? 0.5 * (l - r) / den : 0.0)) * d.dx);
      }
    }
    std::vector<bool> used(peaks.size(), false);
    for (Ridge& rg : ridges) {
      if (!rg.open) continue;
      // Predict from the ridge's own line once it has 4 points.
      double predicted = rg.x.back() + v_guess * (t - rg.t.back());
      if (rg.t.size() >= 4) {
        const LinearFit f = fit_line(rg.t, rg.x);
        predicted = f.intercept + f.slope * t;
      }
      long pick = -1;
      double dist = reach;
      for (std::size_t p = 0; p < peaks.size(); ++p)
        if (!used[p] && std::abs(peaks[p] - predicted) < dist) {
          dist = std::abs(peaks[p] - predicted);
          pick = long(p);
        }
      if (pick < 0) {
        rg.open = false;
        continue;
      }
      used[std::size_t(pick)] = true;
      rg.t.push_back(t);
      rg.x.push_back(peaks[std::size_t(pick)]);
    }
    for (std::size_t p = 0; p < peaks.size(); ++p)
      if (!used[p]) ridges.push_back({{t}, {peaks[p]}, true});
  }
  double sum = 0, weight = 0;
  std::size_t used_ridges = 0;
  for (const Ridge& rg : ridges) {
    if (rg.t.size() < 20) continue; // shorter ones are mostly noise
    const LinearFit f = fit_line(rg.t, rg.x);
    if (f.slope * sign <= 0) continue;
    // Inverse-variance weights: the slope of a least-squares line through L
    // evenly spaced points has a variance ~ 1 / L^3.
    const double w = std::pow(double(rg.t.size()), 3);
    sum += f.slope * w;
    weight += w;
    ++used_ridges;
  }
  return {weight > 0 ? std::abs(sum / weight) : std::numeric_limits<double>::quiet_NaN(),
          used_ridges};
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

SpeedPair angular_fft_speeds(const SpaceTimeDiagram& d) {
  check_size(d);
  const Spectrum s = spectrum(d);
  // Power along the line omega = -v k for each direction: in normalised
  // frequencies (u = f_x / f_x,max, w = -f_t / f_t,max) the line is
  // w = u tan(a), so tan(a) = v dt / dx. The power is read at every k column
  // j >= 1, interpolated linearly between the two nearest omega rows.
  auto line_power = [&](double a) {
    const double slope = -std::tan(a) * double(s.nt2) / double(s.nx2); // rows per column
    double sum = 0;
    for (std::size_t j = 1; j < s.nk; ++j) {
      const double i = slope * double(j);
      if (std::abs(i) >= double(s.nt2 / 2) - 1) break;
      const double i0 = std::floor(i), frac = i - i0;
      auto row = [&](double r) {
        const long ri = long(r);
        return std::size_t(ri < 0 ? ri + long(s.nt2) : ri);
      };
      sum += (1 - frac) * std::norm(s.f[row(i0) * s.nk + j]) +
             frac * std::norm(s.f[row(i0 + 1) * s.nk + j]);
    }
    return sum;
  };
  auto peak_speed = [&](int sign) {
    // Scan 0.5 to 89.5 degrees on the family's side in 0.01 degree steps,
    // then refine the best by a parabola through it and its neighbours.
    const double step = 0.01 * std::numbers::pi / 180.0;
    double best_a = 0, best_p = -1, prev = 0, next = 0;
    const int n = int((89.0 * std::numbers::pi / 180.0) / step);
    std::vector<double> p(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k)
      p[std::size_t(k)] = line_power(sign * (0.5 * std::numbers::pi / 180.0 + k * step));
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
  const Spectrum raw = spectrum(d);
  SpeedPair out;
  for (int sign : {+1, -1}) {
    // The fan keeps speeds within a factor 1.5 of the family's FFT speed.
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
    for (std::size_t k = 0; k < d.nt; ++k)
      for (std::size_t b = 0; b < d.nx; ++b) {
        const double w = hann(k, d.nt) * hann(b, d.nx);
        g[k * d.nx + b] = w > 0.25 ? g[k * d.nx + b] / w : 0.0;
      }
    const auto [speed, n] = ridge_speed(g, d, sign, v);
    (sign > 0 ? out.v_down : out.v_up) = speed;
    (sign > 0 ? out.ridges_down : out.ridges_up) = n;
  }
  return out;
}

WaveSpeeds wave_speeds(const SpaceTimeDiagram& d) {
  check_size(d);
  const SpeedPair fft = angular_fft_speeds(d);
  return {fft, line_fit_speeds(d, fft)};
}

} // namespace hf
