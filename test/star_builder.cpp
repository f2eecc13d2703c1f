// The Bowyer–Watson step (internal/Star_builder.h) on Triangulation_cores of its own, in 1 sheet
// and in the covering:
//  * find_conflicts() marks exactly the stored cells whose circumsphere holds a translate of the
//    point that belongs to the copy being inserted (CGAL's exact in-sphere test on the lifted
//    points, every cell, every such translate near it), and nothing else;
//  * fill_hole() after it, copy after copy, gives the oracle's triangulation, valid, no mark left;
//  * journalled, undo() gives back the identical cells and vertices (handles, vertices,
//    neighbours, offset words, each vertex's cell), commit() the oracle's triangulation;
//  * with the check (a verified 1-sheet triangulation), it refuses exactly the points whose
//    insertion would leave a projection that is not a simplicial complex (the oracle's verdict),
//    and leaves no mark then.
#include "support/core_helpers.h"
#include "support/p3dt_helpers.h"

#include <p3dt/internal/Star_builder.h>
#include <p3dt/internal/Triangulation_core.h>
#include <p3dt/internal/Triangulation_io.h>

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::star_builder_tests {

using p3dt::internal::Offset;
using Core = p3dt::internal::Triangulation_core<Gt, T::Tds>;
using Builder = p3dt::internal::Star_builder<Core>;
using Cell_handle = Core::Cell_handle;
using Vertex_handle = Core::Vertex_handle;

void load(const std::string& stream, Core& core) {
  std::stringstream s(stream);
  p3dt::internal::Triangulation_io<Core>::read(s, core);
}
std::string stream_of(const T& t) {
  std::stringstream s;
  s << t;
  return s.str();
}
Canonical_triangulation canonical(const Core& core, const std::vector<Point_3>& pts) {
  return canonical_core_cells(core, Point_ids<>(pts));
}

// The stored cells whose circumsphere holds q + t strictly, for some t ≡ zeta (mod h) (the
// translates of q that copy `copy` stands for). Exact: the lifted coordinates of dyadic points
// are doubles, CGAL's in-sphere test is exact. A circumball of a Delaunay cell has a radius
// below 1 (an empty ball of a superset of Z^3), so it lies within 2 of its vertices' box.
std::set<Cell_handle> brute_force_conflicts(const Core& core, const Point_3& q, int copy) {
  const p3dt::internal::Sheets& h = core.covering().sheets();
  const Offset zeta = core.covering().copy_shift_of(copy);
  std::set<Cell_handle> out;
  for (auto c = core.tds().cells_begin(); c != core.tds().cells_end(); ++c) {
    std::array<Point_3, 4> x;
    std::array<int, 3> lo = {99, 99, 99}, hi = {-99, -99, -99};
    for (int i = 0; i < 4; ++i) {
      const Point_3& p = c->vertex(i)->point();
      const Offset k = core.get_offset(c, i);
      x[std::size_t(i)] = Point_3(p.x() + k[0], p.y() + k[1], p.z() + k[2]);
      for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], k[a] - 2), hi[a] = std::max(hi[a], k[a] + 3);
    }
    for (int tx = lo[0]; tx <= hi[0]; ++tx)
      for (int ty = lo[1]; ty <= hi[1]; ++ty)
        for (int tz = lo[2]; tz <= hi[2]; ++tz) {
          if ((tx - zeta[0]) % h[0] != 0 || (ty - zeta[1]) % h[1] != 0 || (tz - zeta[2]) % h[2] != 0) continue;
          const auto side = CGAL::side_of_oriented_sphere(x[0], x[1], x[2], x[3], Point_3(q.x() + tx, q.y() + ty, q.z() + tz));
          EXPECT_NE(side, CGAL::ON_ORIENTED_BOUNDARY) << "cospherical: choose other points";
          if (side == CGAL::ON_POSITIVE_SIDE) out.insert(c);
        }
  }
  return out;
}

