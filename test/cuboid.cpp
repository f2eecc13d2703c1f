// Cuboid domains [a, a+c) with c = (cx, cy, cz) not all equal (issue 7), against the oracle of
// test/support/oracle.h (CGAL's Euclidean Delaunay triangulation of enough translated copies,
// certified and checked complete):
//  * the traits: which boxes are accepted, and the covering each one starts with (the smallest
//    sheets proven by doc/cuboid.md, checked here by its defining inequality);
//  * the first point's lattice: a box is cut like the unit cube;
//  * random sets, one by one and by range, on boxes with aspect ratios up to 1:1:10 and 1:3:7;
//  * degenerate sets: rectangular grids (8 cospherical points per grid box) and body-centred
//    lattices in cuboids;
//  * sets that stay in the covering, the edge-criterion switch, the simplicial-complex-test
//    switch and single insertions after it (which may go back to the covering);
//  * every state also passes the exact checks: orientation and local Delaunay property of every
//    stored cell, total stored volume = cx·cy·cz × sheets, consistent counts, is_valid().

#include "support/p3dt_helpers.h"

#include <p3dt/internal/Initial_lattice.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::cuboid_tests {

namespace {

// ---- Boxes and point sets ----------------------------------------------------------------

struct Box {
  std::array<double, 3> a;
  std::array<double, 3> c;
  const char* label;
  Gt::Iso_cuboid_3 iso() const { return Gt::Iso_cuboid_3(a[0], a[1], a[2], a[0] + c[0], a[1] + c[1], a[2] + c[2]); }
  std::string name() const {
    std::ostringstream s;
    s << label << " [" << a[0] << "," << a[0] + c[0] << ")x[" << a[1] << "," << a[1] + c[1] << ")x[" << a[2] << ","
      << a[2] + c[2] << ")";
    return s.str();
  }
  double volume() const { return c[0] * c[1] * c[2]; }
};

const Box box_1_1_10{{0, 0, 0}, {1, 1, 10}, "1:1:10"};
const Box box_1_3_7{{-1, 2, 0.5}, {1, 3, 7}, "1:3:7"};
const Box box_2_1_1{{0, 0, 0}, {2, 1, 1}, "2:1:1"};
const Box box_4_4_5{{-2, -2, -2}, {4, 4, 5}, "4:4:5"};  // nearly a cube: no longer 3x3x3
const std::vector<Box> boxes = {box_2_1_1, box_4_4_5, box_1_3_7, box_1_1_10};

// n distinct dyadic points in the box (their periodic copies are exact in double).
std::vector<Point_3> random_box_points(std::size_t n, const Box& b, std::uint32_t seed) {
  return random_dyadic_box_points(n, b.a, b.c, seed);
}

// The rectangular grid a + (c_x i/n_x, c_y j/n_y, c_z l/n_z), plus the centre of every grid
// box if `centred` (a body-centred lattice stretched to the box).
std::vector<Point_3> box_grid(const Box& b, const Int3& n, bool centred) {
  std::vector<Point_3> pts;
  for (int half = 0; half <= (centred ? 1 : 0); ++half)
    for (int i = 0; i < n[0]; ++i)
      for (int j = 0; j < n[1]; ++j)
        for (int l = 0; l < n[2]; ++l)
          pts.emplace_back(b.a[0] + b.c[0] * ((i + 0.5 * half) / n[0]), b.a[1] + b.c[1] * ((j + 0.5 * half) / n[1]),
                           b.a[2] + b.c[2] * ((l + 0.5 * half) / n[2]));
  return pts;
}

bool is_1_1_10(const Box& b) { return b.c == box_1_1_10.c; }

Canonical_triangulation box_oracle(const std::vector<Point_3>& pts, const Box& b, Oracle_report* rep = nullptr) {
  return oracle_delaunay(pts, b.a, b.c, rep);
}

// Everything that must hold for a state: the library's own validity, the exact checks written
// independently of it and the oracle.
::testing::AssertionResult full_check(const T& t, const std::vector<Point_3>& pts, const Box& b,
                                      const Canonical_triangulation& oracle) {
  if (!valid(t)) return ::testing::AssertionFailure() << "is_valid() fails";
  if (t.number_of_vertices() != pts.size())
    return ::testing::AssertionFailure() << t.number_of_vertices() << " vertices for " << pts.size() << " points";
  const auto ld = locally_delaunay(t);
  if (!ld) return ld;
  // The stored cells tile the stored torus: their exact volumes add up to cx·cy·cz × sheets.
  // (Exact rationals cost ~20 µs a cell; the largest coverings of the 1:1:10 box are skipped.)
  if (t.number_of_stored_cells() <= 400000) {
    const Exact expected = Exact(b.c[0]) * Exact(b.c[1]) * Exact(b.c[2]) * Exact(int(copies_of(t)));
    if (exact_stored_volume(t) != expected)
      return ::testing::AssertionFailure() << "stored volume is not cx*cy*cz x " << copies_of(t) << " sheets";
  }
  const auto cc = consistent_counts(t);
  if (!cc) return cc;
  const auto so = same_as_oracle(canonical_form(t, pts), oracle);
  if (!so) return so;
  return counts_match_oracle(t, oracle);
}

std::string sheets_of(const T& t) {
  const auto h = t.number_of_sheets();
  std::ostringstream s;
  s << h[0] << "x" << h[1] << "x" << h[2] << " (" << how_reached(t) << ")";
  return s.str();
}

// ---- The traits --------------------------------------------------------------------------

TEST(Cuboid, TraitsAcceptBoxesAndRejectBadOnes) {
  for (const Box& b : boxes) {
    SCOPED_TRACE(b.name());
    const Gt gt(b.iso());
    for (int a = 0; a < 3; ++a) EXPECT_EQ(gt.lifted_predicates().edge_lengths()[a], b.c[a]);
    T t(b.iso());
    EXPECT_EQ(t.domain(), b.iso());
    EXPECT_EQ(t.number_of_sheets(), gt.covering_sheets());  // the empty triangulation shows its covering
  }
  auto rejected = [](double x0, double y0, double z0, double x1, double y1, double z1, const char* word) {
    SCOPED_TRACE(word);
    try {
      Gt gt(Gt::Iso_cuboid_3(x0, y0, z0, x1, y1, z1));
      ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  };
  rejected(0, 0, 0, 0, 1, 1, "positive edge length");
  rejected(0, 0, 0, 1, 0, 1, "positive edge length");
  rejected(0, 0, 0, 1, 1, 0, "positive edge length");
  rejected(0, 0, 0, 1, 1, std::numeric_limits<double>::infinity(), "finite");
  rejected(0, 0, 0.1, 1, 1, 1.1, "not exactly representable");     // 1.1 - 0.1 is not exact
  rejected(-1e308, 0, 0, 1e308, 1, 1, "overflows");                 // finite bounds, max - min = inf
  rejected(0, 0, 0, 1, 1, 1000, "too elongated");                  // 2001 x 2001 x 3 copies
  // The traits keep their domain when a new one is rejected.
  Gt gt(box_1_3_7.iso());
  EXPECT_THROW(gt.set_domain(Gt::Iso_cuboid_3(0, 0, 0, 1, 1, 1000)), std::invalid_argument);
  EXPECT_EQ(gt.get_domain(), box_1_3_7.iso());
  EXPECT_EQ(gt.covering_sheets(), (std::array<int, 3>{16, 6, 3}));
  T t(box_1_3_7.iso());
  EXPECT_THROW(t.set_domain(Gt::Iso_cuboid_3(0, 0, 0, 0, 1, 1)), std::invalid_argument);
  EXPECT_EQ(t.domain(), box_1_3_7.iso());
}

// The covering: 3x3x3 for every cube (the paper's Lemma 3); for any other box, on each axis the
// smallest h with h·c_a > 2|c| (doc/cuboid.md), checked here exactly by that inequality.
TEST(Cuboid, CoveringSheetsAreTheSmallestProvenOnes) {
  EXPECT_EQ(Gt(Gt::Iso_cuboid_3(0, 0, 0, 1, 1, 1)).covering_sheets(), (std::array<int, 3>{3, 3, 3}));
  EXPECT_EQ(Gt(Gt::Iso_cuboid_3(-50, -50, -50, 50, 50, 50)).covering_sheets(), (std::array<int, 3>{3, 3, 3}));
  EXPECT_EQ(Gt(box_1_1_10.iso()).covering_sheets(), (std::array<int, 3>{21, 21, 3}));
  EXPECT_EQ(Gt(box_1_3_7.iso()).covering_sheets(), (std::array<int, 3>{16, 6, 3}));
  EXPECT_EQ(Gt(box_2_1_1.iso()).covering_sheets(), (std::array<int, 3>{3, 5, 5}));
  EXPECT_EQ(Gt(Gt::Iso_cuboid_3(0, 0, 0, 1, 1, 4)).covering_sheets(), (std::array<int, 3>{9, 9, 3}));
  std::vector<std::array<double, 3>> sides = {{1, 1, 10}, {1, 3, 7},   {2, 1, 1},     {4, 4, 5},   {1, 1, 4},
                                              {1, 2, 3},  {0.5, 8, 1}, {1, 1, 1.125}, {3, 0.25, 5}, {7, 7, 7.5}};
  for (const auto& s : sides) {
    const Gt gt(Gt::Iso_cuboid_3(0, 0, 0, s[0], s[1], s[2]));
    const auto h = gt.covering_sheets();
    const Exact four_d2 = 4 * (Exact(s[0]) * s[0] + Exact(s[1]) * s[1] + Exact(s[2]) * s[2]);
    for (int a = 0; a < 3; ++a) {
      SCOPED_TRACE(std::to_string(s[0]) + ":" + std::to_string(s[1]) + ":" + std::to_string(s[2]) + " axis " +
                   std::to_string(a));
      const Exact c2 = Exact(s[a]) * s[a];
      EXPECT_TRUE(Exact(h[a]) * h[a] * c2 > four_d2);             // proven...
      EXPECT_FALSE(Exact(h[a] - 1) * (h[a] - 1) * c2 > four_d2);  // ...and the smallest proven
    }
  }
}

// The first point's copies form a box lattice; its perturbed cut must be the one computed for
// the unit cube (the library reuses that one for every domain).
TEST(Cuboid, FirstPointLatticeIsCutLikeTheUnitCube) {
  const auto reference = p3dt::internal::perturbed_cube_triangulation(Gt::Lifted_predicates(), Point_3(0, 0, 0));
  for (const Box& b : boxes) {
    SCOPED_TRACE(b.name());
    const Gt gt(b.iso());
    for (const Point_3& p : random_box_points(3, b, 5u)) {
      EXPECT_EQ(p3dt::internal::perturbed_cube_triangulation(gt.lifted_predicates(), p), reference);
    }
  }
}

// The cell word holds normalised offsets up to 3 per axis; fits_normalized() is what the
// checked 1 sheet of an elongated cuboid uses to refuse a cell that would not fit.
TEST(Cuboid, CellWordFitTest) {
  using O = p3dt::Periodic_3_offset_3;
  EXPECT_TRUE(p3dt::internal::fits_normalized({O(0, 0, 0), O(3, 0, 0), O(0, 3, 0), O(1, 1, 3)}));
  EXPECT_TRUE(p3dt::internal::fits_normalized({O(-5, 2, 7), O(-2, 2, 7), O(-5, 5, 7), O(-5, 2, 10)}));
  EXPECT_FALSE(p3dt::internal::fits_normalized({O(0, 0, 0), O(4, 0, 0), O(0, 0, 0), O(0, 0, 0)}));
  EXPECT_FALSE(p3dt::internal::fits_normalized({O(0, 0, 0), O(0, 0, 0), O(0, -4, 0), O(0, 0, 0)}));
  EXPECT_FALSE(p3dt::internal::fits_normalized({O(0, 0, 11), O(0, 0, 0), O(0, 0, 0), O(0, 0, 1)}));
  // Whatever fits packs and unpacks to the normalised offsets.
  const std::array<O, 4> o = {O(-5, 2, 7), O(-2, 2, 7), O(-5, 5, 7), O(-5, 2, 10)};
  const std::uint32_t w = p3dt::internal::pack_normalized(o);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(p3dt::internal::unpack_offset(w, i), o[std::size_t(i)] - O(-5, 2, 7));
}

// ---- Random sets -----------------------------------------------------------------------------

// Range insertion on every box, small to large: the small sets stay in the covering, the large
// ones reach 1 sheet; each result equals the oracle's and passes the exact checks.
TEST(Cuboid, RandomRangeInsertionMatchesOracle) {
  for (const Box& b : boxes) {
    // Sizes that stay in the covering are kept small where it has hundreds of sheets (1:3:7:
    // 288, 1:1:10: 1323); GridsAndLatticesMatchOracle takes 1:1:10 to 1 sheet.
    std::vector<std::size_t> sizes = {1, 2, 5, 20, 100, 500, 3000};
    if (b.c == box_1_3_7.c) sizes = {1, 2, 5, 20, 100, 3000};
    if (is_1_1_10(b)) sizes = {1, 2, 5, 20, 60};
    for (std::size_t n : sizes) {
      SCOPED_TRACE(b.name() + ", n = " + std::to_string(n));
      const std::vector<Point_3> pts = random_box_points(n, b, 31000u + std::uint32_t(n));
      Oracle_report rep;
      const Canonical_triangulation oracle = box_oracle(pts, b, &rep);
      T t(b.iso());
      EXPECT_EQ(t.insert(pts.begin(), pts.end()), std::ptrdiff_t(n));
      EXPECT_TRUE(full_check(t, pts, b, oracle));
      if (t.is_1_cover()) {
        EXPECT_EQ(t.is_triangulation_in_1_sheet(), true);
      } else {
        EXPECT_EQ(t.number_of_sheets(), t.geom_traits().covering_sheets());
      }
      std::cout << "  " << b.name() << " n=" << n << ": " << t.number_of_cells() << " cells, " << sheets_of(t)
                << ", oracle L=" << rep.L << " (" << rep.copies << " copies)" << std::endl;
    }
  }
}

// One by one in a random order, with is_valid() and the oracle after every insertion while the
// set is small (sets that stay in the covering), then the whole set at the end.
TEST(Cuboid, RandomOneByOneMatchesOracle) {
  for (const Box& b : boxes) {
    const bool huge = is_1_1_10(b), large = b.c == box_1_3_7.c;
    const std::size_t n = huge ? 25 : large ? 100 : 300, checked_prefix = huge ? 8 : 30;
    SCOPED_TRACE(b.name());
    const std::vector<Point_3> all = random_box_points(n, b, 41000u);
    T t(b.iso());
    std::vector<Point_3> pts;
    for (std::size_t i = 0; i < n; ++i) {
      pts.push_back(all[i]);
      const T::Vertex_handle v = t.insert(all[i]);
      ASSERT_EQ(v->point(), all[i]);
      ASSERT_EQ(t.original(v), v);
      if (i < checked_prefix || i + 1 == n) {
        SCOPED_TRACE("after " + std::to_string(i + 1) + " points");
        ASSERT_TRUE(full_check(t, pts, b, box_oracle(pts, b)));
      } else if (!huge && (!large || i % 10 == 0)) {
        ASSERT_TRUE(t.is_valid());
      }
      if (i < checked_prefix) {
        EXPECT_FALSE(t.is_1_cover());  // a handful of points never suffices in these boxes
        EXPECT_EQ(t.number_of_sheets(), t.geom_traits().covering_sheets());
      }
    }
    // Inserting a point twice changes nothing.
    const std::size_t cells = t.number_of_stored_cells();
    EXPECT_EQ(t.insert(all[n / 2])->point(), all[n / 2]);
    EXPECT_EQ(t.number_of_stored_cells(), cells);
    std::cout << "  " << b.name() << ": " << n << " points one by one, " << t.number_of_cells() << " cells, "
              << sheets_of(t) << std::endl;
  }
}

// ---- Degenerate sets -------------------------------------------------------------------------

// Rectangular grids (every grid box has 8 cospherical corners: the perturbation decides) and
// body-centred lattices stretched to the box, by range and one by one in a shuffled order.
TEST(Cuboid, GridsAndLatticesMatchOracle) {
  struct Case {
    Box box;
    Int3 n;
    bool centred;
    bool one_by_one;  // also one by one (a shuffled one-by-one insertion tests the SC switch
                      // only when the count doubles, so 4x4x20 would stay in its 1323 sheets)
  };
  const std::vector<Case> cases = {
      {box_1_1_10, {2, 2, 20}, false, true}, {box_1_1_10, {2, 2, 10}, true, true},
      {box_1_1_10, {4, 4, 20}, false, false}, {box_1_3_7, {2, 6, 14}, false, true},
      {box_1_3_7, {2, 3, 7}, true, true},     {box_1_3_7, {4, 4, 4}, false, true},
      {box_2_1_1, {4, 2, 2}, true, true},     {box_2_1_1, {8, 4, 4}, false, true},
      {box_4_4_5, {4, 4, 5}, true, true},     {box_1_1_10, {1, 1, 1}, false, true},
      {box_1_3_7, {1, 1, 2}, false, true}};
  for (const Case& k : cases) {
    const std::vector<Point_3> pts = box_grid(k.box, k.n, k.centred);
    SCOPED_TRACE(k.box.name() + ", grid " + std::to_string(k.n[0]) + "x" + std::to_string(k.n[1]) + "x" +
                 std::to_string(k.n[2]) + (k.centred ? " body-centred" : ""));
    const Canonical_triangulation oracle = box_oracle(pts, k.box);
    T range(k.box.iso());
    range.insert(pts.begin(), pts.end());
    EXPECT_TRUE(full_check(range, pts, k.box, oracle));
    T one(k.box.iso());
    if (k.one_by_one) {
      for (const Point_3& p : shuffled(pts, 99u)) one.insert(p);
      EXPECT_TRUE(full_check(one, pts, k.box, oracle));
    }
    Local_delaunay_report ld;
    EXPECT_TRUE(locally_delaunay(range, &ld));
    std::cout << "  " << k.box.label << " grid " << k.n[0] << "x" << k.n[1] << "x" << k.n[2]
              << (k.centred ? " bcc" : "") << ": " << pts.size() << " points, " << range.number_of_cells()
              << " cells, " << ld.cospherical << " cospherical facets; range " << sheets_of(range)
              << ", one by one " << (k.one_by_one ? sheets_of(one) : "-") << std::endl;
  }
}

// ---- Covering transitions --------------------------------------------------------------------

// One by one until the edge criterion (no edge of length >= c_min/√6) switches to the
// guaranteed 1 sheet; then no long edge is left (counted exactly), and later insertions stay
// in 1 sheet and equal the oracle.
TEST(Cuboid, EdgeCriterionSwitch) {
  for (const Box& b : {box_2_1_1, box_1_3_7}) {
    SCOPED_TRACE(b.name());
    // A jittered grid with a spacing of about c_min/5 reaches the criterion before it is full.
    const double step = std::min({b.c[0], b.c[1], b.c[2]}) / 8;
    Int3 n;
    for (int a = 0; a < 3; ++a) n[a] = int(std::lround(b.c[a] / step));
    std::vector<Point_3> all = box_grid(b, n, false);
    std::mt19937 rng(5u);
    for (Point_3& p : all) {
      std::array<double, 3> x = {p.x(), p.y(), p.z()};
      for (int a = 0; a < 3; ++a) x[a] += step * double(rng() >> 22) / 4096.0;  // < step/4, dyadic
      p = Point_3(x[0], x[1], x[2]);
    }
    all = shuffled(all, 6u);
    T t(b.iso());
    std::vector<Point_3> pts;
    std::size_t guaranteed_at = 0;
    for (const Point_3& p : all) {
      t.insert(p);
      pts.push_back(p);
      if (t.is_1_cover_guaranteed()) {
        guaranteed_at = pts.size();
        break;
      }
    }
    ASSERT_GT(guaranteed_at, 0u) << "the edge criterion was never met";
    EXPECT_EQ(count_long_edges_exactly(t), 0u);
    EXPECT_TRUE(full_check(t, pts, b, box_oracle(pts, b)));
    for (std::size_t i = guaranteed_at; i < all.size() && i < guaranteed_at + 200; ++i) {
      t.insert(all[i]);
      pts.push_back(all[i]);
      ASSERT_TRUE(t.is_1_cover_guaranteed());
    }
    EXPECT_TRUE(full_check(t, pts, b, box_oracle(pts, b)));
    std::cout << "  " << b.name() << ": guaranteed 1 sheet after " << guaranteed_at << " of " << all.size()
              << " jittered grid points" << std::endl;
  }
}

// The simplicial-complex test (Theorem 2, unchanged) switches random sets to a checked 1
// sheet before the edge criterion; single insertions from there stay correct, whether they
// keep the 1 sheet or go back to the cuboid's covering.
TEST(Cuboid, SingleInsertionsAfterCheckedOneSheet) {
  int start_states = 0, back_to_covering = 0, insertions = 0;
  for (const Box& b : {box_2_1_1, box_4_4_5, box_1_3_7}) {
    for (std::size_t n : {64u, 128u, 256u}) {
      std::vector<Point_3> pts = random_box_points(n, b, 51000u + std::uint32_t(n));
      T t(b.iso());
      t.insert(pts.begin(), pts.end());
      if (!t.is_1_cover() || t.is_1_cover_guaranteed()) continue;
      SCOPED_TRACE(b.name() + ", n = " + std::to_string(n));
      ++start_states;
      ASSERT_TRUE(full_check(t, pts, b, box_oracle(pts, b)));
      std::set<Point_3> present(pts.begin(), pts.end());
      for (const Point_3& p : random_box_points(scaled(20, 5), b, 52000u + std::uint32_t(n))) {
        if (!present.insert(p).second) continue;
        const bool one = t.is_1_cover();
        t.insert(p);
        pts.push_back(p);
        ++insertions;
        ASSERT_TRUE(full_check(t, pts, b, box_oracle(pts, b)));
        if (one && !t.is_1_cover()) {
          ++back_to_covering;
          EXPECT_EQ(t.number_of_sheets(), t.geom_traits().covering_sheets());
        }
      }
    }
  }
  EXPECT_GT(start_states, 0) << "no random set reached a checked 1 sheet";
  std::cout << "  " << insertions << " single insertions from " << start_states << " checked 1-sheet cuboid states, "
            << back_to_covering << " went back to the covering" << std::endl;
}

// A cuboid covering and a cuboid 1-sheet triangulation survive a stream round trip unchanged.
TEST(Cuboid, StreamRoundTrip) {
  for (std::size_t n : {6u, 500u}) {
    const Box& b = n == 6 ? box_1_3_7 : box_2_1_1;
    SCOPED_TRACE(b.name() + ", n = " + std::to_string(n));
    const std::vector<Point_3> pts = random_box_points(n, b, 61000u + std::uint32_t(n));
    T t(b.iso());
    t.insert(pts.begin(), pts.end());
    std::stringstream s;
    s << t;
    T u;
    s >> u;
    EXPECT_EQ(u.domain(), b.iso());
    EXPECT_EQ(u.number_of_sheets(), t.number_of_sheets());
    EXPECT_EQ(canonical_form(u, pts), canonical_form(t, pts));
    EXPECT_TRUE(valid(u));
    EXPECT_EQ(n == 6, !u.is_1_cover());  // both a covering and a 1-sheet state are tested
  }
}

}  // namespace

} // namespace p3dt_test::cuboid_tests
