// The public interface of Periodic_3_Delaunay_triangulation_3: explicit instantiation (every
// member compiles), another kernel (EPECK), vertex info, rejected inputs, the upper faces,
// locate, nearest_vertex, copy / assignment / swap / clear, stream round trips and corrupt
// streams, canonicalize_point and the domain's preconditions.

#include "support/p3dt_helpers.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace p3dt_api_test {

using p3dt_test::Gt;
using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;
using Gt_exact = p3dt::Periodic_3_Delaunay_triangulation_traits_3<Epeck>;
using T_exact = p3dt::Periodic_3_Delaunay_triangulation_3<Gt_exact>;

using Info_vb = CGAL::Triangulation_vertex_base_with_info_3<
    int, Gt, CGAL::Triangulation_vertex_base_3<Gt, p3dt::Periodic_3_triangulation_ds_vertex_base_3<>>>;
using Info_cb = CGAL::Triangulation_cell_base_3<Gt, p3dt::Periodic_3_triangulation_ds_cell_base_3<>>;
using Info_tds = CGAL::Triangulation_data_structure_3<Info_vb, Info_cb>;
using T_info = p3dt::Periodic_3_Delaunay_triangulation_3<Gt, Info_tds>;

}  // namespace p3dt_api_test

// Every member function is compiled, for the default data structure, one with vertex info and
// the exact-constructions kernel.
template class p3dt::Periodic_3_Delaunay_triangulation_3<p3dt_test::Gt>;
template class p3dt::Periodic_3_Delaunay_triangulation_3<p3dt_test::Gt, p3dt_api_test::Info_tds>;
template class p3dt::Periodic_3_Delaunay_triangulation_3<p3dt_api_test::Gt_exact>;

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::triangulation_api_tests {

using namespace p3dt_api_test;

namespace {

// A triangulation together with its points, for "unchanged" checks.
struct Snapshot {
  Canonical_triangulation form;
  std::size_t vertices = 0;
  T::Covering_sheets sheets{};
  bool guaranteed = false;
};

Snapshot snapshot(const T& t, const Point_ids<>& ids) {
  return {canonical_form(t, ids), t.number_of_vertices(), t.number_of_sheets(), t.is_1_cover_guaranteed()};
}

::testing::AssertionResult unchanged(const T& t, const Point_ids<>& ids, const Snapshot& before) {
  if (!t.is_valid()) return ::testing::AssertionFailure() << "no longer valid";
  const Snapshot now = snapshot(t, ids);
  if (now.vertices != before.vertices) return ::testing::AssertionFailure() << "the number of vertices changed";
  if (now.sheets != before.sheets || now.guaranteed != before.guaranteed)
    return ::testing::AssertionFailure() << "the covering state changed";
  if (now.form != before.form) return ::testing::AssertionFailure() << "the triangulation changed";
  return ::testing::AssertionSuccess();
}

std::string coordinates(const Point_3& p) {
  std::ostringstream s;
  s.precision(17);
  s << '(' << p.x() << ", " << p.y() << ", " << p.z() << ')';
  return s.str();
}

// The two states the API is exercised in: a 27-sheeted covering and a 1-sheeted torus.
struct State {
  const char* name;
  Domain domain;
  std::vector<Point_3> points;
};
std::vector<State> states() {
  return {{"covering", unit_cube, random_dyadic_points(8, unit_cube, 61u)},
          {"1 sheet", big_cube, random_dyadic_points(300, big_cube, 62u)}};
}

// ---- Instantiation, handles, an empty triangulation ------------------------------------------

TEST(Api, EmptyTriangulation) {
  const T t;
  EXPECT_TRUE(t.is_valid());
  EXPECT_EQ(t.number_of_vertices(), 0u);
  EXPECT_EQ(t.number_of_cells(), 0u);
  EXPECT_EQ(t.number_of_stored_cells(), 0u);
  EXPECT_EQ(t.dimension(), -2);  // as CGAL's
  EXPECT_EQ(t.number_of_sheets(), (T::Covering_sheets{3, 3, 3}));
  EXPECT_FALSE(t.is_1_cover());
  EXPECT_FALSE(t.is_triangulation_in_1_sheet());
  EXPECT_EQ(t.unique_cells_begin(), t.unique_cells_end());
  EXPECT_EQ(t.domain(), Gt::Iso_cuboid_3(0, 0, 0, 1, 1, 1));
  T::Offset lo;
  T::Locate_type lt;
  int li, lj;
  EXPECT_EQ(t.locate(Point_3(0.5, 0.5, 0.5), lo, lt, li, lj), T::Cell_handle());
  EXPECT_EQ(lt, T::EMPTY);
  EXPECT_EQ(t.nearest_vertex(Point_3(0.5, 0.5, 0.5)), T::Vertex_handle());
  T u;
  EXPECT_FALSE(u.convert_to_1_sheeted_covering());
  EXPECT_TRUE(u.is_valid());
  u.insert(Point_3(0.5, 0.25, 0.125));
  EXPECT_EQ(u.dimension(), 3);
  EXPECT_TRUE(valid(u));
}

// The *_handles() ranges yield handles, as CGAL's (`for (Cell_handle c : t.cell_handles())`).
TEST(Api, HandleRangesYieldHandles) {
  const T t;
  EXPECT_TRUE((std::is_convertible<decltype(*t.cell_handles().begin()), T::Cell_handle>::value));
  EXPECT_TRUE((std::is_convertible<decltype(*t.vertex_handles().begin()), T::Vertex_handle>::value));
  EXPECT_TRUE((std::is_convertible<decltype(*t.unique_cell_handles().begin()), T::Cell_handle>::value));
  EXPECT_TRUE((std::is_convertible<decltype(*t.unique_vertex_handles().begin()), T::Vertex_handle>::value));
  // CGAL's own data structure does it so:
  EXPECT_TRUE((std::is_convertible<decltype(*t.tds().cell_handles().begin()), T::Cell_handle>::value));
}

// ---- Another kernel ----------------------------------------------------------------------------

TEST(Api, ExactConstructionsKernel) {
  for (const State& s : states()) {
    SCOPED_TRACE(s.name);
    std::vector<Epeck::Point_3> exact_points;
    for (const Point_3& p : s.points) exact_points.emplace_back(p.x(), p.y(), p.z());
    T_exact te(Gt_exact::Iso_cuboid_3(s.domain.a, s.domain.a, s.domain.a, s.domain.a + s.domain.c,
                                      s.domain.a + s.domain.c, s.domain.a + s.domain.c));
    EXPECT_EQ(te.insert(exact_points.begin(), exact_points.end()), std::ptrdiff_t(s.points.size()));
    ASSERT_TRUE(valid(te));
    T ti(s.domain.iso());
    ti.insert(s.points.begin(), s.points.end());
    ASSERT_TRUE(valid(ti));
    const Canonical_triangulation form = canonical_form(te, Point_ids<Epeck::Point_3>(exact_points));
    EXPECT_EQ(form, canonical_form(ti, s.points));
    EXPECT_TRUE(same_as_oracle(form, oracle_of(s.points, s.domain)));
    EXPECT_EQ(te.number_of_sheets(), ti.number_of_sheets());
    EXPECT_TRUE(locally_delaunay(te));
    EXPECT_TRUE(consistent_counts(te));
    // One by one too.
    T_exact one(te.domain());
    EXPECT_TRUE(insert_one_by_one(one, shuffled(exact_points, 3u)));
    EXPECT_EQ(canonical_form(one, Point_ids<Epeck::Point_3>(exact_points)), form);
  }
}

// ---- Vertex info -------------------------------------------------------------------------------

::testing::AssertionResult infos_are_indices(const T_info& t, const std::vector<Point_3>& pts) {
  std::set<int> seen;
  for (auto v = t.unique_vertices_begin(); v != t.unique_vertices_end(); ++v) {
    const int i = v->info();
    if (i < 0 || std::size_t(i) >= pts.size() || !(pts[std::size_t(i)] == v->point()))
      return ::testing::AssertionFailure() << "vertex " << v->point() << " has info " << i;
    if (!seen.insert(i).second) return ::testing::AssertionFailure() << "info " << i << " twice";
  }
  if (seen.size() != pts.size()) return ::testing::AssertionFailure() << "wrong number of vertices";
  return ::testing::AssertionSuccess();
}

// Info set by hand after single insertions survives later insertions (including switches of
// the covering) and copies.
TEST(Api, VertexInfo) {
  for (const std::size_t n : {8, 100, 300}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    std::vector<Point_3> pts;
    T_info t(unit_cube.iso());
    for (const Point_3& p : random_dyadic_points(n, unit_cube, 63u + std::uint32_t(n))) {
      const T_info::Vertex_handle v = t.insert(p);
      ASSERT_TRUE(valid(t));
      v->info() = int(pts.size());
      pts.push_back(p);
      ASSERT_TRUE(infos_are_indices(t, pts));
    }
    const T_info copy(t);
    EXPECT_TRUE(valid(copy));
    EXPECT_TRUE(infos_are_indices(copy, pts));
    EXPECT_TRUE(same_as_oracle(canonical_form(copy, Point_ids<>(pts)), oracle_of(pts, unit_cube)));
  }
}

// insert(first, last) over std::pair<Point, Info>: each vertex gets its pair's info (here the
// input index), which survives later insertions and copies; a bad point among the pairs
// inserts nothing.
TEST(Api, VertexInfoFromPairs) {
  for (const std::size_t n : {8, 100, 300}) {  // covering, SC test, edge criterion
    SCOPED_TRACE("n = " + std::to_string(n));
    std::vector<Point_3> pts = random_dyadic_points(n, unit_cube, 63u + std::uint32_t(n));
    std::vector<std::pair<Point_3, int>> with_info;
    for (std::size_t i = 0; i < pts.size(); ++i) with_info.emplace_back(pts[i], int(i));
    T_info t(unit_cube.iso());
    EXPECT_EQ(t.insert(with_info.begin(), with_info.end()), std::ptrdiff_t(n));
    ASSERT_TRUE(valid(t));
    EXPECT_TRUE(infos_are_indices(t, pts));
    EXPECT_TRUE(same_as_oracle(canonical_form(t, Point_ids<>(pts)), oracle_of(pts, unit_cube)));

    // The info survives later insertions, including switches of the covering.
    const std::vector<Point_3> more = random_dyadic_points(40, unit_cube, 64u + std::uint32_t(n));
    const std::set<Point_3> present(pts.begin(), pts.end());
    for (const Point_3& p : more) {
      if (present.count(p)) continue;
      const T_info::Vertex_handle v = t.insert(p);
      ASSERT_TRUE(valid(t));
      v->info() = int(pts.size());
      pts.push_back(p);
      ASSERT_TRUE(infos_are_indices(t, pts));
    }
    const T_info copy(t);
    EXPECT_TRUE(valid(copy));
    EXPECT_TRUE(infos_are_indices(copy, pts));

    // A bad point among pairs: nothing is inserted.
    std::vector<std::pair<Point_3, int>> bad = {{Point_3(0.25, 0.5, 0.75), 1000}, {Point_3(0.5, 2.0, 0.5), 1001}};
    const std::size_t before = t.number_of_vertices();
    EXPECT_THROW(t.insert(bad.begin(), bad.end()), std::invalid_argument);
    EXPECT_EQ(t.number_of_vertices(), before);
    EXPECT_TRUE(valid(t));
    EXPECT_TRUE(infos_are_indices(t, pts));
  }
}

// ---- Rejected points ---------------------------------------------------------------------------

std::vector<Point_3> bad_points(const Domain& d) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const double lo = d.a, hi = d.a + d.c, mid = d.a + 0.375 * d.c, other = d.a + 0.8125 * d.c;
  return {Point_3(nan, mid, other),
          Point_3(mid, inf, other),
          Point_3(mid, other, -inf),
          Point_3(std::nextafter(lo, -inf), mid, other),
          Point_3(mid, lo - 0.5 * d.c, other),
          Point_3(std::nextafter(hi, inf), mid, other),
          Point_3(mid, other, hi + d.c),
          Point_3(mid, std::nextafter(hi, inf), hi),
          Point_3(hi + d.c, mid, -inf)}; // named for its infinity, not for the first coordinate
}

bool has_a_non_finite_coordinate(const Point_3& p) {
  return !std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z());
}

