// Adversarial inputs, each a named test with its expected behaviour stated next to it:
// degenerate sets (one plane, one line, one sphere, exact lattices), very few points, masses of
// duplicates, points on the faces / edges / corners and just below the upper bound, tiny and
// huge domains, extreme clustering, invalid points inside a range; then translation
// invariance, insertion-order determinism, concurrent const queries, and a stream that holds
// two copies of a triangulation.
//
// Every set is checked with is_valid(), against the oracle (test/support/oracle.h) wherever
// its copies p + t*c (|t| <= 2) are exact in double, and otherwise against exact checks of our
// own and CGAL's periodic triangulation. Each test prints one line per set: points, cells,
// sheets and how they were reached, and whether the oracle was compared. Fast: the whole file
// runs in a few seconds in Release.

#include "support/p3dt_helpers.h"

#include <CGAL/Periodic_3_Delaunay_triangulation_3.h>
#include <CGAL/Periodic_3_Delaunay_triangulation_traits_3.h>
#include <CGAL/FPU.h>
#include <CGAL/Interval_nt.h>
#include <CGAL/predicates/kernel_ftC3.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::adversarial_tests {

namespace p3dt_adversarial_test {
namespace {

using Cgal_traits = CGAL::Periodic_3_Delaunay_triangulation_traits_3<Kernel>;
using Cgal_triangulation = CGAL::Periodic_3_Delaunay_triangulation_3<Cgal_traits>;

std::string text_of(const T& t) {
  std::ostringstream os;
  os << t;
  return os.str();
}

// The distinct points of the torus in `input` (a+c written as a), in order of first occurrence.
std::vector<Point_3> distinct_wrapped(const std::vector<Point_3>& input, const Domain& d) {
  std::vector<Point_3> out;
  std::set<Point_3> seen;
  for (const Point_3& p : input) {
    const Point_3 q = wrap_upper_faces(p, d);
    if (seen.insert(q).second) out.push_back(q);
  }
  return out;
}

// What check_set() found.
struct Outcome {
  Canonical_triangulation form;
  std::size_t vertices = 0;
  std::size_t sheets = 27;
  std::string how;            // "covering", "SC test" or "edge criterion" (range insertion)
  bool oracle_compared = false;
};

enum class Reference { oracle, oracle_or_cgal, none };

// The number of lifted points p + k*c (|k_i| <= 2) strictly inside the circumsphere of a
// canonical cell, decided exactly (interval filter, then rationals).
std::size_t points_inside(const Canonical_cell& cell, const std::vector<Point_3>& pts, const Domain& d) {
  using I = CGAL::Interval_nt<false>;
  auto lifted = [&](int id, const Int3& k, auto zero) {
    using NT = decltype(zero);
    const NT c(d.c);
    return std::array<NT, 3>{NT(pts[std::size_t(id)].x()) + c * k[0], NT(pts[std::size_t(id)].y()) + c * k[1],
                             NT(pts[std::size_t(id)].z()) + c * k[2]};
  };
  auto side = [&](int id, const Int3& k, auto zero) {
    std::array<std::array<decltype(zero), 3>, 5> q;
    for (int i = 0; i < 4; ++i) q[std::size_t(i)] = lifted(cell[std::size_t(i)].id, cell[std::size_t(i)].k, zero);
    q[4] = lifted(id, k, zero);
    return CGAL::side_of_bounded_sphereC3(q[0][0], q[0][1], q[0][2], q[1][0], q[1][1], q[1][2], q[2][0], q[2][1],
                                          q[2][2], q[3][0], q[3][1], q[3][2], q[4][0], q[4][1], q[4][2]);
  };
  std::size_t inside = 0;
  for (int id = 0; id < int(pts.size()); ++id)
    for (int kx = -2; kx <= 2; ++kx)
      for (int ky = -2; ky <= 2; ++ky)
        for (int kz = -2; kz <= 2; ++kz) {
          const Int3 k = {kx, ky, kz};
          if (std::any_of(cell.begin(), cell.end(), [&](const Periodic_vertex& v) { return v.id == id && v.k == k; }))
            continue;
          CGAL::Bounded_side s;
          {
            CGAL::Protect_FPU_rounding<true> guard;
            const CGAL::Uncertain<CGAL::Bounded_side> u = side(id, k, I(0));
            if (CGAL::is_certain(u)) {
              inside += CGAL::get_certain(u) == CGAL::ON_BOUNDED_SIDE;
              continue;
            }
          }
          s = side(id, k, Exact(0));
          inside += s == CGAL::ON_BOUNDED_SIDE;
        }
  return inside;
}

// Range insertion of `input`, then one-by-one insertion of a shuffled copy (is_valid() after
// every insertion when `validate_each`): both valid, with the distinct points as vertices, the
// same canonical form, and, where the oracle applies, the oracle's triangulation. Without
// exact copies, an exact local-Delaunay check, the exact volume and (for `oracle_or_cgal`)
// CGAL's periodic triangulation stand in for the oracle.
Outcome check_set(const std::string& name, const Domain& d, const std::vector<Point_3>& input,
                  Reference reference = Reference::oracle, bool validate_each = false) {
  SCOPED_TRACE(name + " in " + d.name());
  Outcome out;
  const std::vector<Point_3> pts = distinct_wrapped(input, d);
  const Point_ids<> ids(pts);

  T t(d.iso());
  EXPECT_EQ(t.insert(input.begin(), input.end()), std::ptrdiff_t(pts.size()));
  EXPECT_TRUE(valid(t));
  EXPECT_EQ(t.number_of_vertices(), pts.size());
  out.form = canonical_form(t, ids);
  out.vertices = t.number_of_vertices();
  out.sheets = copies_of(t);
  out.how = how_reached(t);
  EXPECT_TRUE(consistent_counts(t));
  for (auto v = t.unique_vertices_begin(); v != t.unique_vertices_end(); ++v)
    for (int a = 0; a < 3; ++a) EXPECT_LT(v->point()[a], d.a + d.c) << "a vertex kept a coordinate a+c";

  T one(d.iso());
  const std::vector<Point_3> order = shuffled(input, 4242u);
  if (validate_each) {
    EXPECT_TRUE(insert_one_by_one(one, order));
  } else {
    for (const Point_3& p : order) one.insert(p);
    EXPECT_TRUE(valid(one));
  }
  EXPECT_EQ(canonical_form(one, ids), out.form) << "one-by-one insertion gives another triangulation";

  std::string oracle_note = "not applicable";
  bool exact_copies = true;
  Canonical_triangulation oracle;
  try {
    oracle = oracle_of(pts, d);
  } catch (const std::invalid_argument&) {
    exact_copies = false;
  }
  if (exact_copies) {
    EXPECT_TRUE(same_as_oracle(out.form, oracle));
    EXPECT_TRUE(counts_match_oracle(t, oracle));
    // A range insertion ends in 1 sheet exactly when the torus cells form a simplicial complex.
    EXPECT_EQ(t.is_1_cover(), projection_is_simplicial_complex(oracle));
    out.oracle_compared = true;
    oracle_note = out.form == oracle ? "equal" : "DIFFERENT";
  } else {
    EXPECT_NE(reference, Reference::oracle) << "the set was meant to have exact copies";
    EXPECT_TRUE(locally_delaunay(t));
    const Exact c(d.c);
    EXPECT_EQ(exact_stored_volume(t), c * c * c * Exact(int(copies_of(t))));
    if (reference == Reference::oracle_or_cgal) {
      // CGAL's periodic triangulation. Where it differs, an exact brute-force test decides:
      // p3dt's cells must have empty circumspheres (and CGAL's differing ones must not).
      Cgal_triangulation cgal(Cgal_triangulation::Iso_cuboid(d.a, d.a, d.a, d.a + d.c, d.a + d.c, d.a + d.c));
      cgal.insert(pts.begin(), pts.end());
      const std::function<int(const Point_3&)> id_of = [&ids](const Point_3& p) { return ids(p); };
      const Canonical_triangulation theirs = canonical_from_cgal_periodic(cgal, id_of);
      if (theirs == out.form) {
        oracle_note = "not applicable (copies not exact); CGAL equal";
      } else {
        std::vector<Canonical_cell> only_p3dt, only_cgal;
        std::set_difference(out.form.begin(), out.form.end(), theirs.begin(), theirs.end(), std::back_inserter(only_p3dt));
        std::set_difference(theirs.begin(), theirs.end(), out.form.begin(), out.form.end(), std::back_inserter(only_cgal));
        std::size_t cgal_bad = 0;
        for (const Canonical_cell& cell : only_p3dt) EXPECT_EQ(points_inside(cell, pts, d), 0u) << "p3dt cell " << cell;
        for (const Canonical_cell& cell : only_cgal) cgal_bad += points_inside(cell, pts, d) != 0;
        oracle_note = "not applicable (copies not exact); CGAL 5.5 differs (" + difference(theirs, out.form, "CGAL") +
                      "), " + std::to_string(cgal_bad) + " of its " + std::to_string(only_cgal.size()) +
                      " differing cells have a point strictly inside their circumsphere, p3dt's none";
      }
    } else {
      oracle_note = "not applicable (copies not exact); exact local checks only";
    }
  }
  std::cout << "  [adversarial] " << name << " in " << d.name() << ": " << pts.size() << " points ("
            << input.size() << " given), " << t.number_of_cells() << " cells, " << out.sheets << " sheet(s) ("
            << out.how << "), one by one: " << copies_of(one) << " sheet(s), oracle " << oracle_note << std::endl;
  return out;
}

// ---- Degenerate sets --------------------------------------------------------------------------

// All points on one plane z = const. Expected: valid, the oracle's cells, and the covering is
// never left: every tetrahedron joins two consecutive copies of the plane, and the tetrahedron
// on a Delaunay triangle of the plane has as its apex a copy of one of that triangle's own
// vertices (they are the points nearest the circumcentre), so the projection uses a point
// twice and is no simplicial complex.
TEST(Adversarial, PointsOnOnePlane) {
  std::vector<Point_3> grid;  // an 8x8 grid in the domain's lower face: degenerate
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) grid.emplace_back(i / 8.0, j / 8.0, 0.0);
  const Outcome g = check_set("8x8 grid in the plane z = a", unit_cube, grid);
  EXPECT_EQ(g.sheets, 27u);

