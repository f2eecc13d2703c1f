// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// Sets the neighbour relations of a set of cells from their vertices alone. In a simplicial
// complex a facet is determined by its three vertices, so sorting the facets by their vertex
// triple pairs them up. Used wherever cells are built wholesale: the first point's lattice,
// the switches between the covering and the 1-sheeted torus, and stream input.
#ifndef P3DT_INTERNAL_TDS_GLUING_H
#define P3DT_INTERNAL_TDS_GLUING_H

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <vector>

namespace p3dt {
namespace internal {

/// Glues `cells` along their common facets. Throws std::runtime_error when a vertex triple
/// does not bound exactly two of the cells (the cells do not form a closed simplicial complex).
template <class Cell_handle>
void glue_cells_along_facets(const std::vector<Cell_handle>& cells) {
  struct Facet_key {
    std::array<std::uintptr_t, 3> v;
    std::uint32_t cell;
    std::uint8_t index;
  };
  std::vector<Facet_key> keys;
  keys.reserve(4 * cells.size());
  for (std::size_t c = 0; c < cells.size(); ++c)
    for (int i = 0; i < 4; ++i) {
      Facet_key k;
      for (int j = 1; j < 4; ++j)
        k.v[j - 1] = reinterpret_cast<std::uintptr_t>(&*cells[c]->vertex((i + j) & 3));
      std::sort(k.v.begin(), k.v.end());
      if (k.v[0] == k.v[1] || k.v[1] == k.v[2])
        throw std::runtime_error("p3dt: a cell uses the same vertex twice");
      k.cell = std::uint32_t(c);
      k.index = std::uint8_t(i);
      keys.push_back(k);
    }
  std::sort(keys.begin(), keys.end(),
            [](const Facet_key& a, const Facet_key& b) { return a.v < b.v; });
  for (std::size_t f = 0; f < keys.size(); f += 2) {
    if (f + 1 >= keys.size() || keys[f].v != keys[f + 1].v ||
        (f + 2 < keys.size() && keys[f + 2].v == keys[f].v))
      throw std::runtime_error("p3dt: the cells do not glue into a closed simplicial complex");
    const Cell_handle a = cells[keys[f].cell], b = cells[keys[f + 1].cell];
    if (a == b) throw std::runtime_error("p3dt: a cell is its own neighbour");
    a->set_neighbor(keys[f].index, b);
    b->set_neighbor(keys[f + 1].index, a);
  }
}

/// Points every vertex of `cells` to one of its cells.
template <class Cell_handle>
void set_vertex_cells(const std::vector<Cell_handle>& cells) {
  for (const Cell_handle& c : cells)
    for (int i = 0; i < 4; ++i) c->vertex(i)->set_cell(c);
}

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_TDS_GLUING_H
