// Lawson's flips of the bulk update (internal/Flip_repair.h), on a Triangulation_core of its
// own: 300 spread points in 1 sheet, a fifth of them moved by up to 2^-9 (each move kept only if
// its star stays positively oriented, as the bulk update ensures before it flips), so that
// some facets are no longer locally Delaunay:
//  * the facade's is_locally_delaunay() agrees with CGAL's exact in-sphere test on the lifted
//    points on every facet, and some facets are bad;
//  * run() flips (2→3 and 3→2) to the oracle's triangulation of the moved points, valid;
//  * undo() gives back the identical cells (handles, vertices, neighbours, offset words without
//    the recorded flag), and with the old points the triangulation is valid again;
//  * a run stopped by its flip budget returns false, and either undoes to the identical cells or
//    carries on to the same result.
#include "support/core_helpers.h"
#include "support/p3dt_helpers.h"

#include <p3dt/internal/Flip_repair.h>
#include <p3dt/internal/Triangulation_core.h>

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <tuple>
#include <type_traits>
#include <vector>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::flip_repair_tests {

using p3dt::internal::Offset;
using Core = p3dt::internal::Triangulation_core<Gt, T::Tds>;
using Flips = p3dt::internal::Flip_repair<Core>;
using Cell_handle = Core::Cell_handle;
using Vertex_handle = Core::Vertex_handle;

Point_3 lifted(const Core& core, Cell_handle c, int i, const Offset& shift = Offset()) {
  const Point_3& p = c->vertex(i)->point();
  const Offset k = core.get_offset(c, i) + shift;
  return Point_3(p.x() + k[0], p.y() + k[1], p.z() + k[2]); // exact: dyadic points, unit cube
}

// Facet i of c, by CGAL's exact in-sphere test on the lifted points: the opposite vertex of the
// neighbour, brought into c's frame by the lifts of a shared vertex, strictly outside.
bool exactly_locally_delaunay(const Core& core, Cell_handle c, int i) {
  const Cell_handle n = c->neighbor(i);
  const int mi = n->index(c), iu = (i + 1) & 3;
  const Offset shift = core.get_offset(c, iu) - core.get_offset(n, n->index(c->vertex(iu)));
  const auto side = CGAL::side_of_oriented_sphere(lifted(core, c, 0), lifted(core, c, 1), lifted(core, c, 2),
                                                  lifted(core, c, 3), lifted(core, n, mi, shift));
  EXPECT_NE(side, CGAL::ON_ORIENTED_BOUNDARY) << "cospherical: choose other moves";
  return side == CGAL::ON_NEGATIVE_SIDE;
}

struct Moved {
  std::vector<std::pair<Vertex_handle, Point_3>> old_points;
  std::vector<Point_3> points; // all points, after the moves
};

// The 300 points' triangulation, a fifth of its vertices moved (fixed seed).
void load_and_move(Core& core, Moved& m) {
  const std::vector<Point_3> pts = random_dyadic_points(300, unit_cube, 5);
  T t;
  t.insert(pts.begin(), pts.end());
  load_core(t, core);
  std::mt19937 rng(8);
  for (auto v = core.tds().vertices_begin(); v != core.tds().vertices_end(); ++v) {
    if (rng() % 5 != 0) continue;
    const Point_3 p = v->point();
    const double d = 1.0 / 4096;
    const Point_3 q(p.x() + d * (int(rng() % 17) - 8), p.y() + d * (int(rng() % 17) - 8), p.z() + d * (int(rng() % 17) - 8));
    if (!(q.x() >= 0 && q.x() < 1 && q.y() >= 0 && q.y() < 1 && q.z() >= 0 && q.z() < 1)) continue;
    v->set_point(q);
    std::vector<Cell_handle> star;
    core.tds().incident_cells(v, std::back_inserter(star));
    bool turned = false;
    for (const Cell_handle& c : star)
      turned = turned || CGAL::orientation(lifted(core, c, 0), lifted(core, c, 1), lifted(core, c, 2), lifted(core, c, 3)) != CGAL::POSITIVE;
    if (turned) v->set_point(p);
    else m.old_points.emplace_back(v, p);
  }
  for (auto v = core.tds().vertices_begin(); v != core.tds().vertices_end(); ++v) m.points.push_back(v->point());
}

void push_all_facets(const Core& core, Flips& f) {
  f.start();
  for (auto c = core.tds().cells_begin(); c != core.tds().cells_end(); ++c)
    for (int i = 0; i < 4; ++i) f.push(c, i);
}

