// The sorted copy of a range insertion's input (internal/Draining_sequence.h):
//  * it holds source[index(i)] in order i, across blocks, and frees only blocks wholly before
//    the position released to;
//  * range insertions that span several blocks keep every point and give each vertex its own
//    info, for every kind of iterator (input iterators cannot be measured beforehand), for
//    infos of type bool, and when a range starts over in the covering after the scaffold.

#include "support/p3dt_helpers.h"

#include <p3dt/internal/Draining_sequence.h>
#include <p3dt/internal/Scaffold_lattice.h>

#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <iterator>
#include <list>
#include <numeric>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::draining_sequence_tests {

namespace {

using p3dt::internal::Draining_sequence;

template <class Info>
using T_with = p3dt::Periodic_3_Delaunay_triangulation_3<
    Gt, CGAL::Triangulation_data_structure_3<
            CGAL::Triangulation_vertex_base_with_info_3<
                Info, Gt, CGAL::Triangulation_vertex_base_3<Gt, p3dt::Periodic_3_triangulation_ds_vertex_base_3<>>>,
            CGAL::Triangulation_cell_base_3<Gt, p3dt::Periodic_3_triangulation_ds_cell_base_3<>>>>;

constexpr std::size_t block = Draining_sequence<int>::block_size;

TEST(DrainingSequence, HoldsThePermutedSourceAndFreesOnlyWholeBlocksBefore) {
  const std::size_t n = 2 * block + 5;
  std::vector<std::size_t> source(n);
  std::iota(source.begin(), source.end(), std::size_t(0));
  Draining_sequence<std::size_t> s;
  s.assign(source, n, [n](std::size_t i) { return n - 1 - i; }); // reversed
  EXPECT_TRUE(source.empty());
  EXPECT_EQ(source.capacity(), 0u);
  ASSERT_EQ(s.size(), n);
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(s[i], n - 1 - i) << i;
  s.release_before(block - 1); // block 0 is still needed
  EXPECT_EQ(s[0], n - 1);
  s.release_before(block + 1); // block 0 goes, block 1 stays
  for (std::size_t i = block; i < n; ++i) ASSERT_EQ(s[i], n - 1 - i) << i;
  s.release_before(n); // the last, partial block stays until the end
  EXPECT_EQ(s[n - 1], 0u);
}

TEST(DrainingSequence, BoolElements) {
  std::vector<bool> source(block + 3);
  for (std::size_t i = 0; i < source.size(); ++i) source[i] = i % 3 == 0;
  Draining_sequence<bool> s;
  s.assign(source, block + 3, [](std::size_t i) { return i; });
  for (std::size_t i = 0; i < block + 3; ++i) ASSERT_EQ(bool(s[i]), i % 3 == 0) << i;
}

// Each vertex's info is the index of its point, over several blocks of the sorted copy.
template <class Tr, class Info>
void expect_infos(const Tr& t, const std::vector<Point_3>& pts, Info (*info_of)(std::size_t)) {
  ASSERT_TRUE(t.is_valid());
  ASSERT_EQ(t.number_of_vertices(), pts.size());
  std::vector<int> seen(pts.size(), 0);
  for (auto v = t.unique_vertices_begin(); v != t.unique_vertices_end(); ++v) {
    const auto it = std::lower_bound(pts.begin(), pts.end(), v.base()->point());
    ASSERT_TRUE(it != pts.end() && *it == v.base()->point());
    const std::size_t i = std::size_t(it - pts.begin());
    ++seen[i];
    ASSERT_EQ(v.base()->info(), info_of(i)) << i;
  }
  for (int k : seen) ASSERT_EQ(k, 1);
}

std::size_t same_index(std::size_t i) { return i; }
bool every_third(std::size_t i) { return i % 3 == 0; }

TEST(DrainingSequence, RangeInsertionAcrossBlocksKeepsPointsAndInfos) {
  std::vector<Point_3> pts = random_dyadic_points(block + 1000, unit_cube, 71);
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  const std::vector<Point_3> order = shuffled(pts, 3);
  std::vector<std::pair<Point_3, std::size_t>> input;
  std::vector<std::pair<Point_3, bool>> flags;
  for (const Point_3& p : order) {
    const std::size_t i = std::size_t(std::lower_bound(pts.begin(), pts.end(), p) - pts.begin());
    input.emplace_back(p, i);
    flags.emplace_back(p, every_third(i));
  }
  { // a vector: measured beforehand
    T_with<std::size_t> t(unit_cube.iso());
    EXPECT_EQ(t.insert(input.begin(), input.end()), std::ptrdiff_t(pts.size()));
    expect_infos(t, pts, &same_index);
  }
  { // a list: bidirectional
    const std::list<std::pair<Point_3, std::size_t>> l(input.begin(), input.end());
    T_with<std::size_t> t(unit_cube.iso());
    t.insert(l.begin(), l.end());
    expect_infos(t, pts, &same_index);
  }
  { // infos of type bool
    T_with<bool> t(unit_cube.iso());
    t.insert(flags.begin(), flags.end());
    expect_infos(t, pts, &every_third);
  }
  { // points without infos, from an input iterator (a stream)
    std::stringstream text;
    text.precision(17);
    for (const Point_3& p : order) text << p << '\n';
    T t(unit_cube.iso()), from_vector(unit_cube.iso());
    t.insert(std::istream_iterator<Point_3>(text), std::istream_iterator<Point_3>());
    from_vector.insert(order.begin(), order.end());
    ASSERT_TRUE(t.is_valid());
    EXPECT_EQ(t.number_of_vertices(), pts.size());
    const Canonical_triangulation a = canonical_form(t, pts), b = canonical_form(from_vector, pts);
    EXPECT_TRUE(a == b) << difference(b, a, "from a vector", "from a stream");
  }
}

// A range that does not make a simplicial complex without the dummies even when all its points
// are in (a cluster past the cube's first removal, after 64 points per dummy) starts over in the
// covering from its first point, reading the sorted copy (points and infos) again; every point
// still ends with its own info. (A block holds more points than
// the scaffold takes, so this cannot catch a block freed too early; insert_range frees none
// while the scaffold is up.)
TEST(DrainingSequence, StartOverAfterTheScaffoldReadsTheCopyAgain) {
  std::vector<Point_3> pts =
      dyadic_cluster(p3dt::internal::scaffold_points_per_dummy * 64 + 900, Point_3(0.5, 0.5, 0.5), 1.0 / 32, 9);
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  std::vector<std::pair<Point_3, std::size_t>> input;
  for (std::size_t i = 0; i < pts.size(); ++i) input.emplace_back(pts[i], i);
  T_with<std::size_t> t(input.begin(), input.end());
  EXPECT_FALSE(t.is_1_cover()); // the cluster stays in the covering
  expect_infos(t, pts, &same_index);
}

} // namespace

} // namespace p3dt_test::draining_sequence_tests
