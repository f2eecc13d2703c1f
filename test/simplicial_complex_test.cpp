// Theorem 2 as a star test (internal/Simplicial_complex_test.h):
//  * has_cycle() on hand-made edge lists: none, a 1-cycle (an edge to the centre itself), a
//    2-cycle (two edges to one vertex with different lifts); the same edge twice is no cycle, a
//    null centre has no 1-cycle, start() forgets the edges before;
//  * star_is_simplicial() of every stored vertex and projection_is_simplicial() of the whole
//    covering agree with Theorem 2 decided on the oracle's triangulation of the same points
//    (its cells as (point, lift): a cell with a point twice, or two edges joining two points
//    with different relative lifts): named lattices (one point: 1-cycles; the 2×2×2 grid:
//    2-cycles only; the 4×4×4 grid: a simplicial complex), and a growing random set whose
//    covering goes from "not a complex" to "a complex".
#include "support/core_helpers.h"
#include "support/p3dt_helpers.h"

#include <p3dt/internal/Simplicial_complex_test.h>
#include <p3dt/internal/Triangulation_core.h>

#include <gtest/gtest.h>

#include <map>
#include <utility>
#include <vector>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::simplicial_complex_tests {

using p3dt::internal::Offset;
using Core = p3dt::internal::Triangulation_core<Gt, T::Tds>;
using Sc_test = p3dt::internal::Simplicial_complex_test<Core::Vertex_handle, Core::Cell_handle>;

// The engine's state of t, as a Triangulation_core of its own (read back from t's stream), lifted
// into the covering if it is in 1 sheet.
void load_covering(const T& t, Core& core) {
  load_core(t, core);
  if (core.copies() == 1) core.covering().convert_to_covering(core);
  ASSERT_EQ(core.copies(), 27u);
}

// Per point id, whether its star in the projection of `cells` has a 1- or a 2-cycle.
std::vector<bool> stars_with_cycles(const Canonical_triangulation& cells, std::size_t n) {
  std::vector<bool> bad(n, false);
  std::map<std::pair<int, int>, Int3> edge; // (u, w) -> lift of w minus lift of u
  for (const Canonical_cell& cell : cells)
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        if (i == j) continue;
        const int u = cell[i].id, w = cell[j].id;
        if (u == w) bad[std::size_t(u)] = true;
        const auto r = edge.emplace(std::make_pair(u, w), cell[j].k - cell[i].k);
        if (!r.second && r.first->second != cell[j].k - cell[i].k) bad[std::size_t(u)] = true;
      }
  return bad;
}

bool has_repeated_point(const Canonical_triangulation& cells) {
  for (const Canonical_cell& c : cells)
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        if (c[i].id == c[j].id) return true;
  return false;
}

// Both tests of the stored covering of pts against the oracle's; returns the oracle's verdict.
bool check_against_oracle(const T& t, const std::vector<Point_3>& pts, const char* name) {
  SCOPED_TRACE(name);
  Core core(t.geom_traits());
  load_covering(t, core);
  const Canonical_triangulation oracle = oracle_of(pts, unit_cube);
  const std::vector<bool> bad = stars_with_cycles(oracle, pts.size());
  const Point_ids<> id(pts);
  Sc_test test;
  std::size_t stars = 0;
  for (auto v = core.tds().vertices_begin(); v != core.tds().vertices_end(); ++v, ++stars)
    EXPECT_EQ(test.star_is_simplicial(core, v), !bad[std::size_t(id(v->point()))])
        << "star of a copy " << v->copy_index() << " of " << v->point();
  EXPECT_EQ(stars, 27 * pts.size());
  const bool simplicial = projection_is_simplicial_complex(oracle);
  EXPECT_EQ(test.projection_is_simplicial(core), simplicial);
  EXPECT_EQ(core.covering().projection_is_simplicial_complex(core), simplicial);
  return simplicial;
}