// Every stored cell: handle, vertices, neighbours, offset word (a 3→2 flip's dead cell, kept
// until commit(), has null vertices).
std::set<std::tuple<const void*, std::array<const void*, 8>, std::uint32_t>> snapshot(const Core& core) {
  std::set<std::tuple<const void*, std::array<const void*, 8>, std::uint32_t>> s;
  auto address = [](const auto& h) -> const void* { return h == std::decay_t<decltype(h)>() ? nullptr : &*h; };
  for (auto c = core.tds().cells_begin(); c != core.tds().cells_end(); ++c) {
    std::array<const void*, 8> links;
    for (int i = 0; i < 4; ++i) links[std::size_t(i)] = address(c->vertex(i)), links[std::size_t(4 + i)] = address(c->neighbor(i));
    s.emplace(&*c, links, c->offset_word());
  }
  return s;
}

// Commits the flips and checks the result against the oracle.
void expect_oracle_after(Core& core, Flips& f, const Moved& m) {
  EXPECT_FALSE(f.created_a_cycle(core));
  f.commit(core);
  core.covering().leave_guarantee(core, true); // the points moved: long edges counted again
  ASSERT_TRUE(valid_core(core));
  std::vector<Canonical_cell> cells;
  const Point_ids<> id(m.points);
  for (auto c = core.tds().cells_begin(); c != core.tds().cells_end(); ++c) {
    Canonical_cell cell;
    for (int j = 0; j < 4; ++j) {
      const Offset k = core.get_offset(c, j);
      cell[std::size_t(j)] = Periodic_vertex{id(c->vertex(j)->point()), Int3{k[0], k[1], k[2]}};
    }
    cells.push_back(canonicalize(cell));
  }
  const Canonical_triangulation oracle = oracle_of(m.points, unit_cube);
  EXPECT_TRUE(projection_is_simplicial_complex(oracle));
  EXPECT_TRUE(same_as_oracle(sorted_unique(cells), oracle));
}

TEST(FlipRepair, FlipsMovedPointsToTheOracle) {
  Core core{Gt()};
  Moved m;
  ASSERT_NO_FATAL_FAILURE(load_and_move(core, m));
  ASSERT_GT(m.old_points.size(), 40u);
  std::size_t bad = 0;
  for (auto c = core.tds().cells_begin(); c != core.tds().cells_end(); ++c)
    for (int i = 0; i < 4; ++i) {
      const bool good = exactly_locally_delaunay(core, c, i);
      EXPECT_EQ(core.is_locally_delaunay(c, i), good);
      bad += !good;
    }
  ASSERT_GT(bad, 0u);
  Flips f;
  push_all_facets(core, f);
  ASSERT_TRUE(f.run(core, 100000));
  EXPECT_FALSE(f.is_stuck());
  EXPECT_GT(f.statistics().flips_23, 0u);
  EXPECT_GT(f.statistics().flips_32, 0u);
  expect_oracle_after(core, f, m);
}

TEST(FlipRepair, UndoRestoresTheIdenticalCells) {
  Core core{Gt()};
  Moved m;
  ASSERT_NO_FATAL_FAILURE(load_and_move(core, m));
  const auto before = snapshot(core);
  Flips f;
  push_all_facets(core, f);
  ASSERT_TRUE(f.run(core, 100000));
  ASSERT_GT(f.statistics().flips_23 + f.statistics().flips_32, 0u);
  EXPECT_FALSE(snapshot(core) == before);
  f.undo(core);
  EXPECT_TRUE(snapshot(core) == before) << "undo() did not restore the cells";
  for (const auto& vp : m.old_points) vp.first->set_point(vp.second);
  EXPECT_TRUE(valid_core(core)) << "with its old points the triangulation is the one before";
}

TEST(FlipRepair, ARunStoppedByItsBudgetUndoesOrCarriesOn) {
  Core core{Gt()};
  Moved m;
  ASSERT_NO_FATAL_FAILURE(load_and_move(core, m));
  const auto before = snapshot(core);
  Flips f;
  push_all_facets(core, f);
  EXPECT_FALSE(f.run(core, 0)) << "the first flip is over a budget of 0";
  EXPECT_FALSE(f.is_stuck()) << "stopped by its budget, not stuck";
  EXPECT_EQ(f.statistics().flips_23 + f.statistics().flips_32, 1u);
  f.undo(core);
  EXPECT_TRUE(snapshot(core) == before);
  push_all_facets(core, f);
  EXPECT_FALSE(f.run(core, 5));
  EXPECT_TRUE(f.run(core, 100000)) << "the queue is kept: the next run finishes";
  expect_oracle_after(core, f, m);
}

} // namespace p3dt_test::flip_repair_tests
