#include "neighbor/CellGrid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hf {

void CellGrid::bin(const ParticleStore& s, double cell_size, const PeriodicBox& box) {
  const std::size_t n = s.size();
  const std::vector<double>* coord[3] = {&s.x, &s.y, &s.z};
  const bool periodic[3] = {box.periodic_x, box.periodic_y, false};
  const double plo[3] = {box.x_lo, box.y_lo, 0};
  const double phi[3] = {box.x_hi, box.y_hi, 0};
  // The extent along each axis, over the finite coordinates only (a grain
  // gone non-finite is binned in a corner cell; the run's NaN guard stops it).
  double lo[3], extent[3];
  for (int d = 0; d < 3; ++d) {
    double a = plo[d], b = phi[d];
    if (!periodic[d]) {
      a = std::numeric_limits<double>::max();
      b = std::numeric_limits<double>::lowest();
      for (double c : *coord[d])
        if (std::isfinite(c)) a = std::min(a, c), b = std::max(b, c);
      if (a > b) a = b = 0; // no finite coordinate
    }
    lo[d] = a;
    extent[d] = std::max(b - a, 0.0);
  }
  // At most about 8 cells per particle: a few grains far from the rest (a gas,
  // a grain leaving the channel, a scene value of 1e19 m) must not make the
  // grid huge. The edge grows by 1.5 until the cells fit, counted in double so
  // that no count overflows an int; it ends, since an edge past every extent
  // leaves one cell per axis.
  const double max_cells = 8.0 * static_cast<double>(std::max<std::size_t>(n, 64));
  auto cells_along = [&](int d, double edge) {
    const double k = std::floor(extent[d] / edge);
    return periodic[d] ? std::max(1.0, k) : k + 1;
  };
  double edge = cell_size;
  while (cells_along(0, edge) * cells_along(1, edge) * cells_along(2, edge) > max_cells)
    edge *= 1.5;
  for (int d = 0; d < 3; ++d) {
    const int k = static_cast<int>(cells_along(d, edge));
    m_dims[d] = k;
    m_lo[d] = lo[d];
    m_inv_edge[d] = periodic[d] ? k / extent[d] : 1.0 / edge;
  }
  number_cells();
  const std::size_t ncells = static_cast<std::size_t>(m_dims[0]) * m_dims[1] * m_dims[2];
  m_cell_of.resize(n);
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    int c[3];
    for (int d = 0; d < 3; ++d) {
      // Clamped in double: a coordinate beyond the grid, or not finite, must
      // not reach the int conversion (undefined behaviour out of range).
      const double at = ((*coord[d])[i] - m_lo[d]) * m_inv_edge[d];
      c[d] = std::isfinite(at) ? static_cast<int>(std::clamp(at, 0.0, double(m_dims[d] - 1))) : 0;
    }
    m_cell_of[i] = cell_index(c[0], c[1], c[2]);
  }
  // Counting sort: particles of a cell stay in increasing index order, so the
  // grid (and everything built from it) is the same for any thread count.
  m_cell_start.assign(ncells + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    ++m_cell_start[m_cell_of[i] + 1];
  for (std::size_t c = 0; c < ncells; ++c)
    m_cell_start[c + 1] += m_cell_start[c];
  m_order.resize(n);
  std::vector<std::uint32_t> fill(m_cell_start.begin(), m_cell_start.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    m_order[fill[m_cell_of[i]]++] = static_cast<std::uint32_t>(i);
}

void CellGrid::number_cells() {
  int slow = 2;
  for (int d : {1, 0})
    if (m_dims[d] > m_dims[slow]) slow = d;
  int k = 1;
  m_axes[0] = slow;
  for (int d : {2, 1, 0})
    if (d != slow) m_axes[k++] = d;
  m_stride[m_axes[2]] = 1;
  m_stride[m_axes[1]] = m_dims[m_axes[2]];
  m_stride[m_axes[0]] = m_dims[m_axes[2]] * m_dims[m_axes[1]];
}

std::array<int, 3> CellGrid::coords(std::uint32_t cell) const {
  const int c = static_cast<int>(cell);
  std::array<int, 3> out{};
  const int fast = m_axes[2], mid = m_axes[1];
  out[fast] = c % m_dims[fast];
  out[mid] = (c / m_dims[fast]) % m_dims[mid];
  out[m_axes[0]] = c / (m_dims[fast] * m_dims[mid]);
  return out;
}

} // namespace hf