TEST(SimplicialComplexTest, HasCycleOnHandMadeEdgeLists) {
  CGAL::Triangulation_data_structure_3<> tds;
  using Vh = decltype(tds)::Vertex_handle;
  p3dt::internal::Simplicial_complex_test<Vh, decltype(tds)::Cell_handle> test;
  const Vh centre = tds.create_vertex(), a = tds.create_vertex(), b = tds.create_vertex();
  test.start();
  EXPECT_FALSE(test.has_cycle(centre)) << "no edges";
  test.add(a, Offset(0, 0, 0));
  test.add(b, Offset(1, 0, 0));
  test.add(a, Offset(0, 0, 0)); // the same edge from two cells of the star
  test.add(b, Offset(1, 0, 0));
  EXPECT_FALSE(test.has_cycle(centre)) << "each vertex joined by one edge";
  test.add(a, Offset(0, -1, 0));
  EXPECT_TRUE(test.has_cycle(centre)) << "2-cycle: a at two different lifts";
  test.start();
  EXPECT_FALSE(test.has_cycle(centre)) << "start() forgets the edges";
  test.add(b, Offset(0, 0, 1));
  test.add(centre, Offset(1, 0, 0));
  EXPECT_TRUE(test.has_cycle(centre)) << "1-cycle: an edge from the centre to its own translate";
  EXPECT_FALSE(test.has_cycle(Vh())) << "without a centre (a star to be) only 2-cycles count";
  test.add(b, Offset(0, 0, -1));
  EXPECT_TRUE(test.has_cycle(Vh()));
}

TEST(SimplicialComplexTest, OnePointIsNotAComplexIn1Sheet) {
  const std::vector<Point_3> pts = {Point_3(0.25, 0.5, 0.75)};
  T t;
  t.insert(pts[0]);
  ASSERT_FALSE(t.is_1_cover());
  ASSERT_TRUE(has_repeated_point(oracle_of(pts, unit_cube))) << "the oracle's cells use the point twice";
  EXPECT_FALSE(check_against_oracle(t, pts, "one point"));
}

TEST(SimplicialComplexTest, Grid2x2x2HasOnly2Cycles) {
  const std::vector<Point_3> pts = cubic_grid(2, unit_cube);
  T t;
  ASSERT_TRUE(insert_one_by_one(t, pts));
  ASSERT_FALSE(t.is_1_cover());
  ASSERT_FALSE(has_repeated_point(oracle_of(pts, unit_cube))) << "no cell uses a point twice";
  EXPECT_FALSE(check_against_oracle(t, pts, "2x2x2 grid")) << "each grid edge also joins its ends the other way round";
}

TEST(SimplicialComplexTest, Grid4x4x4IsAComplex) {
  const std::vector<Point_3> pts = cubic_grid(4, unit_cube);
  T t;
  t.insert(pts.begin(), pts.end());
  EXPECT_TRUE(check_against_oracle(t, pts, "4x4x4 grid"));
}

// From one point to many: the stored covering (or the 1-sheet triangulation lifted back into it)
// after insertions, against the oracle. With this seed the projection becomes a complex at 54
// points, three points before the covering's next test (at 57): both verdicts on the covering.
TEST(SimplicialComplexTest, AgreesWithTheOracleAlongAGrowingSet) {
  const std::vector<Point_3> all = random_dyadic_points(60, unit_cube, 2024);
  T t;
  std::vector<Point_3> pts;
  std::size_t not_complexes = 0, complexes_in_covering = 0, complexes_in_1_sheet = 0;
  for (const Point_3& p : all) {
    t.insert(p);
    pts.push_back(p);
    if (pts.size() % 8 != 1 && pts.size() < 50) continue;
    const std::string name = "n = " + std::to_string(pts.size()) + (t.is_1_cover() ? " (1 sheet)" : " (covering)");
    if (!check_against_oracle(t, pts, name.c_str())) ++not_complexes;
    else ++(t.is_1_cover() ? complexes_in_1_sheet : complexes_in_covering);
    if (HasFailure()) return;
  }
  EXPECT_GT(not_complexes, 0u);
  EXPECT_GT(complexes_in_covering, 0u);
  EXPECT_GT(complexes_in_1_sheet, 0u);
}

} // namespace p3dt_test::simplicial_complex_tests