TEST(Api, BadPointsAreRejected) {
  for (const State& s : states()) {
    T t(s.domain.iso());
    t.insert(s.points.begin(), s.points.end());
    ASSERT_TRUE(valid(t));
    const Point_ids<> ids(s.points);
    const Snapshot before = snapshot(t, ids);
    for (const Point_3& bad : bad_points(s.domain)) {
      SCOPED_TRACE(std::string(s.name) + ", bad point " + coordinates(bad));
      // Alone.
      try {
        t.insert(bad);
        ADD_FAILURE() << "insert() accepted it";
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(coordinates(bad)), std::string::npos) << e.what();
        EXPECT_EQ(std::string(e.what()).find("NaN or infinite") != std::string::npos,
                  has_a_non_finite_coordinate(bad))
            << e.what();
      }
      EXPECT_TRUE(unchanged(t, ids, before));
      // In the middle of a range of good points.
      std::vector<Point_3> range = random_dyadic_points(40, s.domain, 65u);
      range.insert(range.begin() + 17, bad);
      try {
        t.insert(range.begin(), range.end());
        ADD_FAILURE() << "insert(first, last) accepted it";
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(coordinates(bad)), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("#17"), std::string::npos) << e.what();
      }
      EXPECT_TRUE(unchanged(t, ids, before));
      // Queries reject it too.
      EXPECT_THROW(t.locate(bad), std::invalid_argument);
      EXPECT_THROW(t.nearest_vertex(bad), std::invalid_argument);
    }
  }
}

