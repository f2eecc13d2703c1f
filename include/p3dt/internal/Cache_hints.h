// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// Prefetch hints for the walks over cells. A walk, a conflict search or a pass over all cells
// waits on the load of each neighbour it reaches (a cell is 72 bytes: two cache lines); asking
// for the neighbours as soon as a cell is reached overlaps those waits with the predicates.
#ifndef P3DT_INTERNAL_CACHE_HINTS_H
#define P3DT_INTERNAL_CACHE_HINTS_H

namespace p3dt {
namespace internal {

/// Asks for both cache lines of c.
template <class Cell_handle>
inline void prefetch_cell(Cell_handle c) {
#if defined(__GNUC__)
  const char* p = reinterpret_cast<const char*>(&*c);
  __builtin_prefetch(p);
  __builtin_prefetch(p + sizeof(*c) - 1);
#else
  (void)c;
#endif
}

/// Asks for both cache lines of each neighbour of c. Only a hint: no effect on the results.
template <class Cell_handle>
inline void prefetch_neighbours(Cell_handle c) {
  for (int i = 0; i < 4; ++i) prefetch_cell(c->neighbor(i));
}

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_CACHE_HINTS_H
