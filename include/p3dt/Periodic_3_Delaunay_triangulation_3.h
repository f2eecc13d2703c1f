// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
#ifndef P3DT_PERIODIC_3_DELAUNAY_TRIANGULATION_3_H
#define P3DT_PERIODIC_3_DELAUNAY_TRIANGULATION_3_H

#include <p3dt/Periodic_3_Delaunay_triangulation_traits_3.h>
#include <p3dt/Periodic_3_offset_3.h>
#include <p3dt/Periodic_3_triangulation_ds_cell_base_3.h>
#include <p3dt/Periodic_3_triangulation_ds_vertex_base_3.h>
#include <p3dt/internal/Cell_layout.h>
#include <p3dt/internal/Flip_repair.h>
#include <p3dt/internal/Initial_lattice.h>
#include <p3dt/internal/Offset_arithmetic.h>
#include <p3dt/internal/Star_builder.h>
#include <p3dt/internal/Tds_gluing.h>
#include <p3dt/internal/Triangulation_core.h>
#include <p3dt/internal/Validity_test.h>
#include <p3dt/internal/Vertex_removal.h>

#include <CGAL/Default.h>
#include <CGAL/Iterator_range.h>
#include <CGAL/Triangulation_cell_base_3.h>
#include <CGAL/Triangulation_data_structure_3.h>
#include <CGAL/Triangulation_vertex_base_3.h>
#include <CGAL/iterator.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <iosfwd>
#include <iterator>
#include <new>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