  std::vector<Point_3> scattered;
  for (const Point_3& p : random_dyadic_points(40, big_cube, 501u)) scattered.emplace_back(p.x(), p.y(), 12.375);
  const Outcome s = check_set("40 random points in the plane z = 12.375", big_cube, scattered);
  EXPECT_EQ(s.sheets, 27u);
}

// All points on one line. Expected: valid, the oracle's cells, 27 sheets (as for a plane).
TEST(Adversarial, PointsOnOneLine) {
  std::vector<Point_3> line;
  for (const Point_3& p : random_dyadic_points(30, unit_cube, 502u)) line.emplace_back(p.x(), 0.25, 0.75);
  EXPECT_EQ(check_set("30 random points on the line y = 1/4, z = 3/4", unit_cube, line).sheets, 27u);

  std::vector<Point_3> diagonal;  // an equally spaced main diagonal: every point on the line
  for (int i = 0; i < 16; ++i) diagonal.emplace_back(i / 16.0, i / 16.0, i / 16.0);
  EXPECT_EQ(check_set("16 points on the main diagonal", unit_cube, diagonal).sheets, 27u);
}

// Points exactly on one sphere: all permutations and sign changes of (3,4,12), (0,5,12) and
// (13,0,0), |v| = 13, scaled by a power of two: 78 cospherical points, decided by the symbolic
// perturbation. Expected: valid and the oracle's cells; a small sphere (radius 13/1024) is a
// tight cluster, and a large one (radius 13/32 of the edge) spans the domain. The sheets are
// reported, not prescribed.
TEST(Adversarial, PointsOnOneSphere) {
  const std::vector<std::array<int, 3>> v = {{3, 4, 12}, {0, 5, 12}, {13, 0, 0}};
  const std::vector<Point_3> small = cospherical_points(Point_3(0.5, 0.5, 0.5), 1.0 / 1024, v);
  ASSERT_EQ(small.size(), 78u);
  check_set("78 points on a sphere of radius 13/1024", unit_cube, small);
  const std::vector<Point_3> large = cospherical_points(Point_3(0.0, 0.0, 0.0), 100.0 / 32, v);
  check_set("78 points on a sphere of radius 13/32 c", big_cube, large);
  std::vector<Point_3> with_centre = cospherical_points(Point_3(0.5, 0.5, 0.5), 1.0 / 32, v);
  with_centre.emplace_back(0.5, 0.5, 0.5);
  check_set("78 points on a sphere of radius 13/32 and its centre", unit_cube, with_centre);
}

// A hexagonal close packing in a cube. Ideal HCP needs sqrt(3) and sqrt(8/3), so it is not
// dyadic and does not close periodically in a cube; this is an approximation: 7 x 4 x 4
// orthorhombic HCP cells (4 atoms each; the ideal box is 7 x 6.93 x 6.53 lattice constants),
// each axis scaled to the unit cube (y by 1.01, z by 1.07) and every coordinate rounded to
// the dyadic grid 2^-20, so the copies are exact and the pattern closes. 448 points, nearly
// but not exactly degenerate (the rounding breaks the ties of the ideal packing).
std::vector<Point_3> hcp_approximation() {
  const int nx = 7, ny = 4, nz = 4;
  const double s3 = std::sqrt(3.0), ch = std::sqrt(8.0 / 3.0);
  const std::array<std::array<double, 3>, 4> basis = {
      {{0.0, 0.0, 0.0}, {0.5, s3 / 2, 0.0}, {0.5, s3 / 6, ch / 2}, {0.0, s3 / 6 + s3 / 2, ch / 2}}};
  const double box[3] = {double(nx), ny * s3, nz * ch};
  auto dyadic = [](double x) {
    const double r = std::round(x * 1048576.0) / 1048576.0;
    return r >= 1.0 ? r - 1.0 : r;
  };
  std::vector<Point_3> pts;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k)
        for (const auto& b : basis)
          pts.emplace_back(dyadic((i + b[0]) / box[0]), dyadic((j * s3 + b[1]) / box[1]),
                           dyadic((k * ch + b[2]) / box[2]));
  return pts;
}

