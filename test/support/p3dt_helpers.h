// Shared helpers of the p3dt tests: the canonical form of a p3dt triangulation (comparable
// with the oracle's, see oracle.h), exact geometric checks written independently of the
// library's is_valid(), point generators (dyadic random sets, lattices, cospherical sets) and
// the run-wide count of oracle comparisons.
//
// Header-only, test code only; clarity over speed.
#ifndef P3DT_TEST_SUPPORT_P3DT_HELPERS_H
#define P3DT_TEST_SUPPORT_P3DT_HELPERS_H

#include "support/oracle.h"
#include "support/scale.h"

#include <p3dt/Periodic_3_Delaunay_triangulation_3.h>

#include <CGAL/Exact_rational.h>
#include <CGAL/NT_converter.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <iostream>
#include <iterator>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace p3dt_test {

using Gt = p3dt::Periodic_3_Delaunay_triangulation_traits_3<Kernel>;
using T = p3dt::Periodic_3_Delaunay_triangulation_3<Gt>;
// The same with an int in each vertex (tests of handles and their info).
using Info_vb = CGAL::Triangulation_vertex_base_with_info_3<
    int, Gt, CGAL::Triangulation_vertex_base_3<Gt, p3dt::Periodic_3_triangulation_ds_vertex_base_3<>>>;
using Info_cb = CGAL::Triangulation_cell_base_3<Gt, p3dt::Periodic_3_triangulation_ds_cell_base_3<>>;
using Ti = p3dt::Periodic_3_Delaunay_triangulation_3<Gt, CGAL::Triangulation_data_structure_3<Info_vb, Info_cb>>;
using Exact = CGAL::Exact_rational;

// ---- Domains ------------------------------------------------------------------------------

// The box [a, a+c·ratio) (the same a on every axis); a cube [a, a+c)^3 unless a ratio is not 1.
struct Domain {
  double a = 0;
  double c = 1;
  std::array<double, 3> ratio{{1, 1, 1}}; // the edges are c·ratio: a cuboid unless all are 1
  double edge(int axis) const { return c * ratio[std::size_t(axis)]; }
  std::array<double, 3> edges() const { return {edge(0), edge(1), edge(2)}; }
  double volume() const { return edge(0) * edge(1) * edge(2); }
  double longest() const { return std::max({edge(0), edge(1), edge(2)}); }
  Gt::Iso_cuboid_3 iso() const { return Gt::Iso_cuboid_3(a, a, a, a + edge(0), a + edge(1), a + edge(2)); }
  std::array<double, 3> corner() const { return {a, a, a}; }
  std::string name() const {
    std::ostringstream s;
    if (ratio == std::array<double, 3>{{1, 1, 1}})
      s << "[" << a << "," << a + c << ")^3";
    else
      s << "[" << a << "," << a + edge(0) << ")x[" << a << "," << a + edge(1) << ")x[" << a << "," << a + edge(2) << ")";
    return s.str();
  }
};

inline const Domain unit_cube{0.0, 1.0};
inline const Domain big_cube{-50.0, 100.0};

// ---- Point generators ---------------------------------------------------------------------

// n distinct points a + c∘m/2^20 (m integer in [0, 2^20) per axis) in the box with lower
// corner a and edge lengths c: the periodic copies p + c∘t are exact in double for the
// domains used here, so the oracle accepts them. The 20 bits come straight from mt19937,
// which is portable.
inline std::vector<Point_3> random_dyadic_box_points(std::size_t n, const std::array<double, 3>& a,
                                                     const std::array<double, 3>& c, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::set<std::array<std::uint32_t, 3>> seen;
  std::vector<Point_3> pts;
  const double s = 1.0 / 1048576.0;
  while (pts.size() < n) {
    std::array<std::uint32_t, 3> m;
    for (auto& mi : m) mi = static_cast<std::uint32_t>(rng() >> 12);
    if (!seen.insert(m).second) continue;
    pts.emplace_back(a[0] + c[0] * (m[0] * s), a[1] + c[1] * (m[1] * s), a[2] + c[2] * (m[2] * s));
  }
  return pts;
}

