#pragma once
#include "core/ParticleStore.hpp"
#include "core/PeriodicBox.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace hf {

// Uniform grid of cells no smaller than the largest pair cut-off, filled by a
// counting sort. Along a periodic axis the cells tile the box exactly; along an
// open axis the grid spans the particles' extent at the time of binning.
class CellGrid {
public:
  // Bins every particle. `cell_size` [m] is the smallest allowed edge.
  void bin(const ParticleStore& store, double cell_size, const PeriodicBox& box);

  std::array<int, 3> dims() const { return m_dims; }
  std::uint32_t cell_of(std::size_t i) const { return m_cell_of[i]; }
  // Particles of cell c are order()[cell_start(c) .. cell_start(c+1)).
  const std::vector<std::uint32_t>& cell_start() const { return m_cell_start; }
  const std::vector<std::uint32_t>& order() const { return m_order; }
  std::array<int, 3> coords(std::uint32_t cell) const;
  // Cells are numbered with the axis of most cells slowest (ties: z, then
  // y), the other two after it, z before y before x. The counting sort
  // orders the grains so, and a grain's 27 neighbour cells then lie within
  // three slabs of the short axes: a channel or bed long in x keeps its
  // working set small however long it is, where z-slowest slabs grew with
  // the length. Thread boundaries stay planes.
  std::uint32_t cell_index(int cx, int cy, int cz) const {
    return static_cast<std::uint32_t>(cx * m_stride[0] + cy * m_stride[1] + cz * m_stride[2]);
  }

private:
  void number_cells(); // m_axes and m_stride from m_dims
  std::array<int, 3> m_dims{1, 1, 1};
  std::array<int, 3> m_axes{2, 1, 0};   // slowest to fastest
  std::array<int, 3> m_stride{1, 1, 1}; // per axis x, y, z
  std::array<double, 3> m_lo{0, 0, 0};
  std::array<double, 3> m_inv_edge{1, 1, 1};
  std::vector<std::uint32_t> m_cell_of, m_cell_start, m_order;
};

} // namespace hf