// ---- The upper faces and duplicates ---------------------------------------------------------

TEST(Api, UpperFacesAreTheLowerFaces) {
  for (const State& s : states()) {
    SCOPED_TRACE(s.name);
    const Domain& d = s.domain;
    const double hi = d.a + d.c, y = d.a + 0.375 * d.c, z = d.a + 0.8125 * d.c;
    T t(d.iso());
    t.insert(s.points.begin(), s.points.end());
    ASSERT_TRUE(valid(t));
    const T::Vertex_handle v = t.insert(Point_3(d.a, y, z));
    ASSERT_TRUE(valid(t));
    const std::size_t n = t.number_of_vertices();
    EXPECT_EQ(t.insert(Point_3(hi, y, z)), v);
    ASSERT_TRUE(valid(t));
    EXPECT_EQ(t.number_of_vertices(), n);
    EXPECT_EQ(v->point(), Point_3(d.a, y, z));
    // A corner given as the far corner.
    const T::Vertex_handle corner = t.insert(Point_3(hi, hi, hi));
    ASSERT_TRUE(valid(t));
    EXPECT_EQ(corner->point(), Point_3(d.a, d.a, d.a));
    EXPECT_EQ(t.insert(Point_3(d.a, hi, d.a)), corner);
    ASSERT_TRUE(valid(t));
    EXPECT_EQ(t.number_of_vertices(), n + 1);
    // A range with both spellings of the same points adds each once.
    T r(d.iso());
    const std::vector<Point_3> both = {Point_3(d.a, y, z), Point_3(hi, y, z), Point_3(hi, hi, hi), Point_3(d.a, d.a, d.a),
                                       Point_3(y, hi, z)};
    EXPECT_EQ(r.insert(both.begin(), both.end()), 3);
    EXPECT_TRUE(valid(r));
  }
}

TEST(Api, DuplicatesReturnTheExistingVertex) {
  for (const State& s : states()) {
    SCOPED_TRACE(s.name);
    T t(s.domain.iso());
    std::vector<T::Vertex_handle> handles;
    for (const Point_3& p : s.points) {
      handles.push_back(t.insert(p));
      ASSERT_TRUE(valid(t));
    }
    const Point_ids<> ids(s.points);
    const Snapshot before = snapshot(t, ids);
    for (std::size_t i = 0; i < s.points.size(); i += 7) {
      EXPECT_EQ(t.insert(s.points[i]), handles[i]);
      EXPECT_TRUE(unchanged(t, ids, before));
    }
    EXPECT_EQ(t.insert(s.points.begin(), s.points.end()), 0);
    EXPECT_TRUE(unchanged(t, ids, before));
    std::vector<Point_3> twice = s.points;
    twice.insert(twice.end(), s.points.begin(), s.points.end());
    T r(s.domain.iso());
    EXPECT_EQ(r.insert(twice.begin(), twice.end()), std::ptrdiff_t(s.points.size()));
    EXPECT_TRUE(valid(r));
    EXPECT_EQ(canonical_form(r, ids), before.form);
  }
}

// ---- locate ------------------------------------------------------------------------------------

// Exact check of a location: the lifted query (q, lo) against the lifted cell, each face
// replaced in turn by the query; the zero pattern must be the one lt announces.
::testing::AssertionResult location_is_right(const T& t, const Point_3& q, T::Cell_handle c, const T::Offset& lo,
                                             T::Locate_type lt, int li, int lj) {
  const auto& pred = t.geom_traits().lifted_predicates();
  std::array<CGAL::Orientation, 4> o;
  for (int i = 0; i < 4; ++i) {
    std::array<const Point_3*, 4> p;
    std::array<T::Offset, 4> k;
    for (int j = 0; j < 4; ++j) {
      p[j] = &c->vertex(j)->point();
      k[j] = t.get_offset(c, j);
    }
    p[i] = &q;
    k[i] = lo;
    o[i] = pred.orientation(*p[0], k[0], *p[1], k[1], *p[2], k[2], *p[3], k[3]);
  }
  std::array<bool, 4> zero_expected = {false, false, false, false};
  switch (lt) {
    case T::CELL: break;
    case T::FACET: zero_expected[li] = true; break;
    case T::EDGE:
      for (int i = 0; i < 4; ++i) zero_expected[i] = i != li && i != lj;
      break;
    case T::VERTEX:
      for (int i = 0; i < 4; ++i) zero_expected[i] = i != li;
      if (!(c->vertex(li)->point() == q) || t.get_offset(c, li) != lo)
        return ::testing::AssertionFailure() << "VERTEX, but not at the query";
      break;
    default: return ::testing::AssertionFailure() << "unexpected locate type " << int(lt);
  }
  for (int i = 0; i < 4; ++i)
    if ((o[i] == CGAL::ZERO) != zero_expected[i] || o[i] == CGAL::NEGATIVE)
      return ::testing::AssertionFailure() << "the lifted query is not where locate type " << int(lt) << " says (face "
                                           << i << ": orientation " << int(o[i]) << ")";
  return ::testing::AssertionSuccess();
}

