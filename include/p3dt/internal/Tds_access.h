// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// Lookups on the cells of a 3D triangulation data structure that the hot loops make often:
// the index of a neighbour or of a vertex in a cell, and the star of a vertex (its incident
// cells). CGAL's Cell::index() searches with a branch per slot, whose outcome is a coin toss:
// here the comparisons choose by conditional moves instead (and lowest_bit() serves loops over
// a mask of facets). CGAL's incident_cells() makes three allocations per call (a
// std::stack, a scratch vector, the output); append_star() makes none once its output vector
// has grown.
#ifndef P3DT_INTERNAL_TDS_ACCESS_H
#define P3DT_INTERNAL_TDS_ACCESS_H

#include <algorithm>
#include <cstddef>
#include <vector>

namespace p3dt {
namespace internal {

/// The cells a walk or a conflict search may enter: all of them, except for a parallel worker,
/// which may enter only its own (internal/Parallel_insertion.h).
struct Admit_all {
  template <class Cell_handle>
  constexpr bool operator()(const Cell_handle&) const {
    return true;
  }
};

/// The index of the lowest set bit of a nonzero x.
inline int lowest_bit(unsigned x) {
#if defined(__GNUC__)
  return __builtin_ctz(x);
#else
  int i = 0;
  while (!(x & 1u)) {
    x >>= 1;
    ++i;
  }
  return i;
#endif
}

// Both answer as CGAL's index(): the first slot that matches (3 where none does, which CGAL
// asserts against), also where a projection that is not a simplicial complex links two cells
// twice.

/// The index of c among the neighbours of n (n must be a neighbour of c), without branches.
template <class Cell_handle>
inline int mirror_index(Cell_handle n, Cell_handle c) {
  int k = n->neighbor(2) == c ? 2 : 3;
  k = n->neighbor(1) == c ? 1 : k;
  return n->neighbor(0) == c ? 0 : k;
}

/// The index of the vertex v in the cell c (v must be one of its vertices), without branches.
template <class Cell_handle, class Vertex_handle>
inline int vertex_index(Cell_handle c, Vertex_handle v) {
  int k = c->vertex(2) == v ? 2 : 3;
  k = c->vertex(1) == v ? 1 : k;
  return c->vertex(0) == v ? 0 : k;
}

/// Appends the cells incident to v (dimension 3) to `out`, each once, breadth first from
/// v->cell(), using `out` as the queue. Marks the cells found in their tds_data() (as CGAL's
/// incident_cells() does: not for concurrent use) and clears them before it returns, also when
/// a push_back throws.
template <class Vertex_handle, class Cell_handle>
void append_star(Vertex_handle v, std::vector<Cell_handle>& out) {
  const std::size_t first = out.size();
  auto unmark = [&]() noexcept {
    for (std::size_t a = first; a < out.size(); ++a) out[a]->tds_data().clear();
  };
  try {
    out.push_back(v->cell());
    out.back()->tds_data().mark_in_conflict();
    for (std::size_t head = first; head < out.size(); ++head) {
      const Cell_handle c = out[head];
      for (int i = 0; i < 4; ++i) {
        if (c->vertex(i) == v) continue;
        const Cell_handle n = c->neighbor(i);
        if (!n->tds_data().is_clear()) continue;
        out.push_back(n); // marked only once it is listed, so that unmark() finds it
        n->tds_data().mark_in_conflict();
      }
    }
  } catch (...) {
    unmark();
    throw;
  }
  unmark();
}

/// The cells incident to v, as append_star() (star cleared first), but marking nothing in the
/// data structure, so that concurrent queries on an unchanging triangulation are safe. A star
/// has a few dozen cells: the linear search for those already found is cheap.
template <class Vertex_handle, class Cell_handle>
void star_cells(Vertex_handle v, std::vector<Cell_handle>& star) {
  star.assign(1, v->cell());
  for (std::size_t k = 0; k < star.size(); ++k) {
    const Cell_handle c = star[k];
    for (int i = 0; i < 4; ++i) {
      if (c->vertex(i) == v) continue;
      const Cell_handle n = c->neighbor(i);
      if (std::find(star.begin(), star.end(), n) == star.end()) star.push_back(n);
    }
  }
}

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_TDS_ACCESS_H
