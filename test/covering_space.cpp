// The covering-space policy (internal/Covering_space.h), on Triangulation_cores of its own:
//  * after_insertion_in_covering() tests the projection at 2 points, then each time the count
//    has grown by an eighth (at least by one); postpone_projection_test(n) waits until 2n;
//  * convert_to_covering() then try_convert_to_1_sheet() give back the same triangulation (the
//    oracle's), valid at each step, each cell stored once per sheet in the covering, the
//    originals' vertex objects kept, the mode the long edges call for; from the guaranteed
//    mode, whose long-edge bits are not kept, the lift counts them afresh;
//  * try_convert_to_1_sheet() refuses a projection that is not a simplicial complex, changing
//    nothing;
//  * every cell's long-edge mask and the total equal an exact count (6|d|² ≥ c_min², rationals)
//    in the covering of a cube and of a cuboid and in a verified 1-sheet triangulation.
#include "support/core_helpers.h"
#include "support/p3dt_helpers.h"

#include <p3dt/internal/Covering_space.h>
#include <p3dt/internal/Triangulation_core.h>
#include <p3dt/internal/Triangulation_io.h>

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <sstream>
#include <tuple>
#include <vector>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::covering_space_tests {

using p3dt::internal::Covering_mode;
using p3dt::internal::Offset;
using Core = p3dt::internal::Triangulation_core<Gt, T::Tds>;
using Covering = p3dt::internal::Covering_space<T::Tds>;

Canonical_triangulation canonical(const Core& core, const Point_ids<>& id) {
  return canonical_core_cells(core, id);
}

// A core stand-in for the schedule: one vertex whose star is a 1-cycle (a cell of four times
// the same vertex), so every projection test fails; counts the tests by their reads of tds().
struct Counting_core {
  using Tds = T::Tds;
  Tds tds_;
  mutable int reads = 0;
  std::size_t n = 0;
  const Tds& tds() const { return ++reads, tds_; }
  Tds& tds() { return ++reads, tds_; }
  void forget_hints() {} // a conversion's: never reached
  std::size_t number_of_vertices() const { return n; }
  Tds::Vertex_handle original(Tds::Vertex_handle v) const { return v; }
  Offset get_offset(Tds::Cell_handle c, int i) const { return c->offset(i); }
};

TEST(CoveringSpace, ProjectionTestScheduleGrowsByAnEighth) {
  Counting_core core;
  const T::Vertex_handle v = core.tds_.create_vertex();
  const T::Cell_handle c = core.tds_.create_cell(v, v, v, v);
  v->set_cell(c);
  c->set_long_edge_mask(1u);
  Covering covering;
  covering.count_cell(c); // a long edge: after_insertion() does not switch on its own
  auto tested_at = [&](std::size_t n) {
    core.n = n;
    core.reads = 0;
    covering.after_insertion_in_covering(core);
    EXPECT_EQ(covering.mode(), Covering_mode::covering);
    return core.reads > 0;
  };
  std::vector<std::size_t> tested;
  for (std::size_t n = 1; n <= 100; ++n)
    if (tested_at(n)) tested.push_back(n);
  const std::vector<std::size_t> expected = {2,  3,  4,  5,  6,  7,  8,  9,  10, 11, 12, 13, 14, 15, 16, 18,
                                             20, 22, 24, 27, 30, 33, 37, 41, 46, 51, 57, 64, 72, 81, 91};
  EXPECT_EQ(tested, expected);
  // A jump (a range insertion): the test at the new count, then an eighth later.
  EXPECT_TRUE(tested_at(800));
  EXPECT_FALSE(tested_at(899));
  EXPECT_TRUE(tested_at(900));
  // After a lift into the covering by a removal or a motion: not before the count doubles.
  covering.postpone_projection_test(500);
  EXPECT_FALSE(tested_at(999));
  EXPECT_TRUE(tested_at(1000));
  EXPECT_FALSE(tested_at(1124));
  EXPECT_TRUE(tested_at(1125));
}

struct Named_set {
  const char* name;
  std::vector<Point_3> pts;
};

class Covering_round_trip : public ::testing::TestWithParam<int> {};