// The same in the box d.
inline std::vector<Point_3> random_dyadic_points(std::size_t n, const Domain& d, std::uint32_t seed) {
  return random_dyadic_box_points(n, d.corner(), d.edges(), seed);
}

// n distinct dyadic points in the small cube [centre - r, centre + r)^3 (r = c*2^-b).
inline std::vector<Point_3> dyadic_cluster(std::size_t n, const Point_3& centre, double r, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::set<std::array<std::uint32_t, 3>> seen;
  std::vector<Point_3> pts;
  const double s = 1.0 / 1024.0;
  while (pts.size() < n) {
    std::array<std::uint32_t, 3> m;
    for (auto& mi : m) mi = static_cast<std::uint32_t>(rng() >> 22);  // 10 bits
    if (!seen.insert(m).second) continue;
    pts.emplace_back(centre.x() + r * (2 * (m[0] * s) - 1), centre.y() + r * (2 * (m[1] * s) - 1),
                     centre.z() + r * (2 * (m[2] * s) - 1));
  }
  return pts;
}

// The grid of k[0] × k[1] × k[2] points a + (c_x/k[0]·i, c_y/k[1]·j, c_z/k[2]·l) (exact when
// each c/k is dyadic).
inline std::vector<Point_3> box_grid(const std::array<int, 3>& k, const Domain& d) {
  std::vector<Point_3> pts;
  const double sx = d.edge(0) / k[0], sy = d.edge(1) / k[1], sz = d.edge(2) / k[2];
  for (int i = 0; i < k[0]; ++i)
    for (int j = 0; j < k[1]; ++j)
      for (int l = 0; l < k[2]; ++l) pts.emplace_back(d.a + sx * i, d.a + sy * j, d.a + sz * l);
  return pts;
}

// The k^3 grid a + (c/k)*(i,j,l) (exact when c/k is dyadic).
inline std::vector<Point_3> cubic_grid(int k, const Domain& d) { return box_grid({k, k, k}, d); }

// Body-centred cubic lattice: the k^3 grid plus the centre of every grid cube.
inline std::vector<Point_3> bcc_lattice(int k, const Domain& d) {
  std::vector<Point_3> pts = cubic_grid(k, d);
  const double sx = d.edge(0) / k, sy = d.edge(1) / k, sz = d.edge(2) / k;
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j)
      for (int l = 0; l < k; ++l) pts.emplace_back(d.a + sx * (i + 0.5), d.a + sy * (j + 0.5), d.a + sz * (l + 0.5));
  return pts;
}

// Face-centred cubic lattice: the k^3 grid plus the centre of every face of every grid cube.
inline std::vector<Point_3> fcc_lattice(int k, const Domain& d) {
  std::vector<Point_3> pts = cubic_grid(k, d);
  const double sx = d.edge(0) / k, sy = d.edge(1) / k, sz = d.edge(2) / k;
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j)
      for (int l = 0; l < k; ++l) {
        pts.emplace_back(d.a + sx * (i + 0.5), d.a + sy * (j + 0.5), d.a + sz * l);
        pts.emplace_back(d.a + sx * (i + 0.5), d.a + sy * j, d.a + sz * (l + 0.5));
        pts.emplace_back(d.a + sx * i, d.a + sy * (j + 0.5), d.a + sz * (l + 0.5));
      }
  return pts;
}

// All sign changes and permutations of the integer vectors v (each with |v| = R) scaled by
// `unit` and added to `centre`: points exactly on the sphere of radius R*unit (dyadic unit).
inline std::vector<Point_3> cospherical_points(const Point_3& centre, double unit,
                                               const std::vector<std::array<int, 3>>& v) {
  std::set<Point_3> out;
  for (std::array<int, 3> w : v) {
    std::sort(w.begin(), w.end());
    do {
      for (int sx = -1; sx <= 1; sx += 2)
        for (int sy = -1; sy <= 1; sy += 2)
          for (int sz = -1; sz <= 1; sz += 2)
            out.insert(Point_3(centre.x() + unit * sx * w[0], centre.y() + unit * sy * w[1],
                               centre.z() + unit * sz * w[2]));
    } while (std::next_permutation(w.begin(), w.end()));
  }
  return std::vector<Point_3>(out.begin(), out.end());
}

