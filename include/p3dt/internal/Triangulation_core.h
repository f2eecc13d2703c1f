// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// The state every part of the engine shares, and the geometry on it: the data structure, the
// traits, the covering policy, the vertex grid and the walk hints; lifts and frames of cells,
// the visibility walk, and the predicate facade (orientation, conflict, local Delaunay test of
// a stored cell, each choosing its own filter layer). The triangulation and its workers (star
// builder, removal, flips, bulk motion) hold this object, not each other.
#ifndef P3DT_INTERNAL_TRIANGULATION_CORE_H
#define P3DT_INTERNAL_TRIANGULATION_CORE_H

#include <p3dt/internal/Cache_hints.h>
#include <p3dt/internal/Covering_space.h>
#include <p3dt/internal/Flat_cell_filter.h>
#include <p3dt/internal/Offset_arithmetic.h>
#include <p3dt/internal/Tds_access.h>
#include <p3dt/internal/Vertex_grid.h>

#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace p3dt {
namespace internal {

/// Where a query point lies (CGAL's names); EMPTY for an empty triangulation.
struct Locate_types {
  enum Locate_type { VERTEX = 0, EDGE, FACET, CELL, EMPTY };
};

template <class Gt, class Tds_>
class Triangulation_core : public Locate_types {
public:
  using Geom_traits = Gt;
  using Tds = Tds_;
  using FT = typename Gt::FT;
  using Point = typename Gt::Point_3;
  using Vertex_handle = typename Tds::Vertex_handle;
  using Cell_handle = typename Tds::Cell_handle;
  using Covering = Covering_space<Tds>;
  using Grid = Vertex_grid<Vertex_handle>;

  explicit Triangulation_core(const Gt& gt) : gt_(gt) {}
  /// A copy: the data structure's copy links each copy to the source's originals, so the links
  /// are made again; the grid is refilled.
  Triangulation_core(const Triangulation_core& other)
      : gt_(other.gt_), tds_(other.tds_), covering_(other.covering_) {
    relink_copies();
    refill_grid();
  }
  Triangulation_core& operator=(const Triangulation_core&) = delete;

  void swap(Triangulation_core& other) {
    std::swap(gt_, other.gt_);
    tds_.swap(other.tds_);
    std::swap(covering_, other.covering_);
    std::swap(grid_, other.grid_);
    forget_hints();
    other.forget_hints();
  }

  // ---- State ------------------------------------------------------------------------------

  const Gt& geom_traits() const { return gt_; }
  Gt& geom_traits() { return gt_; }
  const Tds& tds() const { return tds_; }
  Tds& tds() { return tds_; }
  const Covering& covering() const { return covering_; }
  Covering& covering() { return covering_; }
  const Grid& grid() const { return grid_; }
  Grid& grid() { return grid_; }
  const typename Gt::Lifted_predicates& predicates() const { return gt_.lifted_predicates(); }
  const typename Gt::Iso_cuboid_3& domain() const { return gt_.get_domain(); }
  std::size_t copies() const { return std::size_t(covering_.copies()); }
  std::size_t number_of_vertices() const { return tds_.number_of_vertices() / copies(); }

  /// The original of a vertex: itself, or the original point's vertex for a copy.
  Vertex_handle original(Vertex_handle v) const {
    const Vertex_handle o = v->original_link();
    return o == Vertex_handle() ? v : o;
  }
  /// The lift of vertex i of cell c (its offset in the covering's universal cover).
  Offset get_offset(Cell_handle c, int i) const { return covering_.lift(c, i); }
  std::array<Offset, 4> lifts(Cell_handle c) const {
    return {get_offset(c, 0), get_offset(c, 1), get_offset(c, 2), get_offset(c, 3)};
  }