// Exact lattices. Expected: valid, the oracle's cells, 1 sheet (these are well spread), the
// same triangulation one by one. SC, BCC and FCC are exactly degenerate (cubes of 8
// cospherical points); HCP is the dyadic approximation above.
TEST(Adversarial, ExactLattices) {
  const Outcome sc = check_set("SC 4^3", unit_cube, cubic_grid(4, unit_cube));
  const Outcome bcc = check_set("BCC 4^3 (128 points)", unit_cube, bcc_lattice(4, unit_cube));
  const Domain quarter{0.0, 0.75};
  const Outcome fcc = check_set("FCC 3^3 (108 points, spacing 1/4)", quarter, fcc_lattice(3, quarter));
  const std::vector<Point_3> hcp = hcp_approximation();
  ASSERT_EQ(distinct_wrapped(hcp, unit_cube).size(), hcp.size());
  const Outcome h = check_set("HCP 7x4x4 cells (448 points, dyadic approximation)", unit_cube, hcp);
  for (const Outcome* o : {&sc, &bcc, &fcc, &h}) EXPECT_EQ(o->sheets, 1u);
}

// ---- Few points, many duplicates --------------------------------------------------------------

// 1 to 5 points, random and symmetric. Expected: valid, the oracle's cells, always 27 sheets
// (a triangulation of the 3-torus needs at least 15 vertices), and neither the Theorem 2 test
// nor convert_to_1_sheeted_covering() claims otherwise.
TEST(Adversarial, OneToFivePoints) {
  for (std::size_t n = 1; n <= 5; ++n) {
    for (const Domain& d : {unit_cube, big_cube}) {
      const std::vector<Point_3> pts = random_dyadic_points(n, d, 600u + std::uint32_t(n));
      const Outcome o = check_set(std::to_string(n) + " random point(s)", d, pts, Reference::oracle, true);
      EXPECT_EQ(o.sheets, 27u);
      T t(d.iso());
      t.insert(pts.begin(), pts.end());
      EXPECT_FALSE(t.is_triangulation_in_1_sheet());
      EXPECT_FALSE(t.convert_to_1_sheeted_covering());
      EXPECT_TRUE(valid(t));
    }
    std::vector<Point_3> diagonal;  // n points equally spaced on the diagonal: symmetric
    for (std::size_t i = 0; i < n; ++i) {
      const double x = double(i) / ((n & (n - 1)) == 0 ? double(n) : 8.0);  // exact spacing
      diagonal.emplace_back(x, x, x);
    }
    EXPECT_EQ(check_set(std::to_string(n) + " point(s) on the diagonal", unit_cube, diagonal, Reference::oracle,
                        true)
                  .sheets,
              27u);
  }
  // The lone point at a corner of the domain, given as every one of the 8 corners (a+c wraps).
  std::vector<Point_3> corners;
  for (int m = 0; m < 8; ++m) corners.emplace_back(m & 1 ? 1.0 : 0.0, m & 2 ? 1.0 : 0.0, m & 4 ? 1.0 : 0.0);
  const Outcome one = check_set("one point given as the 8 corners", unit_cube, corners);
  EXPECT_EQ(one.vertices, 1u);
  EXPECT_EQ(one.form.size(), 6u) << "one point: the cube cut into 6 tetrahedra";
}

