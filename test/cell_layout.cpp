// The cells put in Morton order in memory (internal/Cell_layout.h, spatially_sort_cells()):
// the codes, the order the cells end in, and that nothing else changes — the triangulation,
// the vertex objects and their info — in 1 sheet, in the covering and in a cuboid, and that
// the later operations work on the sorted cells. (A failing allocation: exception_safety.cpp.)
#include "support/p3dt_helpers.h"

#include <p3dt/internal/Cell_layout.h>

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <vector>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::cell_layout_tests {

namespace {

TEST(CellLayout, MortonCodeInterleavesTheBits) {
  using p3dt::internal::morton_code;
  EXPECT_EQ(morton_code(0, 0, 0), 0u);
  EXPECT_EQ(morton_code(1, 0, 0), 1u);
  EXPECT_EQ(morton_code(0, 1, 0), 2u);
  EXPECT_EQ(morton_code(0, 0, 1), 4u);
  EXPECT_EQ(morton_code(2, 0, 0), 8u);
  EXPECT_EQ(morton_code(0, 0, 512), 1u << 29);
  EXPECT_EQ(morton_code(1023, 1023, 1023), (1u << 30) - 1);
  EXPECT_EQ(morton_code(5, 3, 6), 0b101'110'011u); // x=101, y=011, z=110 read bit by bit
}

TEST(CellLayout, MortonStepCoversTheDomainAndClamps) {
  using p3dt::internal::morton_step;
  EXPECT_EQ(morton_step(-50.0, -50.0, 100.0), 0u);
  EXPECT_EQ(morton_step(0.0, -50.0, 100.0), 512u);
  EXPECT_EQ(morton_step(50.0 - 1e-9, -50.0, 100.0), 1023u);
  EXPECT_EQ(morton_step(-60.0, -50.0, 100.0), 0u);  // below the domain
  EXPECT_EQ(morton_step(70.0, -50.0, 100.0), 1023u); // above it
  EXPECT_EQ(morton_step(0.25 + 1.0 / 2048, 0.0, 1.0), 256u);
}

// Every cell in order of the key, the same triangulation, the same vertex objects and info.
template <class Tr>
void expect_sorted_and_unchanged(Tr& t, const std::vector<Point_3>& pts) {
  const Canonical_triangulation before = canonical_form(t, Point_ids<>(pts));
  std::map<const void*, Point_3> vertex_before;
  for (auto v = t.tds().vertices_begin(); v != t.tds().vertices_end(); ++v) vertex_before[&*v] = v->point();
  t.spatially_sort_cells();
  ASSERT_TRUE(valid(t));
  EXPECT_EQ(canonical_form(t, Point_ids<>(pts)), before);
  std::map<const void*, Point_3> vertex_after;
  for (auto v = t.tds().vertices_begin(); v != t.tds().vertices_end(); ++v) vertex_after[&*v] = v->point();
  EXPECT_EQ(vertex_after, vertex_before);
  EXPECT_EQ(morton_descents(t), 0u);
}

TEST(CellLayout, OneSheetCellsEndInMortonOrder) {
  const std::vector<Point_3> pts = random_dyadic_points(3000, unit_cube, 7);
  T t(pts.begin(), pts.end());
  ASSERT_TRUE(t.is_1_cover());
  // The insertion leaves them out of order (else this test would show nothing).
  EXPECT_GT(morton_descents(t), t.number_of_cells() / 10);
  expect_sorted_and_unchanged(t, pts);
}

TEST(CellLayout, CoveringAndCuboidAndLattice) {
  const std::vector<Point_3> few = random_dyadic_points(6, unit_cube, 3);
  T covering(few.begin(), few.end());
  ASSERT_FALSE(covering.is_1_cover());
  expect_sorted_and_unchanged(covering, few);

  const Domain box{-50.0, 100.0, {1.0, 0.5, 2.0}};
  const std::vector<Point_3> in_box = random_dyadic_box_points(2000, box.corner(), box.edges(), 5);
  T cuboid(in_box.begin(), in_box.end(), box.iso());
  expect_sorted_and_unchanged(cuboid, in_box);

  const std::vector<Point_3> lattice = cubic_grid(8, unit_cube); // cospherical everywhere
  T grid(lattice.begin(), lattice.end());
  expect_sorted_and_unchanged(grid, lattice);
}

TEST(CellLayout, EmptyAndOnePoint) {
  T empty;
  empty.spatially_sort_cells();
  EXPECT_TRUE(valid(empty));
  EXPECT_EQ(empty.number_of_vertices(), 0u);
  const std::vector<Point_3> one = {Point_3(0.25, 0.5, 0.75)};
  T single(one.begin(), one.end());
  expect_sorted_and_unchanged(single, one);
}

// Handles and info survive; insertion, removal, move_point and a time step go on as on the
// unsorted cells (compared with a triangulation built from the final points).
TEST(CellLayout, LaterOperationsOnSortedCells) {
  const std::vector<Point_3> pts = random_dyadic_points(2000, unit_cube, 17);
  std::vector<std::pair<Point_3, int>> with_info;
  for (std::size_t i = 0; i < pts.size(); ++i) with_info.emplace_back(pts[i], int(i));
  Ti t;
  t.insert(with_info.begin(), with_info.end());
  std::vector<Ti::Vertex_handle> handle(pts.size());
  for (Ti::Vertex_handle v : t.unique_vertex_handles()) handle[std::size_t(v->info())] = v;
  t.spatially_sort_cells();
  ASSERT_TRUE(valid(t));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    ASSERT_EQ(handle[i]->info(), int(i));
    ASSERT_EQ(handle[i]->point(), pts[i]);
  }
  // A time step of small motions (flips), then a point in, a point out, one moved.
  std::vector<Point_3> now = pts;
  std::mt19937 rng(5);
  std::vector<std::pair<Ti::Vertex_handle, Point_3>> step;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    auto r = [&]() { return (double(rng() >> 12) / 1048576.0 * 2 - 1) / 1024.0; };
    Point_3 p(pts[i].x() + r(), pts[i].y() + r(), pts[i].z() + r());
    p = t.canonicalize_point(p);
    now[i] = p;
    step.emplace_back(handle[i], p);
  }
  t.move_points(step.begin(), step.end());
  EXPECT_FALSE(t.motion_statistics().rebuilt);
  const Point_3 extra(0.5 + 1.0 / 4096, 0.5, 0.5);
  t.insert(extra);
  t.remove(handle[3]);
  const Point_3 moved(0.125, 0.875, 0.375 + 1.0 / 8192);
  t.move_point(handle[4], moved);
  ASSERT_TRUE(valid(t));
  std::vector<Point_3> final_points;
  for (std::size_t i = 0; i < now.size(); ++i)
    if (i != 3) final_points.push_back(i == 4 ? moved : now[i]);
  final_points.push_back(extra);
  const T reference(final_points.begin(), final_points.end());
  EXPECT_EQ(canonical_form(t, Point_ids<>(final_points)), canonical_form(reference, final_points));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i != 3) {
      EXPECT_EQ(handle[i]->info(), int(i));
    }
  }
}

} // namespace

} // namespace p3dt_test::cell_layout_tests
