#pragma once
// The 2-D power spectrum of a space-time diagram and its angular scan, shared
// by the speed estimators (WaveSpeeds.cpp) and the detection test
// (WaveDetection.cpp). FFTW's planner is not thread-safe: the analysis runs
// on one thread.
#include "analysis/WaveSpeeds.hpp"

#include <complex>
#include <vector>

namespace hf::spectral {

// Smallest power of two >= 8 and >= factor x n (zero padding).
std::size_t padded(std::size_t n, std::size_t factor);

// Throws std::invalid_argument for a diagram smaller than 8 x 8.
void check_size(const SpaceTimeDiagram& d);

double hann(std::size_t i, std::size_t n);
// Tukey window: flat, with Hann tapers over the first and last eighth.
double tukey(std::size_t i, std::size_t n);
using Window = double (*)(std::size_t, std::size_t);

struct Spectrum {
  std::size_t nt2 = 0, nx2 = 0, nk = 0;
  std::vector<std::complex<double>> f; // f[i * nk + j]
  // Signed temporal index and the speed of cell (i, j), j >= 1 [m/s]:
  // FFTW's forward transform puts f(x - v t) at omega_i = -v k_j.
  long signed_i(std::size_t i) const { return i < nt2 / 2 ? long(i) : long(i) - long(nt2); }
};

// The r2c spectrum of the windowed diagram, zero-padded to `pad` times its
// size (2: the speed estimators' resolution; 1: enough for detection):
// rows = padded t (nt2), columns = nx2 / 2 + 1.
Spectrum spectrum(const SpaceTimeDiagram& d, Window window = hann, std::size_t pad = 2);

// The same spectrum for many diagrams of one size (the detection's
// surrogates): the window's values, the zero-padded input and FFTW's plan
// are made once. Before it, each of 200 surrogates of a paper channel's
// diagram allocated and zeroed a 134 MB input, planned its own transform
// and recomputed two cosines per element. Bit-identical to spectrum(): the
// same values in buffers of the same kind, the same transform.
class SpectrumMaker {
public:
  SpectrumMaker(std::size_t nt, std::size_t nx, Window window, std::size_t pad);
  ~SpectrumMaker();
  SpectrumMaker(const SpectrumMaker&) = delete;
  SpectrumMaker& operator=(const SpectrumMaker&) = delete;
  // The spectrum of d (nt x nx, as constructed), valid until the next call.
  Spectrum& operator()(const SpaceTimeDiagram& d);
  // The last spectrum, handed over; the maker must not be called again.
  Spectrum take() { return std::move(m_s); }

private:
  std::size_t m_nt, m_nx;
  std::vector<double> m_wt, m_wx, m_in;
  Spectrum m_s;
  void* m_plan = nullptr; // fftw_plan, kept out of this header
};

// Divides each omega row by the square root of its mean power over k > 0,
// so that every temporal frequency weighs alike in the angular scan. A
// travelling family keeps its power on its line; slow fluctuations common
// to many columns (the hopper's unsteady feed), which put most of the power
// near omega = 0, no longer outweigh it: on ssh_quick, without it, the
// downstream lines visible in the diagram were not detected (the real peak
// at 0.17-0.21 of the surrogates' 99th percentile) and the scan's peak lay
// at 0.066 m/s; with it, at 1.87 m/s with p = 2e-4. The detection scans
// whitened spectra; the speed estimators do not (a noise-free family's
// empty rows would be blown up), but look near the detection's speed.
void whiten_in_time(Spectrum& s);

// Power along the line omega = -v k at direction a [rad], tan(a) = v dt / dx.
double line_power(const Spectrum& s, double a);

// The line power from 0.5 to 89.5 degrees on one side (sign +1: downstream),
// in steps of step_deg [degrees].
std::vector<double> scan_side(const Spectrum& s, int sign, double step_deg);

} // namespace hf::spectral
