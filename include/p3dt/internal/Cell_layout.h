// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// The cells of a triangulation data structure put in a spatial order in memory: the Morton
// (Z-)order of one point per cell, on a grid of 2^10 steps per axis over the domain.
//
// Why: an insertion takes each new cell's slot from the cells it has just destroyed, and the
// cells at the insertion front are destroyed again by the next points, so slots travel with the
// front and a finished triangulation has its neighbouring cells all over memory (doc/dynamic.md
// has the measurements). Whatever walks from cell to cell then waits on memory. In Morton order
// most neighbours lie within a few pages of each other.
//
// How: one pass gives each cell its key, a radix sort orders them, the cells are copied in that
// order into a fresh container, and each old cell keeps the address of its copy in its
// neighbour 0 (it is read no more), through which the copies' links and the vertices' cells are
// translated. Then the containers are swapped and the old cells freed. Everything that
// allocates comes before the first change; a cell copy that throws (a user's info) is undone
// from the copies made so far. So on failure the triangulation is as it was. Meanwhile the
// cells take twice their memory, plus 24 bytes per cell for the sort.
#ifndef P3DT_INTERNAL_CELL_LAYOUT_H
#define P3DT_INTERNAL_CELL_LAYOUT_H

#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace p3dt {
namespace internal {

/// The Morton code of a grid position (x, y, z < 2^10): the bits of the three coordinates
/// interleaved, x in the lowest place.
inline std::uint32_t morton_code(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  auto spread = [](std::uint32_t v) { // bit i of v to bit 3i
    v &= 1023u;
    v = (v | (v << 16)) & 0x030000FFu;
    v = (v | (v << 8)) & 0x0300F00Fu;
    v = (v | (v << 4)) & 0x030C30C3u;
    v = (v | (v << 2)) & 0x09249249u;
    return v;
  };
  return spread(x) | (spread(y) << 1) | (spread(z) << 2);
}

/// The grid step (0 to 1023) of coordinate t in [lo, lo + c); outside values are clamped.
inline std::uint32_t morton_step(double t, double lo, double c) {
  const double s = (t - lo) / c * 1024.0;
  return s >= 1023.0 ? 1023u : (s > 0.0 ? std::uint32_t(s) : 0u);
}

/// The key of a cell: the Morton code of its vertex 0's point (a representative, not
/// necessarily the cell's lift) in the domain [lo, lo + c).
template <class Cell_handle>
std::uint32_t morton_key(Cell_handle c, const std::array<double, 3>& lo, const std::array<double, 3>& len) {
  const auto& p = c->vertex(0)->point();
  return morton_code(morton_step(CGAL::to_double(p.x()), lo[0], len[0]),
                     morton_step(CGAL::to_double(p.y()), lo[1], len[1]),
                     morton_step(CGAL::to_double(p.z()), lo[2], len[2]));
}

/// Puts the cells of `tds` (dimension 3) in Morton order of morton_key(). Invalidates every
/// cell handle; the vertices stay where they are. Throws (allocation, a cell's copy) with
/// `tds` unchanged.
template <class Tds>
void sort_cells_spatially(Tds& tds, const std::array<double, 3>& lo, const std::array<double, 3>& len) {
  using Cell_handle = typename Tds::Cell_handle;
  using Cell_range = typename Tds::Cell_range;
  const std::size_t n = tds.number_of_cells();
  constexpr int index_bits = 34; // the key's 30 bits above the cell's index
  if (n < 2 || n >= (std::size_t(1) << index_bits)) return;
  // Allocations first.
  std::vector<Cell_handle> old;
  old.reserve(n);
  std::vector<std::uint64_t> keyed(n), spare(n);
  std::vector<std::size_t> count(1025);
  // The copies' cells, made blank first (Compact_container::reserve() is not safe to fail).
  Cell_range fresh;
  for (std::size_t j = 0; j < n; ++j) fresh.emplace();
  std::size_t i = 0;
  for (auto c = tds.cells().begin(); c != tds.cells().end(); ++c, ++i) {
    old.push_back(c);
    keyed[i] = (std::uint64_t(morton_key(Cell_handle(c), lo, len)) << index_bits) | i;
  }
  // Least significant digit first, ten bits at a time (stable, so the result is in key order).
  for (int shift = index_bits; shift < 64; shift += 10) {
    std::fill(count.begin(), count.end(), std::size_t(0));
    for (const std::uint64_t k : keyed) ++count[((k >> shift) & 1023u) + 1];
    for (std::size_t d = 1; d < count.size(); ++d) count[d] += count[d - 1];
    for (const std::uint64_t k : keyed) spare[count[(k >> shift) & 1023u]++] = k;
    keyed.swap(spare);
  }
  const std::uint64_t index_mask = (std::uint64_t(1) << index_bits) - 1;
  // A fresh container hands out its slots in the order it iterates them.
  std::size_t copied = 0;
  try {
    for (auto copy = fresh.begin(); copied < n; ++copied, ++copy) {
      const Cell_handle c = old[std::size_t(keyed[copied] & index_mask)];
      *copy = *c;
      c->set_neighbor(0, copy); // the forward address (the copy holds the old neighbour 0)
    }
  } catch (...) {
    auto copy = fresh.begin();
    for (std::size_t j = 0; j < copied; ++j, ++copy)
      old[std::size_t(keyed[j] & index_mask)]->set_neighbor(0, copy->neighbor(0));
    throw;
  }
  for (auto c = fresh.begin(); c != fresh.end(); ++c)
    for (int j = 0; j < 4; ++j) c->set_neighbor(j, c->neighbor(j)->neighbor(0));
  for (auto v = tds.vertices_begin(); v != tds.vertices_end(); ++v) v->set_cell(v->cell()->neighbor(0));
  tds.cells().swap(fresh); // `fresh` frees the old cells
}

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_CELL_LAYOUT_H
