// The engine's shared state and geometry (internal/Triangulation_core.h), on cores read from
// triangulations of a cube in 1 sheet (300 spread points; the 4×4×4 grid, cospherical
// everywhere) and in the covering (12 points; 6 points in a 1×2×1 cuboid, 5×3×5 sheets):
//  * walk() from any start ends in a cell whose lifted tetrahedron holds the lifted query (CGAL's
//    exact orientations), with the location type and indices those orientations give, and the
//    query's lift still in the class of its copy;
//  * lift_near() gives a lift of the copy's class within half a stored period of the vertex;
//  * frame_shift(c, i, n) is the lift of each shared vertex in n minus its lift in c;
//  * is_canonical() picks exactly one stored translate of each cell, facet and edge;
//  * in_conflict() and is_positively_oriented() agree with CGAL's exact predicates;
//  * validated_point() maps the upper faces to the lower ones and names bad points;
//    canonicalize_point() brings far points into the half-open domain by whole periods.
#include "support/p3dt_helpers.h"

#include <p3dt/internal/Triangulation_core.h>
#include <p3dt/internal/Triangulation_io.h>

#include <gtest/gtest.h>

#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <vector>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::triangulation_core_tests {

using p3dt::internal::Offset;
using Core = p3dt::internal::Triangulation_core<Gt, T::Tds>;
using Cell_handle = Core::Cell_handle;

struct Named_core {
  std::string name;
  std::vector<Point_3> pts;
  std::unique_ptr<Core> core;
};

std::vector<Named_core> cores() {
  const Domain cuboid{0.0, 1.0, {1.0, 2.0, 1.0}};
  std::vector<Named_core> out;
  auto add = [&](const char* name, const Domain& d, const std::vector<Point_3>& pts) {
    T t(d.iso());
    t.insert(pts.begin(), pts.end());
    std::stringstream s;
    s << t;
    out.push_back({name, pts, std::make_unique<Core>(t.geom_traits())});
    p3dt::internal::Triangulation_io<Core>::read(s, *out.back().core);
  };
  add("1 sheet, 300 points", unit_cube, random_dyadic_points(300, unit_cube, 5));
  add("1 sheet, 4x4x4 grid", unit_cube, cubic_grid(4, unit_cube));
  add("covering, 12 points", unit_cube, random_dyadic_points(12, unit_cube, 6));
  add("covering of a cuboid, 6 points", cuboid, random_dyadic_points(6, cuboid, 4));
  EXPECT_EQ(out[0].core->copies(), 1u);
  EXPECT_EQ(out[1].core->copies(), 1u);
  EXPECT_EQ(out[2].core->copies(), 27u);
  EXPECT_EQ(out[3].core->copies(), 75u);
  return out;
}

double edge(const Core& core, int a) { return core.domain().max_coord(a) - core.domain().min_coord(a); }
// p + k∘c: exact in double for the dyadic points and small lifts used here.
Point_3 lifted(const Core& core, const Point_3& p, const Offset& k) {
  return Point_3(p.x() + k[0] * edge(core, 0), p.y() + k[1] * edge(core, 1), p.z() + k[2] * edge(core, 2));
}
Point_3 lifted(const Core& core, Cell_handle c, int i) { return lifted(core, c->vertex(i)->point(), core.get_offset(c, i)); }
bool in_class(const Offset& k, const Offset& zeta, const p3dt::internal::Sheets& h) {
  for (int a = 0; a < 3; ++a)
    if (p3dt::internal::floor_mod(k[a] - zeta[a], h[std::size_t(a)]) != 0) return false;
  return true;
}

