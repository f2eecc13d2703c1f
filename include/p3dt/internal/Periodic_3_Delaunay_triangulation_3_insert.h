// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// Insertion members of Periodic_3_Delaunay_triangulation_3: one point (in 1 sheet, or its copies
// in the covering), the first point's lattice, and range insertion with its scaffold. The
// Bowyer–Watson step itself is internal::Star_builder. Included by the public header.
#ifndef P3DT_INTERNAL_PERIODIC_3_DELAUNAY_TRIANGULATION_3_INSERT_H
#define P3DT_INTERNAL_PERIODIC_3_DELAUNAY_TRIANGULATION_3_INSERT_H

#include <p3dt/internal/Scaffold_lattice.h>

#include <algorithm>
#include <vector>

namespace p3dt {

// ---- Insertion ----------------------------------------------------------------------------

// Inserting a point of the domain (already validated):
//  1. empty triangulation: build the first point's lattice in the covering;
//  2. in the covering: insert the 27 copies one by one (each: locate, conflict region, star),
//     then let the covering policy switch to 1 sheet when no long edge is left, or when the
//     projection is a simplicial complex (tested each time the point count grows by 1/8);
//  3. in 1 sheet: locate, conflict region (verified when the 1-sheet guarantee does not hold:
//     an insertion that would break the simplicial complex goes back to the covering), star.
template <class Gt, class Tds_>
typename Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Vertex_handle
Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::insert_validated(const Point& q, Cell_handle hint) {
  const size_type n = number_of_vertices();
  const std::size_t most = hint == Cell_handle() ? Grid::most_per_bucket_unhinted : Grid::most_per_bucket_hinted;
  grid_.reserve_for(n + 1, most, tds_.vertices_begin(), tds_.vertices_end()); // may allocate: first
  const Vertex_handle v = insert_located(q, hint);
  if (number_of_vertices() != n) grid_.note(q, v);
  return v;
}

template <class Gt, class Tds_>
typename Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Vertex_handle
Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::insert_located(const Point& q, Cell_handle hint) {
  if (number_of_vertices() == 0) return insert_first(q);
  int from = 0; // the start cell's vertex that the query's lift is taken near
  if (hint == Cell_handle()) hint = grid_start(q, from);
  if (!is_1_cover()) return insert_in_covering(q, hint);

  Cell_handle start = start_cell(hint);
  Offset kq = lift_near(q, 0, start, from);
  Locate_type lt;
  int li, lj;
  const Cell_handle c = walk(q, kq, start, lt, li, lj);
  if (lt == VERTEX) return c->vertex(li);
  if (!builder_.find_conflicts(core(), c, q, kq, covering_.verifies_insertions())) {
    covering_.convert_to_covering(core());
    try {
      return insert_in_covering(q, Cell_handle());
    } catch (...) {
      // q is not in: back to the 1 sheet the triangulation came from (its projection is the
      // same simplicial complex). Should that run out of memory too, the same triangulation
      // stays, stored in the covering.
      try {
        covering_.try_convert_to_1_sheet(core());
      } catch (const std::bad_alloc&) {
      }
      throw;
    }
  }
  const Vertex_handle v = builder_.fill_hole(core(), q, 0, Vertex_handle(), false);
  covering_.after_insertion(core());
  last_copies_[0] = v;
  return v;
}

template <class Gt, class Tds_>
typename Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Vertex_handle
Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::insert_first(const Point& q) {
  const internal::Sheets h = number_of_sheets();
  const int n = covering_.copies();
  try {
    return build_first_lattice(q, h, n);
  } catch (...) { // back to the empty triangulation (init_tds() resets the covering too)
    tds_.clear();
    init_tds();
    throw;
  }
}

// The cut of a lattice box depends only on the perturbation order of its corners and on the
// orientations of corner quadruples, the same for every point and every positive edge lengths
// (cube or cuboid): computed once, with exact predicates, then reused.
template <class Gt, class Tds_>
const std::vector<std::array<int, 4>>& Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::lattice_cube_cut() {
  static const std::vector<std::array<int, 4>> cube =
      internal::perturbed_cube_triangulation(typename Gt::Lifted_predicates(), Point(0, 0, 0));
  return cube;
}

// The cells of a lattice's triangulation, periodic with h: vertex[copy_index(ζ, h)] stands at
// lattice point ζ ∈ [0, h), every lattice box is cut like the reference cube, and a box corner g
// splits into the vertex at ζ = g mod h and the cell offset ⌊g / h⌋. The first point's copies in
// the covering (h = the sheets) and the scaffold (h = its points per axis) are such lattices.
template <class Gt, class Tds_>
void Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::build_lattice_cells(const std::vector<Vertex_handle>& vertex,
                                                                         const internal::Sheets& h) {
  const std::vector<std::array<int, 4>>& cube = lattice_cube_cut();
  tds_.set_dimension(3);
  std::vector<Cell_handle> cells;
  cells.reserve(vertex.size() * cube.size());
  for (int b = 0; b < internal::number_of_copies(h); ++b) {
    const Offset base = internal::copy_shift(b, h);
    for (const auto& tet : cube) {
      std::array<Vertex_handle, 4> v;
      std::array<Offset, 4> o;
      for (int i = 0; i < 4; ++i) {
        Offset zeta;
        internal::split(base + internal::cube_corner(tet[std::size_t(i)]), h, zeta, o[std::size_t(i)]);
        v[std::size_t(i)] = vertex[std::size_t(internal::copy_index(zeta, h))];
      }
      const Cell_handle c = tds_.create_cell(v[0], v[1], v[2], v[3]);
      c->set_offsets(o);
      cells.push_back(c);
    }
  }
  internal::glue_cells_along_facets(cells);
  internal::set_vertex_cells(cells);
}

template <class Gt, class Tds_>
typename Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Vertex_handle
Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::build_first_lattice(const Point& q, const internal::Sheets& h, int n) {
  std::vector<Vertex_handle> copies_of_q(static_cast<std::size_t>(n));
  for (int t = 0; t < n; ++t) {
    copies_of_q[std::size_t(t)] = tds_.create_vertex();
    copies_of_q[std::size_t(t)]->set_point(q);
    copies_of_q[std::size_t(t)]->set_copy_index(t);
    if (t != 0) copies_of_q[std::size_t(t)]->set_original_link(copies_of_q[0]);
  }
  build_lattice_cells(copies_of_q, h); // the lattice cubes of the covering
  covering_.recount_long_edges(core());
  last_copies_ = copies_of_q;
  return copies_of_q[0];
}

// The copies go in one after the other, journalled: if any step throws, the copies already
// in are taken out again and the covering is as it was.
template <class Gt, class Tds_>
typename Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Vertex_handle
Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::insert_in_covering(const Point& q, Cell_handle hint) {
  // Copy 0 first: it tells whether q is already there.
  if (last_copies_.size() != std::size_t(covering_.copies()))
    last_copies_.assign(std::size_t(covering_.copies()), Vertex_handle());
  Cell_handle start = start_cell(hint);
  Offset kq = lift_near(q, 0, start, 0);
  Locate_type lt;
  int li, lj;
  const Cell_handle c = walk(q, kq, start, lt, li, lj);
  if (lt == VERTEX) return original(c->vertex(li));
  try {
    insert_copies(q, c, kq, Vertex_handle());
  } catch (...) {
    builder_.undo(core());
    throw;
  }
  builder_.commit(core());
  last_copies_.swap(builder_.new_copies());
  const Vertex_handle v0 = last_copies_[0];
  covering_.after_insertion_in_covering(core());
  return v0;
}

// Inserts the copies of q, which is not a vertex, under the builder's journal (the caller commits or
// undoes), into builder_.new_copies(); copy 0 is in the cell c, at lift kq, and is the vertex object
// `reuse` if one is given (a motion). The later copies start their walks from the last
// point's copies, or from copy 0.
template <class Gt, class Tds_>
void Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::insert_copies(const Point& q, Cell_handle c,
                                                                 const Offset& kq, Vertex_handle reuse) {
  std::vector<Vertex_handle>& copies = builder_.new_copies();
  if (last_copies_.size() != std::size_t(covering_.copies()))
    last_copies_.assign(std::size_t(covering_.copies()), Vertex_handle());
  copies.assign(last_copies_.begin(), last_copies_.end()); // allocates once per covering size
  builder_.find_conflicts(core(), c, q, kq, false);
  copies[0] = builder_.fill_hole(core(), q, 0, Vertex_handle(), true, reuse);
  for (int copy = 1; copy < covering_.copies(); ++copy) {
    const Vertex_handle near = last_copies_[std::size_t(copy)];
    const Vertex_handle ref = near != Vertex_handle() ? near : copies[0];
    Cell_handle start = ref->cell();
    // Start next to the reference copy, in its lattice cell shifted to this copy.
    Offset k = lift_near(q, copy, start, start->index(ref));
    Locate_type lt;
    int li, lj;
    const Cell_handle cc = walk(q, k, start, lt, li, lj);
    builder_.find_conflicts(core(), cc, q, k, false);
    copies[std::size_t(copy)] = builder_.fill_hole(core(), q, copy, copies[0], true);
  }
}

} // namespace p3dt

#endif // P3DT_INTERNAL_PERIODIC_3_DELAUNAY_TRIANGULATION_3_INSERT_H
