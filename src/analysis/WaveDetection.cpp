// Detection of travelling families against phase-randomised surrogates
// (WaveSpeeds.hpp, detect_families; docs/analysis.md, "Detection").
#include "analysis/Spectrum.hpp"
#include "analysis/WaveSpeeds.hpp"
#include "core/Random.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace hf {
namespace {
using namespace spectral;

constexpr double kScanStepDeg = 0.1; // detection needs the peak's height, not its place

struct SideStat {
  double peak = 0;      // largest interior maximum over the side's median line power [-]
  bool interior = true; // false: the scan has no maximum away from its ends
  double speed = std::numeric_limits<double>::quiet_NaN(); // at that maximum [m/s]
};

// Each side's statistic: the contrast of its scan, the largest local maximum
// at least 1 degree from the scan's ends over the median line power on the
// same side. A family's speed is a maximum inside the scan; the ends hold
// the leakage of the other family across omega = 0 (slow stripes of few
// periods) and of the temporal Nyquist fold, not a speed. A ratio to the
// total power would not do either: a strong family on the other side,
// spread over all directions in the surrogates, raises their floor here.
std::pair<SideStat, SideStat> side_stats(const SpaceTimeDiagram& d, SpectrumMaker& make) {
  Spectrum& s = make(d);
  whiten_in_time(s);
  auto side = [&](int sign) {
    std::vector<double> p = scan_side(s, sign, kScanStepDeg);
    const std::size_t edge = std::size_t(std::lround(1.0 / kScanStepDeg));
    SideStat out{0.0, false};
    for (std::size_t k = edge; k + edge < p.size(); ++k)
      if (p[k] >= p[k - 1] && p[k] >= p[k + 1] && p[k] > out.peak) {
        out.peak = p[k];
        out.interior = true;
        const double a = (0.5 + double(k) * kScanStepDeg) * std::numbers::pi / 180.0;
        out.speed = std::tan(a) * d.dx / d.dt;
      }
    auto mid = p.begin() + std::ptrdiff_t(p.size() / 2);
    std::nth_element(p.begin(), mid, p.end());
    out.peak = *mid > 0 ? out.peak / *mid : 0.0;
    return out;
  };
  return {side(+1), side(-1)};
}

// Phase-randomised copies of the diagram: each column's temporal Fourier
// coefficients keep their moduli and get independent uniform phases (the DC
// term, and the Nyquist term of an even length, stay real).
class Surrogates {
public:
  explicit Surrogates(const SpaceTimeDiagram& d)
      : m_d(d), m_surrogate(d), m_nf(d.nt / 2 + 1), m_spec(m_nf * d.nx), m_out(d.nt * d.nx) {
    std::vector<double> in(d.d.begin(), d.d.begin() + std::ptrdiff_t(d.nt * d.nx));
    const int n[] = {int(d.nt)};
    // Columns are strided by nx in the row-major diagram.
    fftw_plan fwd = fftw_plan_many_dft_r2c(1, n, int(d.nx), in.data(), nullptr, int(d.nx), 1,
                                           reinterpret_cast<fftw_complex*>(m_spec.data()), nullptr,
                                           int(d.nx), 1, FFTW_ESTIMATE);
    fftw_execute(fwd);
    fftw_destroy_plan(fwd);
    m_work = m_spec;
    m_inv = fftw_plan_many_dft_c2r(1, n, int(d.nx), reinterpret_cast<fftw_complex*>(m_work.data()),
                                   nullptr, int(d.nx), 1, m_out.data(), nullptr, int(d.nx), 1,
                                   FFTW_ESTIMATE);
  }
  ~Surrogates() { fftw_destroy_plan(m_inv); }
  Surrogates(const Surrogates&) = delete;
  Surrogates& operator=(const Surrogates&) = delete;

  // The next surrogate, valid until the next call (one copy of the diagram
  // is kept, not one per surrogate).
  const SpaceTimeDiagram& next(Random& rng) {
    const std::size_t last = m_d.nt % 2 == 0 ? m_nf - 1 : m_nf; // the Nyquist term stays
    for (std::size_t m = 0; m < m_nf; ++m)
      for (std::size_t b = 0; b < m_d.nx; ++b) {
        const std::size_t q = m * m_d.nx + b;
        if (m == 0 || m >= last) {
          m_work[q] = m_spec[q];
          continue;
        }
        const double phase = 2 * std::numbers::pi * rng.uniform();
        m_work[q] = m_spec[q] * std::polar(1.0, phase);
      }
    fftw_execute(m_inv); // c2r overwrites its input: m_work is refilled each time
    const double scale = 1.0 / double(m_d.nt);
    for (std::size_t q = 0; q < m_out.size(); ++q)
      m_surrogate.d[q] = m_out[q] * scale;
    return m_surrogate;
  }

private:
  const SpaceTimeDiagram& m_d;
  SpaceTimeDiagram m_surrogate;
  std::size_t m_nf;
  std::vector<std::complex<double>> m_spec, m_work;
  std::vector<double> m_out;
  fftw_plan m_inv = nullptr;
};

// Gumbel law fitted by moments to the surrogates' peaks: the upper tail
// probability of x (scale beta = s sqrt(6) / pi, location mu - 0.5772 beta).
double gumbel_tail(const std::vector<double>& sample, double x) {
  double mean = 0, var = 0;
  for (double v : sample)
    mean += v / double(sample.size());
  for (double v : sample)
    var += (v - mean) * (v - mean) / double(sample.size() - 1);
  const double beta = std::sqrt(6.0 * var) / std::numbers::pi;
  if (!(beta > 0)) return x > mean ? 0.0 : 1.0;
  const double loc = mean - 0.5772156649015329 * beta;
  return -std::expm1(-std::exp(-(x - loc) / beta));
}

Detection judge(const SideStat& real, std::vector<double> peaks, double alpha) {
  Detection out;
  out.peak = real.peak;
  std::sort(peaks.begin(), peaks.end());
  out.max_surrogate = peaks.back();
  out.p99 =
      peaks[std::min(peaks.size() - 1, std::size_t(std::ceil(0.99 * double(peaks.size()))) - 1)];
  out.ratio = out.p99 > 0 ? real.peak / out.p99 : std::numeric_limits<double>::infinity();
  out.p_value = gumbel_tail(peaks, real.peak);
  out.at_edge = !real.interior;
  out.speed = real.speed;
  out.detected = !out.at_edge && out.p_value < alpha && real.peak > out.max_surrogate;
  return out;
}

} // namespace

Detections detect_families(const SpaceTimeDiagram& d, std::size_t surrogates, double alpha,
                           std::uint64_t seed) {
  check_size(d);
  Detections out;
  out.surrogates = std::max<std::size_t>(surrogates, 20);
  out.alpha = alpha;
  SpectrumMaker spectra(d.nt, d.nx, hann, 1);
  const auto [down, up] = side_stats(d, spectra);
  Surrogates make(d);
  Random rng(seed);
  std::vector<double> peaks_down, peaks_up;
  for (std::size_t n = 0; n < out.surrogates; ++n) {
    const auto [sd, su] = side_stats(make.next(rng), spectra);
    peaks_down.push_back(sd.peak);
    peaks_up.push_back(su.peak);
  }
  out.down = judge(down, peaks_down, alpha);
  out.up = judge(up, peaks_up, alpha);
  return out;
}

} // namespace hf