template <class V>
V shuffled(V v, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::shuffle(v.begin(), v.end(), rng);
  return v;
}

// The representative in [a, a+c) of a coordinate in [a, a+c] (the upper face is the lower).
inline Point_3 wrap_upper_faces(const Point_3& p, const Domain& d) {
  auto w = [&](double x) { return x == d.a + d.c ? d.a : x; };
  return Point_3(w(p.x()), w(p.y()), w(p.z()));
}

// ---- Point ids and canonical forms ------------------------------------------------------

// point -> index in the reference point list (the oracle's ids).
template <class Point = Point_3>
class Point_ids {
public:
  Point_ids() = default;
  explicit Point_ids(const std::vector<Point>& pts) {
    for (std::size_t i = 0; i < pts.size(); ++i) add(pts[i], static_cast<int>(i));
  }
  void add(const Point& p, int id) {
    if (!ids_.emplace(p, id).second) throw std::logic_error("Point_ids: duplicate point");
  }
  int operator()(const Point& p) const {
    const auto it = ids_.find(p);
    if (it == ids_.end()) {
      std::ostringstream s;
      s.precision(17);
      s << "Point_ids: the triangulation has a point that was not inserted: " << p;
      throw std::logic_error(s.str());
    }
    return it->second;
  }
  std::size_t size() const { return ids_.size(); }

private:
  std::map<Point, int> ids_;
};

// The canonical form of a p3dt triangulation, from its unique cells (one stored translate per
// cell of the torus) and periodic_tetrahedron(). The handles are taken from the iterators'
// base(): see Api.HandleRangesYieldHandles.
template <class Tr, class IdOf>
Canonical_triangulation canonical_form(const Tr& t, const IdOf& id_of) {
  std::vector<Canonical_cell> cells;
  for (auto it = t.unique_cells_begin(); it != t.unique_cells_end(); ++it) {
    const auto tet = t.periodic_tetrahedron(it.base());
    Canonical_cell cell;
    for (int j = 0; j < 4; ++j)
      cell[j] = Periodic_vertex{id_of(tet[j].first), Int3{tet[j].second.x(), tet[j].second.y(), tet[j].second.z()}};
    cells.push_back(canonicalize(cell));
  }
  return sorted_unique(std::move(cells));
}

inline Canonical_triangulation canonical_form(const T& t, const std::vector<Point_3>& pts) {
  return canonical_form(t, Point_ids<>(pts));
}

// Short description of how two canonical triangulations differ.
inline std::string difference(const Canonical_triangulation& x, const Canonical_triangulation& y,
                              const char* xname = "expected", const char* yname = "p3dt") {
  std::vector<Canonical_cell> only_x, only_y;
  std::set_difference(x.begin(), x.end(), y.begin(), y.end(), std::back_inserter(only_x));
  std::set_difference(y.begin(), y.end(), x.begin(), x.end(), std::back_inserter(only_y));
  std::ostringstream os;
  os << x.size() << " vs " << y.size() << " cells; " << only_x.size() << " only in " << xname << ", "
     << only_y.size() << " only in " << yname;
  if (!only_x.empty()) os << "; e.g. " << xname << " " << only_x.front();
  if (!only_y.empty()) os << "; e.g. " << yname << " " << only_y.front();
  return os.str();
}

// ---- Run-wide statistics ------------------------------------------------------------------

// Each ctest test is its own process, so these are printed when the process ends (run the
// p3dt_tests executable directly for the totals of the whole suite).
struct Comparison_stats {
  std::size_t oracle_comparisons = 0;
  std::size_t oracle_cells = 0;
  std::size_t cgal_comparisons = 0;
  std::size_t cgal_cells = 0;
};
inline Comparison_stats& stats() {
  static Comparison_stats s;
  return s;
}