// Into the covering and back: 300 spread points (1 sheet by the edge criterion) and 60 points
// that reach 1 sheet by the simplicial-complex test, with long edges left.
TEST_P(Covering_round_trip, ThroughTheCoveringGivesTheSameTriangulation) {
  const Named_set set = GetParam() == 0 ? Named_set{"300 points", random_dyadic_points(300, unit_cube, 5)}
                                        : Named_set{"60 points", random_dyadic_points(60, unit_cube, 2024)};
  SCOPED_TRACE(set.name);
  T t;
  t.insert(set.pts.begin(), set.pts.end());
  ASSERT_TRUE(t.is_1_cover());
  ASSERT_EQ(t.is_1_cover_guaranteed(), GetParam() == 0) << how_reached(t);
  Core core(t.geom_traits());
  load_core(t, core);
  const Point_ids<> id(set.pts);
  const Canonical_triangulation oracle = oracle_of(set.pts, unit_cube);
  ASSERT_TRUE(same_as_oracle(canonical(core, id), oracle));
  std::set<const void*> originals;
  for (auto v = core.tds().vertices_begin(); v != core.tds().vertices_end(); ++v) originals.insert(&*v);
  const std::size_t n = set.pts.size(), cells = core.tds().number_of_cells();
  if (core.covering().mode() == Covering_mode::one_sheet_guaranteed) {
    // The guaranteed mode keeps no long-edge bits (insertions leave them as they come): the
    // lift must count them afresh, not copy these.
    for (auto c = core.tds().cells_begin(); c != core.tds().cells_end(); ++c) c->set_long_edge_mask(0x3Fu);
    ASSERT_TRUE(valid_core(core));
  }

  core.covering().convert_to_covering(core);
  EXPECT_EQ(core.covering().mode(), Covering_mode::covering);
  EXPECT_EQ(core.tds().number_of_vertices(), 27 * n);
  EXPECT_EQ(core.tds().number_of_cells(), 27 * cells);
  EXPECT_TRUE(valid_core(core));
  EXPECT_TRUE(same_as_oracle(canonical(core, id), oracle));

  ASSERT_TRUE(core.covering().try_convert_to_1_sheet(core));
  EXPECT_EQ(core.copies(), 1u);
  EXPECT_TRUE(valid_core(core));
  EXPECT_TRUE(same_as_oracle(canonical(core, id), oracle));
  std::set<const void*> after;
  for (auto v = core.tds().vertices_begin(); v != core.tds().vertices_end(); ++v) after.insert(&*v);
  EXPECT_EQ(after, originals) << "the originals' vertex objects are kept";
  T back;
  std::stringstream s;
  p3dt::internal::Triangulation_io<Core>::write(s, core);
  s >> back;
  const bool no_long_edge = count_long_edges_exactly(back) == 0;
  EXPECT_EQ(core.covering().mode(), no_long_edge ? Covering_mode::one_sheet_guaranteed : Covering_mode::one_sheet_verified);
  EXPECT_EQ(no_long_edge, GetParam() == 0);
}
INSTANTIATE_TEST_SUITE_P(CoveringSpace, Covering_round_trip, ::testing::Values(0, 1));

// The cells of a core as they are stored: handle, vertices, neighbours, offset word.
using Cell_record = std::tuple<const void*, std::array<const void*, 8>, std::uint32_t>;
std::vector<Cell_record> cell_records(const Core& core) {
  std::vector<Cell_record> r;
  for (auto c = core.tds().cells_begin(); c != core.tds().cells_end(); ++c) {
    std::array<const void*, 8> links;
    for (int i = 0; i < 4; ++i) {
      links[std::size_t(i)] = &*c->vertex(i);
      links[std::size_t(4 + i)] = &*c->neighbor(i);
    }
    r.emplace_back(&*c, links, c->offset_word());
  }
  std::sort(r.begin(), r.end());
  return r;
}

