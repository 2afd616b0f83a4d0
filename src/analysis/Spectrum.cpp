#include "analysis/Spectrum.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace hf::spectral {

std::size_t padded(std::size_t n, std::size_t factor) {
  std::size_t p = 8;
  while (p < factor * n)
    p *= 2;
  return p;
}

void check_size(const SpaceTimeDiagram& d) {
  if (d.nx < 8 || d.nt < 8 || d.d.size() < d.nx * d.nt || !(d.dx > 0) || !(d.dt > 0))
    throw std::invalid_argument("wave speeds: the space-time diagram must be 8 x 8 or larger");
}

double hann(std::size_t i, std::size_t n) {
  return 0.5 - 0.5 * std::cos(2 * std::numbers::pi * (double(i) + 0.5) / double(n));
}

// Tukey window: flat, with Hann tapers over the first and last eighth. The
// line fit uses it to keep most of the diagram (the Hann window leaves about
// a quarter of it above 1/4) while still softening the hard edges.
double tukey(std::size_t i, std::size_t n) {
  const double x = (double(i) + 0.5) / double(n), a = 0.125;
  const double e = std::min(x, 1.0 - x);
  return e >= a ? 1.0 : 0.5 - 0.5 * std::cos(std::numbers::pi * e / a);
}

SpectrumMaker::SpectrumMaker(std::size_t nt, std::size_t nx, Window window, std::size_t pad)
    : m_nt(nt), m_nx(nx), m_wt(nt), m_wx(nx) {
  for (std::size_t k = 0; k < nt; ++k)
    m_wt[k] = window(k, nt);
  for (std::size_t b = 0; b < nx; ++b)
    m_wx[b] = window(b, nx);
  m_s.nt2 = padded(nt, pad);
  m_s.nx2 = padded(nx, pad);
  m_s.nk = m_s.nx2 / 2 + 1;
  m_in.assign(m_s.nt2 * m_s.nx2, 0.0); // the padding stays zero: r2c keeps its input
  m_s.f.resize(m_s.nt2 * m_s.nk);
  // FFTW's planner is not thread-safe; analysis runs on one thread.
  m_plan = fftw_plan_dft_r2c_2d(int(m_s.nt2), int(m_s.nx2), m_in.data(),
                                reinterpret_cast<fftw_complex*>(m_s.f.data()), FFTW_ESTIMATE);
}

SpectrumMaker::~SpectrumMaker() {
  fftw_destroy_plan(static_cast<fftw_plan>(m_plan));
}

Spectrum& SpectrumMaker::operator()(const SpaceTimeDiagram& d) {
  if (d.nt != m_nt || d.nx != m_nx || d.d.size() < m_nt * m_nx)
    throw std::invalid_argument("spectrum: the diagram is not the size the maker was made for");
  for (std::size_t k = 0; k < m_nt; ++k) {
    const double wt = m_wt[k];
    const double* row = d.d.data() + k * m_nx;
    double* to = m_in.data() + k * m_s.nx2;
    for (std::size_t b = 0; b < m_nx; ++b)
      to[b] = row[b] * wt * m_wx[b];
  }
  fftw_execute(static_cast<fftw_plan>(m_plan));
  return m_s;
}

Spectrum spectrum(const SpaceTimeDiagram& d, Window window, std::size_t pad) {
  SpectrumMaker make(d.nt, d.nx, window, pad);
  make(d);
  return make.take();
}

// Power along the line omega = -v k for the direction a [rad]: in normalised
// frequencies (u = f_x / f_x,max, w = -f_t / f_t,max) the line is
// w = u tan(a), so tan(a) = v dt / dx. The power is read at every k column
// j >= 1, interpolated linearly between the two nearest omega rows.
double line_power(const Spectrum& s, double a) {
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
}

// The line power from 0.5 to 89.5 degrees on one side (sign +1: downstream),
// in steps of step_deg.
std::vector<double> scan_side(const Spectrum& s, int sign, double step_deg) {
  const double step = step_deg * std::numbers::pi / 180.0, a0 = 0.5 * std::numbers::pi / 180.0;
  const int n = int((89.0 * std::numbers::pi / 180.0) / step);
  std::vector<double> p(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    p[std::size_t(k)] = line_power(s, sign * (a0 + k * step));
  return p;
}

void whiten_in_time(Spectrum& s) {
  for (std::size_t i = 0; i < s.nt2; ++i) {
    double mean = 0;
    for (std::size_t j = 1; j < s.nk; ++j)
      mean += std::norm(s.f[i * s.nk + j]) / double(s.nk - 1);
    const double scale = mean > 0 ? 1.0 / std::sqrt(mean) : 0.0;
    for (std::size_t j = 0; j < s.nk; ++j)
      s.f[i * s.nk + j] *= scale;
  }
}

} // namespace hf::spectral