TEST(TriangulationCore, WalkEndsInACellHoldingTheQuery) {
  std::vector<Point_3> queries = random_dyadic_points(20, unit_cube, 31);
  for (const Point_3& q : {Point_3(0.25, 0.5, 0.75), Point_3(0.125, 0, 0), Point_3(0.125, 0.125, 0), Point_3(0.125, 0.125, 0.125), Point_3(0, 0.375, 0.75)})
    queries.push_back(q); // on a grid point, edge, face, cube centre
  for (const Named_core& nc : cores()) {
    SCOPED_TRACE(nc.name);
    const Core& core = *nc.core;
    std::vector<Cell_handle> starts;
    for (auto c = core.tds().cells_begin(); c != core.tds().cells_end(); ++c) starts.push_back(c);
    std::map<int, int> types;
    for (std::size_t n = 0; n < queries.size(); ++n)
      for (const Cell_handle& start : {starts.front(), starts[(n * 7919) % starts.size()]}) {
        const Point_3& q = queries[n];
        Offset kq = core.lift_near(q, 0, start, 0);
        Core::Locate_type lt;
        int li = -2, lj = -2;
        const Cell_handle c = core.walk(q, kq, start, lt, li, lj);
        EXPECT_TRUE(in_class(kq, Offset(), core.covering().sheets())) << "the walk left copy 0's lifts";
        std::array<Point_3, 4> x;
        for (int i = 0; i < 4; ++i) x[std::size_t(i)] = lifted(core, c, i);
        std::vector<int> zero;
        for (int i = 0; i < 4; ++i) {
          std::array<Point_3, 4> y = x;
          y[std::size_t(i)] = lifted(core, q, kq);
          const CGAL::Orientation o = CGAL::orientation(y[0], y[1], y[2], y[3]);
          ASSERT_NE(o, CGAL::NEGATIVE) << q << ": outside facet " << i;
          if (o == CGAL::ZERO) zero.push_back(i);
        }
        ++types[lt];
        const std::size_t expected_zeros[] = {3, 2, 1, 0}; // VERTEX, EDGE, FACET, CELL
        ASSERT_LT(int(lt), 4);
        ASSERT_EQ(zero.size(), expected_zeros[lt]) << q;
        auto is_zero = [&](int i) { return std::find(zero.begin(), zero.end(), i) != zero.end(); };
        if (lt == Core::VERTEX) {
          EXPECT_EQ(x[std::size_t(li)], lifted(core, q, kq));
        } else if (lt == Core::EDGE) {
          EXPECT_TRUE(li != lj && !is_zero(li) && !is_zero(lj));
        } else if (lt == Core::FACET) {
          EXPECT_TRUE(is_zero(li));
        }
      }
    if (nc.name == "1 sheet, 4x4x4 grid") {
      EXPECT_TRUE(types[Core::VERTEX] > 0 && types[Core::EDGE] > 0);
    }
  }
}

TEST(TriangulationCore, LiftNearIsWithinHalfAStoredPeriodInTheCopysClass) {
  const std::vector<Point_3> queries = random_dyadic_points(4, unit_cube, 32);
  for (const Named_core& nc : cores()) {
    SCOPED_TRACE(nc.name);
    const Core& core = *nc.core;
    const p3dt::internal::Sheets& h = core.covering().sheets();
    std::size_t n = 0;
    for (auto c = core.tds().cells_begin(); c != core.tds().cells_end() && n < 100; ++c, ++n)
      for (int i = 0; i < 4; ++i)
        for (const Point_3& q0 : queries) {
          const Point_3 q(q0.x(), q0.y() * edge(core, 1), q0.z()); // in the cuboid too
          for (int copy = 0; copy < int(core.copies()); copy += 1 + int(n % 7)) {
            const Offset k = core.lift_near(q, copy, c, i);
            ASSERT_TRUE(in_class(k, core.covering().copy_shift_of(copy), h));
            const Point_3 y = lifted(core, q, k), v = lifted(core, c, i);
            for (int a = 0; a < 3; ++a) ASSERT_LE(2 * std::abs(y[a] - v[a]), h[std::size_t(a)] * edge(core, a)) << "axis " << a;
          }
        }
  }
}