// Thousands of copies of a few points (also written on the upper faces). Expected: the
// vertex count stays the number of distinct points, insert() returns the existing vertex for
// every copy, range insert() counts only new vertices; valid and the oracle's cells.
TEST(Adversarial, ThousandsOfDuplicates) {
  const std::vector<Point_3> few = {{0.0, 0.0, 0.0}, {0.5, 0.25, 0.125}, {0.75, 0.5, 0.0625}, {0.375, 0.875, 0.5}};
  std::vector<Point_3> many;
  for (int r = 0; r < 1000; ++r)
    for (const Point_3& p : few) many.push_back(p);
  for (int r = 0; r < 250; ++r) many.emplace_back(1.0, 0.0, 1.0);  // the first point on an upper edge
  const Outcome o = check_set("4 points x 1000 copies + 250 on the upper faces", unit_cube, many);
  EXPECT_EQ(o.vertices, 4u);
  EXPECT_EQ(o.sheets, 27u);

  T t(unit_cube.iso());
  std::vector<T::Vertex_handle> first;
  for (const Point_3& p : few) first.push_back(t.insert(p));
  for (const Point_3& p : shuffled(many, 9u)) {
    const T::Vertex_handle v = t.insert(p);
    const auto it = std::find_if(few.begin(), few.end(), [&](const Point_3& q) { return q == wrap_upper_faces(p, unit_cube); });
    ASSERT_NE(it, few.end());
    ASSERT_EQ(v, first[std::size_t(it - few.begin())]) << "a duplicate did not return the existing vertex";
  }
  EXPECT_EQ(t.number_of_vertices(), 4u);
  EXPECT_EQ(t.insert(many.begin(), many.end()), 0);
  EXPECT_TRUE(valid(t));

  // A 1-sheeted case: the 4^3 grid, each point 50 times.
  std::vector<Point_3> grid50;
  const std::vector<Point_3> grid = cubic_grid(4, unit_cube);
  for (int r = 0; r < 50; ++r) grid50.insert(grid50.end(), grid.begin(), grid.end());
  const Outcome g = check_set("SC 4^3 x 50 copies", unit_cube, grid50);
  EXPECT_EQ(g.vertices, 64u);
  EXPECT_EQ(g.sheets, 1u);
}

// ---- The boundary of the domain ---------------------------------------------------------------

// Points on the faces, edges and corners, with coordinates a, a+c/2 and a+c (= a). Expected:
// the vertices are the distinct torus points (no vertex keeps a coordinate a+c), valid, the
// oracle's cells, and the same cells whatever the upper/lower spelling.
TEST(Adversarial, FacesEdgesAndCorners) {
  const Domain& d = big_cube;
  const double v3[3] = {d.a, d.a + d.c / 2, d.a + d.c};
  std::vector<Point_3> lattice;  // 27 spellings of 8 torus points
  for (double x : v3)
    for (double y : v3)
      for (double z : v3) lattice.emplace_back(x, y, z);
  const Outcome o = check_set("{a, a+c/2, a+c}^3", d, lattice);
  EXPECT_EQ(o.vertices, 8u);

  std::vector<Point_3> faces;  // random points moved onto the faces, edges and corners
  std::uint32_t s = 1;
  for (const Point_3& p : random_dyadic_points(120, d, 503u)) {
    s = s * 1103515245u + 12345u;
    const unsigned m = (s >> 16) % 27;  // per axis: keep, a, or a+c
    auto put = [&](double x, unsigned k) { return k == 0 ? x : k == 1 ? d.a : d.a + d.c; };
    faces.emplace_back(put(p.x(), m % 3), put(p.y(), (m / 3) % 3), put(p.z(), m / 9));
  }
  check_set("120 points on faces, edges and corners (a and a+c)", d, faces);
}

