// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// Prefetch hints for the walks over cells. A walk, a conflict search or a pass over all cells
// waits on the load of each neighbour it reaches (a cell is 72 bytes: two cache lines); asking
// for the neighbours as soon as a cell is reached overlaps those waits with the predicates.
// The conflict search asks for the neighbours' vertices too, one step later.
#ifndef P3DT_INTERNAL_CACHE_HINTS_H
#define P3DT_INTERNAL_CACHE_HINTS_H

namespace p3dt {
namespace internal {

/// Asks for the lines of the first and the last byte of the cell or vertex h: all of its
/// lines when it has at most 72 bytes and is 8-byte aligned (a cell; a vertex has 48, more
/// with user data), which then spans two lines at most.
template <class Handle>
inline void prefetch_object(Handle h) {
#if defined(__GNUC__)
  const char* p = reinterpret_cast<const char*>(&*h);
  __builtin_prefetch(p);
  __builtin_prefetch(p + sizeof(*h) - 1);
#else
  (void)h;
#endif
}

/// Asks for both cache lines of each neighbour of c. Only a hint: no effect on the results.
template <class Cell_handle>
inline void prefetch_neighbours(Cell_handle c) {
  for (int i = 0; i < 4; ++i) prefetch_object(c->neighbor(i));
}

/// Asks for the vertices of c's neighbours (points, and the fields that the star reads
/// later), once those cells are in the cache (or on their way: reading a neighbour's vertex
/// waits for the neighbour). The conflict search calls it for the cell after the one it
/// tests, whose neighbours were asked for when it was queued: the in-sphere tests then find
/// the neighbours' opposite vertices there instead of waiting for each in turn.
template <class Cell_handle>
inline void prefetch_neighbours_vertices(Cell_handle c) {
  for (int i = 0; i < 4; ++i) {
    const Cell_handle n = c->neighbor(i);
    for (int j = 0; j < 4; ++j) prefetch_object(n->vertex(j));
  }
}

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_CACHE_HINTS_H
