// Vertex removal (Periodic_3_Delaunay_triangulation_3::remove, internal/Vertex_removal.h):
// every removal is followed by is_valid(), and the state is compared with the oracle (CGAL's
// Euclidean Delaunay triangulation of the copies of the surviving points) — on random sets in
// both domains, on lattices (degenerate holes: cospherical links), through the transitions
// 1 sheet -> 27 sheets -> 1 sheet, down to one point and to the empty triangulation.

#include "support/p3dt_helpers.h"

#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::triangulation_remove_tests {

namespace {

// The vertex of the point p (an original), or a null handle.
T::Vertex_handle vertex_at(const T& t, const Point_3& p) {
  for (T::Vertex_handle v : t.unique_vertex_handles())
    if (v->point() == p) return v;
  return T::Vertex_handle();
}

// Removes the points of `order` one by one from t (which holds `pts`), with is_valid() after
// each removal and an oracle comparison every `every` removals and for the last few points.
::testing::AssertionResult remove_and_compare(T& t, std::vector<Point_3> left, const std::vector<Point_3>& order,
                                              const Domain& d, std::size_t every) {
  for (std::size_t r = 0; r < order.size(); ++r) {
    const T::Vertex_handle v = vertex_at(t, order[r]);
    if (v == T::Vertex_handle()) return ::testing::AssertionFailure() << "no vertex for removal #" << r;
    t.remove(v);
    left.erase(std::find(left.begin(), left.end(), order[r]));
    if (t.number_of_vertices() != left.size())
      return ::testing::AssertionFailure() << "wrong vertex count after removal #" << r;
    if (!t.is_valid()) {
      t.is_valid(true);
      return ::testing::AssertionFailure() << "invalid after removal #" << r << " (" << left.size() << " left, "
                                           << copies_of(t) << " sheet(s))";
    }
    if (!left.empty() && (r % every == 0 || left.size() <= 6)) {
      const auto res = same_as_oracle(canonical_form(t, left), oracle_of(left, d));
      if (!res) return ::testing::AssertionFailure() << "after removal #" << r << ": " << res.message();
    }
  }
  return ::testing::AssertionSuccess();
}

void random_removals_to_empty(const Domain& d, std::size_t n, std::uint32_t seed) {
  SCOPED_TRACE(d.name() + ", n = " + std::to_string(n));
  const std::vector<Point_3> pts = random_dyadic_points(n, d, seed);
  T t(d.iso());
  t.insert(pts.begin(), pts.end());
  ASSERT_TRUE(valid(t));
  EXPECT_TRUE(remove_and_compare(t, pts, shuffled(pts, seed + 1), d, 25));
  EXPECT_EQ(t.number_of_vertices(), 0u);
  EXPECT_EQ(t.number_of_stored_cells(), 0u);
  EXPECT_EQ(t.dimension(), -2);
  EXPECT_TRUE(valid(t));
}

TEST(Remove, RandomDownToEmptyUnitCube) { random_removals_to_empty(unit_cube, 150, 101); }
TEST(Remove, RandomDownToEmptyBigCube) { random_removals_to_empty(big_cube, 150, 202); }

// Lattices: the link of every vertex is cospherical, so the hole is retriangulated by the
// perturbation alone; the oracle (CGAL's DT3 on exact copies, same lexicographic perturbation)
// must agree after each removal.
TEST(Remove, CubicGridLinksAreDegenerate) {
  const std::vector<Point_3> pts = cubic_grid(4, unit_cube);
  T t(unit_cube.iso());
  t.insert(pts.begin(), pts.end());
  ASSERT_TRUE(valid(t));
  EXPECT_TRUE(remove_and_compare(t, pts, shuffled(pts, 5u), unit_cube, 4));
  EXPECT_EQ(t.number_of_vertices(), 0u);
}

TEST(Remove, BccAndFccLattices) {
  for (const auto& pts : {bcc_lattice(4, big_cube), fcc_lattice(2, big_cube)}) {
    T t(big_cube.iso());
    t.insert(pts.begin(), pts.end());
    ASSERT_TRUE(valid(t));
    std::vector<Point_3> order = shuffled(pts, 9u);
    order.resize(order.size() / 2);
    EXPECT_TRUE(remove_and_compare(t, pts, order, big_cube, 7));
  }
}

// Removing points from a well-spread 1-sheeted set eventually breaks the simplicial complex:
// p3dt goes back to the covering, and inserting points again brings it back to 1 sheet.
TEST(Remove, OneSheetToCoveringAndBack) {
  const std::vector<Point_3> pts = random_dyadic_points(300, unit_cube, 77);
  T t(unit_cube.iso());
  t.insert(pts.begin(), pts.end());
  ASSERT_TRUE(t.is_1_cover());
  std::vector<Point_3> left = pts;
  std::size_t r = 0;
  while (t.is_1_cover() && left.size() > 1) {
    t.remove(vertex_at(t, left.back()));
    left.pop_back();
    ASSERT_TRUE(valid(t)) << "removal #" << r;
    ++r;
  }
  ASSERT_FALSE(t.is_1_cover()) << "never left 1 sheet";
  ASSERT_GT(left.size(), 1u);
  EXPECT_TRUE(same_as_oracle(canonical_form(t, left), oracle_of(left, unit_cube)));
  // The removal that switched: the oracle's projection is not a simplicial complex.
  EXPECT_FALSE(projection_is_simplicial_complex(oracle_of(left, unit_cube)));
  // Back: insert the removed points again (a range insertion tests Theorem 2 at the end).
  const std::vector<Point_3> again(pts.begin() + std::ptrdiff_t(left.size()), pts.end());
  t.insert(again.begin(), again.end());
  ASSERT_TRUE(valid(t));
  EXPECT_TRUE(t.is_1_cover());
  EXPECT_TRUE(same_as_oracle(canonical_form(t, pts), oracle_of(pts, unit_cube)));
}

// In the covering, removing down to one point gives exactly the first point's lattice of the
// insertion path.
TEST(Remove, DownToOnePointIsTheFirstPointLattice) {
  const std::vector<Point_3> pts = random_dyadic_points(6, big_cube, 31);
  T t(big_cube.iso());
  t.insert(pts.begin(), pts.end());
  ASSERT_FALSE(t.is_1_cover());
  for (std::size_t i = 1; i < pts.size(); ++i) {
    t.remove(vertex_at(t, pts[i]));
    ASSERT_TRUE(valid(t));
  }
  T single(big_cube.iso());
  single.insert(pts[0]);
  EXPECT_EQ(t.number_of_stored_vertices(), 27u);
  EXPECT_EQ(t.number_of_stored_cells(), single.number_of_stored_cells());
  EXPECT_EQ(canonical_form(t, std::vector<Point_3>{pts[0]}), canonical_form(single, std::vector<Point_3>{pts[0]}));
  t.remove(t.unique_vertices_begin().base());
  EXPECT_EQ(t.number_of_vertices(), 0u);
  EXPECT_TRUE(valid(t));
  t.insert(pts[1]); // usable again
  EXPECT_TRUE(valid(t));
}

// A copy's handle removes its point; the range removal ignores duplicates and ends in 1 sheet
// when Theorem 2 allows it.
TEST(Remove, CopyHandleAndRange) {
  const std::vector<Point_3> pts = random_dyadic_points(40, unit_cube, 41);
  T t(unit_cube.iso());
  for (const Point_3& p : pts) t.insert(p); // one by one: may stay in the covering longer
  std::vector<T::Vertex_handle> doomed;
  for (std::size_t i = 0; i < 10; ++i) doomed.push_back(vertex_at(t, pts[i]));
  doomed.push_back(doomed.front()); // a duplicate
  if (!t.is_1_cover()) {
    T::Vertex_handle copy;
    for (auto v = t.vertices_begin(); v != t.vertices_end(); ++v)
      if (v->copy_index() != 0 && t.original(v) == doomed[1]) copy = v;
    doomed[1] = copy;
  }
  EXPECT_EQ(t.remove(doomed.begin(), doomed.end()), 10u);
  ASSERT_TRUE(valid(t));
  const std::vector<Point_3> left(pts.begin() + 10, pts.end());
  EXPECT_TRUE(same_as_oracle(canonical_form(t, left), oracle_of(left, unit_cube)));
  EXPECT_EQ(t.is_1_cover(), projection_is_simplicial_complex(oracle_of(left, unit_cube)));
}

// The handles and the info of the other vertices survive removals, also across a switch to
// the covering.
TEST(Remove, OtherHandlesAndInfoSurvive) {
  using Vb = CGAL::Triangulation_vertex_base_with_info_3<
      int, Gt, CGAL::Triangulation_vertex_base_3<Gt, p3dt::Periodic_3_triangulation_ds_vertex_base_3<>>>;
  using Cb = CGAL::Triangulation_cell_base_3<Gt, p3dt::Periodic_3_triangulation_ds_cell_base_3<>>;
  using Ti = p3dt::Periodic_3_Delaunay_triangulation_3<Gt, CGAL::Triangulation_data_structure_3<Vb, Cb>>;
  const std::vector<Point_3> pts = random_dyadic_points(50, unit_cube, 61);
  Ti t(unit_cube.iso());
  std::vector<Ti::Vertex_handle> h;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    h.push_back(t.insert(pts[i]));
    h.back()->info() = int(i);
  }
  bool was_covering = false;
  for (std::size_t i = 0; i + 3 < pts.size(); ++i) {
    t.remove(h[i]);
    was_covering = was_covering || !t.is_1_cover();
    ASSERT_TRUE(t.is_valid());
    for (std::size_t j = i + 1; j < pts.size(); ++j) {
      ASSERT_EQ(h[j]->info(), int(j));
      ASSERT_EQ(h[j]->point(), pts[j]);
      ASSERT_EQ(t.original(h[j]), h[j]);
    }
  }
  EXPECT_TRUE(was_covering);
}

} // namespace

} // namespace p3dt_test::triangulation_remove_tests