class Stats_printer : public ::testing::Environment {
public:
  void TearDown() override {
    const Comparison_stats& s = stats();
    if (s.oracle_comparisons + s.cgal_comparisons == 0) return;
    std::cout << "[p3dt stats] oracle comparisons: " << s.oracle_comparisons
              << ", cells compared with the oracle: " << s.oracle_cells
              << "; CGAL comparisons: " << s.cgal_comparisons << ", cells compared with CGAL: " << s.cgal_cells
              << std::endl;
  }
};
inline ::testing::Environment* const stats_printer = ::testing::AddGlobalTestEnvironment(new Stats_printer);

// The oracle's triangulation of pts (which must lie in the half-open domain, distinct).
inline Canonical_triangulation oracle_of(const std::vector<Point_3>& pts, const Domain& d) {
  return oracle_delaunay(pts, d.corner(), d.c);
}

// Compares p3dt's canonical form with the oracle's; counts the comparison.
inline ::testing::AssertionResult same_as_oracle(const Canonical_triangulation& p3dt_form,
                                                 const Canonical_triangulation& oracle) {
  ++stats().oracle_comparisons;
  stats().oracle_cells += oracle.size();
  if (p3dt_form == oracle) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "p3dt differs from the oracle: " << difference(oracle, p3dt_form, "oracle");
}

// ---- Independent exact checks -------------------------------------------------------------

template <class Tr>
std::size_t copies_of(const Tr& t) {
  const auto h = t.number_of_sheets();
  return std::size_t(h[0]) * std::size_t(h[1]) * std::size_t(h[2]);
}

// "edge criterion" (1 sheet with the guarantee: at some point no edge was long), "SC test"
// (1 sheet by the simplicial-complex test alone, long edges remain) or "covering".
template <class Tr>
std::string how_reached(const Tr& t) {
  if (t.is_1_cover_guaranteed()) return "edge criterion";
  if (t.is_1_cover()) return "SC test";
  return "covering";
}

// The domain's exact edge lengths (cx, cy, cz).
template <class Tr>
std::array<Exact, 3> exact_edge_lengths(const Tr& t) {
  CGAL::NT_converter<typename Tr::FT, Exact> to_exact;
  std::array<Exact, 3> c;
  for (int a = 0; a < 3; ++a) c[a] = to_exact(t.domain().max_coord(a)) - to_exact(t.domain().min_coord(a));
  return c;
}

// Exact lifted coordinates p + k∘c of vertex i of stored cell ch.
template <class Tr>
std::array<Exact, 3> exact_lifted(const Tr& t, typename Tr::Cell_handle ch, int i) {
  const auto pp = t.periodic_point(ch, i);
  CGAL::NT_converter<typename Tr::FT, Exact> to_exact;
  const std::array<Exact, 3> c = exact_edge_lengths(t);
  return {to_exact(pp.first.x()) + Exact(pp.second.x()) * c[0], to_exact(pp.first.y()) + Exact(pp.second.y()) * c[1],
          to_exact(pp.first.z()) + Exact(pp.second.z()) * c[2]};
}

// Exact sum of the signed volumes of the stored cells (each from its exact lifted vertices).
template <class Tr>
Exact exact_stored_volume(const Tr& t) {
  Exact total(0);
  for (auto ch = t.cells_begin(); ch != t.cells_end(); ++ch) {
    std::array<std::array<Exact, 3>, 4> q;
    for (int i = 0; i < 4; ++i) q[i] = exact_lifted(t, ch, i);
    Exact m[3][3];
    for (int r = 0; r < 3; ++r)
      for (int a = 0; a < 3; ++a) m[r][a] = q[r + 1][a] - q[0][a];
    const Exact det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                      m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                      m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    total += det / Exact(6);
  }
  return total;
}

// An independent local-Delaunay check across every facet of every stored cell, with the
// library's exact lifted predicates but its own frame bookkeeping: the neighbour's opposite
// vertex is brought into the cell's frame through the three shared vertices (which must agree),
// every cell must be positively oriented and the unperturbed in-sphere test must never say
// ON_POSITIVE_SIDE. Counts the cospherical facets (decided by the perturbation).
struct Local_delaunay_report {
  std::size_t facets = 0;
  std::size_t cospherical = 0;
};