// Coordinates just below the upper bound, so that pairs of points are one ulp (or 2^-20 c)
// apart across a face. Expected: valid; with hi - 2^-20 c the copies are exact and the oracle
// applies; with nextafter(a+c, -inf) they are not (p + c is not a double), and the exact
// local-Delaunay check, the exact volume and CGAL's periodic triangulation stand in for it.
// The sets are kept free of exact degeneracies (one pair across each face, random elsewhere),
// so that CGAL's triangulation is the same however it breaks ties.
TEST(Adversarial, JustBelowTheUpperBound) {
  for (const Domain& d : {unit_cube, big_cube, Domain{-3.0, 3.0}}) {
    const double hi = d.a + d.c;
    for (const bool ulp : {false, true}) {
      const double below = ulp ? std::nextafter(hi, -std::numeric_limits<double>::infinity()) : hi - d.c / 1048576;
      std::vector<Point_3> pts = random_dyadic_points(60, d, 504u);
      // One pair across each face: (below, y, z) next to (a, y, z), and so on.
      pts.emplace_back(below, pts[0].y(), pts[0].z());
      pts.emplace_back(d.a, pts[0].y(), pts[0].z());
      pts.emplace_back(pts[1].x(), below, pts[1].z());
      pts.emplace_back(pts[1].x(), d.a, pts[1].z());
      pts.emplace_back(pts[2].x(), pts[2].y(), below);
      pts.emplace_back(pts[2].x(), pts[2].y(), d.a);
      // Points with one, two or three coordinates just below the bound.
      for (int i = 3; i < 20; ++i) {
        const Point_3& p = pts[std::size_t(i)];
        pts[std::size_t(i)] = Point_3(i & 1 ? below : p.x(), i & 2 ? below : p.y(), i & 4 ? below : p.z());
      }
      pts.emplace_back(below, below, below);
      // With one-ulp gaps the copies are not exact in double, so there is no oracle; CGAL 5.5.1's
      // periodic triangulation is no reference either: in [-50,50)^3 and [-3,0)^3 it returns
      // cells with a point strictly inside their circumsphere (checked with exact rationals on
      // the exact translates; its debug build asserts in its perturbed in-sphere test). The
      // exact local-Delaunay check on every facet and the exact volume stand in.
      check_set(std::string("60 points, some at ") + (ulp ? "nextafter(a+c, -inf)" : "a+c - 2^-20 c"), d, pts,
                ulp ? Reference::none : Reference::oracle);
    }
  }
}

// ---- Scale ------------------------------------------------------------------------------------

// The same 200 points (dyadic, 2^-20 c) in tiny and huge domains, with negative origins and
// edges 3 and 100 that are not powers of two. Expected: valid, the oracle's cells, and the
// very same triangulation (same cells by point index) in every domain: scaling by c and
// translating by a keep every predicate and the perturbation order.
TEST(Adversarial, TinyAndHugeDomains) {
  const std::vector<Point_3> unit = random_dyadic_points(200, unit_cube, 505u);
  const Outcome ref = check_set("200 points", unit_cube, unit);
  const std::vector<Domain> domains = {Domain{0.0, 0x1p-30},       Domain{-0x1p-31, 0x1p-30}, Domain{0.0, 0x1p40},
                                       Domain{-0x1p39, 0x1p40},   Domain{-1e12, 0x1p40},     Domain{-7.0, 3.0},
                                       Domain{-1000.0, 100.0},    Domain{1e12, 0x1p20}};
  for (const Domain& d : domains) {
    std::vector<Point_3> pts;
    for (const Point_3& p : unit) pts.emplace_back(d.a + d.c * p.x(), d.a + d.c * p.y(), d.a + d.c * p.z());
    const Outcome o = check_set("200 points", d, pts);
    EXPECT_EQ(o.form, ref.form) << "the triangulation changed with the scale or origin of " << d.name();
    EXPECT_EQ(o.sheets, ref.sheets);
  }
  // Few points in a tiny domain (the covering) and the 1e-9 edge, whose copies are not exact.
  check_set("3 points", Domain{-0x1p-31, 0x1p-30}, random_dyadic_points(3, Domain{-0x1p-31, 0x1p-30}, 506u));
  const Domain nano{0.0, 1e-9};
  std::vector<Point_3> np;
  for (const Point_3& p : unit) np.emplace_back(nano.c * p.x(), nano.c * p.y(), nano.c * p.z());
  check_set("200 points, edge 1e-9", nano, np, Reference::oracle_or_cgal);
}

