// p3dt against two independent references on random dyadic point sets:
//  * the oracle (test/support/oracle.h): Euclidean Delaunay triangulation of translated copies,
//    certified and checked complete — for range insertion and for one-by-one insertion in a
//    random order;
//  * CGAL's own Periodic_3_Delaunay_triangulation_3: the same cells, and p3dt never needs more
//    sheets than CGAL.

#include "support/p3dt_helpers.h"

#include <CGAL/Periodic_3_Delaunay_triangulation_3.h>
#include <CGAL/Periodic_3_Delaunay_triangulation_traits_3.h>

#include <gtest/gtest.h>

#include <functional>
#include <iostream>
#include <vector>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::triangulation_oracle_tests {

namespace {

using Cgal_traits = CGAL::Periodic_3_Delaunay_triangulation_traits_3<Kernel>;
using Cgal_triangulation = CGAL::Periodic_3_Delaunay_triangulation_3<Cgal_traits>;

// Under P3DT_TEST_SCALE the largest range keeps at least 5000 points: past the removal of the
// scaffold's dummies (after 4096 points in a cube), so that 1-sheet insertion follows it.
const std::vector<std::size_t> range_sizes = {1, 2, 3, 5, 10, 20, 50, 100, 300, 1000, 3000, scaled(10000, 5000)};
// The largest one-by-one set costs the most (is_valid() after every insertion): under
// P3DT_TEST_SCALE it keeps at least 500 points, well past the switch to 1 sheet.
const std::vector<std::size_t> one_by_one_sizes = {1, 2, 3, 5, 10, 20, 50, 100, 300, scaled(1000, 500)};

std::uint32_t seed_of(const Domain& d, std::size_t n) { return (d.a == 0 ? 11000u : 22000u) + std::uint32_t(n); }

// Range insertion: p3dt == oracle, counts consistent with the oracle's faces.
void range_insert_against_oracle(const Domain& d) {
  for (std::size_t n : range_sizes) {
    SCOPED_TRACE(d.name() + ", n = " + std::to_string(n));
    const std::vector<Point_3> pts = random_dyadic_points(n, d, seed_of(d, n));
    Oracle_report rep;
    const Canonical_triangulation oracle = oracle_delaunay(pts, d.corner(), d.c, &rep);

    T t(d.iso());
    EXPECT_EQ(t.insert(pts.begin(), pts.end()), std::ptrdiff_t(n));
    ASSERT_TRUE(valid(t));
    EXPECT_EQ(t.number_of_vertices(), n);
    EXPECT_TRUE(same_as_oracle(canonical_form(t, pts), oracle));
    EXPECT_TRUE(counts_match_oracle(t, oracle));
    EXPECT_TRUE(consistent_counts(t));
    std::cout << "  " << d.name() << " n=" << n << ": " << t.number_of_cells() << " cells, "
              << t.number_of_sheets()[0] * t.number_of_sheets()[1] * t.number_of_sheets()[2] << " sheet(s) ("
              << how_reached(t) << "), oracle L=" << rep.L << std::endl;
  }
}

TEST(Oracle, RangeInsertUnitCube) { range_insert_against_oracle(unit_cube); }
TEST(Oracle, RangeInsertBigCube) { range_insert_against_oracle(big_cube); }

// One-by-one insertion in a random order gives the oracle's triangulation too (and so the same
// as range insertion), with is_valid() after every insertion.
void one_by_one_against_oracle(const Domain& d) {
  for (std::size_t n : one_by_one_sizes) {
    SCOPED_TRACE(d.name() + ", n = " + std::to_string(n));
    const std::vector<Point_3> pts = random_dyadic_points(n, d, seed_of(d, n));
    const Canonical_triangulation oracle = oracle_of(pts, d);
    T t(d.iso());
    ASSERT_TRUE(insert_one_by_one(t, shuffled(pts, 7u + std::uint32_t(n))));
    EXPECT_EQ(t.number_of_vertices(), n);
    EXPECT_TRUE(same_as_oracle(canonical_form(t, pts), oracle));
    EXPECT_TRUE(consistent_counts(t));
    std::cout << "  " << d.name() << " n=" << n << " one by one: " << t.number_of_cells() << " cells, "
              << copies_of(t) << " sheet(s) (" << how_reached(t) << ")" << std::endl;
  }
}

TEST(Oracle, OneByOneUnitCube) { one_by_one_against_oracle(unit_cube); }
TEST(Oracle, OneByOneBigCube) { one_by_one_against_oracle(big_cube); }

// CGAL's periodic triangulation: the same cells; where CGAL managed 1 sheet, p3dt did too.
void against_cgal(const Domain& d) {
  for (std::size_t n : range_sizes) {
    SCOPED_TRACE(d.name() + ", n = " + std::to_string(n));
    const std::vector<Point_3> pts = random_dyadic_points(n, d, seed_of(d, n));
    const Point_ids<> ids(pts);

    T t(d.iso());
    t.insert(pts.begin(), pts.end());
    ASSERT_TRUE(valid(t));
    const Canonical_triangulation mine = canonical_form(t, ids);

    Cgal_triangulation ct(Cgal_triangulation::Iso_cuboid(d.a, d.a, d.a, d.a + d.c, d.a + d.c, d.a + d.c));
    ct.insert(pts.begin(), pts.end());
    ASSERT_TRUE(ct.is_valid());
    const std::function<int(const Point_3&)> id_of = [&ids](const Point_3& p) { return ids(p); };
    const Canonical_triangulation theirs = canonical_from_cgal_periodic(ct, id_of);
    ++stats().cgal_comparisons;
    stats().cgal_cells += theirs.size();
    EXPECT_TRUE(theirs == mine) << difference(theirs, mine, "CGAL");
    const auto hs = ct.number_of_sheets();
    const int cgal_sheets = hs[0] * hs[1] * hs[2];
    EXPECT_LE(int(copies_of(t)), cgal_sheets);
    if (ct.is_1_cover()) {
      EXPECT_TRUE(t.is_1_cover());
    }
    std::cout << "  " << d.name() << " n=" << n << ": " << mine.size() << " cells; p3dt " << copies_of(t)
              << " sheet(s) (" << how_reached(t) << "), CGAL " << cgal_sheets << " sheet(s)" << std::endl;
  }
}

TEST(Oracle, SameAsCgalUnitCube) { against_cgal(unit_cube); }
TEST(Oracle, SameAsCgalBigCube) { against_cgal(big_cube); }

}  // namespace

} // namespace p3dt_test::triangulation_oracle_tests