TEST(CoveringSpace, TryConvertRefusesAProjectionThatIsNoComplex) {
  for (const Named_set& set : {Named_set{"one point", {Point_3(0.25, 0.5, 0.75)}},
                               Named_set{"2x2x2 grid", cubic_grid(2, unit_cube)}}) {
    SCOPED_TRACE(set.name);
    T t;
    ASSERT_TRUE(insert_one_by_one(t, set.pts));
    ASSERT_FALSE(projection_is_simplicial_complex(oracle_of(set.pts, unit_cube)));
    Core core(t.geom_traits());
    load_core(t, core);
    const std::vector<Cell_record> before = cell_records(core);
    const std::size_t long_edges = core.covering().long_edge_incidences();
    EXPECT_FALSE(core.covering().try_convert_to_1_sheet(core));
    EXPECT_EQ(core.covering().mode(), Covering_mode::covering);
    EXPECT_EQ(core.covering().long_edge_incidences(), long_edges);
    EXPECT_TRUE(cell_records(core) == before) << "the cells changed";
  }
}

// 6|d|² ≥ c_min² for each edge of a stored cell, in rationals from p + k∘c (Tr: T or Core).
template <class Tr>
unsigned exact_long_edge_mask(const Tr& core, T::Cell_handle c) {
  std::array<Exact, 3> e;
  for (int a = 0; a < 3; ++a) e[std::size_t(a)] = Exact(core.domain().max_coord(a)) - Exact(core.domain().min_coord(a));
  const Exact cmin = std::min({e[0], e[1], e[2]});
  std::array<std::array<Exact, 3>, 4> x;
  for (int i = 0; i < 4; ++i)
    for (int a = 0; a < 3; ++a)
      x[std::size_t(i)][std::size_t(a)] = Exact(c->vertex(i)->point()[a]) + Exact(core.get_offset(c, i)[a]) * e[std::size_t(a)];
  unsigned m = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      Exact d2(0);
      for (std::size_t a = 0; a < 3; ++a) d2 += (x[std::size_t(j)][a] - x[std::size_t(i)][a]) * (x[std::size_t(j)][a] - x[std::size_t(i)][a]);
      if (Exact(6) * d2 >= cmin * cmin) m |= 1u << p3dt::internal::edge_index(i, j);
    }
  return m;
}

TEST(CoveringSpace, LongEdgesMatchAnExactCount) {
  const Domain cuboid{0.0, 1.0, {1.0, 2.0, 1.0}};
  struct Case {
    const char* name;
    Domain d;
    std::vector<Point_3> pts;
  };
  for (const Case& k : {Case{"covering, 15 points", unit_cube, random_dyadic_points(15, unit_cube, 2024)},
                        Case{"covering of a cuboid, 6 points", cuboid, random_dyadic_points(6, cuboid, 4)},
                        Case{"verified 1 sheet, 60 points", unit_cube, random_dyadic_points(60, unit_cube, 2024)},
                        Case{"verified 1 sheet, 4x4x4 grid", unit_cube, cubic_grid(4, unit_cube)}}) {
    SCOPED_TRACE(k.name);
    T t(k.d.iso());
    for (const Point_3& p : k.pts) t.insert(p);
    ASSERT_TRUE(valid(t));
    ASSERT_FALSE(t.is_1_cover_guaranteed());
    // The masks kept up to date by the insertions, then those counted afresh (a read recounts).
    std::size_t kept = 0;
    for (auto c = t.cells_begin(); c != t.cells_end(); ++c) {
      EXPECT_EQ(c->long_edge_mask(), exact_long_edge_mask(t, c));
      kept += std::size_t(c->long_edge_count());
    }
    Core core(t.geom_traits());
    load_core(t, core);
    std::size_t total = 0;
    for (auto c = core.tds().cells_begin(); c != core.tds().cells_end(); ++c) {
      const unsigned m = exact_long_edge_mask(core, c);
      EXPECT_EQ(c->long_edge_mask(), m);
      EXPECT_EQ(core.covering().long_edge_mask(core, c), m);
      total += std::size_t(p3dt::internal::popcount6(m));
    }
    EXPECT_GT(total, 0u);
    EXPECT_LT(total, 6 * core.tds().number_of_cells()) << "short edges too";
    EXPECT_EQ(core.covering().long_edge_incidences(), total);
    EXPECT_EQ(t.number_of_too_long_edge_incidences(), total);
    EXPECT_EQ(kept, total);
  }
}

} // namespace p3dt_test::covering_space_tests