// 2000 points in a ball of radius 2^-20 (about 1e-6) plus 5 points far away. Expected: valid
// and the oracle's cells. Few "effective" points are seen at the scale of the domain, so the
// triangulation probably stays in the covering, or reaches 1 sheet only by the
// simplicial-complex test; the result is reported.
TEST(Adversarial, ExtremeClustering) {
  const Point_3 centre(0.5, 0.5, 0.5);
  const double r = 0x1p-20;
  std::vector<Point_3> pts;
  for (const Point_3& p : dyadic_cluster(4200, centre, r, 507u)) {
    const double dx = p.x() - centre.x(), dy = p.y() - centre.y(), dz = p.z() - centre.z();
    if (dx * dx + dy * dy + dz * dz <= r * r && pts.size() < 2000) pts.push_back(p);
  }
  ASSERT_EQ(pts.size(), 2000u);
  for (const Point_3& p : {Point_3(0.125, 0.125, 0.125), Point_3(0.875, 0.25, 0.625), Point_3(0.25, 0.75, 0.0),
                           Point_3(0.0, 0.5, 0.9375), Point_3(0.625, 0.0, 0.375)})
    pts.push_back(p);
  const Outcome o = check_set("2000 points in a ball of radius 2^-20 + 5 far away", unit_cube, pts);
  std::cout << "  [adversarial] extreme clustering ends in " << o.sheets << " sheet(s), reached by: " << o.how
            << std::endl;
}

// ---- Invalid input ----------------------------------------------------------------------------

// A NaN, an infinity or a value outside the domain in the middle of a range. Expected:
// std::invalid_argument naming the bad point's position ("point #10"), nothing inserted (the
// written text is unchanged), for an empty and for a filled triangulation; the constructor
// from a range throws too; insert(p), locate(p) and nearest_vertex(p) of the bad point throw.
TEST(Adversarial, InvalidPointsInTheMiddleOfARange) {
  const Domain& d = big_cube;
  const double hi = d.a + d.c, inf = std::numeric_limits<double>::infinity();
  const std::vector<double> bad = {std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::quiet_NaN(),
                                   inf, -inf, std::nextafter(d.a, -inf), std::nextafter(hi, inf), hi + d.c,
                                   d.a - d.c, 1e308, -1e308};
  const std::vector<Point_3> good = random_dyadic_points(20, d, 508u);
  T filled(d.iso());
  const std::vector<Point_3> fill = random_dyadic_points(100, d, 509u);
  filled.insert(fill.begin(), fill.end());
  for (double x : bad) {
    for (int axis = 0; axis < 3; ++axis) {
      std::vector<Point_3> range = good;
      std::array<double, 3> c = {range[10].x(), range[10].y(), range[10].z()};
      c[std::size_t(axis)] = x;
      const Point_3 p(c[0], c[1], c[2]);
      range.insert(range.begin() + 10, p);
      SCOPED_TRACE("bad coordinate " + std::to_string(x) + " on axis " + std::to_string(axis));
      for (T* target : {static_cast<T*>(nullptr), &filled}) {
        T empty(d.iso());
        T& t = target ? *target : empty;
        const std::string before = text_of(t);
        try {
          t.insert(range.begin(), range.end());
          ADD_FAILURE() << "a range with a bad point was accepted";
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("point #10 "), std::string::npos) << e.what();
        }
        EXPECT_EQ(text_of(t), before) << "a refused range changed the triangulation";
        EXPECT_THROW(t.insert(p), std::invalid_argument);
        EXPECT_EQ(text_of(t), before);
        if (t.number_of_vertices() != 0) {
          EXPECT_THROW(t.locate(p), std::invalid_argument);
          EXPECT_THROW(t.nearest_vertex(p), std::invalid_argument);
        }
      }
      EXPECT_THROW({ T u(range.begin(), range.end(), d.iso()); }, std::invalid_argument);
    }
  }
  EXPECT_TRUE(valid(filled));
  EXPECT_EQ(filled.number_of_vertices(), 100u);
}

// ---- Invariance -------------------------------------------------------------------------------