// The cells marked in conflict; `boundary`: those marked as on the region's boundary.
std::set<Cell_handle> marked_cells(const Core& core, std::set<Cell_handle>* boundary = nullptr) {
  std::set<Cell_handle> out;
  for (auto c = core.tds().cells_begin(); c != core.tds().cells_end(); ++c) {
    if (c->tds_data().is_in_conflict()) out.insert(c);
    if (boundary != nullptr && c->tds_data().is_on_boundary()) boundary->insert(c);
  }
  return out;
}
// The cells outside the region across its facets.
std::set<Cell_handle> outside_neighbours(const std::set<Cell_handle>& region) {
  std::set<Cell_handle> out;
  for (const Cell_handle& c : region)
    for (int i = 0; i < 4; ++i)
      if (!region.count(c->neighbor(i))) out.insert(c->neighbor(i));
  return out;
}

::testing::AssertionResult no_marks(const Core& core) {
  for (auto v = core.tds().vertices_begin(); v != core.tds().vertices_end(); ++v)
    if (v->scratch() != -1) return ::testing::AssertionFailure() << "a vertex keeps a number";
  for (auto c = core.tds().cells_begin(); c != core.tds().cells_end(); ++c)
    if (!c->tds_data().is_clear()) return ::testing::AssertionFailure() << "a cell keeps a mark";
  return ::testing::AssertionSuccess();
}

// Every stored cell (handle, vertices, neighbours, offset word) and vertex (handle, its cell).
using Snapshot = std::pair<std::set<std::tuple<const void*, std::array<const void*, 8>, std::uint32_t>>,
                           std::set<std::pair<const void*, const void*>>>;
Snapshot snapshot(const Core& core) {
  Snapshot s;
  for (auto c = core.tds().cells_begin(); c != core.tds().cells_end(); ++c) {
    std::array<const void*, 8> links;
    for (int i = 0; i < 4; ++i) links[std::size_t(i)] = &*c->vertex(i), links[std::size_t(4 + i)] = &*c->neighbor(i);
    s.first.emplace(&*c, links, c->offset_word());
  }
  for (auto v = core.tds().vertices_begin(); v != core.tds().vertices_end(); ++v) s.second.emplace(&*v, &*v->cell());
  return s;
}

// Inserts every copy of q (not a vertex) as the triangulation does. Unjournalled, each copy's
// conflict region is compared with the brute force first.
void insert_copies(Core& core, Builder& b, const Point_3& q, bool journalled) {
  std::vector<Vertex_handle> copies;
  for (int copy = 0; copy < int(core.copies()); ++copy) {
    const Cell_handle start = copy == 0 ? Cell_handle(core.tds().cells_begin()) : copies[0]->cell();
    Offset kq = core.lift_near(q, copy, start, copy == 0 ? 0 : start->index(copies[0]));
    Core::Locate_type lt;
    int li, lj;
    const Cell_handle c = core.walk(q, kq, start, lt, li, lj);
    ASSERT_NE(lt, Core::VERTEX);
    ASSERT_TRUE(b.find_conflicts(core, c, q, kq, false));
    if (!journalled) {
      std::set<Cell_handle> boundary;
      const std::set<Cell_handle> region = marked_cells(core, &boundary);
      ASSERT_TRUE(region == brute_force_conflicts(core, q, copy)) << "copy " << copy << ": " << region.size() << " cells marked";
      ASSERT_TRUE(boundary == outside_neighbours(region)) << "copy " << copy;
    }
    copies.push_back(b.fill_hole(core, q, copy, copy == 0 ? Vertex_handle() : copies[0], journalled));
    if (!journalled) {
      ASSERT_TRUE(no_marks(core));
    }
  }
}

struct Case {
  const char* name;
  bool in_1_sheet;
  std::vector<Point_3> pts;
};
// In 1 sheet (the edge criterion) and in the covering; the queries are dyadic, off the points.
const Case one_sheet{"1 sheet, 300 points", true, random_dyadic_points(300, unit_cube, 5)};
const Case covering{"covering, 12 points", false, random_dyadic_points(12, unit_cube, 6)};
const std::vector<Point_3> queries = random_dyadic_points(3, unit_cube, 99);

