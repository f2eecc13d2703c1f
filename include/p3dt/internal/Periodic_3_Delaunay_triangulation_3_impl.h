// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// Long members of Periodic_3_Delaunay_triangulation_3: input checking, insertion (the walk,
// the conflict region, the star), queries and validation. Included by the public header.
#ifndef P3DT_INTERNAL_PERIODIC_3_DELAUNAY_TRIANGULATION_3_IMPL_H
#define P3DT_INTERNAL_PERIODIC_3_DELAUNAY_TRIANGULATION_3_IMPL_H

#include <algorithm>
#include <iostream>
#include <numeric>
#include <tuple>

namespace p3dt {

namespace internal {
template <class T, class Point>
struct Is_point_info_pair : std::false_type {};
template <class Point, class Info>
struct Is_point_info_pair<std::pair<Point, Info>, Point> : std::true_type {};
// The info of a (point, info) range goes to the vertex's info(); a Vertex_slot goes to a table
// of vertex handles instead (so the bulk update's rebuild learns which point made which vertex).
template <class Vertex_handle>
struct Vertex_slot {
  std::vector<Vertex_handle>* table;
  std::size_t index;
};
template <class Vertex_handle, class Info>
void assign_info(Vertex_handle v, const Info& x) {
  v->info() = x;
}
template <class Vertex_handle>
void assign_info(Vertex_handle v, const Vertex_slot<Vertex_handle>& x) {
  (*x.table)[x.index] = v;
}
} // namespace internal

// ---- Input --------------------------------------------------------------------------------

template <class Gt, class Tds_>
typename Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Point
Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::checked_point(const Point& p,
                                                            std::size_t index_in_range) const {
  auto complain = [&](const char* what) {
    std::ostringstream s;
    s.precision(17);
    s << "p3dt: ";
    if (index_in_range != std::size_t(-1)) s << "point #" << index_in_range << ' ';
    else s << "point ";
    s << '(' << p.x() << ", " << p.y() << ", " << p.z() << ") " << what << " [" << domain().min()
      << "] .. [" << domain().max() << "] (upper faces identified with lower ones)";
    throw std::invalid_argument(s.str());
  };
  std::array<FT, 3> x = {p.x(), p.y(), p.z()};
  for (int a = 0; a < 3; ++a) // first, so that (DBL_MAX, 0, inf) is named for its infinity
    if (!CGAL::is_finite(CGAL::to_double(x[a]))) complain("has a NaN or infinite coordinate; the domain is");
  bool moved = false;
  for (int a = 0; a < 3; ++a) {
    const FT lo = domain().min_coord(a), hi = domain().max_coord(a);
    if (x[a] < lo || x[a] > hi) complain("lies outside the periodic domain");
    if (x[a] == hi) {
      x[a] = lo; // the same point of the torus, exactly
      moved = true;
    }
  }
  return moved ? Point(x[0], x[1], x[2]) : p;
}

template <class Gt, class Tds_>
typename Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Point
Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::canonicalize_point(const Point& p) const {
  std::array<FT, 3> x = {p.x(), p.y(), p.z()};
  for (int a = 0; a < 3; ++a) {
    if (!CGAL::is_finite(CGAL::to_double(x[a])))
      return checked_point(p, std::size_t(-1)); // throws with the standard message
    const FT lo = domain().min_coord(a), hi = domain().max_coord(a), c = hi - lo;
    if (x[a] >= lo && x[a] < hi) continue;
    if (x[a] == hi) {
      x[a] = lo;
      continue;
    }
    x[a] -= c * FT(std::floor(CGAL::to_double((x[a] - lo) / c)));
    if (x[a] < lo || x[a] >= hi) x[a] = lo; // a rounding error away from a face
  }
  return Point(x[0], x[1], x[2]);
}

// ---- Insertion ----------------------------------------------------------------------------

template <class Gt, class Tds_>
template <class InputIterator, class Progress>
std::ptrdiff_t Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::insert_range(InputIterator first,
                                                                         InputIterator last,
                                                                         Progress& progress) {
  using Value = typename std::iterator_traits<InputIterator>::value_type;
  using K = typename Gt::Kernel;
  constexpr bool with_info = internal::Is_point_info_pair<Value, Point>::value;
  const size_type n0 = number_of_vertices();
  // Copy and check everything before the first change.
  std::vector<Point> points;
  std::vector<std::size_t> order;
  using Infos = std::vector<typename std::conditional_t<with_info, Value, std::pair<Point, int>>::second_type>;
  Infos infos;
  if constexpr (std::is_base_of<std::forward_iterator_tag,
                                typename std::iterator_traits<InputIterator>::iterator_category>::value) {
    const std::size_t count = std::size_t(std::distance(first, last));
    points.reserve(count);
    if constexpr (with_info) infos.reserve(count);
  }
  for (std::size_t i = 0; first != last; ++first, ++i) {
    if constexpr (with_info) {
      points.push_back(checked_point(first->first, i));
      infos.push_back(first->second);
    } else {
      points.push_back(checked_point(*first, i));
    }
  }
  if constexpr (with_info) {
    order.resize(points.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    using Pmap = typename CGAL::Pointer_property_map<Point>::const_type;
    CGAL::spatial_sort(order.begin(), order.end(),
                       CGAL::Spatial_sort_traits_adapter_3<K, Pmap>(
                           CGAL::make_property_map(static_cast<const std::vector<Point>&>(points))));
  } else {
    CGAL::spatial_sort(points.begin(), points.end(), static_cast<const K&>(gt_));
  }
  // In insertion order, freed block by block once in (internal/Draining_sequence.h).
  internal::Draining_sequence<Point> sorted;
  internal::Draining_sequence<typename Infos::value_type> sorted_infos;
  const std::size_t count = points.size();
  if constexpr (with_info) {
    sorted.assign(points, count, [&order](std::size_t i) { return order[i]; });
    sorted_infos.assign(infos, count, [&order](std::size_t i) { return order[i]; });
    std::vector<std::size_t>().swap(order);
  } else {
    sorted.assign(points, count, [](std::size_t i) { return i; });
  }
  // Into the empty triangulation, a large range starts on the scaffold, in 1 sheet, instead of
  // in the covering (internal/Scaffold_lattice.h). Until the dummies are out, a failure clears
  // the triangulation: it is then as it was, empty. When the points in by then do not make a
  // simplicial complex without the dummies, they all stay and are tried again later (each time
  // the points in have grown by an eighth); if they cannot go even after the last point, the
  // triangulation of a large range lifts into the covering and they are removed there, or, for
  // a range of fewer than 64 points per dummy or when the lift would be large, the range starts
  // over the paper's way, in the covering.
  std::vector<Vertex_handle> dummies;
  bool on_scaffold = false;
  std::size_t scaffold_until = count;
  // Report about a thousand times, and at the end (not again while starting over).
  const std::size_t every = std::max<std::size_t>(1, (count + 1023) / 1024);
  std::size_t reported = 0;
  bool cancelled = false;
  Cell_handle hint;
  try {
    on_scaffold = n0 == 0 && count >= internal::scaffold_min_points; // also while it is built
    if (on_scaffold) on_scaffold = build_scaffold(dummies);
    if (on_scaffold) scaffold_until = std::min(count, internal::scaffold_points_per_dummy * dummies.size());
    const bool may_lift = scaffold_until < count; // a range of at least 64 points per dummy
    for (std::size_t n = 0; n < count; ++n) {
      if (n % every == 0 && n >= reported) {
        reported = n + 1;
        if (!progress(double(n) / double(count))) {
          cancelled = true;
          break;
        }
      }
      if (!on_scaffold) { // no start over from here on
        sorted.release_before(n);
        sorted_infos.release_before(n);
      }
      const Point& p = sorted[n];
      const size_type before = number_of_vertices();
      const Vertex_handle v = insert_checked(p, hint);
      if (on_scaffold && number_of_vertices() == before) { // p is a dummy's point: keep it
        const auto d = std::find(dummies.begin(), dummies.end(), v);
        if (d != dummies.end()) dummies.erase(d);
      }
      if constexpr (with_info) internal::assign_info(v, sorted_infos[n]);
      hint = v->cell();
      if (on_scaffold && n + 1 == scaffold_until) {
        hint = Cell_handle();
        if (remove_scaffold(dummies, n + 1 == count)) {
          on_scaffold = false;
        } else if (n + 1 < count) { // the dummies stay a while longer
          scaffold_until = std::min(count, n + 1 + (n + 1) / 8);
        } else if (may_lift && std::size_t(internal::number_of_copies(gt_.covering_sheets())) * tds_.number_of_cells() <=
                                   internal::scaffold_lift_max_cells) {
          remove(dummies.begin(), dummies.end()); // lifts into the covering
          covering_.scaffold_removed();
          on_scaffold = false;
        } else {
          clear();
          on_scaffold = false;
          n = std::size_t(-1); // start over (the loop's ++n makes it 0)
        }
      }
    }
    if (on_scaffold) { // cancelled on the scaffold: the dummies go, in 1 sheet or in the covering
      remove(dummies.begin(), dummies.end());
      covering_.scaffold_removed();
      on_scaffold = false;
    }
  } catch (...) {
    if (on_scaffold) clear(); // allocates nothing (the covering's tables keep their capacity)
    throw;
  }
  if (!is_1_cover() && number_of_vertices() != 0) {
    try {
      covering_.try_convert_to_1_sheet(*this);
    } catch (const std::bad_alloc&) { // an optimisation only: the covering stays valid
    }
  }
  if (!cancelled) progress(1.0);
  return std::ptrdiff_t(number_of_vertices()) - std::ptrdiff_t(n0);
}

// Inserting a point of the domain (already checked):
//  1. empty triangulation: build the first point's lattice in the covering;
//  2. in the covering: insert the 27 copies one by one (each: locate, conflict region, star),
//     then let the covering policy switch to 1 sheet when no long edge is left, or when the
//     projection is a simplicial complex (tested each time the point count grows by 1/8);
//  3. in 1 sheet: locate, conflict region (checked when the 1-sheet guarantee does not hold:
//     an insertion that would break the simplicial complex goes back to the covering), star.
template <class Gt, class Tds_>
typename Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Vertex_handle
Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::insert_checked(const Point& q, Cell_handle hint) {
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
  if (!find_conflicts(c, q, kq, covering_.checks_insertions())) {
    covering_.convert_to_covering(*this);
    try {
      return insert_in_covering(q, Cell_handle());
    } catch (...) {
      // q is not in: back to the 1 sheet the triangulation came from (its projection is the
      // same simplicial complex). Should that run out of memory too, the same triangulation
      // stays, stored in the covering.
      try {
        covering_.try_convert_to_1_sheet(*this);
      } catch (const std::bad_alloc&) {
      }
      throw;
    }
  }
  const Vertex_handle v = fill_hole(q, 0, Vertex_handle());
  covering_.after_insertion(*this);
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
  covering_.recount_long_edges(*this);
  last_copies_ = copies_of_q;
  return copies_of_q[0];
}

// The scaffold of a range insertion into the empty triangulation (internal/Scaffold_lattice.h):
// the 1-sheet Delaunay triangulation of the dummy lattice. Returns false, changing nothing, when
// the lattice would not be exact. If it throws, the caller clears the triangulation.
template <class Gt, class Tds_>
bool Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::build_scaffold(std::vector<Vertex_handle>& dummies) {
  std::array<FT, 3> lo, c;
  for (int a = 0; a < 3; ++a) {
    lo[std::size_t(a)] = domain().min_coord(a);
    c[std::size_t(a)] = domain().max_coord(a) - domain().min_coord(a);
  }
  std::array<std::vector<FT>, 3> x;
  if (!internal::scaffold_coordinates(lo, c, x)) return false;
  const internal::Sheets m = {int(x[0].size()), int(x[1].size()), int(x[2].size())};
  dummies.assign(std::size_t(internal::number_of_copies(m)), Vertex_handle());
  for (int k = 0; k < m[2]; ++k)
    for (int j = 0; j < m[1]; ++j)
      for (int i = 0; i < m[0]; ++i) {
        const Vertex_handle v = tds_.create_vertex();
        v->set_point(Point(x[0][std::size_t(i)], x[1][std::size_t(j)], x[2][std::size_t(k)]));
        dummies[std::size_t(internal::copy_index(Offset(i, j, k), m))] = v;
      }
  build_lattice_cells(dummies, m);
  covering_.adopt_1_sheet(*this);
  grid_.reserve_for(dummies.size(), Grid::most_per_bucket_hinted, tds_.vertices_begin(), tds_.vertices_end());
  forget_hints();
  return true;
}

// Takes the scaffold's dummies out, one atomic removal after the other, all or none. When a
// removal would leave 1 sheet (the points with the dummies left do not project to a simplicial
// complex), the dummies already out go back in, the last out first: each insertion restores
// the triangulation the matching removal started from (the perturbed Delaunay triangulation
// of a point set is unique), a simplicial complex, so it stays in 1 sheet, and the whole
// scaffold's guarantee holds again for the insertions that follow. (Leaving some dummies out
// would leave a checked triangulation with long edges, which a later insertion may have to
// lift into the covering, dummies and all.) The dummy that could not go is tried first next
// time. After the range's `last` point the dummies that went stay out: the caller removes the
// others in the covering or starts over. Returns whether the dummies are out.
template <class Gt, class Tds_>
bool Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::remove_scaffold(std::vector<Vertex_handle>& dummies, bool last) {
  const typename internal::Covering_space<Self>::Policy_state before = covering_.policy_state();
  std::vector<Point> out;
  out.reserve(dummies.size());
  while (!dummies.empty()) {
    const Point p = dummies.back()->point();
    if (!replace_original(dummies.back(), nullptr, false)) break; // the range's points stay
    out.push_back(p);
    dummies.pop_back();
  }
  if (dummies.empty()) {
    covering_.scaffold_removed();
    return true;
  }
  if (last) return false; // the caller lifts the rest into the covering, or starts over
  const Vertex_handle stuck = dummies.back();
  dummies.pop_back();
  for (; !out.empty(); out.pop_back()) dummies.push_back(insert_checked(out.back(), Cell_handle()));
  dummies.push_back(stuck);
  covering_.restore(before); // the cells are those it was counted on
  return false;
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
    undo(journal_);
    throw;
  }
  commit(journal_);
  last_copies_.swap(new_copies_);
  const Vertex_handle v0 = last_copies_[0];
  leave_covering_if_possible();
  return v0;
}

// Inserts the copies of q, which is not a vertex, under journal_ (the caller commits or
// undoes), into new_copies_; copy 0 is in the cell c, at lift kq, and is the vertex object
// `reuse` if one is given (a motion). The later copies start their walks from the last
// point's copies, or from copy 0.
template <class Gt, class Tds_>
void Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::insert_copies(const Point& q, Cell_handle c,
                                                                 const Offset& kq, Vertex_handle reuse) {
  std::vector<Vertex_handle>& copies = new_copies_;
  if (last_copies_.size() != std::size_t(covering_.copies()))
    last_copies_.assign(std::size_t(covering_.copies()), Vertex_handle());
  copies.assign(last_copies_.begin(), last_copies_.end()); // allocates once per covering size
  find_conflicts(c, q, kq, false);
  copies[0] = fill_hole(q, 0, Vertex_handle(), &journal_, reuse);
  for (int copy = 1; copy < covering_.copies(); ++copy) {
    const Vertex_handle near = last_copies_[std::size_t(copy)];
    const Vertex_handle ref = near != Vertex_handle() ? near : copies[0];
    Cell_handle start = ref->cell();
    // Start next to the reference copy, in its lattice cell shifted to this copy.
    Offset k = lift_near(q, copy, start, start->index(ref));
    Locate_type lt;
    int li, lj;
    const Cell_handle cc = walk(q, k, start, lt, li, lj);
    find_conflicts(cc, q, k, false);
    copies[std::size_t(copy)] = fill_hole(q, copy, copies[0], &journal_);
  }
}

// The switch to 1 sheet after an insertion in the covering: when no long edge is left (the
// paper's criterion), or when the projection is a simplicial complex (Theorem 2), tried each
// time the point count has grown by an eighth. The test reads the n·27 stored cells once and
// sorts the edges of the n canonical ones, a few microseconds per point, while a point costs
// 27 insertions in the covering: so testing that often is cheap (O(1) amortised per point)
// and a set that does not meet the edge criterion soon leaves the covering at most 12.5%
// later than it could. The switch is an optimisation: if memory runs out during it, the
// covering (valid, unchanged) stays and a later insertion tries again.
template <class Gt, class Tds_>
void Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::leave_covering_if_possible() {
  try {
    if (covering_.after_insertion(*this)) return;
    if (!is_1_cover() && number_of_vertices() >= next_projection_test_) {
      next_projection_test_ = number_of_vertices() + std::max<size_type>(1, number_of_vertices() / 8);
      covering_.try_convert_to_1_sheet(*this);
    }
  } catch (const std::bad_alloc&) {
  }
}

// A cell of the grid's vertex near q, and that vertex's index in it (`from`: the walk takes
// q's lift near it, its point having just been read); null while the grid is empty.
template <class Gt, class Tds_>
typename Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Cell_handle
Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::grid_start(const Point& q, int& from) const {
  const Vertex_handle near = grid_.near(q);
  if (near == Vertex_handle()) return Cell_handle();
  const Cell_handle c = near->cell();
  from = c->index(near);
  return c;
}

template <class Gt, class Tds_>
typename Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Cell_handle
Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::start_cell(Cell_handle hint) const {
  if (hint != Cell_handle()) return hint;
  if (last_copies_[0] != Vertex_handle()) return last_copies_[0]->cell();
  return tds_.cells_begin();
}

// The frame of a cell is the lift given by its stored offsets. Crossing the facet i of c into
// its neighbour n changes the frame by the difference of a shared vertex's lifts (frame_shift(),
// inline for the common case where neither cell wraps; this is the other case).
template <class Gt, class Tds_>
typename Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Offset
Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::wrapped_frame_shift(Cell_handle c, int i,
                                                                   Cell_handle n) const {
  const int iu = (i + 1) & 3;
  const int ju = n->index(c->vertex(iu));
  return internal::scale(n->offset(ju) - c->offset(iu), number_of_sheets());
}

// Where a walk to q starts: the lift of copy `copy` of q, in the frame of cell c, that lies
// nearest to c's vertex i (copy class fixed: kq ≡ lift − ζ_vertex + ζ_copy modulo the sheets).
// Any lift of the class is correct; a far one only lengthens the walk — taking the vertex's own
// lift made the walk cross the whole domain whenever q and the vertex lay on opposite sides of
// a face (3% of the walks of a range insertion, half of all the steps).
template <class Gt, class Tds_>
typename Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Offset
Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::lift_near(const Point& q, int copy, Cell_handle c, int i) const {
  const internal::Sheets h = number_of_sheets();
  const Vertex_handle v = c->vertex(i);
  const Offset zv = covering_.copy_shift_of(v->copy_index()), zq = covering_.copy_shift_of(copy);
  Offset k = get_offset(c, i) - zv + zq;
  const auto& edge = gt_.lifted_predicates().edge_lengths();
  for (int a = 0; a < 3; ++a) {
    const double periods = CGAL::to_double((v->point()[a] - q[a]) / edge[std::size_t(a)]) + double(zv[a] - zq[a]);
    k[a] += h[std::size_t(a)] * int(std::lround(periods / double(h[std::size_t(a)])));
  }
  return k;
}

// Visibility walk (remembering, stochastic), in the universal cover: kq is the query's lift in
// the current cell's frame and follows it across each facet.
template <class Gt, class Tds_>
typename Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Cell_handle
Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::walk(const Point& q, Offset& kq, Cell_handle c,
                                                   Locate_type& lt, int& li, int& lj) const {
  const auto& pred = gt_.lifted_predicates();
  unsigned rnd = 0x2545F491u;
  int came_from = -1;
  for (;;) {
    internal::prefetch_neighbours(c); // the next cell is one of them
    std::array<const Point*, 4> p;
    for (int i = 0; i < 4; ++i) p[std::size_t(i)] = &c->vertex(i)->point();
    // All lifts zero (an interior cell of the 1-sheeted torus): the kernel's filtered
    // predicate on the points themselves. In 1 sheet a zero offset word says so without
    // unpacking the offsets.
    std::array<Offset, 4> k;
    bool flat = kq.is_null() && covering_.copies() == 1 &&
                (c->offset_word() & internal::cell_offsets_field()) == 0;
    if (!flat) {
      for (int i = 0; i < 4; ++i) k[std::size_t(i)] = get_offset(c, i);
      flat = kq.is_null() && k[0].is_null() && k[1].is_null() && k[2].is_null() && k[3].is_null();
    }
    rnd = rnd * 1103515245u + 12345u;
    const int i0 = int(rnd >> 16) & 3;
    int zeros = 0, zero_at[4] = {-1, -1, -1, -1};
    bool moved = false;
    for (int t = 0; t < 4; ++t) {
      const int i = (i0 + t) & 3;
      if (i == came_from) continue;
      std::array<const Point*, 4> pp = p;
      pp[std::size_t(i)] = &q;
      CGAL::Orientation o;
      if (flat) {
        o = typename Gt::Kernel().orientation_3_object()(*pp[0], *pp[1], *pp[2], *pp[3]);
      } else {
        std::array<Offset, 4> kk = k;
        kk[std::size_t(i)] = kq;
        o = pred.orientation(*pp[0], kk[0], *pp[1], kk[1], *pp[2], kk[2], *pp[3], kk[3]);
      }
      if (o == CGAL::NEGATIVE) {
        const Cell_handle n = c->neighbor(i);
        kq += frame_shift(c, i, n);
        came_from = n->index(c);
        c = n;
        moved = true;
        break;
      }
      if (o == CGAL::COPLANAR) zero_at[zeros++] = i;
    }
    if (moved) continue;
    li = lj = -1;
    if (zeros == 0) {
      lt = CELL;
    } else if (zeros == 1) {
      lt = FACET;
      li = zero_at[0];
    } else {
      int rest[4], n = 0;
      for (int i = 0; i < 4; ++i)
        if (std::find(zero_at, zero_at + zeros, i) == zero_at + zeros) rest[n++] = i;
      lt = zeros == 2 ? EDGE : VERTEX;
      li = rest[0];
      if (zeros == 2) lj = rest[1];
    }
    return c;
  }
}

template <class Gt, class Tds_>
bool Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::in_conflict(Cell_handle c, const Point& q,
                                                               const Offset& kq) const {
  const auto& pred = gt_.lifted_predicates();
  const Point &p0 = c->vertex(0)->point(), &p1 = c->vertex(1)->point(),
              &p2 = c->vertex(2)->point(), &p3 = c->vertex(3)->point();
  // All five lifts zero (1 sheet, a zero offset word): a filter on the points themselves (the
  // kernel's for other number types), the offsets never unpacked.
  if (kq.is_null() && covering_.copies() == 1 && (c->offset_word() & internal::cell_offsets_field()) == 0) {
    if constexpr (std::is_same<FT, double>::value) {
      const int s = internal::filtered_side_of_oriented_sphere(p0, p1, p2, p3, q);
      if (s != 0) return s > 0;
    } else {
      const CGAL::Oriented_side s = typename Gt::Kernel().side_of_oriented_sphere_3_object()(p0, p1, p2, p3, q);
      if (s != CGAL::ON_ORIENTED_BOUNDARY) return s == CGAL::ON_POSITIVE_SIDE;
    }
    const Offset o;
    return pred.side_of_oriented_sphere_perturbed(p0, o, p1, o, p2, o, p3, o, q, o) == CGAL::ON_POSITIVE_SIDE;
  }
  // Else (a cell across the domain's faces, or the query lifted into a neighbouring period) the
  // same filter on the lifted differences, for doubles.
  const std::array<Offset, 4> k = {get_offset(c, 0), get_offset(c, 1), get_offset(c, 2), get_offset(c, 3)};
  if constexpr (std::is_same<FT, double>::value) {
    internal::Flat_cell_filter filter(pred.edge_lengths());
    filter.set(std::array<const Point*, 4>{&p0, &p1, &p2, &p3}, k);
    const int s = filter.side_of_oriented_sphere(q, kq);
    if (s != 0) return s > 0;
  }
  return pred.side_of_oriented_sphere_perturbed(p0, k[0], p1, k[1], p2, k[2], p3, k[3], q, kq) ==
         CGAL::ON_POSITIVE_SIDE;
}

// Bowyer–Watson conflict region, grown from the located cell c. With `check`, also verifies
// that the region lifts to the universal cover without overlapping its own translates and that
// the new vertex would be joined to each vertex by one edge only (no 1- or 2-cycle, Theorem 2);
// returns false (marks cleared, nothing changed) when it does not.
template <class Gt, class Tds_>
bool Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::find_conflicts(Cell_handle c0, const Point& q,
                                                                  const Offset& kq0, bool check) {
  conflicts_.clear();
  conflict_lift_.clear();
  boundary_cells_.clear();
  boundary_lift_.clear();
  boundary_.clear();
  // The recorded lift of a cell already reached; only the checked mode asks, and a conflict
  // region has a few dozen cells, so a linear search beats a per-cell index field.
  auto recorded = [](const std::vector<Cell_handle>& cells, const std::vector<Offset>& lifts,
                     Cell_handle c) {
    return lifts[std::size_t(std::find(cells.begin(), cells.end(), c) - cells.begin())];
  };
  bool ok = true;
  // Every cell is recorded before it is marked, so that the marks can always be cleared: if
  // a predicate or an allocation throws, the triangulation is left as it was.
  try {
    conflicts_.push_back(c0);
    conflict_lift_.push_back(kq0);
    c0->tds_data().mark_in_conflict();
    internal::prefetch_neighbours(c0);
    std::size_t asked = 0; // the queued cells whose neighbours' vertices were asked for
    for (std::size_t n = 0; n < conflicts_.size() && ok; ++n) {
      const Cell_handle c = conflicts_[n];
      const Offset kq = conflict_lift_[n];
      // The vertices of the neighbours of c and of the next cell in the queue: those cells
      // were asked for when their cell was queued, their vertices come in while c's tests run.
      for (; asked < conflicts_.size() && asked <= n + 1; ++asked)
        internal::prefetch_neighbours_vertices(conflicts_[asked]);
      for (int i = 0; i < 4 && ok; ++i) {
        const Cell_handle nb = c->neighbor(i);
        if (nb->tds_data().is_in_conflict()) {
          if (check && recorded(conflicts_, conflict_lift_, nb) != kq + frame_shift(c, i, nb)) ok = false;
          continue;
        }
        if (nb->tds_data().is_on_boundary()) {
          if (check && recorded(boundary_cells_, boundary_lift_, nb) != kq + frame_shift(c, i, nb))
            ok = false;
          boundary_.push_back({c, i, kq});
          continue;
        }
        const Offset kn = kq + frame_shift(c, i, nb);
        if (in_conflict(nb, q, kn)) {
          conflicts_.push_back(nb);
          conflict_lift_.push_back(kn);
          nb->tds_data().mark_in_conflict();
          internal::prefetch_neighbours(nb); // tested when nb's turn comes
        } else {
          boundary_cells_.push_back(nb);
          boundary_lift_.push_back(kn);
          nb->tds_data().mark_on_boundary();
          boundary_.push_back({c, i, kq});
        }
      }
    }
    if (ok && check) {
      for (const Boundary_facet& b : boundary_) {
        // The new cell's offsets must fit a cell word (always so for a cube; Offset_arithmetic.h).
        std::array<Offset, 4> o;
        for (int j = 0; j < 4; ++j) o[std::size_t(j)] = j == b.index ? b.query_lift : b.cell->offset(j);
        if (!internal::fits_normalized(o)) ok = false;
        for (int j = 0; j < 4 && ok; ++j) {
          if (j == b.index) continue;
          const Vertex_handle u = b.cell->vertex(j);
          const Offset rel = get_offset(b.cell, j) - b.query_lift;
          if (u->scratch() < 0) {
            marked_vertices_.push_back(u);
            vertex_lift_.push_back(rel);
            u->scratch() = std::int32_t(marked_vertices_.size() - 1);
          } else if (vertex_lift_[std::size_t(u->scratch())] != rel) {
            ok = false;
          }
        }
      }
    }
  } catch (...) {
    unmark_vertices();
    clear_conflict_marks();
    throw;
  }
  unmark_vertices();
  if (!ok) clear_conflict_marks();
  return ok;
}

template <class Gt, class Tds_>
void Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::unmark_vertices() noexcept {
  for (const Vertex_handle& u : marked_vertices_) u->scratch() = -1;
  marked_vertices_.clear();
  vertex_lift_.clear();
}

template <class Gt, class Tds_>
void Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::clear_conflict_marks() noexcept {
  for (const Cell_handle& c : conflicts_) c->tds_data().clear();
  for (const Cell_handle& c : boundary_cells_) c->tds_data().clear();
}

// Replaces the conflict region by the star of the new vertex. Each boundary facet (c, i) gets
// a new cell: c with its vertex i replaced by the new one, with c's offsets and the new
// vertex's offset taken from the query's lift in c's frame.
//
// Two steps, for exception safety: first everything that can throw (allocations, and the exact
// predicates of the long-edge test) builds the new vertex and cells off to the side — on
// failure they are deleted and the triangulation is as it was —, then a step that cannot throw
// wires them in. With a journal, the replaced cells are kept, not deleted, and every changed
// link is recorded, so that the whole insertion of a point's copies can be undone. With
// `reuse` (a motion, under a journal), the new vertex is that object, detached by the removal
// of its old point, instead of a new one; the caller puts its point and cell back on undo.
template <class Gt, class Tds_>
typename Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Vertex_handle
Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::fill_hole(const Point& q, int copy,
                                                        Vertex_handle original, Journal* journal,
                                                        Vertex_handle reuse) {
  const internal::Sheets h = number_of_sheets();
  const Offset zeta = covering_.copy_shift_of(copy);
  const std::size_t nf = boundary_.size();
  Vertex_handle v;
  new_cells_.clear();
  hole_vertices_.clear();
  try {
    new_cells_.reserve(nf);
    // Number the boundary vertices of the hole locally (in their scratch field): an edge of
    // the boundary then is a key into a small table. The boundary is a sphere: V = F/2 + 2.
    hole_vertices_.reserve(nf / 2 + 2);
    for (const Boundary_facet& b : boundary_)
      for (int j = 0; j < 4; ++j) {
        const Vertex_handle u = b.cell->vertex(j);
        if (j == b.index || u->scratch() >= 0) continue;
        hole_vertices_.push_back(u);
        u->scratch() = std::int32_t(hole_vertices_.size() - 1);
      }
    const std::size_t nh = hole_vertices_.size();
    if (edge_slots_.size() < nh * nh) {
      edge_slots_.assign(nh * nh * 2, Edge_slot());
      edge_stamp_ = 0;
    }
    if (journal != nullptr) journal->reserve_more(nf, nf, nh, conflicts_.size());

    v = reuse != Vertex_handle() ? reuse : tds_.create_vertex();
    v->set_point(q);
    v->set_copy_index(copy);
    v->set_original_link(original);
    const bool one_sheet = covering_.copies() == 1;
    for (const Boundary_facet& b : boundary_) {
      const Cell_handle c = b.cell;
      const Offset& kq = b.query_lift;
      std::uint32_t word;
      if (one_sheet && kq.is_null()) {
        // The new vertex at lift 0, the least one: c's word stays normalised (the usual case).
        word = c->offset_word() & internal::cell_offsets_field() & ~internal::vertex_offset_mask(b.index);
      } else {
        std::array<Offset, 4> o;
        for (int j = 0; j < 4; ++j) o[std::size_t(j)] = c->offset(j);
        Offset& oq = o[std::size_t(b.index)];
        if (one_sheet) {
          oq = kq;
        } else {
          for (int a = 0; a < 3; ++a) oq[a] = (kq[a] - zeta[a]) / h[std::size_t(a)];
        }
        word = internal::pack_normalized(o);
      }
      // (Selecting each vertex, not overwriting one in an array: that store, read back as a
      // wider load, stalled store forwarding.)
      const int i = b.index;
      const Cell_handle nc = tds_.create_cell(i == 0 ? v : c->vertex(0), i == 1 ? v : c->vertex(1),
                                              i == 2 ? v : c->vertex(2), i == 3 ? v : c->vertex(3));
      new_cells_.push_back(nc);
      nc->set_offset_word(word);
      covering_.prepare_star_cell(*this, nc, c->long_edge_mask(), b.index);
    }
  } catch (...) {
    for (const Cell_handle& nc : new_cells_) tds_.delete_cell(nc);
    new_cells_.clear();
    if (v != Vertex_handle() && v != reuse) tds_.delete_vertex(v);
    for (const Vertex_handle& u : hole_vertices_) u->scratch() = -1;
    clear_conflict_marks();
    throw;
  }

  // From here on nothing allocates or throws.
  for (std::size_t n = 0; n < nf; ++n) {
    const Cell_handle nc = new_cells_[n], c = boundary_[n].cell;
    const int i = boundary_[n].index;
    const Cell_handle out = c->neighbor(i);
    const int io = out->index(c);
    covering_.count_cell(nc);
    nc->set_neighbor(i, out);
    if (journal != nullptr) journal->relinked.push_back({out, io, c});
    out->set_neighbor(io, nc);
  }
  if (journal != nullptr)
    for (const Vertex_handle& u : hole_vertices_) journal->vertex_cells.push_back({u, u->cell()});
  v->set_cell(new_cells_.front());
  const std::size_t nh = hole_vertices_.size();
  if (++edge_stamp_ == 0) { // the stamp wrapped: clear once every 2^32 insertions
    for (Edge_slot& e : edge_slots_) e.stamp = 0;
    edge_stamp_ = 1;
  }
  // Link the new cells to each other. Around the new vertex, two new cells meet along each
  // edge (a, b) of the hole's boundary: no walk through the old cells, no map.
  for (std::size_t n = 0; n < nf; ++n) {
    const Cell_handle nc = new_cells_[n];
    const int i = boundary_[n].index;
    for (int j = 0; j < 4; ++j) {
      if (j == i) continue;
      nc->vertex(j)->set_cell(nc);
      // The facet opposite j holds v and the edge (a, b) of the two remaining vertices.
      const int ia = internal::other_two(i, j).first, ib = internal::other_two(i, j).second;
      std::size_t ka = std::size_t(nc->vertex(ia)->scratch()), kb = std::size_t(nc->vertex(ib)->scratch());
      if (ka > kb) std::swap(ka, kb);
      Edge_slot& e = edge_slots_[ka * nh + kb];
      if (e.stamp != edge_stamp_) {
        e.stamp = edge_stamp_;
        e.cell = nc;
        e.index = j;
      } else {
        nc->set_neighbor(j, e.cell);
        e.cell->set_neighbor(e.index, nc);
      }
    }
  }
  for (const Vertex_handle& u : hole_vertices_) u->scratch() = -1;
  for (const Cell_handle& c : conflicts_) {
    covering_.cell_deleted(c);
    if (journal != nullptr) journal->replaced.push_back(c);
    else tds_.delete_cell(c);
  }
  for (const Cell_handle& c : boundary_cells_) c->tds_data().clear();
  if (journal != nullptr) {
    if (v != reuse) journal->created_vertices.push_back(v);
    journal->created.insert(journal->created.end(), new_cells_.begin(), new_cells_.end());
  }
  return v;
}

// Puts back what the journalled fill_hole() and removal calls changed, newest first. The
// removed vertices were never detached from the replaced cells: they come back with them.
template <class Gt, class Tds_>
void Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::undo(Journal& journal) noexcept {
  for (auto r = journal.relinked.rbegin(); r != journal.relinked.rend(); ++r)
    r->cell->set_neighbor(r->index, r->old);
  for (auto r = journal.vertex_cells.rbegin(); r != journal.vertex_cells.rend(); ++r)
    r->first->set_cell(r->second);
  // A cell of one copy's star may have been replaced by a later copy: it is in both lists,
  // so put the replaced cells back before deleting the created ones.
  for (const Cell_handle& c : journal.replaced) {
    c->tds_data().clear();
    covering_.count_cell(c);
  }
  for (const Cell_handle& c : journal.created) {
    covering_.cell_deleted(c);
    tds_.delete_cell(c);
  }
  for (const Vertex_handle& v : journal.created_vertices) tds_.delete_vertex(v);
  journal.clear();
}

template <class Gt, class Tds_>
void Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::commit(Journal& journal) noexcept {
  for (const Cell_handle& c : journal.replaced) tds_.delete_cell(c);
  for (const Vertex_handle& v : journal.removed_vertices) tds_.delete_vertex(v);
  journal.clear();
}

// ---- Queries ------------------------------------------------------------------------------

template <class Gt, class Tds_>
typename Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Cell_handle
Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::locate(const Point& p, Offset& lo, Locate_type& lt,
                                                     int& li, int& lj, Cell_handle start) const {
  li = lj = -1;
  lo = Offset();
  const Point q = checked_point(p, std::size_t(-1)); // bad points throw, even when empty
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
  checked_point(p, std::size_t(-1)); // bad points throw, even when empty
  if (number_of_vertices() == 0) return Vertex_handle();
  const auto& pred = gt_.lifted_predicates();
  Offset kq;
  Locate_type lt;
  int li, lj;
  const Point q = checked_point(p, std::size_t(-1));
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
void Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::relink_copies() {
  forget_hints();
  if (copies() == 1) return;
  std::vector<Vertex_handle> v;
  for (auto it = tds_.vertices_begin(); it != tds_.vertices_end(); ++it) v.push_back(it);
  auto key = [](const Vertex_handle& w) {
    return std::make_tuple(w->point().x(), w->point().y(), w->point().z(), w->copy_index());
  };
  std::sort(v.begin(), v.end(), [&](const Vertex_handle& a, const Vertex_handle& b) { return key(a) < key(b); });
  Vertex_handle orig;
  for (const Vertex_handle& w : v) {
    if (w->copy_index() == 0) {
      orig = w;
      w->set_original_link(Vertex_handle());
    } else {
      w->set_original_link(orig);
    }
  }
}

template <class Gt, class Tds_>
bool Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::is_valid(bool verbose) const {
  auto fail = [&](const char* why) {
    if (verbose) std::cerr << "p3dt::is_valid: " << why << '\n';
    return false;
  };
  if (tds_.number_of_vertices() == 0)
    return tds_.number_of_cells() == 0 ? true : fail("cells without vertices");
  if (tds_.dimension() != 3) return fail("vertices but no 3-dimensional data structure");
  try {
    if (!tds_.is_valid(verbose)) return fail("the data structure is invalid");
  } catch (const CGAL::Failure_exception&) { // CGAL's checks assert in debug builds
    return fail("the data structure is invalid");
  }
  const internal::Sheets h = number_of_sheets();
  const auto& pred = gt_.lifted_predicates();

  std::vector<size_type> per_copy(copies(), 0);
  for (auto v = tds_.vertices_begin(); v != tds_.vertices_end(); ++v) {
    for (int a = 0; a < 3; ++a)
      if (!(v->point()[a] >= domain().min_coord(a) && v->point()[a] < domain().max_coord(a)))
        return fail("a vertex lies outside the half-open domain");
    if (size_type(v->copy_index()) >= copies()) return fail("a copy index exceeds the sheets");
    ++per_copy[size_type(v->copy_index())];
    const Vertex_handle o = original(v);
    if (o->copy_index() != 0 || !(o->point() == v->point()))
      return fail("a copy is not linked to its original");
  }
  for (size_type n : per_copy)
    if (n != per_copy[0]) return fail("the points do not all have the same number of copies");

  std::size_t long_edges = 0;
  for (auto c = tds_.cells_begin(); c != tds_.cells_end(); ++c) {
    std::array<Offset, 4> k;
    for (int i = 0; i < 4; ++i) k[std::size_t(i)] = get_offset(c, i);
    const Offset m = internal::min_offset(internal::min_offset(c->offset(0), c->offset(1)),
                                          internal::min_offset(c->offset(2), c->offset(3)));
    if (!m.is_null()) return fail("cell offsets are not normalised");
    if (pred.orientation(c->vertex(0)->point(), k[0], c->vertex(1)->point(), k[1],
                         c->vertex(2)->point(), k[2], c->vertex(3)->point(), k[3]) != CGAL::POSITIVE)
      return fail("a cell is not positively oriented");
    for (int i = 0; i < 4; ++i) {
      const Cell_handle n = c->neighbor(i);
      const int mi = n->index(Cell_handle(c));
      const Offset shift = frame_shift(c, i, n);
      for (int j = 1; j < 4; ++j) {
        const int iu = (i + j) & 3;
        if (internal::scale(n->offset(n->index(c->vertex(iu))) - c->offset(iu), h) != shift)
          return fail("the offsets of two neighbours disagree on their common facet");
      }
      const Offset km = get_offset(n, mi) - shift;
      if (pred.side_of_oriented_sphere_perturbed(c->vertex(0)->point(), k[0], c->vertex(1)->point(), k[1],
                                                 c->vertex(2)->point(), k[2], c->vertex(3)->point(), k[3],
                                                 n->vertex(mi)->point(), km) != CGAL::ON_NEGATIVE_SIDE)
        return fail("a facet is not locally Delaunay");
    }
    if (covering_.mode() != internal::Covering_mode::one_sheet_guaranteed) {
      const unsigned ml = covering_.long_edge_mask(*this, c);
      if (ml != c->long_edge_mask()) return fail("a cell's long edges are stale");
      long_edges += std::size_t(internal::popcount6(ml));
    }
  }
  if (long_edges != covering_.long_edge_incidences()) return fail("the long-edge total is stale");
  if (is_1_cover() && !covering_.projection_is_simplicial_complex(*this))
    return fail("the 1-sheeted triangulation is not a simplicial complex");
  return true;
}

} // namespace p3dt

#endif // P3DT_INTERNAL_PERIODIC_3_DELAUNAY_TRIANGULATION_3_IMPL_H