template <class Tr>
::testing::AssertionResult locally_delaunay(const Tr& t, Local_delaunay_report* report = nullptr) {
  using Offset = typename Tr::Offset;
  const auto& pred = t.geom_traits().lifted_predicates();
  Local_delaunay_report rep;
  for (auto ch = t.cells_begin(); ch != t.cells_end(); ++ch) {
    std::array<Offset, 4> k;
    for (int i = 0; i < 4; ++i) k[i] = t.get_offset(ch, i);
    auto P = [&](int i) -> const typename Tr::Point& { return ch->vertex(i)->point(); };
    if (pred.orientation(P(0), k[0], P(1), k[1], P(2), k[2], P(3), k[3]) != CGAL::POSITIVE)
      return ::testing::AssertionFailure() << "a stored cell is not positively oriented";
    for (int i = 0; i < 4; ++i) {
      const auto n = ch->neighbor(i);
      if (!n->has_neighbor(ch)) return ::testing::AssertionFailure() << "neighbour relation is not symmetric";
      const int mi = n->index(ch);
      bool have_shift = false;
      Offset shift;
      for (int j = 0; j < 4; ++j) {
        if (j == i) continue;
        int jn = -1;
        if (!n->has_vertex(ch->vertex(j), jn))
          return ::testing::AssertionFailure() << "neighbours do not share the facet's vertices";
        const Offset s = k[j] - t.get_offset(n, jn);
        if (have_shift && s != shift)
          return ::testing::AssertionFailure() << "the lifts of a shared facet do not differ by one translation";
        shift = s;
        have_shift = true;
      }
      const Offset km = t.get_offset(n, mi) + shift;
      const CGAL::Oriented_side side =
          pred.side_of_oriented_sphere(P(0), k[0], P(1), k[1], P(2), k[2], P(3), k[3], n->vertex(mi)->point(), km);
      ++rep.facets;
      if (side == CGAL::ON_POSITIVE_SIDE)
        return ::testing::AssertionFailure() << "a facet is not locally Delaunay: the opposite vertex "
                                             << n->vertex(mi)->point() << " + " << km
                                             << " is strictly inside a cell's circumsphere";
      if (side == CGAL::ON_ORIENTED_BOUNDARY) ++rep.cospherical;
    }
  }
  if (report) *report = rep;
  return ::testing::AssertionSuccess();
}

