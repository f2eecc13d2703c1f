// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// Query members of Periodic_3_Delaunay_triangulation_3: canonicalize_point, locate,
// nearest_vertex, the copies' links and the exact validity test. Included by the public header.
#ifndef P3DT_INTERNAL_PERIODIC_3_DELAUNAY_TRIANGULATION_3_QUERIES_H
#define P3DT_INTERNAL_PERIODIC_3_DELAUNAY_TRIANGULATION_3_QUERIES_H

#include <algorithm>
#include <iostream>
#include <tuple>

namespace p3dt {

// ---- Input --------------------------------------------------------------------------------

// ---- Queries ------------------------------------------------------------------------------

template <class Gt, class Tds_>
typename Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Cell_handle
Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::locate(const Point& p, Offset& lo, Locate_type& lt,
                                                     int& li, int& lj, Cell_handle start) const {
  li = lj = -1;
  lo = Offset();
  const Point q = this->validated_point(p, std::size_t(-1)); // bad points throw, even when empty
  if (number_of_vertices() == 0) {
    lt = EMPTY;
    return Cell_handle();
  }
  int from = 0;
  if (start == Cell_handle()) start = grid_start(q, from);
  if (start == Cell_handle()) start = tds_.cells_begin();
  lo = lift_near(q, 0, start, from);
  return walk(q, lo, start, lt, li, lj);
}

template <class Gt, class Tds_>
typename Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Vertex_handle
Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::nearest_vertex(const Point& p, Cell_handle start) const {
  this->validated_point(p, std::size_t(-1)); // bad points throw, even when empty
  if (number_of_vertices() == 0) return Vertex_handle();
  const auto& pred = gt_.lifted_predicates();
  Offset kq;
  Locate_type lt;
  int li, lj;
  const Point q = this->validated_point(p, std::size_t(-1));
  const Cell_handle c = locate(q, kq, lt, li, lj, start);
  Vertex_handle best = c->vertex(0);
  Offset kb = get_offset(c, 0);
  for (int i = 1; i < 4; ++i)
    if (pred.compare_distance(q, kq, c->vertex(i)->point(), get_offset(c, i), best->point(), kb) ==
        CGAL::SMALLER) {
      best = c->vertex(i);
      kb = get_offset(c, i);
    }
  // Greedy descent on the Delaunay graph of the universal cover: a vertex with no nearer
  // neighbour is the nearest vertex.
  std::vector<Cell_handle> star;
  for (bool improved = true; improved;) {
    improved = false;
    star.assign(1, best->cell());
    Vertex_handle next = best;
    Offset knext = kb;
    for (std::size_t s = 0; s < star.size(); ++s) {
      const Cell_handle cc = star[s];
      const int jb = cc->index(best);
      const Offset shift = kb - get_offset(cc, jb); // this cell's frame -> best's frame
      for (int i = 0; i < 4; ++i) {
        if (i == jb) continue;
        const Offset ku = get_offset(cc, i) + shift;
        if (pred.compare_distance(q, kq, cc->vertex(i)->point(), ku, next->point(), knext) ==
            CGAL::SMALLER) {
          next = cc->vertex(i);
          knext = ku;
        }
        const Cell_handle nb = cc->neighbor(i); // facets opposite i != jb contain best
        if (std::find(star.begin(), star.end(), nb) == star.end()) star.push_back(nb);
      }
    }
    if (next != best) {
      best = next;
      kb = knext;
      improved = true;
    }
  }
  return original(best);
}

// ---- Copies and validity ------------------------------------------------------------------

template <class Gt, class Tds_>
bool Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::is_valid(bool verbose) const {
  return internal::is_valid_triangulation(core(), verbose);
}

} // namespace p3dt

#endif // P3DT_INTERNAL_PERIODIC_3_DELAUNAY_TRIANGULATION_3_QUERIES_H
