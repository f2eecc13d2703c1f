// The lookups of internal/Tds_access.h against CGAL's own: mirror_index() and vertex_index()
// give CGAL's index() for every cell, append_star() and star_cells() find the cells of
// incident_cells(), each once, append after what the vector holds and leave no cell marked;
// in 1 sheet, in the covering and on a lattice. (A failing allocation: exception_safety.cpp.)
#include "support/p3dt_helpers.h"

#include <p3dt/internal/Tds_access.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <set>
#include <vector>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::tds_access_tests {

namespace {

using Cell_handle = T::Cell_handle;
using Vertex_handle = T::Vertex_handle;

TEST(TdsAccess, LowestBit) {
  using p3dt::internal::lowest_bit;
  for (unsigned x = 1; x < 16; ++x) {
    int expected = 0;
    while (!((x >> expected) & 1u)) ++expected;
    EXPECT_EQ(lowest_bit(x), expected) << x;
  }
  EXPECT_EQ(lowest_bit(1u << 31), 31);
  EXPECT_EQ(lowest_bit(0b1011000u), 3);
}

bool all_clear(const T& t) {
  for (auto c = t.tds().cells_begin(); c != t.tds().cells_end(); ++c)
    if (!c->tds_data().is_clear()) return false;
  return true;
}

void expect_lookups_as_cgal(const T& t) {
  ASSERT_EQ(t.dimension(), 3);
  std::size_t checked = 0;
  for (auto c = t.tds().cells_begin(); c != t.tds().cells_end(); ++c)
    for (int i = 0; i < 4; ++i) {
      const Cell_handle n = c->neighbor(i);
      ASSERT_EQ(p3dt::internal::mirror_index(n, Cell_handle(c)), n->index(Cell_handle(c)));
      ASSERT_EQ(p3dt::internal::vertex_index(Cell_handle(c), c->vertex(i)), i);
      ++checked;
    }
  EXPECT_EQ(checked, 4 * t.tds().number_of_cells()); // every stored cell, also in the covering

  std::vector<Cell_handle> cgal, mine, unmarked;
  const Cell_handle sentinel = t.tds().cells_begin();
  for (auto v = t.tds().vertices_begin(); v != t.tds().vertices_end(); ++v) {
    cgal.clear();
    t.tds().incident_cells(Vertex_handle(v), std::back_inserter(cgal));
    mine.assign(2, sentinel); // appended after what is there
    p3dt::internal::append_star(Vertex_handle(v), mine);
    ASSERT_EQ(mine.size(), cgal.size() + 2);
    EXPECT_EQ(mine[0], sentinel);
    EXPECT_EQ(mine[1], sentinel);
    EXPECT_EQ(mine[2], v->cell()); // breadth first from the vertex's cell
    const std::set<Cell_handle> a(cgal.begin(), cgal.end()), b(mine.begin() + 2, mine.end());
    EXPECT_EQ(b.size(), cgal.size()) << "a cell found twice";
    EXPECT_EQ(a, b);
    for (const Cell_handle& c : mine) EXPECT_TRUE(c->has_vertex(Vertex_handle(v)) || c == sentinel);
    p3dt::internal::star_cells(Vertex_handle(v), unmarked);
    EXPECT_EQ(std::set<Cell_handle>(unmarked.begin(), unmarked.end()), a);
    EXPECT_EQ(unmarked.size(), cgal.size());
  }
  EXPECT_TRUE(all_clear(t)) << "a cell stays marked";
}

TEST(TdsAccess, OneSheet) {
  const std::vector<Point_3> pts = random_dyadic_points(2000, unit_cube, 3);
  T t(pts.begin(), pts.end());
  ASSERT_TRUE(t.is_1_cover());
  expect_lookups_as_cgal(t);
}

TEST(TdsAccess, Covering) {
  const std::vector<Point_3> pts = random_dyadic_points(12, unit_cube, 5);
  T t(pts.begin(), pts.end());
  ASSERT_FALSE(t.is_1_cover());
  expect_lookups_as_cgal(t);
}

TEST(TdsAccess, Lattice) { // many cospherical points: stars shaped by the perturbation
  const std::vector<Point_3> pts = cubic_grid(6, unit_cube);
  T t(pts.begin(), pts.end());
  expect_lookups_as_cgal(t);
}

} // namespace

} // namespace p3dt_test::tds_access_tests