TEST(TriangulationCore, FrameShiftIsTheDifferenceOfTheSharedLifts) {
  for (const Named_core& nc : cores()) {
    SCOPED_TRACE(nc.name);
    const Core& core = *nc.core;
    std::size_t nonzero = 0;
    for (auto c = core.tds().cells_begin(); c != core.tds().cells_end(); ++c)
      for (int i = 0; i < 4; ++i) {
        const Cell_handle n = c->neighbor(i);
        const Offset s = core.frame_shift(c, i, n);
        nonzero += !s.is_null();
        for (int j = 0; j < 4; ++j) {
          if (j == i) continue;
          ASSERT_EQ(s, core.get_offset(n, n->index(c->vertex(j))) - core.get_offset(c, j));
        }
      }
    EXPECT_GT(nonzero, 0u) << "some cells wrap around the torus";
  }
}

// Groups the stored simplices of N vertices by their torus class; each class must have
// copies() members of which is_canonical() picks exactly one.
template <std::size_t N>
struct Classes {
  std::map<Periodic_simplex<N>, std::pair<std::size_t, std::size_t>> count; // members, canonical
  template <class Ids>
  void add(const Core& core, const Ids& id, Cell_handle c, const std::array<int, N>& idx, bool canonical) {
    Periodic_simplex<N> s;
    for (std::size_t j = 0; j < N; ++j) {
      const Offset k = core.get_offset(c, idx[j]);
      s[j] = Periodic_vertex{id(c->vertex(idx[j])->point()), Int3{k[0], k[1], k[2]}};
    }
    auto& e = count[canonicalize_simplex<N>(s)];
    ++e.first;
    e.second += canonical;
  }
  ::testing::AssertionResult one_each(std::size_t copies) const {
    for (const auto& e : count)
      if (e.second.first != copies || e.second.second != 1)
        return ::testing::AssertionFailure() << e.first << ": " << e.second.first << " stored, " << e.second.second << " canonical";
    return ::testing::AssertionSuccess();
  }
};

TEST(TriangulationCore, IsCanonicalPicksOneTranslateOfEachSimplex) {
  for (const Named_core& nc : cores()) {
    SCOPED_TRACE(nc.name);
    const Core& core = *nc.core;
    const Point_ids<> id(nc.pts);
    Classes<4> cells;
    Classes<3> facets;
    Classes<2> edges;
    for (auto c = core.tds().cells_begin(); c != core.tds().cells_end(); ++c) cells.add(core, id, c, {0, 1, 2, 3}, core.is_canonical(c));
    for (auto f = core.tds().facets_begin(); f != core.tds().facets_end(); ++f)
      facets.add(core, id, f->first, {(f->second + 1) & 3, (f->second + 2) & 3, (f->second + 3) & 3}, core.is_canonical(*f));
    for (auto e = core.tds().edges_begin(); e != core.tds().edges_end(); ++e)
      edges.add(core, id, e->first, {e->second, e->third}, core.is_canonical(*e));
    EXPECT_TRUE(cells.one_each(core.copies()));
    EXPECT_TRUE(facets.one_each(core.copies()));
    EXPECT_TRUE(edges.one_each(core.copies()));
  }
}

TEST(TriangulationCore, PredicateFacadeAgreesWithCgalsExactPredicates) {
  const std::vector<Point_3> queries = random_dyadic_points(3, unit_cube, 33);
  for (const Named_core& nc : cores()) {
    SCOPED_TRACE(nc.name);
    const Core& core = *nc.core;
    std::size_t conflicts = 0, tests = 0;
    for (auto c = core.tds().cells_begin(); c != core.tds().cells_end(); ++c) {
      const Point_3 x0 = lifted(core, c, 0), x1 = lifted(core, c, 1), x2 = lifted(core, c, 2), x3 = lifted(core, c, 3);
      EXPECT_EQ(core.is_positively_oriented(c), CGAL::orientation(x0, x1, x2, x3) == CGAL::POSITIVE);
      for (const Point_3& q0 : queries)
        for (const Offset& kq : {Offset(), Offset(1, 0, 0), Offset(0, -1, 1), core.get_offset(c, 2)}) {
          const Point_3 q(q0.x(), q0.y() * edge(core, 1), q0.z());
          const auto side = CGAL::side_of_oriented_sphere(x0, x1, x2, x3, lifted(core, q, kq));
          if (side == CGAL::ON_ORIENTED_BOUNDARY) continue; // the perturbation decides
          ++tests;
          conflicts += side == CGAL::ON_POSITIVE_SIDE;
          ASSERT_EQ(core.in_conflict(c, q, kq), side == CGAL::ON_POSITIVE_SIDE);
        }
    }
    EXPECT_GT(conflicts, 0u);
    EXPECT_LT(conflicts, tests);
  }
}