  /// Whether the stored simplex is the canonical translate of its class (always in 1 sheet).
  bool is_canonical(Cell_handle c) const {
    if (copies() == 1) return true;
    const std::array<Offset, 4> k = lifts(c);
    return is_canonical_lift_set(k.begin(), k.end(), covering_.sheets());
  }
  bool is_canonical(const typename Tds::Edge& e) const {
    if (copies() == 1) return true;
    const std::array<Offset, 2> k = {get_offset(e.first, e.second), get_offset(e.first, e.third)};
    return is_canonical_lift_set(k.begin(), k.end(), covering_.sheets());
  }
  bool is_canonical(const typename Tds::Facet& f) const {
    if (copies() == 1) return true;
    std::array<Offset, 3> k;
    for (int j = 1; j < 4; ++j) k[std::size_t(j - 1)] = get_offset(f.first, (f.second + j) & 3);
    return is_canonical_lift_set(k.begin(), k.end(), covering_.sheets());
  }

  /// The change of frame across facet i of c into its neighbour n: zero, inline, unless one of
  /// the two cells wraps around the torus.
  Offset frame_shift(Cell_handle c, int i, Cell_handle n) const {
    if (((c->offset_word() | n->offset_word()) & cell_offsets_field()) == 0) return Offset();
    return wrapped_frame_shift(c, i, n);
  }
  Offset wrapped_frame_shift(Cell_handle c, int i, Cell_handle n) const {
    const int iu = (i + 1) & 3;
    const int ju = n->index(c->vertex(iu));
    return scale(n->offset(ju) - c->offset(iu), covering_.sheets());
  }

  Offset lift_near(const Point& q, int copy, Cell_handle c, int i) const;
  /// The cell of q at lift kq (in start's frame; kq follows the walk), and where in it q lies.
  /// Returns a null handle, the moment it reaches one, at a cell that `admit` refuses.
  template <class Admit = Admit_all>
  Cell_handle walk(const Point& q, Offset& kq, Cell_handle start, Locate_type& lt, int& li, int& lj,
                   const Admit& admit = Admit()) const;

  // ---- Predicate facade -------------------------------------------------------------------
  // Each test takes the cheapest layer that decides: the kernel's filter on unlifted points,
  // the flat-cell filter on lifted differences, then the exact perturbed predicate.

  /// Whether the stored cell c is positively oriented at its lifts (exact).
  bool is_positively_oriented(Cell_handle c) const {
    const std::array<Offset, 4> k = lifts(c);
    return predicates().orientation(c->vertex(0)->point(), k[0], c->vertex(1)->point(), k[1],
                                    c->vertex(2)->point(), k[2], c->vertex(3)->point(), k[3]) ==
           CGAL::POSITIVE;
  }
  /// Whether q at lift kq (in c's frame) lies inside the perturbed circumsphere of c.
  bool in_conflict(Cell_handle c, const Point& q, const Offset& kq) const;
  /// Whether facet i of c is locally (perturbed) Delaunay.
  bool is_locally_delaunay(Cell_handle c, int i) const {
    const Cell_handle n = c->neighbor(i);
    return is_locally_delaunay(c, i, n, mirror_index(n, c));
  }
  /// The same, for a facet whose other side is known: n = c->neighbor(i), c = n->neighbor(mi).
  bool is_locally_delaunay(Cell_handle c, int i, Cell_handle n, int mi) const {
    // The lift of n's vertex in c's frame: zero, without unpacking, when neither cell wraps.
    const bool flat = copies() == 1 && ((c->offset_word() | n->offset_word()) & cell_offsets_field()) == 0;
    const Offset kq = flat ? Offset() : get_offset(n, mi) - frame_shift(c, i, n);
    return !in_conflict(c, n->vertex(mi)->point(), kq); // the perturbed test has no ties
  }

  /// p, validated as an input point: finite, in the closed domain, a coordinate on an upper face
  /// taken as the lower one (the same point of the torus, exactly). Throws
  /// std::invalid_argument naming the point (its position `index_in_range` in a range, unless
  /// it is -1) otherwise.
  Point validated_point(const Point& p, std::size_t index_in_range) const;
  /// p translated into the half-open domain (see the public canonicalize_point()).
  Point canonicalize_point(const Point& p) const;

  // ---- Hints ------------------------------------------------------------------------------

