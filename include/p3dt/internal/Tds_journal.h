// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// What a sequence of star replacements changed in the data structure, until it is committed
// or undone: the insertion of a point's copies in the covering, the removal of a point (its one
// vertex in 1 sheet, its copies in the covering), and a motion (a removal, then an insertion
// with the same vertex object). Nothing is deleted while the journal is open: the cells a
// replacement took out are kept, detached, with their old vertices and neighbours, and so are
// the removed vertices, so that an undo puts everything back without allocating. The
// triangulation plays it back (undo) or deletes what was taken out (commit); see
// doc/implementation.md, section 4.5.
//
// While a journal is open the data structure holds detached cells and vertices: nothing may
// iterate over all cells or vertices (no conversion, no count) until commit or undo.
#ifndef P3DT_INTERNAL_TDS_JOURNAL_H
#define P3DT_INTERNAL_TDS_JOURNAL_H

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace p3dt {
namespace internal {

/// Makes room for k more elements in v (doubling), so that the next k push_back cannot throw.
template <class V>
void reserve_room(V& v, std::size_t k) {
  if (v.capacity() < v.size() + k) v.reserve(std::max(2 * v.capacity(), v.size() + k));
}

template <class Vertex_handle, class Cell_handle>
struct Tds_journal {
  struct Relink {
    Cell_handle cell;
    int index;
    Cell_handle old; // cell->neighbor(index) before
  };
  std::vector<Vertex_handle> created_vertices; // deleted by an undo
  std::vector<Vertex_handle> removed_vertices; // detached; deleted by a commit
  std::vector<Cell_handle> created;            // deleted by an undo
  std::vector<Cell_handle> replaced;           // detached; deleted by a commit
  std::vector<Relink> relinked;
  std::vector<std::pair<Vertex_handle, Cell_handle>> vertex_cells; // old vertex->cell()

  /// Room for one more replacement, so that recording it cannot throw: `cells` new cells glued
  /// across `facets` outside facets, `vertices` vertices whose cell() changes, `taken_out`
  /// cells replaced, and one vertex created or removed.
  void reserve_more(std::size_t cells, std::size_t facets, std::size_t vertices, std::size_t taken_out) {
    reserve_room(created_vertices, 1);
    reserve_room(removed_vertices, 1);
    reserve_room(created, cells);
    reserve_room(replaced, taken_out);
    reserve_room(relinked, facets);
    reserve_room(vertex_cells, vertices);
  }
  void clear() noexcept {
    created_vertices.clear();
    removed_vertices.clear();
    created.clear();
    replaced.clear();
    relinked.clear();
    vertex_cells.clear();
  }
};

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_TDS_JOURNAL_H
