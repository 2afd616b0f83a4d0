#pragma once
// Wave speeds from a space-time diagram D(x, t) = h(x, t) - <h>(x) (the
// paper's Fig. 5 and its text): narrow lines moving downstream at the surface
// velocity and wide stripes moving upstream. A pattern f(x - v t) has speed v
// [m/s]; v > 0 is downstream.
#include <cstddef>
#include <limits>
#include <vector>

namespace hf {

struct SpaceTimeDiagram {
  std::size_t nx = 0, nt = 0; // bins along x, samples in t
  double dx = 0, dt = 0;      // [m], [s]
  std::vector<double> d;      // d[k * nx + b] at x_b, t_k [units of h]
};

// The diagram of h(x, t) over samples t >= t_from, each bin's time mean removed.
SpaceTimeDiagram steady_diagram(const std::vector<double>& x, const std::vector<double>& t,
                                const std::vector<double>& h, double t_from);

struct SpeedPair {
  double v_down = std::numeric_limits<double>::quiet_NaN(); // downstream speed [m/s] (> 0)
  double v_up = std::numeric_limits<double>::quiet_NaN();   // upstream speed [m/s] (> 0)
  std::size_t ridges_down = 0, ridges_up = 0;               // line fit: lines used
};

struct WaveSpeeds {
  SpeedPair fft, lines;
};

// Angular FFT: the 2-D power spectrum |F(k, omega)|^2 of the Hann-windowed,
// zero-padded diagram (FFTW) lies along lines omega = -v k through the
// origin, one per family; the power summed by angle gives one peak per
// family, and its power-weighted centroid the speed v = tan(angle) dx/dt.
SpeedPair angular_fft_speeds(const SpaceTimeDiagram& d);

// Line fit: each family is isolated by a fan filter in (k, omega) around
// the speed `guide` gives it (within a factor 2; aliases of the other family
// lie outside) on a Tukey-windowed diagram. Its ridges are found by the Hough
// transform (the lines along which the filtered diagram's mean is largest);
// then a least-squares line x = a + v t is fitted to each ridge's crest, row
// by row, and the speed is the mean of the ridges' slopes weighted by the
// inverse of their variance (length^3).
SpeedPair line_fit_speeds(const SpaceTimeDiagram& d, const SpeedPair& guide);

// Both; throws std::invalid_argument for a diagram smaller than 8 x 8.
WaveSpeeds wave_speeds(const SpaceTimeDiagram& d);

} // namespace hf