  /// The copies of the last point inserted (walk starts for the next one).
  std::vector<Vertex_handle>& last_copies() { return last_copies_; }
  void forget_hints() { std::fill(last_copies_.begin(), last_copies_.end(), Vertex_handle()); }
  /// A cell of the grid's vertex near q and that vertex's index in it; null while empty.
  Cell_handle grid_start(const Point& q, int& from) const {
    const Vertex_handle near = grid_.near(q);
    if (near == Vertex_handle()) return Cell_handle();
    const Cell_handle c = near->cell();
    from = c->index(near);
    return c;
  }
  Cell_handle start_cell(Cell_handle hint) const {
    if (hint != Cell_handle()) return hint;
    if (last_copies_[0] != Vertex_handle()) return last_copies_[0]->cell();
    return tds_.cells_begin();
  }
  /// The domain's lower corner and edge lengths in double (the grid, the cell sort).
  void domain_in_double(std::array<double, 3>& lo, std::array<double, 3>& c) const {
    for (int a = 0; a < 3; ++a) {
      lo[std::size_t(a)] = CGAL::to_double(domain().min_coord(a));
      c[std::size_t(a)] = CGAL::to_double(domain().max_coord(a) - domain().min_coord(a));
    }
  }
  void reset_grid() {
    grid_.clear();
    std::array<double, 3> lo, c;
    domain_in_double(lo, c);
    grid_.set_domain(lo, c);
  }
  void refill_grid() {
    reset_grid();
    grid_.reserve_for(number_of_vertices(), Grid::most_per_bucket_unhinted, tds_.vertices_begin(),
                      tds_.vertices_end());
  }

  /// Links every copy to its original (the vertex of the same point with copy index 0).
  void relink_copies() {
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
      if (w->copy_index() == 0) orig = w;
      w->set_original_link(w->copy_index() == 0 ? Vertex_handle() : orig);
    }
  }

protected:
  Gt gt_;
  Tds tds_;
  Covering covering_;
  Grid grid_; // walk starts for calls without a hint
  std::vector<Vertex_handle> last_copies_ = std::vector<Vertex_handle>(27);
};

template <class Gt, class Tds>
typename Triangulation_core<Gt, Tds>::Point
Triangulation_core<Gt, Tds>::validated_point(const Point& p, std::size_t index_in_range) const {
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
      x[a] = lo;
      moved = true;
    }
  }
  return moved ? Point(x[0], x[1], x[2]) : p;
}