// The points translated by a dyadic vector s modulo the domain: p' = p + s - w c with w in
// {0,1}^3, all exact. The triangulation of the torus must be the same up to the offsets: a
// cell with vertices (i, k_i) becomes (i, k_i + w_i). Checked on a random set and on
// degenerate lattices (the perturbation's order is the lexicographic order of the lifted points
// in R^3, which translations keep), in two domains.
TEST(Adversarial, TranslationInvariance) {
  struct Case {
    std::string name;
    Domain d;
    std::vector<Point_3> pts;
  };
  const std::vector<Case> cases = {{"300 random points", unit_cube, random_dyadic_points(300, unit_cube, 510u)},
                                   {"300 random points", big_cube, random_dyadic_points(300, big_cube, 511u)},
                                   {"SC 4^3", unit_cube, cubic_grid(4, unit_cube)},
                                   {"BCC 4^3", big_cube, bcc_lattice(4, big_cube)},
                                   {"4 random points (covering)", unit_cube, random_dyadic_points(4, unit_cube, 512u)}};
  for (const Case& k : cases) {
    const Point_ids<> ids(k.pts);
    T t(k.d.iso());
    t.insert(k.pts.begin(), k.pts.end());
    const Canonical_triangulation form = canonical_form(t, ids);
    for (const std::array<double, 3>& unit_shift :
         {std::array<double, 3>{0.5, 0.25, 0.125}, {0.3125, 0.9375, 0.015625}, {0x1p-20, 0.0, 0.0}, {0.0, 0.0, 0.5}}) {
      SCOPED_TRACE(k.name + " in " + k.d.name() + ", shifted by (" + std::to_string(unit_shift[0]) + ", " +
                   std::to_string(unit_shift[1]) + ", " + std::to_string(unit_shift[2]) + ") c");
      std::vector<Point_3> moved;
      std::vector<Int3> w;
      for (const Point_3& p : k.pts) {
        std::array<double, 3> x;
        Int3 wi = {0, 0, 0};
        for (int a = 0; a < 3; ++a) {
          x[std::size_t(a)] = p[a] + unit_shift[std::size_t(a)] * k.d.c;
          if (x[std::size_t(a)] >= k.d.a + k.d.c) {
            x[std::size_t(a)] -= k.d.c;
            wi[std::size_t(a)] = 1;
          }
        }
        moved.emplace_back(x[0], x[1], x[2]);
        w.push_back(wi);
      }
      T u(k.d.iso());
      u.insert(moved.begin(), moved.end());
      ASSERT_TRUE(valid(u));
      std::vector<Canonical_cell> mapped;
      for (Canonical_cell cell : form) {
        for (Periodic_vertex& v : cell) v.k = v.k + w[std::size_t(v.id)];
        mapped.push_back(canonicalize(cell));
      }
      EXPECT_EQ(canonical_form(u, Point_ids<>(moved)), sorted_unique(mapped)) << "translation changed the triangulation";
      EXPECT_EQ(copies_of(u), copies_of(t));
    }
  }
}

// Shuffled insertion orders, one by one and as ranges, give the same canonical form; range
// insertions also end in the same number of sheets. On a random set and on the SC and BCC
// lattices (where the perturbation decides).
TEST(Adversarial, Determinism) {
  struct Case {
    std::string name;
    Domain d;
    std::vector<Point_3> pts;
  };
  const std::vector<Case> cases = {{"300 random points", unit_cube, random_dyadic_points(300, unit_cube, 513u)},
                                   {"SC 4^3", unit_cube, cubic_grid(4, unit_cube)},
                                   {"SC 5^3", Domain{-2.5, 5.0}, cubic_grid(5, Domain{-2.5, 5.0})},
                                   {"BCC 4^3", unit_cube, bcc_lattice(4, unit_cube)},
                                   {"BCC 3^3", Domain{0.0, 0.75}, bcc_lattice(3, Domain{0.0, 0.75})}};
  for (const Case& k : cases) {
    SCOPED_TRACE(k.name + " in " + k.d.name());
    const Point_ids<> ids(k.pts);
    T ref(k.d.iso());
    ref.insert(k.pts.begin(), k.pts.end());
    const Canonical_triangulation form = canonical_form(ref, ids);
    for (std::uint32_t seed = 1; seed <= 6; ++seed) {
      const std::vector<Point_3> order = shuffled(k.pts, seed);
      T range(k.d.iso());
      range.insert(order.begin(), order.end());
      EXPECT_EQ(canonical_form(range, ids), form) << "range order #" << seed;
      EXPECT_EQ(copies_of(range), copies_of(ref));
      T one(k.d.iso());
      for (const Point_3& p : order) one.insert(p);
      EXPECT_EQ(canonical_form(one, ids), form) << "one-by-one order #" << seed;
    }
    EXPECT_TRUE(valid(ref));
    std::cout << "  [adversarial] determinism, " << k.name << ": " << ref.number_of_cells() << " cells, "
              << copies_of(ref) << " sheet(s), 6 orders x 2 modes identical" << std::endl;
  }
}

// ---- Concurrency ------------------------------------------------------------------------------

// 8 threads run locate(), nearest_vertex() and the unique iterators at the same time on one
// const triangulation (1 sheet, and the covering); every result equals the single-threaded
// one. The documented guarantee: the const members write nothing.
struct Query_result {
  T::Cell_handle cell;
  T::Offset lo;
  T::Locate_type lt;
  int li, lj;
  T::Vertex_handle nearest;
  bool operator==(const Query_result& o) const {
    return cell == o.cell && lo == o.lo && lt == o.lt && li == o.li && lj == o.lj && nearest == o.nearest;
  }
};

std::vector<Query_result> run_queries(const T& t, const std::vector<Point_3>& queries) {
  std::vector<Query_result> out;
  out.reserve(queries.size());
  for (const Point_3& q : queries) {
    Query_result r;
    r.cell = t.locate(q, r.lo, r.lt, r.li, r.lj);
    r.nearest = t.nearest_vertex(q);
    out.push_back(r);
  }
  return out;
}

