// The covering-space policy, transition by transition:
//  * 27 sheets -> 1 by the edge criterion (no edge >= c/sqrt(6) left: is_1_cover_guaranteed());
//  * 27 sheets -> 1 by the simplicial-complex test of Theorem 2 alone (long edges remain);
//  * sets that stay in the 27-sheeted covering;
//  * single insertions after a checked 1-sheet state (which may go back to the covering);
//  * explicit convert_to_1_sheeted_covering();
// and what holds in each state: stored = 27 x unique counts in the covering, the unique
// iterators, copies sharing their original's point, original vertex handles surviving every
// switch. The number of sheets is judged against exact, library-independent facts: the
// oracle's triangulation decides Theorem 2's condition, an exact count decides the long edges.

#include "support/p3dt_helpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <set>
#include <string>
#include <vector>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::triangulation_covering_tests {

namespace {

// What must hold in any state, from exact facts only:
//  * without the 1-sheet guarantee (covering or checked 1 sheet) some edge is long: with none
//    left the triangulation would have switched (Lemma 4). With the guarantee, edges of length
//    in [c/sqrt(6), c/2) may come back after the switch (the empty balls stay smaller than
//    c/2), so nothing is asserted about them then;
//  * the library's long-edge count is zero exactly with the guarantee;
//  * 1 sheet => the projection is a simplicial complex (decided on the oracle's cells);
//  * is_triangulation_in_1_sheet() is the oracle's answer.
::testing::AssertionResult state_is_justified(const T& t, const Canonical_triangulation& oracle) {
  const bool sc = projection_is_simplicial_complex(oracle);
  std::ostringstream why;
  if (!t.is_1_cover_guaranteed() && count_long_edges_exactly(t) == 0)
    why << "no long edge, yet no 1-sheet guarantee (" << how_reached(t) << "); ";
  if (t.is_1_cover_guaranteed() != (t.number_of_too_long_edge_incidences() == 0))
    why << "the library's long-edge count disagrees with is_1_cover_guaranteed(); ";
  if (t.is_1_cover() && !sc) why << "1-sheeted although the projection is not a simplicial complex; ";
  if (t.is_triangulation_in_1_sheet() != sc)
    why << "is_triangulation_in_1_sheet() = " << t.is_triangulation_in_1_sheet() << ", the oracle says " << sc << "; ";
  if (t.is_1_cover() != (t.number_of_sheets() == T::Covering_sheets{1, 1, 1}) ||
      (!t.is_1_cover() && t.number_of_sheets() != T::Covering_sheets{3, 3, 3}))
    why << "number_of_sheets() disagrees with is_1_cover(); ";
  if (why.str().empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << why.str();
}

// Copies: each original has exactly copies_of(t) stored vertices, all with its point and
// distinct copy shifts in {0..h-1}^3; the canonical form from the unique cells equals the one
// from all stored cells (where each torus cell must appear copies_of(t) times).
::testing::AssertionResult copies_are_consistent(const T& t, const Point_ids<>& ids) {
  std::map<const T::Vertex*, std::set<std::array<int, 3>>> shifts;
  for (auto v = t.vertices_begin(); v != t.vertices_end(); ++v) {
    const T::Vertex_handle o = t.original(v);
    if (t.original(o) != o) return ::testing::AssertionFailure() << "original() of an original is not itself";
    if (!(o->point() == v->point())) return ::testing::AssertionFailure() << "a copy has another point";
    const T::Offset s = t.periodic_point(v).second;
    for (int a = 0; a < 3; ++a)
      if (s[a] < 0 || s[a] >= t.number_of_sheets()[a])
        return ::testing::AssertionFailure() << "copy shift out of range: " << s;
    if ((v == o) != s.is_null()) return ::testing::AssertionFailure() << "the original's shift is not zero";
    if (!shifts[&*o].insert({s.x(), s.y(), s.z()}).second)
      return ::testing::AssertionFailure() << "two copies of a point with the same shift";
  }
  if (shifts.size() != t.number_of_vertices()) return ::testing::AssertionFailure() << "wrong number of originals";
  for (const auto& e : shifts)
    if (e.second.size() != copies_of(t))
      return ::testing::AssertionFailure() << "a point has " << e.second.size() << " copies";
  const std::function<int(const Point_3&)> id_of = [&ids](const Point_3& p) { return ids(p); };
  if (canonical_from_cgal_periodic(t, id_of) != canonical_form(t, ids))
    return ::testing::AssertionFailure() << "the unique cells are not one translate of each stored class";
  return ::testing::AssertionSuccess();
}

// All checks of one state against the oracle of its points.
void check_state(const T& t, const std::vector<Point_3>& pts, const Canonical_triangulation& oracle) {
  ASSERT_TRUE(valid(t));
  const Point_ids<> ids(pts);
  EXPECT_TRUE(same_as_oracle(canonical_form(t, ids), oracle));
  EXPECT_TRUE(consistent_counts(t));
  EXPECT_TRUE(counts_match_oracle(t, oracle));
  EXPECT_TRUE(copies_are_consistent(t, ids));
  EXPECT_TRUE(state_is_justified(t, oracle));
}

// ---- 27 -> 1 by the edge criterion ---------------------------------------------------------

// A large uniform range ends with the 1-sheet guarantee, which only the edge criterion gives.
TEST(Covering, EdgeCriterionSwitchRange) {
  for (const Domain& d : {unit_cube, big_cube}) {
    SCOPED_TRACE(d.name());
    const std::vector<Point_3> pts = random_dyadic_points(3000, d, 32u);
    T t(d.iso());
    t.insert(pts.begin(), pts.end());
    EXPECT_TRUE(t.is_1_cover_guaranteed());
    check_state(t, pts, oracle_of(pts, d));
  }
}

// One by one, a uniform set in random order and one from the outside in (farthest from the
// cube's centre first): the number of points at which the triangulation reaches 1 sheet and
// then the guarantee, and whether the guarantee came straight from the covering (the edge
// criterion) or after a checked 1-sheet phase (the SC test is tried whenever the number of
// points has grown by an eighth). The guarantee is never lost; the vertex handles returned by
// insert() survive every switch.
TEST(Covering, EdgeCriterionSwitchOneByOne) {
  int straight_from_covering = 0;
  for (const bool outside_in : {false, true}) {
    const Domain d = outside_in ? big_cube : unit_cube;
    std::vector<Point_3> pts = random_dyadic_points(outside_in ? 250 : 300, d, 31u);
    if (outside_in) {
      auto from_centre = [&](const Point_3& p) {
        double s = 0;
        for (int a = 0; a < 3; ++a) s += (p[a] - (d.a + d.c / 2)) * (p[a] - (d.a + d.c / 2));
        return s;
      };
      std::sort(pts.begin(), pts.end(),
                [&](const Point_3& p, const Point_3& q) { return from_centre(p) > from_centre(q); });
    }
    const std::string order = outside_in ? "outside in" : "random order";
    SCOPED_TRACE(d.name() + ", " + order);
    T t(d.iso());
    std::vector<T::Vertex_handle> handles;
    std::size_t one_sheet_at = 0, guaranteed_at = 0, back_to_covering = 0;
    bool from_covering = false;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const bool was_1_cover = t.is_1_cover(), was_guaranteed = t.is_1_cover_guaranteed();
      handles.push_back(t.insert(pts[i]));
      if (check_after_step(i, pts.size())) {
        ASSERT_TRUE(valid(t)) << "after point #" << i;
      }
      if (was_guaranteed) {
        ASSERT_TRUE(t.is_1_cover_guaranteed()) << "lost the guarantee at point #" << i;
      }
      if (t.is_1_cover() && !was_1_cover && one_sheet_at == 0) one_sheet_at = i + 1;
      if (!t.is_1_cover() && was_1_cover) ++back_to_covering;
      if (t.is_1_cover_guaranteed() && !was_guaranteed) {
        guaranteed_at = i + 1;
        from_covering = !was_1_cover;
        EXPECT_EQ(count_long_edges_exactly(t), 0u) << "the guarantee came with a long edge";
      }
      if (t.is_1_cover() != was_1_cover || t.is_1_cover_guaranteed() != was_guaranteed) {
        // The full check at every switch, and the handles.
        const std::vector<Point_3> so_far(pts.begin(), pts.begin() + std::ptrdiff_t(i + 1));
        check_state(t, so_far, oracle_of(so_far, d));
        std::set<const T::Vertex*> alive;
        for (auto v = t.unique_vertices_begin(); v != t.unique_vertices_end(); ++v) alive.insert(&*v);
        for (std::size_t j = 0; j < handles.size(); ++j) {
          ASSERT_TRUE(alive.count(&*handles[j])) << "the handle of point #" << j << " died at point #" << i;
          ASSERT_EQ(handles[j]->point(), pts[j]);
        }
      }
    }
    ASSERT_NE(guaranteed_at, 0u) << "the uniform points never reached the 1-sheet guarantee";
    check_state(t, pts, oracle_of(pts, d));
    straight_from_covering += from_covering ? 1 : 0;
    std::cout << "  " << d.name() << " " << order << ": 1 sheet after " << one_sheet_at << " points, "
              << back_to_covering << " time(s) back to the covering, guaranteed after " << guaranteed_at << " of "
              << pts.size()
              << (from_covering ? " (by the edge criterion straight from the covering)"
                                : " (by the edge criterion in a checked 1-sheet phase)")
              << std::endl;
  }
  // The simplicial-complex test runs each time the point count grows by an eighth, and a
  // projection without long edges is a simplicial complex, so the edge criterion rarely fires
  // straight from the covering one by one (it can: between two tests). Either way the
  // transitions above were checked against the oracle.
  std::cout << "  guarantee straight from the covering in " << straight_from_covering << " of 2 orders" << std::endl;
}

// ---- 27 -> 1 by the simplicial-complex test; the census -----------------------------------

struct Census {
  int edge_criterion = 0, sc_test = 0, covering = 0;
};

// Small random sets: after a range insertion the triangulation is 1-sheeted exactly when the
// oracle's projection is a simplicial complex, and some of them get there only by the SC test.
// Returns the point sets that ended 1-sheeted by the SC test.
std::vector<std::vector<Point_3>> census(const Domain& d, Census& c, bool full_checks = true) {
  std::vector<std::vector<Point_3>> sc_sets;
  for (std::size_t n : {20, 30, 40, 50, 60, 70, 80, 100, 120, 150, 200}) {
    for (std::uint32_t seed = 1; seed <= 4; ++seed) {
      SCOPED_TRACE(d.name() + ", n = " + std::to_string(n) + ", seed " + std::to_string(seed));
      const std::vector<Point_3> pts = random_dyadic_points(n, d, 4000u + 10u * std::uint32_t(n) + seed);
      T t(d.iso());
      t.insert(pts.begin(), pts.end());
      EXPECT_TRUE(valid(t));
      if (full_checks) {
        const Canonical_triangulation oracle = oracle_of(pts, d);
        check_state(t, pts, oracle);
        EXPECT_EQ(t.is_1_cover(), projection_is_simplicial_complex(oracle));
      }
      if (t.is_1_cover_guaranteed()) {
        ++c.edge_criterion;
      } else if (t.is_1_cover()) {
        ++c.sc_test;
        if (full_checks) {
          EXPECT_GT(count_long_edges_exactly(t), 0u);
        }
        sc_sets.push_back(pts);
      } else {
        ++c.covering;
      }
    }
  }
  return sc_sets;
}

TEST(Covering, SimplicialComplexTestSwitch) {
  Census total;
  for (const Domain& d : {unit_cube, big_cube}) {
    Census c;
    const auto sc_sets = census(d, c);
    EXPECT_GT(sc_sets.size(), 0u) << "no small set reached 1 sheet by the simplicial-complex test alone";
    std::cout << "  " << d.name() << ": of " << c.edge_criterion + c.sc_test + c.covering
              << " random sets (n = 20..200, range insertion), " << c.edge_criterion << " ended 1-sheeted by the edge criterion, "
              << c.sc_test << " by the SC test, " << c.covering << " in the 27-sheeted covering" << std::endl;
    total.edge_criterion += c.edge_criterion;
    total.sc_test += c.sc_test;
    total.covering += c.covering;
  }
  std::cout << "  census: edge criterion " << total.edge_criterion << " / SC test " << total.sc_test << " / covering "
            << total.covering << std::endl;
}

// ---- staying in the covering -----------------------------------------------------------------

// Sets whose projection is not a simplicial complex: tiny sets, clusters, a flat layer. They
// stay 27-sheeted, is_triangulation_in_1_sheet() says no, and convert_to_1_sheeted_covering()
// refuses and changes nothing.
TEST(Covering, StaysInTheCovering) {
  for (const Domain& d : {unit_cube, big_cube}) {
    const Point_3 centre(d.a + 0.375 * d.c, d.a + 0.5 * d.c, d.a + 0.625 * d.c);
    std::vector<std::pair<std::string, std::vector<Point_3>>> sets = {
        {"1 point", random_dyadic_points(1, d, 41u)},
        {"2 points", random_dyadic_points(2, d, 42u)},
        {"3 points", random_dyadic_points(3, d, 43u)},
        {"cluster of 5", dyadic_cluster(5, centre, d.c / 64, 44u)},
        {"cluster of 30", dyadic_cluster(30, centre, d.c / 64, 45u)},
        {"cluster of 60", dyadic_cluster(60, centre, d.c / 16, 46u)},
        {"tiny cluster of 20 (radius 2^-30 c)", dyadic_cluster(20, centre, d.c * std::ldexp(1.0, -30), 50u)},
    };
    std::vector<Point_3> two_clusters = dyadic_cluster(20, centre, d.c / 64, 47u);
    for (const Point_3& p : dyadic_cluster(20, Point_3(d.a, d.a + d.c / 8, d.a + d.c / 4), d.c / 64, 48u)) {
      auto in = [&](double x) { return x < d.a ? x + d.c : x; };
      two_clusters.emplace_back(in(p.x()), in(p.y()), in(p.z()));  // wrapped across three faces
    }
    sets.emplace_back("two clusters", two_clusters);
    std::vector<Point_3> layer;  // 64 points on the plane z = a
    for (const Point_3& p : random_dyadic_points(64, d, 49u)) layer.emplace_back(p.x(), p.y(), d.a);
    sets.emplace_back("flat layer of 64", layer);

    for (const auto& s : sets) {
      SCOPED_TRACE(s.first + " in " + d.name());
      const std::vector<Point_3>& pts = s.second;
      const Canonical_triangulation oracle = oracle_of(pts, d);
      for (int how = 0; how < (d.a == big_cube.a ? 2 : 1); ++how) {  // one by one: in one domain
        T t(d.iso());
        if (how == 0) {
          t.insert(pts.begin(), pts.end());
        } else {
          ASSERT_TRUE(insert_one_by_one(t, pts));
        }
        check_state(t, pts, oracle);
        EXPECT_FALSE(t.is_1_cover());
        EXPECT_EQ(t.number_of_sheets(), (T::Covering_sheets{3, 3, 3}));
        EXPECT_FALSE(t.is_triangulation_in_1_sheet());
        EXPECT_EQ(t.number_of_stored_cells(), 27 * t.number_of_cells());
        EXPECT_EQ(t.number_of_stored_vertices(), 27 * pts.size());
        EXPECT_FALSE(t.convert_to_1_sheeted_covering());
        check_state(t, pts, oracle);
        EXPECT_FALSE(t.is_1_cover());
        if (how == 0) {
          std::cout << "  " << s.first << " in " << d.name() << ": " << t.number_of_cells() << " cells, "
                    << t.number_of_stored_cells() << " stored, stays 27-sheeted" << std::endl;
        }
      }
    }
  }
}

// ---- after a checked 1-sheet state -----------------------------------------------------------

// The circumcentre of the cell with the largest circumball, rounded to the dyadic grid of the
// generators and brought into the domain: the insertion with the largest conflict region, the
// likeliest to break the simplicial complex.
Point_3 centre_of_largest_ball(const T& t, const Domain& d) {
  double best = -1;
  Point_3 centre(0, 0, 0);
  for (auto it = t.unique_cells_begin(); it != t.unique_cells_end(); ++it) {
    const auto tet = t.tetrahedron(t.periodic_tetrahedron(it.base()));
    const Point_3 o = CGAL::circumcenter(tet[0], tet[1], tet[2], tet[3]);
    const double r2 = CGAL::squared_distance(o, tet[0]);
    if (r2 > best) {
      best = r2;
      centre = o;
    }
  }
  auto snap = [&](double x) {
    double m = std::floor((x - d.a) / d.c * 1048576.0);
    m -= 1048576.0 * std::floor(m / 1048576.0);
    return d.a + d.c * (m / 1048576.0);
  };
  return Point_3(snap(centre.x()), snap(centre.y()), snap(centre.z()));
}

// From checked 1-sheet states found by the census, 25 more points one by one (random ones,
// and centres of the largest empty balls): always valid and equal to the oracle; the switches
// are counted.
TEST(Covering, SingleInsertionsAfterCheckedOneSheet) {
  int back_to_covering = 0, to_guaranteed = 0, back_to_one_sheet = 0, insertions = 0, start_states = 0;
  for (const Domain& d : {unit_cube, big_cube}) {
    Census ignored;
    const auto sc_sets = census(d, ignored, false);
    const std::size_t sets = scaled(3, 1);  // starting states per domain, at least one
    for (std::size_t s = 0; s < sc_sets.size() && s < sets; ++s) {
      for (int strategy = 0; strategy < 2; ++strategy) {
        SCOPED_TRACE(d.name() + ", SC set #" + std::to_string(s) + (strategy ? ", largest balls" : ", random"));
        std::vector<Point_3> pts = sc_sets[s];
        std::set<Point_3> present(pts.begin(), pts.end());
        T t(d.iso());
        t.insert(pts.begin(), pts.end());
        ASSERT_TRUE(t.is_1_cover() && !t.is_1_cover_guaranteed());
        check_state(t, pts, oracle_of(pts, d));
        ++start_states;
        const std::vector<Point_3> extra = random_dyadic_points(25, d, 900u + std::uint32_t(s));
        for (int i = 0; i < 25; ++i) {
          const Point_3 p = strategy == 0 ? extra[std::size_t(i)] : centre_of_largest_ball(t, d);
          if (!present.insert(p).second) continue;
          pts.push_back(p);
          const bool one = t.is_1_cover(), guaranteed = t.is_1_cover_guaranteed();
          const T::Vertex_handle v = t.insert(p);
          ++insertions;
          ASSERT_EQ(v->point(), p);
          check_state(t, pts, oracle_of(pts, d));
          if (one && !t.is_1_cover()) ++back_to_covering;
          if (!one && t.is_1_cover()) ++back_to_one_sheet;
          if (!guaranteed && t.is_1_cover_guaranteed()) ++to_guaranteed;
        }
      }
    }
  }
  EXPECT_GT(start_states, 0);
  std::cout << "  " << insertions << " single insertions from " << start_states << " checked 1-sheet states: "
            << back_to_covering << " went back to the covering, " << back_to_one_sheet << " returned to 1 sheet, "
            << to_guaranteed << " reached the 1-sheet guarantee" << std::endl;
}

// ---- explicit conversion ---------------------------------------------------------------------

// One by one, the SC test only runs when the number of points has grown by an eighth, so
// between two tests a covering whose projection is already a simplicial complex occurs;
// convert_to_1_sheeted_covering() then converts it without changing the triangulation, and the
// original vertex handles survive.
TEST(Covering, ExplicitConversion) {
  int converted = 0;
  for (const Domain& d : {unit_cube, big_cube}) {
    for (std::size_t n : {100, 200}) {
      SCOPED_TRACE(d.name() + ", n = " + std::to_string(n));
      std::vector<Point_3> all = random_dyadic_points(n, d, 5000u + std::uint32_t(n));
      std::sort(all.begin(), all.end());
      T t(d.iso());
      std::vector<T::Vertex_handle> handles;
      std::vector<Point_3> pts;
      for (const Point_3& p : all) {  // sorted along x: the SC test fails while half is empty
        handles.push_back(t.insert(p));
        pts.push_back(p);
        if (check_after_step(pts.size() - 1, all.size())) {
          ASSERT_TRUE(valid(t));
        }
        if (!t.is_1_cover() && t.is_triangulation_in_1_sheet()) break;
      }
      if (t.is_1_cover() || !t.is_triangulation_in_1_sheet()) continue;
      const Canonical_triangulation oracle = oracle_of(pts, d);
      check_state(t, pts, oracle);
      ASSERT_TRUE(projection_is_simplicial_complex(oracle));
      EXPECT_TRUE(t.is_triangulation_in_1_sheet());
      EXPECT_TRUE(t.convert_to_1_sheeted_covering());
      ++converted;
      std::cout << "  " << d.name() << ", " << n << " points swept along x: converted explicitly" << std::endl;
      EXPECT_TRUE(t.is_1_cover());
      check_state(t, pts, oracle);
      for (std::size_t j = 0; j < handles.size(); ++j) {
        EXPECT_EQ(handles[j]->point(), pts[j]);
        EXPECT_EQ(t.original(handles[j]), handles[j]);
      }
      EXPECT_TRUE(t.convert_to_1_sheeted_covering());  // already 1-sheeted: a no-op
      check_state(t, pts, oracle);
      // And it goes on: more points, one by one.
      std::vector<Point_3> more = pts;
      for (const Point_3& p : random_dyadic_points(20, d, 6000u + std::uint32_t(n))) {
        if (std::find(more.begin(), more.end(), p) != more.end()) continue;
        more.push_back(p);
        t.insert(p);
        ASSERT_TRUE(valid(t));
      }
      check_state(t, more, oracle_of(more, d));
    }
  }
  EXPECT_GT(converted, 0) << "no covering with a simplicial-complex projection was found";
  std::cout << "  explicit conversions to 1 sheet: " << converted << std::endl;
}

}  // namespace

} // namespace p3dt_test::triangulation_covering_tests