template <class Gt, class Tds>
typename Triangulation_core<Gt, Tds>::Point
Triangulation_core<Gt, Tds>::canonicalize_point(const Point& p) const {
  std::array<FT, 3> x = {p.x(), p.y(), p.z()};
  for (int a = 0; a < 3; ++a) {
    if (!CGAL::is_finite(CGAL::to_double(x[a])))
      return validated_point(p, std::size_t(-1)); // throws with the standard message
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

// Where a walk to q starts: the lift of copy `copy` of q, in the frame of cell c, that lies
// nearest to c's vertex i (copy class fixed: kq ≡ lift − ζ_vertex + ζ_copy modulo the sheets).
// Any lift of the class is correct; a far one only lengthens the walk, and the vertex's own
// lift would make it cross the whole domain whenever q and the vertex lie on opposite sides of
// a face.
template <class Gt, class Tds>
Offset Triangulation_core<Gt, Tds>::lift_near(const Point& q, int copy, Cell_handle c, int i) const {
  const Sheets& h = covering_.sheets();
  const Vertex_handle v = c->vertex(i);
  const Offset zv = covering_.copy_shift_of(v->copy_index()), zq = covering_.copy_shift_of(copy);
  Offset k = get_offset(c, i) - zv + zq;
  const auto& edge = predicates().edge_lengths();
  for (int a = 0; a < 3; ++a) {
    const double periods = CGAL::to_double((v->point()[a] - q[a]) / edge[std::size_t(a)]) + double(zv[a] - zq[a]);
    k[a] += h[std::size_t(a)] * int(std::lround(periods / double(h[std::size_t(a)])));
  }
  return k;
}

// Visibility walk (remembering, stochastic), in the universal cover: kq is the query's lift in
// the current cell's frame and follows it across each facet.
template <class Gt, class Tds>
template <class Admit>
typename Triangulation_core<Gt, Tds>::Cell_handle
Triangulation_core<Gt, Tds>::walk(const Point& q, Offset& kq, Cell_handle c, Locate_type& lt, int& li, int& lj,
                                  const Admit& admit) const {
  unsigned rnd = 0x2545F491u;
  int came_from = -1;
  if (!admit(c)) return Cell_handle();
  for (;;) {
    prefetch_neighbours(c); // the next cell is one of them
    std::array<const Point*, 4> p;
    for (int i = 0; i < 4; ++i) p[std::size_t(i)] = &c->vertex(i)->point();
    // All lifts zero (an interior cell of the 1-sheeted torus): the kernel's filtered predicate
    // on the points themselves; in 1 sheet a zero offset word says so without unpacking.
    std::array<Offset, 4> k;
    bool flat = kq.is_null() && copies() == 1 && (c->offset_word() & cell_offsets_field()) == 0;
    if (!flat) {
      k = lifts(c);
      flat = kq.is_null() && k[0].is_null() && k[1].is_null() && k[2].is_null() && k[3].is_null();
    }
    rnd = rnd * 1103515245u + 12345u;
    const int i0 = int(rnd >> 16) & 3;
    int zeros = 0, zero_at[4] = {-1, -1, -1, -1};
    bool moved = false;
    for (int t = 0; t < 4 && !moved; ++t) {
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
        o = predicates().orientation(*pp[0], kk[0], *pp[1], kk[1], *pp[2], kk[2], *pp[3], kk[3]);
      }
      if (o == CGAL::NEGATIVE) {
        const Cell_handle n = c->neighbor(i);
        if (!admit(n)) return Cell_handle(); // before anything of n is read but its vertices
        kq += frame_shift(c, i, n);
        came_from = n->index(c);
        c = n;
        moved = true;
      } else if (o == CGAL::COPLANAR) {
        zero_at[zeros++] = i;
      }
    }
    if (moved) continue;
    li = lj = -1;
    lt = zeros == 0 ? CELL : zeros == 1 ? FACET : zeros == 2 ? EDGE : VERTEX;
    if (zeros == 1) li = zero_at[0];
    if (zeros >= 2) { // the vertices off the zero facets: the edge's two, or the vertex
      int rest[4], n = 0;
      for (int i = 0; i < 4; ++i)
        if (std::find(zero_at, zero_at + zeros, i) == zero_at + zeros) rest[n++] = i;
      li = rest[0];
      if (zeros == 2) lj = rest[1];
    }
    return c;
  }
}

template <class Gt, class Tds>
bool Triangulation_core<Gt, Tds>::in_conflict(Cell_handle c, const Point& q, const Offset& kq) const {
  const auto& pred = predicates();
  const Point &p0 = c->vertex(0)->point(), &p1 = c->vertex(1)->point(), &p2 = c->vertex(2)->point(),
              &p3 = c->vertex(3)->point();
  // All five lifts zero (1 sheet, a zero offset word): a filter on the points themselves (the
  // kernel's for other number types), the offsets never unpacked.
  if (kq.is_null() && copies() == 1 && (c->offset_word() & cell_offsets_field()) == 0) {
    if constexpr (std::is_same<FT, double>::value) {
      const int s = filtered_side_of_oriented_sphere(p0, p1, p2, p3, q);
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
  const std::array<Offset, 4> k = lifts(c);
  if constexpr (std::is_same<FT, double>::value) {
    Flat_cell_filter filter(pred.edge_lengths());
    filter.set(std::array<const Point*, 4>{&p0, &p1, &p2, &p3}, k);
    const int s = filter.side_of_oriented_sphere(q, kq);
    if (s != 0) return s > 0;
  }
  return pred.side_of_oriented_sphere_perturbed(p0, k[0], p1, k[1], p2, k[2], p3, k[3], q, kq) ==
         CGAL::ON_POSITIVE_SIDE;
}

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_TRIANGULATION_CORE_H
