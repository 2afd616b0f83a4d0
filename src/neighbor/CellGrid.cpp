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
  // At most about 8 cells per particle: a few grains far from the rest (a gas,
  // a grain leaving the channel) must not make the grid huge.
  const double max_cells = 8.0 * static_cast<double>(std::max<std::size_t>(n, 64));
  double edge = cell_size;
  for (int attempt = 0; attempt < 64; ++attempt) {
    double cells = 1;
    for (int d = 0; d < 3; ++d) {
      double lo = plo[d], hi = phi[d];
      if (!periodic[d]) {
        lo = std::numeric_limits<double>::max();
        hi = std::numeric_limits<double>::lowest();
        for (double c : *coord[d]) {
          lo = std::min(lo, c);
          hi = std::max(hi, c);
        }
        if (n == 0) lo = hi = 0;
      }
      const double extent = std::max(hi - lo, 0.0);
      int k = periodic[d] ? std::max(1, static_cast<int>(std::floor(extent / edge)))
                          : static_cast<int>(std::floor(extent / edge)) + 1;
      m_dims[d] = k;
      m_lo[d] = lo;
      m_inv_edge[d] = periodic[d] ? k / extent : 1.0 / edge;
      cells *= k;
    }
    if (cells <= max_cells) break;
    edge *= 1.5;
  }
  const std::size_t ncells = static_cast<std::size_t>(m_dims[0]) * m_dims[1] * m_dims[2];
  m_cell_of.resize(n);
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    int c[3];
    for (int d = 0; d < 3; ++d) {
      c[d] = static_cast<int>(((*coord[d])[i] - m_lo[d]) * m_inv_edge[d]);
      c[d] = std::clamp(c[d], 0, m_dims[d] - 1);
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

std::array<int, 3> CellGrid::coords(std::uint32_t cell) const {
  const int c = static_cast<int>(cell);
  return {c % m_dims[0], (c / m_dims[0]) % m_dims[1], c / (m_dims[0] * m_dims[1])};
}

} // namespace hf
