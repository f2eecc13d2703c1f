// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// The exact validity test of a stored triangulation (is_valid()): the data structure, the
// vertices and their copies, every cell positively oriented at its lifts, the offsets of two
// neighbours consistent on their facet, every facet locally (perturbed) Delaunay, the covering
// policy's long-edge bookkeeping, and in 1 sheet the simplicial-complex property. Every
// decision is an exact predicate; it changes nothing but the cells' scratch marks that the
// simplicial-complex test sets and clears.
#ifndef P3DT_INTERNAL_VALIDITY_TEST_H
#define P3DT_INTERNAL_VALIDITY_TEST_H

#include <p3dt/internal/Covering_space.h>
#include <p3dt/internal/Offset_arithmetic.h>

#include <CGAL/assertions.h>

#include <array>
#include <cstddef>
#include <iostream>
#include <vector>

namespace p3dt {
namespace internal {

// The reason for the first failure, or null.
template <class Core>
const char* invalid_vertices(const Core& t) {
  const auto& tds = t.tds();
  std::vector<std::size_t> per_copy(t.copies(), 0);
  for (auto v = tds.vertices_begin(); v != tds.vertices_end(); ++v) {
    for (int a = 0; a < 3; ++a)
      if (!(v->point()[a] >= t.domain().min_coord(a) && v->point()[a] < t.domain().max_coord(a)))
        return "a vertex lies outside the half-open domain";
    if (std::size_t(v->copy_index()) >= t.copies()) return "a copy index exceeds the sheets";
    ++per_copy[std::size_t(v->copy_index())];
    const auto o = t.original(v);
    if (o->copy_index() != 0 || !(o->point() == v->point())) return "a copy is not linked to its original";
  }
  for (std::size_t n : per_copy)
    if (n != per_copy[0]) return "the points do not all have the same number of copies";
  return nullptr;
}

template <class Core>
const char* invalid_cell(const Core& t, typename Core::Cell_handle c) {
  const auto& pred = t.predicates();
  const Sheets& h = t.covering().sheets();
  const std::array<Offset, 4> k = t.lifts(c);
  const Offset m = min_offset(min_offset(c->offset(0), c->offset(1)), min_offset(c->offset(2), c->offset(3)));
  if (!m.is_null()) return "cell offsets are not normalised";
  if (!t.is_positively_oriented(c)) return "a cell is not positively oriented";
  for (int i = 0; i < 4; ++i) {
    const auto n = c->neighbor(i);
    const int mi = n->index(c);
    const Offset shift = t.frame_shift(c, i, n);
    for (int j = 1; j < 4; ++j) {
      const int iu = (i + j) & 3;
      if (scale(n->offset(n->index(c->vertex(iu))) - c->offset(iu), h) != shift)
        return "the offsets of two neighbours disagree on their common facet";
    }
    const Offset km = t.get_offset(n, mi) - shift;
    if (pred.side_of_oriented_sphere_perturbed(c->vertex(0)->point(), k[0], c->vertex(1)->point(), k[1],
                                               c->vertex(2)->point(), k[2], c->vertex(3)->point(), k[3],
                                               n->vertex(mi)->point(), km) != CGAL::ON_NEGATIVE_SIDE)
      return "a facet is not locally Delaunay";
  }
  return nullptr;
}

template <class Core>
const char* invalid_triangulation(const Core& t, bool verbose) {
  const auto& tds = t.tds();
  if (tds.number_of_vertices() == 0) return tds.number_of_cells() == 0 ? nullptr : "cells without vertices";
  if (tds.dimension() != 3) return "vertices but no 3-dimensional data structure";
  try {
    if (!tds.is_valid(verbose)) return "the data structure is invalid";
  } catch (const CGAL::Failure_exception&) { // CGAL's checks assert in debug builds
    return "the data structure is invalid";
  }
  if (const char* why = invalid_vertices(t)) return why;
  const auto& covering = t.covering();
  std::size_t long_edges = 0;
  for (auto c = tds.cells_begin(); c != tds.cells_end(); ++c) {
    if (const char* why = invalid_cell(t, c)) return why;
    if (covering.mode() != Covering_mode::one_sheet_guaranteed) {
      const unsigned ml = covering.long_edge_mask(t, c);
      if (ml != c->long_edge_mask()) return "a cell's long edges are stale";
      long_edges += std::size_t(popcount6(ml));
    }
  }
  if (long_edges != covering.long_edge_incidences()) return "the long-edge total is stale";
  if (covering.is_1_cover() && !covering.projection_is_simplicial_complex(t))
    return "the 1-sheeted triangulation is not a simplicial complex";
  return nullptr;
}

/// Whether the stored triangulation of `t` (a Triangulation_core) is valid; with `verbose`, the
/// reason of a failure goes to std::cerr.
template <class Core>
bool is_valid_triangulation(const Core& t, bool verbose) {
  const char* why = invalid_triangulation(t, verbose);
  if (why != nullptr && verbose) std::cerr << "p3dt::is_valid: " << why << '\n';
  return why == nullptr;
}

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_VALIDITY_TEST_H
