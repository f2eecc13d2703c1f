// The scaffold of range insertions into an empty triangulation (internal/Scaffold_lattice.h):
//  * the dummy lattice is used only where it is exact (scaffold_coordinates());
//  * whatever path the range takes — dummies out after the whole range or after its first
//    scaffold_points_per_dummy points per dummy, dummies that stay longer because the points in
//    do not make a simplicial complex without them yet, a start over in the covering (a
//    cluster), range points on dummy points (a lattice containing the scaffold's), infos, a
//    cancelled range, a cuboid — the result is the oracle's triangulation of the range's
//    points, and no dummy is left.

#include "support/p3dt_helpers.h"

#include <p3dt/internal/Scaffold_lattice.h>

#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <set>
#include <string>
#include <utility>
#include <vector>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::scaffold_lattice_tests {

namespace {

using p3dt::internal::scaffold_min_points;
// The cube's scaffold has 64 dummies: they go out after this many points of a range.
const std::size_t scaffold_removal_after = p3dt::internal::scaffold_points_per_dummy * 64;

// Every vertex is one of pts (no dummy left), each point once.
::testing::AssertionResult holds_exactly(const T& t, const std::vector<Point_3>& pts) {
  std::set<Point_3> want(pts.begin(), pts.end()), have;
  for (auto v = t.unique_vertices_begin(); v != t.unique_vertices_end(); ++v) {
    if (!want.count(v.base()->point())) return ::testing::AssertionFailure() << "a vertex at " << v.base()->point() << " is no range point";
    have.insert(v.base()->point());
  }
  if (have.size() != want.size()) return ::testing::AssertionFailure() << have.size() << " of " << want.size() << " points held";
  return ::testing::AssertionSuccess();
}

void expect_oracle(const std::vector<Point_3>& pts, const Domain& d) {
  T t(d.iso());
  t.insert(pts.begin(), pts.end());
  ASSERT_TRUE(valid(t));
  std::vector<Point_3> distinct(pts);
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  EXPECT_TRUE(holds_exactly(t, distinct));
  EXPECT_TRUE(same_as_oracle(canonical_form(t, distinct), oracle_of(distinct, d)));
}

TEST(Scaffold, UsedOnlyWhereTheLatticeIsExact) {
  using V = std::vector<double>;
  std::array<V, 3> x;
  ASSERT_TRUE(p3dt::internal::scaffold_coordinates<double>({0, 0, 0}, {1, 1, 1}, x));
  EXPECT_EQ(x[0], (V{0, 0.25, 0.5, 0.75}));
  ASSERT_TRUE(p3dt::internal::scaffold_coordinates<double>({-50, 0, 1e9}, {100, 100, 100}, x));
  EXPECT_EQ(x[0], (V{-50, -25, 0, 25}));
  EXPECT_EQ(x[2], (V{1e9, 1e9 + 25, 1e9 + 50, 1e9 + 75}));
  // A cuboid: 4 points along the shortest axis, proportionally more along the others (boxes of
  // about equal sides), 4·⌈c_a/c_min⌉.
  ASSERT_TRUE(p3dt::internal::scaffold_coordinates<double>({0, 0, 0}, {1, 1.5, 4}, x));
  EXPECT_EQ(x[0].size(), 4u);
  EXPECT_EQ(x[1].size(), 8u);
  EXPECT_EQ(x[2], (V{0, 0.25, 0.5, 0.75, 1, 1.25, 1.5, 1.75, 2, 2.25, 2.5, 2.75, 3, 3.25, 3.5, 3.75}));
  // 3·(0.1/4) and 0.1 + 1/4 are rounded in double: no scaffold, the covering as before.
  EXPECT_FALSE(p3dt::internal::scaffold_coordinates<double>({0, 0, 0}, {0.1, 0.1, 0.1}, x));
  EXPECT_FALSE(p3dt::internal::scaffold_coordinates<double>({0.1, 0, 0}, {1, 1, 1}, x));
  // Too elongated: 4 x 4 x 80 dummies is more than scaffold_max_points.
  EXPECT_FALSE(p3dt::internal::scaffold_coordinates<double>({0, 0, 0}, {1, 1, 20}, x));
}

// Uniform sets from the smallest size with a scaffold to past the early removal, in both test
// cubes; the sizes just below and at the thresholds are included.
TEST(Scaffold, RandomRangesMatchTheOracle) {
  const std::vector<std::size_t> sizes = {scaffold_min_points - 1, scaffold_min_points, 100, 500,
                                          scaffold_removal_after, scaffold_removal_after + 1, 6000};
  for (const Domain& d : {unit_cube, big_cube})
    for (std::size_t n : sizes) {
      SCOPED_TRACE(d.name() + ", n = " + std::to_string(n));
      expect_oracle(random_dyadic_points(n, d, 900u + std::uint32_t(n)), d);
    }
}

// Cuboids: the lattice stretched to boxes of about equal sides (1:1:4, 2:1:1); a box too
// elongated for a scaffold is refused above (its covering is slow to test here).
TEST(Scaffold, CuboidRangesMatchTheOracle) {
  struct Box {
    std::array<double, 3> a, c;
  };
  for (const Box& b : {Box{{0, 0, 0}, {1, 1, 4}}, Box{{-1, 0, 0}, {2, 1, 1}}})
    for (std::size_t n : {std::size_t(300), scaffold_removal_after + 100}) {
      SCOPED_TRACE("box " + std::to_string(b.c[0]) + "x" + std::to_string(b.c[1]) + "x" + std::to_string(b.c[2]) +
                   ", n = " + std::to_string(n));
      const std::vector<Point_3> pts = random_dyadic_box_points(n, b.a, b.c, 700u + std::uint32_t(n));
      T t(Gt::Iso_cuboid_3(b.a[0], b.a[1], b.a[2], b.a[0] + b.c[0], b.a[1] + b.c[1], b.a[2] + b.c[2]));
      t.insert(pts.begin(), pts.end());
      ASSERT_TRUE(valid(t));
      EXPECT_TRUE(holds_exactly(t, pts));
      EXPECT_TRUE(same_as_oracle(canonical_form(t, pts), oracle_delaunay(pts, b.a, b.c)));
    }
}

// A box flat like 4:4:1 has 16 times the cube's dummies and needs about as many more points
// before the dummies can go (its short period is a quarter of the long ones). With the cube's
// 4096 points the removal used to fail and the range started over in the covering (108 copies
// of every point: 6 s for 5000 points, and a cell container 90 times too large ever after).
// The range stays in 1 sheet: the cell container never held many more cells than the result.
TEST(Scaffold, FlatBoxRangeStaysInOneSheet) {
  const std::array<double, 3> a = {0, 0, 0}, c = {4, 4, 1};
  const std::vector<Point_3> pts = random_dyadic_box_points(5000, a, c, 701u);
  T t(Gt::Iso_cuboid_3(a[0], a[1], a[2], c[0], c[1], c[2]));
  t.insert(pts.begin(), pts.end());
  ASSERT_TRUE(valid(t));
  EXPECT_TRUE(t.is_1_cover());
  EXPECT_TRUE(holds_exactly(t, pts));
  EXPECT_LT(t.tds().cells().capacity(), 2 * t.number_of_stored_cells());
  EXPECT_TRUE(same_as_oracle(canonical_form(t, pts), oracle_delaunay(pts, a, c)));
}

// n points of a dense cluster (radius 1/32 around centre) and `spread` uniform points, distinct.
std::vector<Point_3> cluster_and_spread(std::size_t n, const Point_3& centre, std::uint32_t seed, std::size_t spread) {
  std::vector<Point_3> pts = dyadic_cluster(n, centre, 1.0 / 32, seed);
  const std::vector<Point_3> around = random_dyadic_points(spread, unit_cube, seed + 1);
  pts.insert(pts.end(), around.begin(), around.end());
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  return pts;
}

// A dense cluster with a few uniform points around it: the first 4096 points of the (randomised)
// insertion order hold 25 to 50 of the uniform ones, too few for a simplicial complex without
// the dummies, so the dummies stay while more points come in, and go before the end. (With 400
// uniform points this range used to start over in the covering: a container of 770 000 cells
// for 203 000. With 200 the dummies that could go went, and the checked triangulation left
// had to lift into the covering at the next insertion, dummies and all: 4 million cells.)
TEST(Scaffold, DummiesThatCannotGoYetStayLonger) {
  for (std::size_t spread_points : {std::size_t(200), std::size_t(400)}) {
    SCOPED_TRACE("uniform points: " + std::to_string(spread_points));
    const std::vector<Point_3> pts = cluster_and_spread(30000, Point_3(0.5, 0.5, 0.5), 5, spread_points);
    T t(unit_cube.iso());
    t.insert(pts.begin(), pts.end());
    ASSERT_TRUE(valid(t));
    EXPECT_TRUE(t.is_1_cover());
    EXPECT_TRUE(holds_exactly(t, pts));
    EXPECT_LT(t.tds().cells().capacity(), 2 * t.number_of_stored_cells());
    EXPECT_TRUE(same_as_oracle(canonical_form(t, pts), oracle_of(pts, unit_cube)));
  }
}

// A cluster: without the dummies its points do not project to a simplicial complex, so the
// scaffold's removal fails after the last point, and the range, shorter than 64 points per
// dummy, starts over in the covering.
TEST(Scaffold, ClusterEndsInTheCovering) {
  for (std::size_t n : {scaffold_min_points, std::size_t(300), std::size_t(1000)}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const std::vector<Point_3> pts = dyadic_cluster(n, Point_3(0.5, 0.5, 0.5), 1.0 / 32, 31u + std::uint32_t(n));
    expect_oracle(pts, unit_cube);
    // The oracle says the projection is no simplicial complex, so some removal of a dummy
    // failed in 1 sheet (a 1-sheet state always is one): the range started over.
    EXPECT_FALSE(projection_is_simplicial_complex(oracle_of(pts, unit_cube)));
    T t(unit_cube.iso());
    t.insert(pts.begin(), pts.end());
    EXPECT_FALSE(t.is_1_cover());
  }
}

// A cluster of 5000 points with 30 uniform ones around it: the dummies cannot go at any try,
// the last included; the range had earlier tries and is small, so the triangulation lifts
// into the covering and the dummies left are removed there.
TEST(Scaffold, ClusterWithFewPointsAroundLiftsIntoTheCovering) {
  const std::vector<Point_3> pts = cluster_and_spread(5000, Point_3(0.5, 0.25, 0.75), 17, 30);
  T t(unit_cube.iso());
  t.insert(pts.begin(), pts.end());
  ASSERT_TRUE(valid(t));
  EXPECT_FALSE(t.is_1_cover());
  EXPECT_TRUE(holds_exactly(t, pts));
  EXPECT_TRUE(same_as_oracle(canonical_form(t, pts), oracle_of(pts, unit_cube)));
}

// A lone dense cluster: its dummies cannot go even after the last point, and lifting its
// 200 000 cells 27 times would exceed internal::scaffold_lift_max_cells, so the range starts
// over in the covering, which it leaves early: the result is 1-sheeted, and the container
// (which keeps the capacity of the start over's covering phase) never held 27 copies of it.
TEST(Scaffold, LargeClusterStartsOverInTheCovering) {
  const std::vector<Point_3> pts = dyadic_cluster(30000, Point_3(0.5, 0.5, 0.5), 1.0 / 32, 7);
  T t(unit_cube.iso());
  t.insert(pts.begin(), pts.end());
  ASSERT_TRUE(valid(t));
  EXPECT_TRUE(t.is_1_cover());
  EXPECT_GT(27 * t.number_of_stored_cells(), p3dt::internal::scaffold_lift_max_cells);
  EXPECT_LT(t.tds().cells().capacity(), 27 * t.number_of_stored_cells());
  EXPECT_TRUE(holds_exactly(t, pts));
  EXPECT_TRUE(same_as_oracle(canonical_form(t, pts), oracle_of(pts, unit_cube)));
}

// Lattices that contain the scaffold's points (the 8^3 grid holds every dummy of [0,1)^3) and
// one that does not (a shifted BCC lattice), plus duplicates of dummy points in a random set.
TEST(Scaffold, RangePointsOnDummyPoints) {
  expect_oracle(cubic_grid(8, unit_cube), unit_cube);
  expect_oracle(cubic_grid(4, unit_cube), unit_cube); // exactly the scaffold's points
  expect_oracle(bcc_lattice(4, big_cube), big_cube);
  std::vector<Point_3> pts = random_dyadic_points(400, unit_cube, 77);
  for (int i = 0; i < 4; ++i) {
    pts.emplace_back(0.25 * i, 0.5, 0.75);
    pts.emplace_back(0.25 * i, 0.5, 0.75); // twice
  }
  expect_oracle(shuffled(pts, 5), unit_cube);
}

// With infos, a range point on a dummy's point keeps its own info.
TEST(Scaffold, InfosOfPointsOnDummyPoints) {
  using Vb = CGAL::Triangulation_vertex_base_with_info_3<
      int, Gt, CGAL::Triangulation_vertex_base_3<Gt, p3dt::Periodic_3_triangulation_ds_vertex_base_3<>>>;
  using Cb = CGAL::Triangulation_cell_base_3<Gt, p3dt::Periodic_3_triangulation_ds_cell_base_3<>>;
  using T_info = p3dt::Periodic_3_Delaunay_triangulation_3<Gt, CGAL::Triangulation_data_structure_3<Vb, Cb>>;
  const std::vector<Point_3> pts = cubic_grid(8, unit_cube);
  std::vector<std::pair<Point_3, int>> input;
  for (std::size_t i = 0; i < pts.size(); ++i) input.emplace_back(pts[i], int(i));
  T_info t(input.begin(), input.end());
  ASSERT_TRUE(t.is_valid());
  ASSERT_EQ(t.number_of_vertices(), pts.size());
  for (auto v = t.unique_vertices_begin(); v != t.unique_vertices_end(); ++v)
    EXPECT_EQ(pts[std::size_t(v.base()->info())], v.base()->point());
}

// Cancelled on the scaffold (and after it): the points in by then, without dummies.
TEST(Scaffold, CancelledRange) {
  const std::vector<Point_3> pts = random_dyadic_points(6000, unit_cube, 4242);
  for (double stop_at : {0.0, 0.01, 0.3, 0.9}) {
    SCOPED_TRACE("stopped at " + std::to_string(stop_at));
    T t;
    t.insert(pts.begin(), pts.end(), [stop_at](double f) { return f < stop_at; });
    ASSERT_TRUE(valid(t));
    std::vector<Point_3> held;
    for (auto v = t.unique_vertices_begin(); v != t.unique_vertices_end(); ++v) held.push_back(v.base()->point());
    ASSERT_TRUE(holds_exactly(t, held)); // distinct
    for (const Point_3& p : held) ASSERT_NE(std::find(pts.begin(), pts.end(), p), pts.end());
    if (stop_at == 0.0) {
      EXPECT_EQ(t.number_of_vertices(), 0u);
    } else {
      EXPECT_TRUE(same_as_oracle(canonical_form(t, held), oracle_of(held, unit_cube)));
    }
  }
}

// Into a non-empty triangulation there is no scaffold; the result is the same.
TEST(Scaffold, RangeIntoANonEmptyTriangulation) {
  const std::vector<Point_3> pts = random_dyadic_points(700, unit_cube, 616);
  T t;
  t.insert(pts[0]);
  t.insert(pts.begin() + 1, pts.end());
  ASSERT_TRUE(valid(t));
  EXPECT_TRUE(holds_exactly(t, pts));
  EXPECT_TRUE(same_as_oracle(canonical_form(t, pts), oracle_of(pts, unit_cube)));
}

}  // namespace

} // namespace p3dt_test::scaffold_lattice_tests