// The point of the domain at the exact dyadic combination sum w_i * (p_i + k_i c) of lifted
// vertices (weights with a power-of-two sum), brought back into the domain.
Point_3 lifted_combination(const T& t, T::Cell_handle c, const std::vector<std::pair<int, int>>& index_weight,
                           const Domain& d) {
  std::array<double, 3> x = {0, 0, 0};
  int total = 0;
  for (const auto& iw : index_weight) {
    const auto pp = t.periodic_point(c, iw.first);
    for (int a = 0; a < 3; ++a) x[a] += iw.second * (pp.first[a] + pp.second[a] * d.c);
    total += iw.second;
  }
  for (double& xa : x) {
    xa /= total;
    xa -= d.c * std::floor((xa - d.a) / d.c);
  }
  return Point_3(x[0], x[1], x[2]);
}

TEST(Api, Locate) {
  for (const State& s : states()) {
    SCOPED_TRACE(s.name);
    T t(s.domain.iso());
    t.insert(s.points.begin(), s.points.end());
    ASSERT_TRUE(valid(t));
    T::Offset lo;
    T::Locate_type lt;
    int li, lj;
    int counts[4] = {0, 0, 0, 0};
    // The vertices.
    for (auto v = t.unique_vertices_begin(); v != t.unique_vertices_end(); ++v) {
      const T::Cell_handle c = t.locate(v->point(), lo, lt, li, lj);
      ASSERT_EQ(lt, T::VERTEX);
      EXPECT_EQ(t.original(c->vertex(li)), v.base());
      EXPECT_TRUE(location_is_right(t, v->point(), c, lo, lt, li, lj));
      ++counts[lt];
    }
    // Random points (cells), points inside edges and facets.
    for (const Point_3& q : random_dyadic_points(200, s.domain, 66u)) {
      const T::Cell_handle c = t.locate(q, lo, lt, li, lj);
      EXPECT_TRUE(location_is_right(t, q, c, lo, lt, li, lj));
      ++counts[lt];
    }
    int n = 0;
    for (auto it = t.unique_cells_begin(); it != t.unique_cells_end() && n < 100; ++it, ++n) {
      const Point_3 on_edge = lifted_combination(t, it.base(), {{n % 4, 1}, {(n + 1) % 4, 1}}, s.domain);
      T::Cell_handle c = t.locate(on_edge, lo, lt, li, lj);
      EXPECT_EQ(lt, T::EDGE);
      EXPECT_TRUE(location_is_right(t, on_edge, c, lo, lt, li, lj));
      ++counts[lt];
      const Point_3 on_facet = lifted_combination(t, it.base(), {{n % 4, 1}, {(n + 1) % 4, 1}, {(n + 2) % 4, 2}}, s.domain);
      c = t.locate(on_facet, lo, lt, li, lj);
      EXPECT_EQ(lt, T::FACET);
      EXPECT_TRUE(location_is_right(t, on_facet, c, lo, lt, li, lj));
      ++counts[lt];
    }
    // On the upper faces: the same point as on the lower ones.
    const Domain& d = s.domain;
    for (const Point_3& q : {Point_3(d.a + d.c, d.a + 0.25 * d.c, d.a + 0.5 * d.c), Point_3(d.a + d.c, d.a + d.c, d.a + d.c)}) {
      const T::Cell_handle c = t.locate(q, lo, lt, li, lj);
      EXPECT_TRUE(location_is_right(t, wrap_upper_faces(q, d), c, lo, lt, li, lj));
    }
    EXPECT_GT(counts[T::CELL], 0);
    std::cout << "  " << s.name << ": located " << counts[T::VERTEX] << " vertices, " << counts[T::EDGE] << " edges, "
              << counts[T::FACET] << " facets, " << counts[T::CELL] << " cells" << std::endl;
  }
}

// ---- nearest_vertex ----------------------------------------------------------------------------

// The nearest lift of v to q (both in the domain: the lifts -1, 0, 1 per axis suffice).
T::Offset nearest_lift(const T& t, const Point_3& q, T::Vertex_handle v) {
  const auto& pred = t.geom_traits().lifted_predicates();
  T::Offset best(0, 0, 0);
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (pred.compare_distance(q, T::Offset(), v->point(), T::Offset(x, y, z), v->point(), best) == CGAL::SMALLER)
          best = T::Offset(x, y, z);
  return best;
}

TEST(Api, NearestVertexAgainstBruteForce) {
  for (const State& s : states()) {
    SCOPED_TRACE(s.name);
    T t(s.domain.iso());
    t.insert(s.points.begin(), s.points.end());
    ASSERT_TRUE(valid(t));
    const auto& pred = t.geom_traits().lifted_predicates();
    std::vector<Point_3> queries = random_dyadic_points(300, s.domain, 67u);
    queries.insert(queries.end(), s.points.begin(), s.points.begin() + 5);
    queries.emplace_back(s.domain.a, s.domain.a, s.domain.a);
    queries.emplace_back(s.domain.a + s.domain.c, s.domain.a + s.domain.c / 2, s.domain.a);
    for (const Point_3& q0 : queries) {
      const Point_3 q = wrap_upper_faces(q0, s.domain);
      T::Vertex_handle best;
      T::Offset kbest;
      for (auto v = t.unique_vertices_begin(); v != t.unique_vertices_end(); ++v) {
        const T::Offset k = nearest_lift(t, q, v.base());
        if (best == T::Vertex_handle() ||
            pred.compare_distance(q, T::Offset(), v->point(), k, best->point(), kbest) == CGAL::SMALLER) {
          best = v.base();
          kbest = k;
        }
      }
      const T::Vertex_handle nv = t.nearest_vertex(q0);
      ASSERT_NE(nv, T::Vertex_handle());
      EXPECT_EQ(t.original(nv), nv);
      EXPECT_EQ(pred.compare_distance(q, T::Offset(), nv->point(), nearest_lift(t, q, nv), best->point(), kbest),
                CGAL::EQUAL)
          << "query " << q << ": nearest_vertex " << nv->point() << ", brute force " << best->point();
    }
  }
}