TEST(StarBuilder, ConflictRegionsAndStarsMatchBruteForceAndOracle) {
  for (const Case& k : {one_sheet, covering}) {
    SCOPED_TRACE(k.name);
    T t;
    t.insert(k.pts.begin(), k.pts.end());
    ASSERT_EQ(t.is_1_cover(), k.in_1_sheet);
    Core core(t.geom_traits());
    load(stream_of(t), core);
    std::vector<Point_3> pts = k.pts;
    Builder b;
    for (const Point_3& q : queries) {
      ASSERT_NO_FATAL_FAILURE(insert_copies(core, b, q, false));
      pts.push_back(q);
      ASSERT_TRUE(valid_core(core));
      ASSERT_TRUE(same_as_oracle(canonical(core, pts), oracle_of(pts, unit_cube)));
    }
  }
}

TEST(StarBuilder, JournalledStarsUndoToTheIdenticalCellsAndCommitToTheOracle) {
  for (const Case& k : {one_sheet, covering}) {
    SCOPED_TRACE(k.name);
    T t;
    t.insert(k.pts.begin(), k.pts.end());
    Core core(t.geom_traits());
    load(stream_of(t), core);
    const Snapshot before = snapshot(core);
    const std::size_t long_edges = core.covering().long_edge_incidences();
    Builder b;
    ASSERT_NO_FATAL_FAILURE(insert_copies(core, b, queries[0], true));
    ASSERT_NO_FATAL_FAILURE(insert_copies(core, b, queries[1], true)); // two points in one journal
    b.undo(core);
    EXPECT_TRUE(snapshot(core) == before) << "undo() did not restore the cells";
    EXPECT_EQ(core.covering().long_edge_incidences(), long_edges);
    EXPECT_TRUE(no_marks(core));
    ASSERT_NO_FATAL_FAILURE(insert_copies(core, b, queries[0], true));
    b.commit(core);
    EXPECT_TRUE(valid_core(core));
    std::vector<Point_3> pts = k.pts;
    pts.push_back(queries[0]);
    EXPECT_TRUE(same_as_oracle(canonical(core, pts), oracle_of(pts, unit_cube)));
  }
}

// 60 points that reach 1 sheet by the simplicial-complex test: some insertions would break it.
TEST(StarBuilder, CheckRefusesExactlyTheStarsThatBreakTheComplex) {
  const std::vector<Point_3> pts = random_dyadic_points(60, unit_cube, 2024);
  T t;
  for (const Point_3& p : pts) t.insert(p);
  ASSERT_TRUE(t.is_1_cover());
  ASSERT_FALSE(t.is_1_cover_guaranteed());
  Core core(t.geom_traits());
  load(stream_of(t), core);
  const Snapshot before = snapshot(core);
  Builder b;
  std::size_t refused = 0, accepted = 0;
  for (const Point_3& q : random_dyadic_points(40, unit_cube, 77)) {
    std::vector<Point_3> with_q = pts;
    with_q.push_back(q);
    const bool complex = projection_is_simplicial_complex(oracle_of(with_q, unit_cube));
    const Cell_handle start = core.tds().cells_begin();
    Offset kq = core.lift_near(q, 0, start, 0);
    Core::Locate_type lt;
    int li, lj;
    const Cell_handle c = core.walk(q, kq, start, lt, li, lj);
    const bool ok = b.find_conflicts(core, c, q, kq, true);
    ASSERT_EQ(ok, complex) << "at " << q;
    if (ok) {
      ++accepted;
      b.fill_hole(core, q, 0, Vertex_handle(), true);
      b.undo(core);
    } else {
      ++refused;
      ASSERT_TRUE(no_marks(core));
    }
    ASSERT_TRUE(snapshot(core) == before);
  }
  EXPECT_GT(refused, 0u);
  EXPECT_GT(accepted, 0u);
}

} // namespace p3dt_test::star_builder_tests