namespace p3dt {

template <class Gt, class Tds_ = CGAL::Default>
class Periodic_3_Delaunay_triangulation_3;

namespace internal {
template <class Core>
struct Triangulation_io;
}

/// The default data structure: CGAL's TDS over p3dt's vertex and cell bases.
template <class Gt>
using Default_periodic_3_tds = CGAL::Triangulation_data_structure_3<
    CGAL::Triangulation_vertex_base_3<Gt, Periodic_3_triangulation_ds_vertex_base_3<>>,
    CGAL::Triangulation_cell_base_3<Gt, Periodic_3_triangulation_ds_cell_base_3<>>>;

/// The Delaunay triangulation of a finite point set in the 3D flat torus
/// `R^3 / (cx·Z × cy·Z × cz·Z)`, with domain `[a, a+c)` (a cube or any cuboid), computed by the
/// algorithm of Caroli & Teillaud ("Computing 3D Periodic Triangulations", ESA 2009).
///
/// The triangulation is stored either in the 1-sheeted torus (each point once; the usual case
/// as soon as the points are reasonably spread) or in a covering space — 27-sheeted (3×3×3
/// copies of each point) for a cube, with more sheets for a cuboid (doc/cuboid.md) — when the
/// projection to the torus would not be a simplicial complex (few or badly spread points).
/// `number_of_sheets()` says which. Degenerate inputs (grids, lattices, cospherical points) are
/// resolved by a symbolic perturbation that depends only on the point set, so the
/// triangulation does not depend on the insertion order.
///
/// Handles: an insertion may switch between the covering and the 1-sheeted torus; a switch
/// invalidates every cell handle, and every vertex handle of a copy, but never the vertex
/// handle of an original point (the one `insert()` returned). Without a switch, an insertion
/// invalidates only the cells it destroys, as in CGAL.
///
/// Names and signatures follow CGAL's `Periodic_3_Delaunay_triangulation_3`, so code written
/// for CGAL compiles after a change of namespace.
template <class Gt, class Tds_>
class Periodic_3_Delaunay_triangulation_3
    : private internal::Triangulation_core<Gt, typename CGAL::Default::Get<Tds_, Default_periodic_3_tds<Gt>>::type> {
  using Self = Periodic_3_Delaunay_triangulation_3<Gt, Tds_>;
  using Core = internal::Triangulation_core<Gt, typename CGAL::Default::Get<Tds_, Default_periodic_3_tds<Gt>>::type>;
  // The shared state and geometry (internal/Triangulation_core.h), used by name below.
  using Core::covering_;
  using Core::grid_;
  using Core::gt_;
  using Core::tds_;
  using Core::forget_hints;
  using Core::frame_shift;
  using Core::grid_start;
  using Core::is_positively_oriented;
  using Core::last_copies_;
  using Core::lift_near;
  using Core::start_cell;
  using Core::walk;
  using Grid = typename Core::Grid;

public:
  using Geom_traits = Gt;
  using Triangulation_data_structure = typename Core::Tds;
  using Tds = Triangulation_data_structure;

  using FT = typename Gt::FT;
  using Point = typename Gt::Point_3;
  using Segment = typename Gt::Segment_3;
  using Triangle = typename Gt::Triangle_3;
  using Tetrahedron = typename Gt::Tetrahedron_3;
  using Iso_cuboid = typename Gt::Iso_cuboid_3;
  using Offset = Periodic_3_offset_3;
  using Covering_sheets = std::array<int, 3>;

  using Periodic_point = std::pair<Point, Offset>;
  using Periodic_segment = std::array<Periodic_point, 2>;
  using Periodic_triangle = std::array<Periodic_point, 3>;
  using Periodic_tetrahedron = std::array<Periodic_point, 4>;

  using Vertex = typename Tds::Vertex;
  using Cell = typename Tds::Cell;
  using Vertex_handle = typename Tds::Vertex_handle;
  using Cell_handle = typename Tds::Cell_handle;
  using Facet = typename Tds::Facet;
  using Edge = typename Tds::Edge;
  using size_type = typename Tds::size_type;
  using difference_type = typename Tds::difference_type;

  using Vertex_iterator = typename Tds::Vertex_iterator;
  using Cell_iterator = typename Tds::Cell_iterator;
  using Edge_iterator = typename Tds::Edge_iterator;
  using Facet_iterator = typename Tds::Facet_iterator;

  /// Where a query point lies (as CGAL's); EMPTY for an empty triangulation.
  using Locate_type = internal::Locate_types::Locate_type;
  static constexpr Locate_type VERTEX = internal::Locate_types::VERTEX;
  static constexpr Locate_type EDGE = internal::Locate_types::EDGE;
  static constexpr Locate_type FACET = internal::Locate_types::FACET;
  static constexpr Locate_type CELL = internal::Locate_types::CELL;
  static constexpr Locate_type EMPTY = internal::Locate_types::EMPTY;

private:
  // Predicates of the "unique" iterators: they skip the stored simplices that are not the
  // canonical translate of their class (in the covering, 26 of each 27).
  struct Not_original {
    bool operator()(const Vertex_iterator& v) const { return v->copy_index() != 0; }
    bool operator()(const CGAL::Prevent_deref<Vertex_iterator>& v) const { return (*v)->copy_index() != 0; }
  };
  struct Not_canonical {
    const Self* t = nullptr;
    bool operator()(const Cell_iterator& c) const { return !t->is_canonical(c); }
    bool operator()(const CGAL::Prevent_deref<Cell_iterator>& c) const { return !t->is_canonical(*c); }
    bool operator()(const Edge_iterator& e) const { return !t->is_canonical(*e); }
    bool operator()(const Facet_iterator& f) const { return !t->is_canonical(*f); }
  };

public:
  /// Each vertex, cell, edge and facet of the triangulation of the torus once, with handles.
  using Unique_vertex_iterator = CGAL::Filter_iterator<Vertex_iterator, Not_original>;
  using Unique_cell_iterator = CGAL::Filter_iterator<Cell_iterator, Not_canonical>;
  using Unique_edge_iterator = CGAL::Filter_iterator<Edge_iterator, Not_canonical>;
  using Unique_facet_iterator = CGAL::Filter_iterator<Facet_iterator, Not_canonical>;

  // ---- Creation -------------------------------------------------------------------------

  /// An empty triangulation of the domain `domain` (a cube or any cuboid; throws
  /// std::invalid_argument if the traits reject it, see their set_domain()).
  explicit Periodic_3_Delaunay_triangulation_3(const Iso_cuboid& domain = Iso_cuboid(0, 0, 0, 1, 1, 1),
                                               const Geom_traits& gt = Geom_traits())
      : Core(gt) {
    gt_.set_domain(domain);
    init_tds();
  }
  explicit Periodic_3_Delaunay_triangulation_3(const Geom_traits& gt) : Core(gt) { init_tds(); }

  /// The triangulation of the points of [first, last) (see insert(first, last)).
  template <class InputIterator>
  Periodic_3_Delaunay_triangulation_3(InputIterator first, InputIterator last,
                                      const Iso_cuboid& domain = Iso_cuboid(0, 0, 0, 1, 1, 1),
                                      const Geom_traits& gt = Geom_traits())
      : Periodic_3_Delaunay_triangulation_3(domain, gt) {
    insert(first, last);
  }

  Periodic_3_Delaunay_triangulation_3(const Periodic_3_Delaunay_triangulation_3& other) : Core(other) {}
  Periodic_3_Delaunay_triangulation_3& operator=(Periodic_3_Delaunay_triangulation_3 other) {
    swap(other);
    return *this;
  }
  /// Exchanges the two triangulations in O(1); handles stay valid and change owner.
  void swap(Periodic_3_Delaunay_triangulation_3& other) { Core::swap(other); }
  /// Removes all points; the domain stays.
  void clear() {
    covering_.reset(gt_.covering_sheets()); // the one step that may allocate: first
    tds_.clear();
    init_tds();
    forget_hints();
  }

  // ---- Access ---------------------------------------------------------------------------

  const Geom_traits& geom_traits() const { return gt_; }
  const Tds& tds() const { return tds_; }
  /// The original domain `[a, a+c)^3` (its upper faces identified with its lower ones).
  const Iso_cuboid& domain() const { return gt_.get_domain(); }
  /// Sets the domain of an empty triangulation; throws std::logic_error if not empty.
  void set_domain(const Iso_cuboid& d) {
    if (number_of_vertices() != 0)
      throw std::logic_error("p3dt: set_domain() needs an empty triangulation");
    gt_.set_domain(d);
    init_tds();
  }

  /// {3,3,3} in the 27-sheeted covering of a cube (a cuboid's covering has more sheets on its
  /// short axes: Geom_traits::covering_sheets()), {1,1,1} in the 1-sheeted torus.
  Covering_sheets number_of_sheets() const { return covering_.sheets(); }
  bool is_1_cover() const { return covering_.is_1_cover(); }
  /// True if every later insertion is guaranteed to stay in 1 sheet (every edge is shorter than
  /// c/√6 — the paper's Lemma 4 — or was when the triangulation switched to 1 sheet).
  bool is_1_cover_guaranteed() const {
    return covering_.mode() == internal::Covering_mode::one_sheet_guaranteed;
  }
  /// The number of edges of the stored triangulation of length ≥ c/√6, counted with
  /// multiplicity over their incident cells (0 once the 1-sheet guarantee holds).
  std::size_t number_of_too_long_edge_incidences() const { return covering_.long_edge_incidences(); }

  size_type number_of_vertices() const { return tds_.number_of_vertices() / copies(); }
  size_type number_of_cells() const { return tds_.number_of_cells() / copies(); }
  size_type number_of_facets() const { return tds_.number_of_facets() / copies(); }
  size_type number_of_edges() const { return tds_.number_of_edges() / copies(); }
  size_type number_of_stored_vertices() const { return tds_.number_of_vertices(); }
  size_type number_of_stored_cells() const { return tds_.number_of_cells(); }
  size_type number_of_stored_facets() const { return tds_.number_of_facets(); }
  size_type number_of_stored_edges() const { return tds_.number_of_edges(); }
  /// 3 once a point is inserted, -2 when empty (as CGAL's).
  int dimension() const { return tds_.dimension(); }

  // ---- Geometric access -----------------------------------------------------------------

  /// The original of a vertex: itself for an original, the original point's vertex for a
  /// periodic copy in the covering.
  Vertex_handle original(Vertex_handle v) const { return Core::original(v); }
  /// The lift of vertex i of cell c: c uses the copy v->point() + get_offset(c, i)∘c.
  Offset get_offset(Cell_handle c, int i) const { return Core::get_offset(c, i); }
  /// (point, offset of the copy): the offset is zero for an original vertex.
  Periodic_point periodic_point(Vertex_handle v) const {
    return Periodic_point(v->point(), covering_.copy_shift_of(v->copy_index()));
  }
  Periodic_point periodic_point(Cell_handle c, int i) const {
    return Periodic_point(c->vertex(i)->point(), get_offset(c, i));
  }
  Periodic_segment periodic_segment(Cell_handle c, int i, int j) const {
    return {{periodic_point(c, i), periodic_point(c, j)}};
  }
  Periodic_segment periodic_segment(const Edge& e) const {
    return periodic_segment(e.first, e.second, e.third);
  }
  Periodic_triangle periodic_triangle(Cell_handle c, int i) const {
    return {{periodic_point(c, (i + 1) & 3), periodic_point(c, (i + 2) & 3),
             periodic_point(c, (i + 3) & 3)}};
  }
  Periodic_triangle periodic_triangle(const Facet& f) const {
    return periodic_triangle(f.first, f.second);
  }
  Periodic_tetrahedron periodic_tetrahedron(Cell_handle c) const {
    return {{periodic_point(c, 0), periodic_point(c, 1), periodic_point(c, 2), periodic_point(c, 3)}};
  }
  /// The point p + o∘c. A construction: rounded with an inexact kernel.
  Point construct_point(const Point& p, const Offset& o) const { return gt_.construct_point(p, o); }
  Point point(const Periodic_point& pp) const { return construct_point(pp.first, pp.second); }
  Point point(Cell_handle c, int i) const { return point(periodic_point(c, i)); }
  Segment segment(const Periodic_segment& s) const { return Segment(point(s[0]), point(s[1])); }
  Triangle triangle(const Periodic_triangle& t) const {
    return Triangle(point(t[0]), point(t[1]), point(t[2]));
  }
  Tetrahedron tetrahedron(const Periodic_tetrahedron& t) const {
    return Tetrahedron(point(t[0]), point(t[1]), point(t[2]), point(t[3]));
  }
  // CGAL 5.5's names for the same constructions.
  Segment construct_segment(const Periodic_segment& s) const { return segment(s); }
  Triangle construct_triangle(const Periodic_triangle& t) const { return triangle(t); }
  Tetrahedron construct_tetrahedron(const Periodic_tetrahedron& t) const { return tetrahedron(t); }
  /// The point of a vertex, translated to its copy in the covering (v->point() itself for an
  /// original).
  Point point(Vertex_handle v) const { return point(periodic_point(v)); }
  /// The offset of the copy a vertex stands for (zero for an original).
  Offset get_offset(Vertex_handle v) const { return covering_.copy_shift_of(v->copy_index()); }
  /// CGAL's name for original().
  Vertex_handle get_original_vertex(Vertex_handle v) const { return original(v); }

  /// The representative of p in the domain, computed exactly when p is already in the closed
  /// domain (a coordinate on an upper face becomes the lower one). Otherwise p is translated by
  /// a multiple of the edge length — rounded in floating point, so a point far outside may land
  /// a rounding error away from its exact image. Throws std::invalid_argument for a NaN or an
  /// infinite coordinate. For simulation codes whose particles drift out of the box.
  Point canonicalize_point(const Point& p) const { return Core::canonicalize_point(p); }

  // ---- Queries --------------------------------------------------------------------------

  /// Locates p (which must lie in the closed domain; throws std::invalid_argument otherwise).
  /// Returns a cell c and `lo` such that the lifted point p + lo∘c lies in the lifted
  /// tetrahedron periodic_tetrahedron(c), with the location type (VERTEX: li is the vertex;
  /// EDGE: li, lj are its vertices; FACET: li is the facet; CELL; EMPTY for no point).
  /// Thread-safe: writes nothing.
  Cell_handle locate(const Point& p, Offset& lo, Locate_type& lt, int& li, int& lj,
                     Cell_handle start = Cell_handle()) const;
  Cell_handle locate(const Point& p, Locate_type& lt, int& li, int& lj,
                     Cell_handle start = Cell_handle()) const {
    Offset lo;
    return locate(p, lo, lt, li, lj, start);
  }
  Cell_handle locate(const Point& p, Cell_handle start = Cell_handle()) const {
    Locate_type lt;
    int li, lj;
    return locate(p, lt, li, lj, start);
  }

  /// The (original) vertex nearest to p in the torus metric; null if empty. Thread-safe.
  Vertex_handle nearest_vertex(const Point& p, Cell_handle start = Cell_handle()) const;

  /// Theorem 2 of the paper: true iff the projection of the stored triangulation to the
  /// 1-sheeted torus is a simplicial complex (always true once in 1 sheet).
  bool is_triangulation_in_1_sheet() const {
    return number_of_vertices() != 0 && covering_.projection_is_simplicial_complex(core());
  }

  // ---- Insertion ------------------------------------------------------------------------

  /// Inserts p and returns its vertex; a point equal to an existing one (as a point of the
  /// torus) returns the existing vertex. A coordinate on an upper face of the domain is taken
  /// as the lower one. Throws std::invalid_argument, leaving the triangulation unchanged, if
  /// p has a NaN or infinite coordinate or lies outside the closed domain.
  ///
  /// Strong guarantee: if anything throws (std::bad_alloc), the triangulation of the torus is
  /// as before — in the covering, the copies already in are taken out again. One exception to
  /// "as stored before": an insertion that had to go from 1 sheet back to the covering and then
  /// failed returns to 1 sheet, or, if that too runs out of memory, keeps the same
  /// triangulation stored in the covering (cell handles are invalidated then). The optional
  /// switch from the covering to 1 sheet after an insertion is skipped, not reported, when
  /// memory runs out during it; a later insertion tries again.
  Vertex_handle insert(const Point& p, Cell_handle hint = Cell_handle()) {
    return insert_validated(this->validated_point(p, std::size_t(-1)), hint);
  }

  /// Inserts the points of [first, last) after sorting them along a space-filling curve
  /// (CGAL's spatial_sort, a biased randomised insertion order); returns the number of new
  /// vertices. All points are validated first: if any is invalid, std::invalid_argument names it
  /// and nothing is inserted. If the result is still in the covering, its projection is tried
  /// (Theorem 2): the result is 1-sheeted whenever that projection is a simplicial complex.
  /// The value type is Point, or std::pair<Point, Info> with a vertex base that has `info()`
  /// (the info of a point equal to an existing vertex replaces that vertex's info).
  ///
  /// If an insertion throws (std::bad_alloc, or the copy assignment of an Info), the
  /// exception propagates and the triangulation is valid and holds the points inserted before
  /// it (each insertion has the strong guarantee; a vertex whose Info assignment threw keeps a
  /// default-constructed Info). `is_large_point_set` is accepted for CGAL compatibility and
  /// ignored: there is no start-up cost to avoid. With a data structure tagged CGAL::Parallel_tag
  /// it runs on the threads of the current TBB arena, with the same result (doc/user_guide.md).
  template <class InputIterator>
  std::ptrdiff_t insert(InputIterator first, InputIterator last, bool is_large_point_set = false) {
    (void)is_large_point_set;
    auto always = [](double) { return true; };
    return insert_range(first, last, always);
  }

  /// As insert(first, last), reporting progress: `progress(f)` is called with the fraction f
  /// of the points done, about a thousand times and with 1.0 at the end. If it returns false,
  /// insertion stops there: the triangulation is valid and holds the points inserted so far
  /// (not a prefix of the input: the points go in along a space-filling curve), and the count
  /// of new vertices is returned. `progress` is anything callable as bool(double), e.g. a
  /// std::function<bool(double)>.
  template <class InputIterator, class Progress,
            class = std::enable_if_t<std::is_invocable_r_v<bool, Progress&, double>>>
  std::ptrdiff_t insert(InputIterator first, InputIterator last, Progress&& progress) {
    return insert_range(first, last, progress);
  }

  /// Converts to the 1-sheeted torus if the projection is a simplicial complex; returns
  /// whether the triangulation is now 1-sheeted. Invalidates cell handles on conversion.
  bool convert_to_1_sheeted_covering() {
    if (is_1_cover()) return true;
    if (number_of_vertices() == 0) return false;
    return covering_.try_convert_to_1_sheet(core());
  }

  // ---- Removal and motion (doc/dynamic.md) ----------------------------------------------

  /// Removes the point of v (an original, or any of its copies in the covering); the result is
  /// the Delaunay triangulation of the remaining points, with the same perturbation as
  /// insertion. Removing the last point empties the triangulation. A removal in 1 sheet that
  /// would break the simplicial complex goes back to the covering (invalidating cell handles);
  /// otherwise it invalidates the cells of v's star. Other vertex handles stay valid. After a
  /// removal, is_1_cover_guaranteed() is false (Lemma 4 only covers supersets): later
  /// insertions are verified. Strong guarantee: if it throws (std::bad_alloc, or an exact
  /// predicate), the triangulation is unchanged (a failure in the optional switch to 1 sheet
  /// afterwards is absorbed).
  void remove(Vertex_handle v);

  /// Removes the vertices of a range of Vertex_handles (duplicates allowed); returns how many
  /// were removed. If the result is in the covering, the simplicial-complex test (Theorem 2) is tried at the end.
  /// Each removal is atomic: if one throws, the removals before it (in the order of the
  /// vertices' addresses) are done, and the triangulation is valid.
  template <class InputIterator>
  size_type remove(InputIterator first, InputIterator last);

  /// Moves the point of v to p, keeping the Delaunay property: the same as remove(v) then
  /// insert(p), except that v's handle, and its info, survive (the vertex object is reused).
  /// p is wrapped into the domain with canonicalize_point() (a point that left the box comes
  /// back through the opposite face). If another vertex w already has p, v is removed and w is
  /// returned (CGAL's meaning); otherwise v is returned. Throws std::invalid_argument, with
  /// nothing changed, for a NaN or infinite coordinate. Strong guarantee: if it throws, v is
  /// still at its old point and nothing changed; v's handle and info survive either way.
  Vertex_handle move_point(Vertex_handle v, const Point& p);

  /// Bulk update for a time step: moves each vertex of a range of std::pair<Vertex_handle,
  /// Point> to its point (wrapped as in move_point; a vertex named twice goes to its last
  /// target), reusing what is still valid. All points are validated first (std::invalid_argument,
  /// nothing changed; in 1 sheet also for a handle that is not a vertex of this triangulation).
  /// In 1 sheet, all points are moved in place; the vertices of cells that turned over are
  /// moved back until every cell is positively oriented; the facets that are no longer locally
  /// Delaunay are flipped (Lawson's flips with the exact predicates); the vertices moved back
  /// then advance in rounds of flips, and those left go one by one through move_point(). When
  /// the flips get stuck or would be too many, the triangulation of the new points is rebuilt
  /// instead, still keeping the vertex objects (or, when fewer than one vertex in 16 moved,
  /// everything is put back and the movers go through move_point()). In the covering every vertex goes through
  /// move_point(). Vertex handles and their info survive; cell handles may not. Vertices sent
  /// to the same point merge as in move_point: a vertex sent onto the point of one that does
  /// not move is removed, and of several movers sent to one new point one stays (the first
  /// listed, unless the flips moved another one there first) and the others are removed. Returns the number of
  /// vertices that were not updated by the flips (moved one by one, or all moved vertices
  /// after a rebuild); motion_statistics() tells more.
  template <class InputIterator>
  size_type move_points(InputIterator first, InputIterator last);

  /// What the last move_points() did.
  struct Motion_statistics {
    size_type moved = 0;       ///< vertices whose point changed
    size_type one_by_one = 0;  ///< of those, moved by move_point() (all of them in the covering)
    size_type bad_facets = 0;  ///< facets not locally Delaunay once the points were moved
    size_type held_back = 0;   ///< vertices held back (a cell of theirs turned over, or the flips got stuck)
    size_type unstuck = 0;     ///< of those, held back to free the flips where they got stuck
    size_type flips_23 = 0, flips_32 = 0;
    bool rebuilt = false;      ///< the triangulation of the new points was built from scratch
    bool undone = false;       ///< the update in place was undone, every mover moved by move_point()
  };
  const Motion_statistics& motion_statistics() const { return motion_statistics_; }

  // ---- Memory layout --------------------------------------------------------------------

  /// Puts the cells in a spatial order in memory (the Morton order of their vertex 0 on a
  /// 1024³ grid over the domain). Insertion leaves neighbouring cells far apart in memory;
  /// sorted, they mostly lie within a few pages of each other, and what goes from cell to cell
  /// (a move_points() time step) waits less on memory. Costs a fraction of a range insertion,
  /// and the cells' memory twice while it runs: worth it before a run of time steps
  /// (doc/dynamic.md has the figures). The triangulation does not change;
  /// invalidates every cell handle (vertex handles and their info stay). If it throws
  /// (std::bad_alloc, or a cell info's copy), nothing changed.
  void spatially_sort_cells() {
    std::array<double, 3> lo, c;
    this->domain_in_double(lo, c);
    if (dimension() == 3) internal::sort_cells_spatially(tds_, lo, c);
  }

  // ---- Iteration ------------------------------------------------------------------------
  // The stored simplices (27 translates of each in the covering) and the unique ones (each
  // simplex of the torus once). All come with handles; get_offset() places them.

  Vertex_iterator vertices_begin() const { return tds_.vertices_begin(); }
  Vertex_iterator vertices_end() const { return tds_.vertices_end(); }
  Cell_iterator cells_begin() const { return tds_.cells_begin(); }
  Cell_iterator cells_end() const { return tds_.cells_end(); }
  Edge_iterator edges_begin() const { return tds_.edges_begin(); }
  Edge_iterator edges_end() const { return tds_.edges_end(); }
  Facet_iterator facets_begin() const { return tds_.facets_begin(); }
  Facet_iterator facets_end() const { return tds_.facets_end(); }

  Unique_vertex_iterator unique_vertices_begin() const {
    return CGAL::filter_iterator(vertices_end(), Not_original(), vertices_begin());
  }
  Unique_vertex_iterator unique_vertices_end() const {
    return CGAL::filter_iterator(vertices_end(), Not_original());
  }
  Unique_cell_iterator unique_cells_begin() const {
    return CGAL::filter_iterator(cells_end(), Not_canonical{this}, cells_begin());
  }
  Unique_cell_iterator unique_cells_end() const {
    return CGAL::filter_iterator(cells_end(), Not_canonical{this});
  }
  Unique_edge_iterator unique_edges_begin() const {
    return CGAL::filter_iterator(edges_end(), Not_canonical{this}, edges_begin());
  }
  Unique_edge_iterator unique_edges_end() const {
    return CGAL::filter_iterator(edges_end(), Not_canonical{this});
  }
  Unique_facet_iterator unique_facets_begin() const {
    return CGAL::filter_iterator(facets_end(), Not_canonical{this}, facets_begin());
  }
  Unique_facet_iterator unique_facets_end() const {
    return CGAL::filter_iterator(facets_end(), Not_canonical{this});
  }

  // Ranges of handles (the iterators dereference to handles, as CGAL's *_handles() ranges).
  using Vertex_handles = CGAL::Iterator_range<CGAL::Prevent_deref<Vertex_iterator>>;
  using Cell_handles = CGAL::Iterator_range<CGAL::Prevent_deref<Cell_iterator>>;
  using Unique_vertex_handle_iterator =
      CGAL::Filter_iterator<CGAL::Prevent_deref<Vertex_iterator>, Not_original>;
  using Unique_cell_handle_iterator =
      CGAL::Filter_iterator<CGAL::Prevent_deref<Cell_iterator>, Not_canonical>;
  using Unique_vertex_handles = CGAL::Iterator_range<Unique_vertex_handle_iterator>;
  using Unique_cell_handles = CGAL::Iterator_range<Unique_cell_handle_iterator>;

  Vertex_handles vertex_handles() const { return Vertex_handles(vertices_begin(), vertices_end()); }
  Cell_handles cell_handles() const { return Cell_handles(cells_begin(), cells_end()); }
  CGAL::Iterator_range<Edge_iterator> edges() const { return {edges_begin(), edges_end()}; }
  CGAL::Iterator_range<Facet_iterator> facets() const { return {facets_begin(), facets_end()}; }
  /// Each vertex (original) and each cell of the torus once, as handles.
  Unique_vertex_handles unique_vertex_handles() const {
    using P = CGAL::Prevent_deref<Vertex_iterator>;
    return Unique_vertex_handles(CGAL::filter_iterator(P(vertices_end()), Not_original(), P(vertices_begin())),
                                 CGAL::filter_iterator(P(vertices_end()), Not_original()));
  }
  Unique_cell_handles unique_cell_handles() const {
    using P = CGAL::Prevent_deref<Cell_iterator>;
    return Unique_cell_handles(CGAL::filter_iterator(P(cells_end()), Not_canonical{this}, P(cells_begin())),
                               CGAL::filter_iterator(P(cells_end()), Not_canonical{this}));
  }
  CGAL::Iterator_range<Unique_edge_iterator> unique_edges() const {
    return {unique_edges_begin(), unique_edges_end()};
  }
  CGAL::Iterator_range<Unique_facet_iterator> unique_facets() const {
    return {unique_facets_begin(), unique_facets_end()};
  }

  /// True for the one stored translate of each simplex of the torus that the unique
  /// iterators report (every stored simplex in 1 sheet).
  using Core::is_canonical;

  /// The full validity test, exact: the data structure, positive orientation of every cell, consistent
  /// offsets across every facet, the (perturbed) empty-sphere property across every facet, the
  /// covering's bookkeeping, and in 1 sheet the simplicial-complex property.
  bool is_valid(bool verbose = false) const;

private:
  template <class G, class T> friend std::ostream& operator<<(std::ostream&, const Periodic_3_Delaunay_triangulation_3<G, T>&);
  template <class G, class T> friend std::istream& operator>>(std::istream&, Periodic_3_Delaunay_triangulation_3<G, T>&);

  Core& core() { return *this; }
  const Core& core() const { return *this; }
  size_type copies() const { return size_type(covering_.copies()); }
  void init_tds() {
    tds_.set_dimension(-2); // 3 from the first point on
    covering_.reset(gt_.covering_sheets());
    this->reset_grid();
  }

  // Insertion (internal/Periodic_3_Delaunay_triangulation_3_insert.h).
  Vertex_handle insert_validated(const Point& q, Cell_handle hint);
  Vertex_handle insert_located(const Point& q, Cell_handle hint);
  template <class InputIterator, class Progress>
  std::ptrdiff_t insert_range(InputIterator first, InputIterator last, Progress& progress);
  template <class Info, class Progress>
  class Range_insertion; // internal/Range_insertion.h
  Vertex_handle insert_first(const Point& q);
  static const std::vector<std::array<int, 4>>& lattice_cube_cut();
  void build_lattice_cells(const std::vector<Vertex_handle>& vertex, const internal::Sheets& h);
  Vertex_handle build_first_lattice(const Point& q, const internal::Sheets& h, int n);
  Vertex_handle insert_in_covering(const Point& q, Cell_handle hint);
  void insert_copies(const Point& q, Cell_handle c, const Offset& kq, Vertex_handle reuse);

  // Removal and motion (internal/Periodic_3_Delaunay_triangulation_3_dynamic.h).
  bool replace_original(Vertex_handle v, const Point* q, bool may_lift = true);
  bool replace_in_1_sheet(Vertex_handle v, const Point* q);
  void replace_in_covering(Vertex_handle v, const Point* q);
  Cell_handle start_of_motion(Vertex_handle v, const Point& q) const;
  void stored_copies(Vertex_handle v, std::vector<Vertex_handle>& out) const;
  void move_one_by_one(std::vector<std::pair<Vertex_handle, Point>>& moves);
  bool rebuild_keeping_vertices(const std::vector<Vertex_handle>& verts, const std::vector<Point>& new_point,
                                const std::vector<char>& moved, const std::vector<std::size_t>& rank);

  // The workers, each with its own scratch state.
  internal::Star_builder<Core> builder_;
  internal::Vertex_removal<Core> remover_;
  internal::Flip_repair<Core> flips_;
  Motion_statistics motion_statistics_;
};

/// Writes the domain, the covering state, the points and the cells with their offsets.
template <class Gt, class Tds>
std::ostream& operator<<(std::ostream& os, const Periodic_3_Delaunay_triangulation_3<Gt, Tds>& t);
/// Reads what operator<< wrote, replacing t. Throws std::runtime_error on malformed or
/// inconsistent input and leaves t unchanged then.
template <class Gt, class Tds>
std::istream& operator>>(std::istream& is, Periodic_3_Delaunay_triangulation_3<Gt, Tds>& t);

} // namespace p3dt

#include <p3dt/internal/Periodic_3_Delaunay_triangulation_3_insert.h>
#include <p3dt/internal/Range_insertion.h>
#include <p3dt/internal/Periodic_3_Delaunay_triangulation_3_queries.h>
#include <p3dt/internal/Periodic_3_Delaunay_triangulation_3_dynamic.h>
#include <p3dt/internal/Triangulation_io.h>

#endif // P3DT_PERIODIC_3_DELAUNAY_TRIANGULATION_3_H