// Hints (a cell of the triangulation, as CGAL's insert(p, hint) and locate(p, start)) change
// nothing but the speed.
TEST(Api, HintsChangeNothing) {
  for (const State& s : states()) {
    SCOPED_TRACE(s.name);
    T plain(s.domain.iso()), hinted(s.domain.iso());
    std::mt19937 rng(74u);
    for (const Point_3& p : s.points) {
      plain.insert(p);
      T::Cell_handle hint;
      if (hinted.number_of_vertices() != 0) {  // some stored cell, far or near
        auto it = hinted.cells_begin();
        std::advance(it, std::ptrdiff_t(rng() % hinted.number_of_stored_cells()));
        hint = it;
      }
      hinted.insert(p, hint);
      ASSERT_TRUE(valid(hinted));
    }
    ASSERT_TRUE(valid(plain));
    EXPECT_EQ(canonical_form(hinted, s.points), canonical_form(plain, s.points));
    for (const Point_3& q : random_dyadic_points(50, s.domain, 75u)) {
      T::Offset lo1, lo2;
      T::Locate_type lt1, lt2;
      int li1, lj1, li2, lj2;
      auto start = hinted.cells_begin();
      std::advance(start, std::ptrdiff_t(rng() % hinted.number_of_stored_cells()));
      hinted.locate(q, lo1, lt1, li1, lj1);
      const T::Cell_handle c2 = hinted.locate(q, lo2, lt2, li2, lj2, start);
      EXPECT_EQ(lt1, lt2);
      EXPECT_TRUE(location_is_right(hinted, q, c2, lo2, lt2, li2, lj2));
      EXPECT_EQ(hinted.nearest_vertex(q, start), hinted.nearest_vertex(q));
    }
  }
}

// ---- copy, assignment, swap, clear ---------------------------------------------------------------

std::set<const T::Vertex*> vertex_addresses(const T& t) {
  std::set<const T::Vertex*> a;
  for (auto v = t.vertices_begin(); v != t.vertices_end(); ++v) a.insert(&*v);
  return a;
}

// The copy owns all its vertices: every original() link stays inside it.
::testing::AssertionResult self_contained(const T& t) {
  const auto mine = vertex_addresses(t);
  for (auto v = t.vertices_begin(); v != t.vertices_end(); ++v)
    if (!mine.count(&*t.original(v))) return ::testing::AssertionFailure() << "original() points into another triangulation";
  for (auto c = t.cells_begin(); c != t.cells_end(); ++c)
    for (int i = 0; i < 4; ++i)
      if (!mine.count(&*c->vertex(i))) return ::testing::AssertionFailure() << "a cell uses a foreign vertex";
  return ::testing::AssertionSuccess();
}

TEST(Api, CopyAndAssignment) {
  for (const State& s : states()) {
    SCOPED_TRACE(s.name);
    const Point_ids<> ids(s.points);
    T t(s.domain.iso());
    t.insert(s.points.begin(), s.points.end());
    ASSERT_TRUE(valid(t));
    const Snapshot before = snapshot(t, ids);
    const std::vector<Point_3> extra = random_dyadic_points(20, s.domain, 68u);
    Point_ids<> more_ids(s.points);
    for (std::size_t i = 0; i < extra.size(); ++i) more_ids.add(extra[i], int(s.points.size() + i));

    for (int how = 0; how < 2; ++how) {
      SCOPED_TRACE(how == 0 ? "copy constructor" : "assignment");
      T copy(big_cube.iso());
      copy.insert(Point_3(1, 2, 3));  // something to overwrite
      ASSERT_TRUE(valid(copy));
      if (how == 0) {
        T constructed(t);
        copy.swap(constructed);
      } else {
        copy = t;
      }
      ASSERT_TRUE(valid(copy));
      EXPECT_TRUE(unchanged(copy, ids, before));
      EXPECT_EQ(copy.domain(), t.domain());
      EXPECT_TRUE(self_contained(copy));
      const auto theirs = vertex_addresses(t);
      for (const T::Vertex* v : vertex_addresses(copy)) EXPECT_EQ(theirs.count(v), 0u) << "a shared vertex";
      // Mutate the copy; the original does not move.
      for (const Point_3& p : extra) {
        copy.insert(p);
        ASSERT_TRUE(valid(copy));
      }
      EXPECT_EQ(copy.number_of_vertices(), s.points.size() + extra.size());
      EXPECT_TRUE(unchanged(t, ids, before));
      std::vector<Point_3> all = s.points;
      all.insert(all.end(), extra.begin(), extra.end());
      EXPECT_TRUE(same_as_oracle(canonical_form(copy, more_ids), oracle_of(all, s.domain)));
    }

    // Self-assignment.
    T& alias = t;
    t = alias;
    EXPECT_TRUE(unchanged(t, ids, before));
    // A copy outlives its source.
    T* source = new T(t);
    T survivor(*source);
    delete source;
    EXPECT_TRUE(valid(survivor));
    EXPECT_TRUE(unchanged(survivor, ids, before));
    // A copy goes on exactly as its original: the same cells and the same covering state after
    // each of the same insertions.
    T copy(t);
    for (const Point_3& p : extra) {
      copy.insert(p);
      t.insert(p);
      ASSERT_TRUE(valid(copy));
      ASSERT_TRUE(valid(t));
      EXPECT_EQ(copy.number_of_sheets(), t.number_of_sheets());
      EXPECT_EQ(copy.is_1_cover_guaranteed(), t.is_1_cover_guaranteed());
    }
    EXPECT_EQ(canonical_form(copy, more_ids), canonical_form(t, more_ids));
  }
}

TEST(Api, Swap) {
  const std::vector<State> st = states();
  T a(st[0].domain.iso()), b(st[1].domain.iso());
  a.insert(st[0].points.begin(), st[0].points.end());
  b.insert(st[1].points.begin(), st[1].points.end());
  ASSERT_TRUE(valid(a));
  ASSERT_TRUE(valid(b));
  const Point_ids<> ida(st[0].points), idb(st[1].points);
  const Snapshot sa = snapshot(a, ida), sb = snapshot(b, idb);
  const T::Vertex_handle va = a.unique_vertices_begin().base();
  a.swap(b);
  EXPECT_TRUE(unchanged(a, idb, sb));
  EXPECT_TRUE(unchanged(b, ida, sa));
  EXPECT_EQ(a.domain(), st[1].domain.iso());
  EXPECT_EQ(b.domain(), st[0].domain.iso());
  EXPECT_EQ(vertex_addresses(b).count(&*va), 1u) << "handles change owner";
  // Both go on working.
  for (const Point_3& p : random_dyadic_points(10, st[1].domain, 69u)) {
    a.insert(p);
    ASSERT_TRUE(valid(a));
  }
  for (const Point_3& p : random_dyadic_points(10, st[0].domain, 70u)) {
    b.insert(p);
    ASSERT_TRUE(valid(b));
  }
}