TEST(Adversarial, ConcurrentQueries) {
  const std::vector<Point_3> many = random_dyadic_points(3000, big_cube, 514u);
  const std::vector<Point_3> few = random_dyadic_points(8, big_cube, 515u);
  for (const std::vector<Point_3>* pts : {&many, &few}) {
    T t(big_cube.iso());
    t.insert(pts->begin(), pts->end());
    const T& ct = t;
    std::vector<Point_3> queries = random_dyadic_points(1500, big_cube, 516u);
    queries.insert(queries.end(), pts->begin(), pts->end());
    queries.emplace_back(50.0, 50.0, 50.0);  // the upper corner (= the lower one)
    const std::vector<Query_result> expected = run_queries(ct, queries);
    const Point_ids<> ids(*pts);
    const Canonical_triangulation form = canonical_form(ct, ids);
    const std::size_t stored_cells = ct.number_of_stored_cells();

    constexpr int n_threads = 8;
    std::vector<std::vector<Query_result>> results(n_threads);
    std::vector<Canonical_triangulation> forms(n_threads);
    std::vector<std::size_t> cell_counts(n_threads), unique_edges(n_threads);
    std::atomic<int> ready{0};
    std::vector<std::thread> threads;
    for (int i = 0; i < n_threads; ++i)
      threads.emplace_back([&, i] {
        ++ready;
        while (ready.load() < n_threads) std::this_thread::yield();  // start together
        // Every thread goes through the queries from its own starting point.
        std::vector<Point_3> mine(queries.begin() + std::ptrdiff_t(i * 97 % queries.size()), queries.end());
        mine.insert(mine.end(), queries.begin(), queries.begin() + std::ptrdiff_t(i * 97 % queries.size()));
        std::vector<Query_result> r = run_queries(ct, mine);
        std::rotate(r.begin(), r.end() - std::ptrdiff_t(i * 97 % queries.size()), r.end());
        results[std::size_t(i)] = std::move(r);
        forms[std::size_t(i)] = canonical_form(ct, ids);
        cell_counts[std::size_t(i)] = std::size_t(std::distance(ct.cells_begin(), ct.cells_end()));
        unique_edges[std::size_t(i)] = std::size_t(std::distance(ct.unique_edges_begin(), ct.unique_edges_end()));
      });
    for (std::thread& th : threads) th.join();
    for (int i = 0; i < n_threads; ++i) {
      SCOPED_TRACE("thread " + std::to_string(i) + ", " + std::to_string(pts->size()) + " points");
      ASSERT_EQ(results[std::size_t(i)].size(), expected.size());
      std::size_t mismatches = 0;
      for (std::size_t q = 0; q < expected.size(); ++q) mismatches += !(results[std::size_t(i)][q] == expected[q]);
      EXPECT_EQ(mismatches, 0u);
      EXPECT_EQ(forms[std::size_t(i)], form);
      EXPECT_EQ(cell_counts[std::size_t(i)], stored_cells);
      EXPECT_EQ(unique_edges[std::size_t(i)], ct.number_of_edges());
    }
    EXPECT_TRUE(valid(ct));
    std::cout << "  [adversarial] concurrency: " << pts->size() << " points, " << copies_of(ct) << " sheet(s), "
              << n_threads << " threads x " << expected.size() << " locate + nearest_vertex queries, identical"
              << std::endl;
  }
}

// ---- A stream with two copies of a triangulation ----------------------------------------------

// The text of t with every vertex and cell listed twice (the second copy renumbered): two
// disjoint copies of the same triangulation, every point twice. Every local property holds,
// but it is not a triangulation of the torus (it covers it twice, and each point has two
// vertices). Expected: operator>> throws std::runtime_error and leaves the target unchanged.
std::string doubled(const std::string& text) {
  std::istringstream is(text);
  std::vector<std::string> lines;
  for (std::string l; std::getline(is, l);) lines.push_back(l);
  const std::size_t nv = std::stoul(lines[3]);
  const std::size_t nc = std::stoul(lines[4 + nv]);
  std::ostringstream os;
  for (std::size_t i = 0; i < 3; ++i) os << lines[i] << '\n';
  os << 2 * nv << '\n';
  for (int copy = 0; copy < 2; ++copy)
    for (std::size_t i = 0; i < nv; ++i) {
      std::istringstream w(lines[4 + i]);
      std::string x, y, z;
      long long index, original;
      w >> x >> y >> z >> index >> original;
      os << x << ' ' << y << ' ' << z << ' ' << index << ' '
         << (original < 0 ? original : original + copy * (long long)nv) << '\n';
    }
  os << 2 * nc << '\n';
  for (int copy = 0; copy < 2; ++copy)
    for (std::size_t i = 0; i < nc; ++i) {
      std::istringstream w(lines[5 + nv + i]);
      long long v[4];
      for (long long& x : v) w >> x;
      std::string rest;
      std::getline(w, rest);
      for (long long x : v) os << x + copy * (long long)nv << ' ';
      os << rest << '\n';
    }
  return os.str();
}

TEST(Adversarial, StreamRejectsATriangulationListedTwice) {
  for (const std::size_t n : {std::size_t(60), std::size_t(5)}) {  // 1 sheet, covering
    SCOPED_TRACE(std::to_string(n) + " points");
    const std::vector<Point_3> pts = random_dyadic_points(n, unit_cube, 517u);
    T t(unit_cube.iso());
    t.insert(pts.begin(), pts.end());
    const std::string twice = doubled(text_of(t));
    T target(big_cube.iso());
    const std::string before = text_of(target);
    std::istringstream is(twice);
    EXPECT_THROW(is >> target, std::runtime_error);
    EXPECT_TRUE(text_of(target) == before) << "the target changed";
  }
}

}  // namespace
}  // namespace p3dt_adversarial_test

} // namespace p3dt_test::adversarial_tests