TEST(TriangulationCore, ValidatedPointMapsUpperFacesAndNamesBadPoints) {
  Gt gt;
  gt.set_domain(big_cube.iso());
  const Core core(gt);
  EXPECT_EQ(core.validated_point(Point_3(-50, 0, 49.75), 0), Point_3(-50, 0, 49.75));
  EXPECT_EQ(core.validated_point(Point_3(50, 0.5, 50), 0), Point_3(-50, 0.5, -50)) << "upper faces are the lower ones";
  auto message = [&](const Point_3& p, std::size_t index) -> std::string {
    try {
      core.validated_point(p, index);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no exception";
  };
  const std::string domain = " [-50 -50 -50] .. [50 50 50] (upper faces identified with lower ones)";
  EXPECT_EQ(message(Point_3(50.5, 0, 0), 7), "p3dt: point #7 (50.5, 0, 0) lies outside the periodic domain" + domain);
  EXPECT_EQ(message(Point_3(0, -50.25, 0), std::size_t(-1)), "p3dt: point (0, -50.25, 0) lies outside the periodic domain" + domain);
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(message(Point_3(1e300, 0, inf), 3), "p3dt: point #3 (1.0000000000000001e+300, 0, inf) has a NaN or infinite coordinate; the domain is" + domain)
      << "named for its infinity, not for lying outside";
  EXPECT_NE(message(Point_3(0, nan, 0), 0).find("has a NaN or infinite coordinate"), std::string::npos);
}

TEST(TriangulationCore, CanonicalizePointMovesByWholePeriods) {
  Gt gt;
  gt.set_domain(big_cube.iso());
  const Core big(gt);
  const Core unit{Gt()};
  EXPECT_EQ(unit.canonicalize_point(Point_3(1e6 + 0.25, -3.75, 2.5)), Point_3(0.25, 0.25, 0.5));
  EXPECT_EQ(unit.canonicalize_point(Point_3(1, 0.5, 1)), Point_3(0, 0.5, 0));
  EXPECT_EQ(big.canonicalize_point(Point_3(150, -51, 49.5)), Point_3(-50, 49, 49.5));
  // A rounding error below the lower face would land on the upper one: the lower face it is.
  EXPECT_EQ(unit.canonicalize_point(Point_3(-1e-20, 0.5, 0.5)), Point_3(0, 0.5, 0.5));
  std::mt19937 rng(34);
  for (int n = 0; n < 200; ++n) {
    const Core& core = n % 2 ? big : unit;
    std::array<double, 3> x;
    for (double& xa : x) xa = (double(rng() % 2000001) - 1e6) + double(rng() % 1024) / 1024;
    const Point_3 r = core.canonicalize_point(Point_3(x[0], x[1], x[2]));
    for (int a = 0; a < 3; ++a) {
      ASSERT_TRUE(r[a] >= core.domain().min_coord(a) && r[a] < core.domain().max_coord(a)) << r;
      const Exact periods = (Exact(x[std::size_t(a)]) - Exact(r[a])) / Exact(edge(core, a));
      ASSERT_EQ(Exact(std::floor(CGAL::to_double(periods))), periods) << "moved by " << periods << " periods";
    }
  }
  EXPECT_THROW(unit.canonicalize_point(Point_3(std::numeric_limits<double>::quiet_NaN(), 0, 0)), std::invalid_argument);
}

} // namespace p3dt_test::triangulation_core_tests