TEST(Api, ClearAndReuse) {
  for (const State& s : states()) {
    SCOPED_TRACE(s.name);
    T t(s.domain.iso());
    t.insert(s.points.begin(), s.points.end());
    ASSERT_TRUE(valid(t));
    t.clear();
    EXPECT_TRUE(valid(t));
    EXPECT_EQ(t.number_of_vertices(), 0u);
    EXPECT_EQ(t.number_of_stored_cells(), 0u);
    EXPECT_EQ(t.dimension(), -2);
    EXPECT_EQ(t.number_of_sheets(), (T::Covering_sheets{3, 3, 3}));
    EXPECT_EQ(t.domain(), s.domain.iso());
    // Reuse, one by one: the same as a fresh triangulation.
    EXPECT_TRUE(insert_one_by_one(t, s.points));
    T fresh(s.domain.iso());
    ASSERT_TRUE(insert_one_by_one(fresh, s.points));
    EXPECT_EQ(canonical_form(t, s.points), canonical_form(fresh, s.points));
    EXPECT_EQ(t.number_of_sheets(), fresh.number_of_sheets());
    t.clear();
    t.clear();
    EXPECT_TRUE(valid(t));
    // set_domain on an empty triangulation only.
    t.set_domain(big_cube.iso());
    EXPECT_TRUE(valid(t));
    t.insert(Point_3(1, 2, 3));
    EXPECT_TRUE(valid(t));
    EXPECT_THROW(t.set_domain(unit_cube.iso()), std::logic_error);
    EXPECT_EQ(t.domain(), big_cube.iso());
    EXPECT_TRUE(valid(t));
  }
}

// ---- streams -----------------------------------------------------------------------------------

std::string text_of(const T& t) {
  std::ostringstream os;
  os << t;
  return os.str();
}

