// Self-check of the test oracle (test/support/oracle.h) against CGAL's own
// periodic Delaunay triangulation, before the oracle is used to judge p3dt.

#include "support/oracle.h"

#include <CGAL/Periodic_3_Delaunay_triangulation_3.h>
#include <CGAL/Periodic_3_Delaunay_triangulation_traits_3.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <iostream>
#include <random>
#include <set>
#include <tuple>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::oracle_selfcheck_tests {

namespace {

using P3DT_traits = CGAL::Periodic_3_Delaunay_triangulation_traits_3<Kernel>;
using P3DT = CGAL::Periodic_3_Delaunay_triangulation_3<P3DT_traits>;

// n distinct points a + c*m/2^20, m integer in [0, 2^20): dyadic, so every
// copy p + c*t is exact when c is a power of two. The 20 bits are taken
// straight from mt19937 (not via a std distribution) to be portable.
std::vector<Point_3> random_dyadic_points(std::size_t n, const std::array<double, 3>& a, double c,
                                          std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::set<std::array<std::uint32_t, 3>> seen;
  std::vector<Point_3> pts;
  while (pts.size() < n) {
    std::array<std::uint32_t, 3> m;
    for (auto& mi : m) mi = static_cast<std::uint32_t>(rng() >> 12);
    if (!seen.insert(m).second) continue;
    const double s = 1.0 / 1048576.0;
    pts.emplace_back(a[0] + c * (m[0] * s), a[1] + c * (m[1] * s), a[2] + c * (m[2] * s));
  }
  return pts;
}

struct Cgal_result {
  Canonical_triangulation cells;
  bool one_cover = false;
  std::size_t stored_cells = 0;
};

Cgal_result cgal_periodic(const std::vector<Point_3>& pts, const std::array<double, 3>& a, double c) {
  P3DT t(P3DT::Iso_cuboid(a[0], a[1], a[2], a[0] + c, a[1] + c, a[2] + c));
  t.insert(pts.begin(), pts.end());
  std::map<Point_3, int> ids;
  for (std::size_t i = 0; i < pts.size(); ++i) ids[pts[i]] = static_cast<int>(i);
  const std::function<int(const Point_3&)> id_of = [&ids](const Point_3& p) {
    auto it = ids.find(p);
    if (it == ids.end()) throw std::logic_error("CGAL returned a point that was not inserted");
    return it->second;
  };
  Cgal_result r;
  r.cells = canonical_from_cgal_periodic(t, id_of);
  r.one_cover = t.is_1_cover();
  r.stored_cells = t.number_of_stored_cells();
  EXPECT_EQ(r.cells.size(), t.number_of_cells());
  return r;
}

// Short description of how two canonical triangulations differ.
std::string cell_difference(const Canonical_triangulation& x, const Canonical_triangulation& y) {
  std::vector<Canonical_cell> only_x, only_y;
  std::set_difference(x.begin(), x.end(), y.begin(), y.end(), std::back_inserter(only_x));
  std::set_difference(y.begin(), y.end(), x.begin(), x.end(), std::back_inserter(only_y));
  std::ostringstream os;
  os << only_x.size() << " cells only in oracle, " << only_y.size() << " only in CGAL";
  if (!only_x.empty()) os << "; e.g. oracle " << only_x.front();
  if (!only_y.empty()) os << "; e.g. CGAL " << only_y.front();
  return os.str();
}

// Runs the oracle with its own sanity checks (Euler characteristic, every
// point a vertex) and returns it.
Canonical_triangulation checked_oracle(const std::vector<Point_3>& pts, const std::array<double, 3>& a, double c,
                                       Oracle_report& rep) {
  Canonical_triangulation cells = oracle_delaunay(pts, a, c, &rep);
  EXPECT_EQ(euler_characteristic(cells), 0);
  EXPECT_EQ(canonical_faces<1>(cells).size(), pts.size());
  for (const Canonical_cell& cell : cells) EXPECT_EQ(canonicalize(cell), cell);
  return cells;
}

void compare_random_sets(const std::array<double, 3>& a, double c, std::uint32_t seed0) {
  for (std::size_t n : {1, 2, 5, 20, 100, 1000}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const auto pts = random_dyadic_points(n, a, c, seed0 + static_cast<std::uint32_t>(n));
    Oracle_report rep;
    const Canonical_triangulation oracle = checked_oracle(pts, a, c, rep);
    const Cgal_result cgal = cgal_periodic(pts, a, c);
    std::cout << "  n=" << n << ": " << oracle.size() << " torus cells (oracle L=" << rep.L << ", "
              << rep.copies << " copies, " << rep.dt_cells << " DT cells); CGAL "
              << (cgal.one_cover ? "1-sheeted" : "27-sheeted") << ", " << cgal.stored_cells << " stored cells, "
              << cgal.cells.size() << " torus cells" << std::endl;
    if (!rep.retry_reason.empty()) std::cout << "    (L=1 failed: " << rep.retry_reason << ")" << std::endl;
    EXPECT_TRUE(oracle == cgal.cells) << cell_difference(oracle, cgal.cells);
  }
}

TEST(OracleSelfCheck, RandomUnitCube) { compare_random_sets({0.0, 0.0, 0.0}, 1.0, 1000); }

TEST(OracleSelfCheck, RandomShiftedCube) { compare_random_sets({-32.0, -32.0, -32.0}, 64.0, 2000); }

TEST(OracleSelfCheck, RandomPerAxisOrigin) { compare_random_sets({-32.0, 0.0, 96.0}, 64.0, 3000); }

// 4x4x4 grid, spacing c/4: every cube of 8 grid points is cospherical, so the
// result is decided entirely by the symbolic perturbation.
TEST(OracleSelfCheck, CubicGridDegenerate) {
  for (const auto& domain : {std::make_pair(std::array<double, 3>{0.0, 0.0, 0.0}, 1.0),
                             std::make_pair(std::array<double, 3>{-32.0, -32.0, -32.0}, 64.0)}) {
    const auto& a = domain.first;
    const double c = domain.second;
    std::vector<Point_3> pts;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        for (int k = 0; k < 4; ++k) pts.emplace_back(a[0] + c * i / 4, a[1] + c * j / 4, a[2] + c * k / 4);
    Oracle_report rep;
    const Canonical_triangulation oracle = checked_oracle(pts, a, c, rep);
    // 64 unit cubes, each split into tetrahedra by the perturbation: at least 5 per cube.
    EXPECT_GE(oracle.size(), 5u * 64u);
    const Cgal_result cgal = cgal_periodic(pts, a, c);
    std::cout << "  grid 4^3, a=" << a[0] << ", c=" << c << ": oracle " << oracle.size() << " torus cells (L="
              << rep.L << "); CGAL " << (cgal.one_cover ? "1-sheeted" : "27-sheeted") << ", " << cgal.cells.size()
              << " torus cells; CGAL " << (oracle == cgal.cells ? "AGREES" : "DIFFERS") << " with the oracle";
    if (oracle != cgal.cells) std::cout << " (" << cell_difference(oracle, cgal.cells) << ")";
    std::cout << std::endl;
  }
}

TEST(OracleSelfCheck, CanonicalizeIsTranslationAndOrderInvariant) {
  std::mt19937 rng(42);
  auto small = [&rng] { return static_cast<int>(rng() % 7) - 3; };
  for (int iter = 0; iter < 2000; ++iter) {
    std::array<Periodic_vertex, 4> cell;
    // ids from a tiny range so that repeated ids (also the minimum) are common
    for (auto& v : cell) v = Periodic_vertex{static_cast<int>(rng() % 3), Int3{small(), small(), small()}};
    const Canonical_cell canon = canonicalize(cell);
    EXPECT_TRUE(std::is_sorted(canon.begin(), canon.end()));
    EXPECT_EQ(canonicalize(canon), canon);
    const Int3 t{small(), small(), small()};
    std::array<Periodic_vertex, 4> moved = cell;
    for (auto& v : moved) v.k = v.k + t;
    std::shuffle(moved.begin(), moved.end(), rng);
    EXPECT_EQ(canonicalize(moved), canon);
  }
  // Same id twice: both translates have a vertex 0@(0,0,0); the smaller one wins.
  const Canonical_cell c = canonicalize({Periodic_vertex{0, {0, 0, 0}}, Periodic_vertex{0, {1, 0, 0}},
                                         Periodic_vertex{1, {0, 0, 0}}, Periodic_vertex{2, {0, 0, 0}}});
  const Canonical_cell expected{Periodic_vertex{0, {-1, 0, 0}}, Periodic_vertex{0, {0, 0, 0}},
                                Periodic_vertex{1, {-1, 0, 0}}, Periodic_vertex{2, {-1, 0, 0}}};
  EXPECT_EQ(c, expected);
}

TEST(OracleSelfCheck, SortedUniqueRejectsDuplicates) {
  const Canonical_cell x{Periodic_vertex{0, {0, 0, 0}}, Periodic_vertex{1, {0, 0, 0}}, Periodic_vertex{2, {0, 0, 0}},
                         Periodic_vertex{3, {0, 0, 0}}};
  Canonical_cell y = x;
  y[3].k = {0, 0, 1};
  EXPECT_EQ(sorted_unique({y, x}), (Canonical_triangulation{x, y}));
  EXPECT_THROW(sorted_unique({x, y, x}), std::logic_error);
}

TEST(OracleSelfCheck, RejectsBadInput) {
  // 0.1 + 1 is rounded in double: not a valid oracle input.
  EXPECT_THROW(oracle_delaunay({Point_3(0.1, 0.5, 0.5)}, {0.0, 0.0, 0.0}, 1.0), std::invalid_argument);
  // Outside the half-open domain.
  EXPECT_THROW(oracle_delaunay({Point_3(1.0, 0.5, 0.5)}, {0.0, 0.0, 0.0}, 1.0), std::invalid_argument);
  // Duplicates.
  EXPECT_THROW(oracle_delaunay({Point_3(0.5, 0.5, 0.5), Point_3(0.5, 0.5, 0.5)}, {0.0, 0.0, 0.0}, 1.0),
               std::invalid_argument);
  EXPECT_TRUE(oracle_delaunay({}, {0.0, 0.0, 0.0}, 1.0).empty());
}

}  // namespace

} // namespace p3dt_test::oracle_selfcheck_tests