// The library's counts, the unique iterators' counts and the stored counts agree, and
// V - E + F - C = 0.
template <class Tr>
::testing::AssertionResult consistent_counts(const Tr& t) {
  const std::size_t copies = copies_of(t);
  const std::size_t V = t.number_of_vertices(), E = t.number_of_edges(), F = t.number_of_facets(),
                    C = t.number_of_cells();
  const std::size_t uV = std::size_t(std::distance(t.unique_vertices_begin(), t.unique_vertices_end()));
  const std::size_t uE = std::size_t(std::distance(t.unique_edges_begin(), t.unique_edges_end()));
  const std::size_t uF = std::size_t(std::distance(t.unique_facets_begin(), t.unique_facets_end()));
  const std::size_t uC = std::size_t(std::distance(t.unique_cells_begin(), t.unique_cells_end()));
  std::ostringstream why;
  if (uV != V || uE != E || uF != F || uC != C)
    why << "unique iterators visit V,E,F,C = " << uV << "," << uE << "," << uF << "," << uC
        << " but the counts say " << V << "," << E << "," << F << "," << C << "; ";
  if (t.number_of_stored_vertices() != copies * uV || t.number_of_stored_edges() != copies * uE ||
      t.number_of_stored_facets() != copies * uF || t.number_of_stored_cells() != copies * uC)
    why << "stored counts are not " << copies << " times the unique ones; ";
  if (long(V) - long(E) + long(F) - long(C) != 0) why << "library counts: V-E+F-C != 0; ";
  if (long(uV) - long(uE) + long(uF) - long(uC) != 0) why << "unique iterators: V-E+F-C != 0; ";
  if (why.str().empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << why.str();
}

// The face counts of the torus from the oracle match the library's.
template <class Tr>
::testing::AssertionResult counts_match_oracle(const Tr& t, const Canonical_triangulation& oracle) {
  const std::size_t V = canonical_faces<1>(oracle).size(), E = canonical_faces<2>(oracle).size(),
                    F = canonical_faces<3>(oracle).size(), C = oracle.size();
  if (t.number_of_vertices() == V && t.number_of_edges() == E && t.number_of_facets() == F &&
      t.number_of_cells() == C)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "oracle V,E,F,C = " << V << "," << E << "," << F << "," << C << "; p3dt "
                                       << t.number_of_vertices() << "," << t.number_of_edges() << ","
                                       << t.number_of_facets() << "," << t.number_of_cells();
}

// is_valid(), re-run verbosely (to stderr) when it fails.
template <class Tr>
::testing::AssertionResult valid(const Tr& t) {
  if (t.is_valid()) return ::testing::AssertionSuccess();
  t.is_valid(true);
  return ::testing::AssertionFailure() << "is_valid() is false (see stderr)";
}

// How many cells, in the order the data structure iterates them, have a smaller Morton key
// (internal/Cell_layout.h) than the cell before: 0 once spatially_sort_cells() has run.
template <class Tr>
std::size_t morton_descents(const Tr& t) {
  const auto& d = t.domain();
  const std::array<double, 3> lo = {d.xmin(), d.ymin(), d.zmin()};
  const std::array<double, 3> len = {d.xmax() - d.xmin(), d.ymax() - d.ymin(), d.zmax() - d.zmin()};
  std::uint32_t last = 0;
  std::size_t descents = 0;
  for (auto c = t.tds().cells_begin(); c != t.tds().cells_end(); ++c) {
    const std::uint32_t key = p3dt::internal::morton_key(c, lo, len);
    descents += key < last;
    last = key;
  }
  return descents;
}

// Inserts the points one by one, checking is_valid() after each insertion (under
// P3DT_TEST_SCALE after a share of them: check_after_step()) and that insert() returns an
// original vertex.
template <class Tr, class Points>
::testing::AssertionResult insert_one_by_one(Tr& t, const Points& pts) {
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto v = t.insert(pts[i]);
    if (t.original(v) != v)
      return ::testing::AssertionFailure() << "insert() returned a copy for point #" << i << " (" << pts[i] << ")";
    if (check_after_step(i, pts.size()) && !t.is_valid())
      return ::testing::AssertionFailure() << "invalid after inserting point #" << i << " (" << pts[i] << ")";
  }
  return ::testing::AssertionSuccess();
}

// Theorem 2's condition, decided on a canonical triangulation (the oracle's): no cell uses a
// point twice and no two edges join the same two points with different relative offsets.
inline bool projection_is_simplicial_complex(const Canonical_triangulation& cells) {
  std::map<std::pair<int, int>, Int3> edge;
  for (const Canonical_cell& cell : cells)
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const Periodic_vertex& u = cell[i].id < cell[j].id ? cell[i] : cell[j];
        const Periodic_vertex& w = cell[i].id < cell[j].id ? cell[j] : cell[i];
        if (u.id == w.id) return false;
        const auto r = edge.emplace(std::make_pair(u.id, w.id), w.k - u.k);
        if (!r.second && r.first->second != w.k - u.k) return false;
      }
  return true;
}

// The paper's long edges (length >= c_min/sqrt(6), i.e. 6|d|^2 >= c_min^2, c_min the shortest
// edge of the domain), counted exactly over the unique edges, independently of the library's
// bookkeeping.
template <class Tr>
std::size_t count_long_edges_exactly(const Tr& t) {
  const std::array<Exact, 3> cs = exact_edge_lengths(t);
  const Exact c = std::min({cs[0], cs[1], cs[2]});
  std::size_t n = 0;
  for (auto it = t.unique_edges_begin(); it != t.unique_edges_end(); ++it) {
    const auto p = exact_lifted(t, it->first, it->second), q = exact_lifted(t, it->first, it->third);
    Exact d2(0);
    for (int a = 0; a < 3; ++a) d2 += (q[a] - p[a]) * (q[a] - p[a]);
    if (Exact(6) * d2 >= c * c) ++n;
  }
  return n;
}

}  // namespace p3dt_test

#endif  // P3DT_TEST_SUPPORT_P3DT_HELPERS_H