// A 1-sheeted triangulation with the guarantee and a long edge, which a guaranteed
// triangulation may have (edges in [c/sqrt(6), c/2) can come back after the switch): a set
// that ends guaranteed, then one point near the far side of a large circumball from one of the
// cell's vertices, so that the new edge is almost a diameter of a ball wider than c/sqrt(6).
// The points; the last one is to be inserted alone after a range insertion of the others.
std::vector<Point_3> guaranteed_with_a_long_edge() {
  const std::vector<Point_3> pts = random_dyadic_points(250, unit_cube, 777u + 2 * 31 + 250);
  T t(unit_cube.iso());
  t.insert(pts.begin(), pts.end());
  if (!t.is_valid() || !t.is_1_cover_guaranteed()) return {};
  std::vector<std::pair<double, T::Cell_handle>> cells;
  for (auto it = t.unique_cells_begin(); it != t.unique_cells_end(); ++it) {
    const auto tet = t.tetrahedron(t.periodic_tetrahedron(it.base()));
    cells.emplace_back(CGAL::squared_distance(CGAL::circumcenter(tet[0], tet[1], tet[2], tet[3]), tet[0]), it.base());
  }
  std::sort(cells.begin(), cells.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  auto snap = [](double x) {
    double m = std::floor(x * 1048576.0);
    m -= 1048576.0 * std::floor(m / 1048576.0);
    return m / 1048576.0;
  };
  for (std::size_t k = 0; k < 10 && k < cells.size(); ++k) {
    const auto tet = t.tetrahedron(t.periodic_tetrahedron(cells[k].second));
    const Point_3 o = CGAL::circumcenter(tet[0], tet[1], tet[2], tet[3]);
    for (int i = 0; i < 4; ++i) {
      const Point_3 p = o + (o - tet[i]) * 0.98;
      const Point_3 q(snap(p.x()), snap(p.y()), snap(p.z()));
      T u(t);
      u.insert(q);
      if (u.is_valid() && u.is_1_cover_guaranteed() && count_long_edges_exactly(u) > 0) {
        std::vector<Point_3> out = pts;
        out.push_back(q);
        return out;
      }
    }
  }
  return {};
}

// Writes t, reads it into a non-empty triangulation of another domain, and checks that the
// result is the same triangulation in the same state, and goes on like it. The one documented
// exception (`guarantee_reads_back` false): a guaranteed 1-sheet triangulation that has long
// edges again reads back in the checked 1-sheet state, since the guarantee is a fact about its
// history that the cells cannot prove.
void check_round_trip(T& t, const std::vector<Point_3>& pts, const Domain& d, bool guarantee_reads_back = true) {
  ASSERT_TRUE(valid(t));
  const Point_ids<> ids(pts);
  Snapshot before = snapshot(t, ids);
  if (!guarantee_reads_back) before.guaranteed = false;
  std::istringstream is(text_of(t));
  T u;
  u.insert(Point_3(0.5, 0.5, 0.5));
  ASSERT_TRUE(valid(u));
  ASSERT_NO_THROW(is >> u);
  ASSERT_TRUE(valid(u));
  ASSERT_TRUE(unchanged(u, ids, before));
  EXPECT_EQ(u.dimension(), t.dimension());
  EXPECT_EQ(u.number_of_stored_cells(), t.number_of_stored_cells());
  EXPECT_EQ(u.domain(), t.domain());
  if (guarantee_reads_back) {
    EXPECT_EQ(text_of(u), text_of(t));
  }
  const std::vector<Point_3> extra = random_dyadic_points(10, d, 71u);
  for (const Point_3& p : extra) {
    t.insert(p);
    u.insert(p);
    ASSERT_TRUE(valid(t));
    ASSERT_TRUE(valid(u));
  }
  std::vector<Point_3> all = pts;
  all.insert(all.end(), extra.begin(), extra.end());
  EXPECT_EQ(canonical_form(u, all), canonical_form(t, all));
}

TEST(Api, StreamRoundTrip) {
  for (const State& s : states()) {
    SCOPED_TRACE(s.name);
    T t(s.domain.iso());
    t.insert(s.points.begin(), s.points.end());
    check_round_trip(t, s.points, s.domain);
  }
  {
    SCOPED_TRACE("checked 1 sheet");
    const std::vector<Point_3> pts = random_dyadic_points(100, unit_cube, 11100u);
    T t(unit_cube.iso());
    t.insert(pts.begin(), pts.end());
    ASSERT_TRUE(t.is_1_cover() && !t.is_1_cover_guaranteed()) << "the set was chosen for that state";
    check_round_trip(t, pts, unit_cube);
  }
  {
    SCOPED_TRACE("guaranteed 1 sheet with a long edge");
    const std::vector<Point_3> pts = guaranteed_with_a_long_edge();
    ASSERT_FALSE(pts.empty()) << "no such triangulation was found";
    T t(unit_cube.iso());
    t.insert(pts.begin(), pts.end() - 1);
    t.insert(pts.back());
    ASSERT_TRUE(t.is_1_cover_guaranteed() && count_long_edges_exactly(t) > 0);
    check_round_trip(t, pts, unit_cube, false);
  }
  {
    SCOPED_TRACE("empty");
    T t(big_cube.iso());
    check_round_trip(t, {}, big_cube);
  }
}

// Line-level edits of a written triangulation.
struct Text {
  std::vector<std::string> lines;
  explicit Text(const std::string& s) {
    std::istringstream is(s);
    for (std::string l; std::getline(is, l);) lines.push_back(l);
  }
  std::string str() const {
    std::string s;
    for (const std::string& l : lines) s += l + "\n";
    return s;
  }
  std::size_t vertices() const { return std::stoul(lines[3]); }
  std::size_t first_vertex_line() const { return 4; }
  std::size_t first_cell_line() const { return 5 + vertices(); }
  static std::vector<std::string> words(const std::string& l) {
    std::istringstream is(l);
    std::vector<std::string> w;
    for (std::string x; is >> x;) w.push_back(x);
    return w;
  }
  static std::string join(const std::vector<std::string>& w) {
    std::string s;
    for (const std::string& x : w) s += (s.empty() ? "" : " ") + x;
    return s;
  }
  // Replaces word `i` of line `l`.
  Text with_word(std::size_t l, std::size_t i, const std::string& value) const {
    Text t = *this;
    auto w = words(t.lines[l]);
    w.at(i) = value;
    t.lines[l] = join(w);
    return t;
  }
};

TEST(Api, CorruptStreamsAreRejected) {
  for (const State& s : states()) {
    SCOPED_TRACE(s.name);
    T t(s.domain.iso());
    t.insert(s.points.begin(), s.points.end());
    ASSERT_TRUE(valid(t));
    const Text good(text_of(t));
    const std::size_t V = good.vertices(), cell = good.first_cell_line(), vertex = good.first_vertex_line();

    std::vector<std::pair<std::string, std::string>> corrupt;
    const std::string g = good.str();
    for (double f : {0.0, 0.02, 0.25, 0.5, 0.75, 0.999})
      corrupt.emplace_back("truncated at " + std::to_string(f), g.substr(0, std::size_t(f * double(g.size()))));
    {
      Text t2 = good;
      t2.lines.pop_back();
      corrupt.emplace_back("last cell missing", t2.str());
    }
    corrupt.emplace_back("wrong magic", good.with_word(0, 0, "p3dt-periodic-3-regular").str());
    corrupt.emplace_back("wrong version", good.with_word(0, 1, "2").str());
    corrupt.emplace_back("not a number", good.with_word(vertex, 0, "abc").str());
    corrupt.emplace_back("unknown covering state", good.with_word(2, 0, "2").str());
    corrupt.emplace_back("vertex index out of range", good.with_word(cell, 0, std::to_string(V)).str());
    corrupt.emplace_back("negative vertex index", good.with_word(cell, 1, "-1").str());
    corrupt.emplace_back("offset out of range (4)", good.with_word(cell, 4, "4").str());
    corrupt.emplace_back("negative offset", good.with_word(cell + 1, 6, "-1").str());
    corrupt.emplace_back("vertex outside the domain", good.with_word(vertex, 0, std::to_string(s.domain.a + 1.5 * s.domain.c)).str());
    corrupt.emplace_back("vertex below the domain", good.with_word(vertex, 2, std::to_string(s.domain.a - 0.25 * s.domain.c)).str());
    corrupt.emplace_back("vertex on an upper face", good.with_word(vertex, 1, std::to_string(s.domain.a + s.domain.c)).str());
    {
      // Flip the orientation of a cell: swap its first two vertices and their offsets.
      auto w = Text::words(good.lines[cell]);
      std::swap(w[0], w[1]);
      for (int a = 0; a < 3; ++a) std::swap(w[4 + a], w[7 + a]);
      Text t2 = good;
      t2.lines[cell] = Text::join(w);
      corrupt.emplace_back("flipped cell orientation", t2.str());
    }
    {
      // A consistent-looking but wrong offset: one vertex of one cell moved by a period.
      auto w = Text::words(good.lines[cell]);
      w[4] = w[4] == "0" ? "1" : "0";
      Text t2 = good;
      t2.lines[cell] = Text::join(w);
      corrupt.emplace_back("wrong offset", t2.str());
    }
    {
      Text t2 = good;  // a cell twice
      t2.lines[cell - 1] = std::to_string(std::stoul(t2.lines[cell - 1]) + 1);
      t2.lines.insert(t2.lines.begin() + std::ptrdiff_t(cell), t2.lines[cell]);
      corrupt.emplace_back("duplicated cell", t2.str());
    }
    if (t.is_1_cover()) {
      // Two vertices exchange their points (in the covering, copies must keep their original's
      // point, which rejects this for a simpler reason).
      Text t2 = good;
      auto w0 = Text::words(t2.lines[vertex]), w1 = Text::words(t2.lines[vertex + 1]);
      for (int a = 0; a < 3; ++a) std::swap(w0[a], w1[a]);
      t2.lines[vertex] = Text::join(w0);
      t2.lines[vertex + 1] = Text::join(w1);
      corrupt.emplace_back("two vertices exchanged", t2.str());
    }
    if (t.is_1_cover()) {
      corrupt.emplace_back("covering state of a 1-sheeted file", good.with_word(2, 3, "0").str());
    } else {
      corrupt.emplace_back("1-sheet state of a covering file", good.with_word(2, 0, "1").with_word(2, 1, "1").with_word(2, 2, "1").with_word(2, 3, "1").str());
      corrupt.emplace_back("wrong copy index", good.with_word(vertex + 1, 3, "5").str());
    }

    // The target: another, valid, triangulation.
    const std::vector<Point_3> target_points = random_dyadic_points(50, big_cube, 72u);
    const Point_ids<> ids(target_points);
    T target(big_cube.iso());
    target.insert(target_points.begin(), target_points.end());
    ASSERT_TRUE(valid(target));
    const Snapshot before = snapshot(target, ids);
    for (const auto& c : corrupt) {
      SCOPED_TRACE(c.first);
      T victim(target);
      std::istringstream is(c.second);
      EXPECT_THROW(is >> victim, std::runtime_error);
      EXPECT_TRUE(unchanged(victim, ids, before));
      EXPECT_EQ(victim.domain(), big_cube.iso());
    }
    // And the good text is still read.
    std::istringstream is(g);
    is >> target;
    EXPECT_TRUE(valid(target));
    EXPECT_EQ(canonical_form(target, s.points), canonical_form(t, s.points));
  }
}

// ---- canonicalize_point and the domain ----------------------------------------------------------

TEST(Api, CanonicalizePoint) {
  for (const Domain& d : {unit_cube, big_cube}) {
    SCOPED_TRACE(d.name());
    T t(d.iso());
    for (const Point_3& p : random_dyadic_points(50, d, 73u)) {
      EXPECT_EQ(t.canonicalize_point(p), p);
      for (int x = -3; x <= 3; x += 2)
        for (int y = -2; y <= 2; y += 2)
          for (int z : {-1, 4, 1000}) {
            const Point_3 q(p.x() + x * d.c, p.y() + y * d.c, p.z() + z * d.c);  // exact: dyadic
            EXPECT_EQ(t.canonicalize_point(q), p) << q;
          }
    }
    const double hi = d.a + d.c, inf = std::numeric_limits<double>::infinity();
    EXPECT_EQ(t.canonicalize_point(Point_3(hi, hi, hi)), Point_3(d.a, d.a, d.a));
    EXPECT_EQ(t.canonicalize_point(Point_3(d.a + 2 * d.c, d.a - d.c, hi)), Point_3(d.a, d.a, d.a));
    // Just outside, far outside: always in the half-open domain (and accepted by insert).
    for (const double x : {std::nextafter(d.a, -inf), std::nextafter(hi, inf), -1e-300, 1e-300, 1e300, -1e300,
                           d.a - 1e-14 * d.c, hi + 1e-14 * d.c, -std::numeric_limits<double>::denorm_min()}) {
      const Point_3 q = t.canonicalize_point(Point_3(x, d.a + 0.5 * d.c, x));
      for (int a = 0; a < 3; ++a) {
        EXPECT_GE(q[a], d.a) << "x = " << x;
        EXPECT_LT(q[a], hi) << "x = " << x;
      }
      EXPECT_NO_THROW(t.insert(q));
      EXPECT_TRUE(valid(t));
    }
    EXPECT_TRUE(valid(t));
    EXPECT_THROW(t.canonicalize_point(Point_3(std::numeric_limits<double>::quiet_NaN(), 0, 0)), std::invalid_argument);
    EXPECT_THROW(t.canonicalize_point(Point_3(0, inf, 0)), std::invalid_argument);
  }
}

TEST(Api, DomainMustBeAProperBox) {
  // (A NaN bound is not a valid CGAL::Iso_cuboid_3 to begin with.)
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Gt::Iso_cuboid_3> bad = {
      Gt::Iso_cuboid_3(0, 0, 0, 1, 0, 1),   Gt::Iso_cuboid_3(0, 0, 0, 1, 1, 0),   Gt::Iso_cuboid_3(0, 0, 0, 0, 0, 0),
      Gt::Iso_cuboid_3(1, 1, 1, 1, 1, 1),   Gt::Iso_cuboid_3(0, 0, 0, inf, inf, inf),
      Gt::Iso_cuboid_3(-inf, -inf, -inf, 0, 0, 0)};
  for (const auto& d : bad) {
    SCOPED_TRACE(::testing::PrintToString(d.min()) + " .. " + ::testing::PrintToString(d.max()));
    EXPECT_THROW(T t(d), std::invalid_argument);
    EXPECT_THROW(Gt gt(d), std::invalid_argument);
    T t;
    EXPECT_THROW(t.set_domain(d), std::invalid_argument);
    EXPECT_EQ(t.domain(), unit_cube.iso());
  }
  // A cube at any place and of any size is fine, and so is a cuboid (test/cuboid.cpp).
  EXPECT_NO_THROW(T t(Gt::Iso_cuboid_3(-3, 5, 0.5, 1, 9, 4.5)));
  EXPECT_NO_THROW(T t(Gt::Iso_cuboid_3(0, 0, 0, 1, 2, 1)));
  EXPECT_NO_THROW(T t(Gt::Iso_cuboid_3(0, 0, 0, 1, 1, 1.5)));
}

TEST(Api, RangeInsertionReportsProgress) {
  const std::vector<Point_3> pts = random_dyadic_points(5000, unit_cube, 314);
  std::vector<double> seen;
  T t;
  const std::function<bool(double)> progress = [&](double f) {
    seen.push_back(f);
    return true;
  };
  EXPECT_EQ(t.insert(pts.begin(), pts.end(), progress), std::ptrdiff_t(pts.size()));
  ASSERT_GE(seen.size(), 100u);
  EXPECT_LE(seen.size(), 1026u); // at most 1024 during, and 1.0 at the end
  EXPECT_EQ(seen.front(), 0.0);
  EXPECT_EQ(seen.back(), 1.0);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_TRUE(valid(t));
  // A lambda works too, and the plain overload is still the bool one.
  T u;
  EXPECT_EQ(u.insert(pts.begin(), pts.begin() + 10, [](double) { return true; }), 10);
  EXPECT_EQ(u.insert(pts.begin() + 10, pts.begin() + 20, true), 10);
}

TEST(Api, RangeInsertionCanBeCancelled) {
  const std::vector<Point_3> pts = random_dyadic_points(3000, unit_cube, 315);
  for (double stop_at : {0.0, 0.01, 0.5, 0.99}) {
    SCOPED_TRACE(stop_at);
    T t;
    double last = -1;
    const std::ptrdiff_t n = t.insert(pts.begin(), pts.end(), [&](double f) {
      last = f;
      return f < stop_at;
    });
    EXPECT_LT(last, 1.0);
    EXPECT_EQ(n, std::ptrdiff_t(t.number_of_vertices()));
    EXPECT_LT(t.number_of_vertices(), pts.size());
    EXPECT_NEAR(double(n) / double(pts.size()), stop_at, 0.002);
    ASSERT_TRUE(valid(t));
    // The points that went in, triangulated exactly.
    std::vector<Point_3> held;
    for (auto v = t.unique_vertices_begin(); v != t.unique_vertices_end(); ++v) held.push_back(v.base()->point());
    if (!held.empty()) {
      EXPECT_TRUE(same_as_oracle(canonical_form(t, Point_ids<>(held)), oracle_of(held, unit_cube)));
    }
    // Going on from there inserts the rest.
    t.insert(pts.begin(), pts.end());
    EXPECT_EQ(t.number_of_vertices(), pts.size());
    EXPECT_TRUE(valid(t));
  }
}

}  // namespace

} // namespace p3dt_test::triangulation_api_tests
