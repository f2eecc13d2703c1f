// Degenerate inputs, where the symbolic perturbation decides: cubic grids, BCC and FCC
// lattices, cospherical sets (also across the domain's faces) and points on the faces, edges
// and corners of the domain (also given on the upper faces, which wrap to the lower ones).
//
// For each set: is_valid(); the oracle's triangulation; an exact local-Delaunay check of our own
// across every stored facet (the unperturbed in-sphere test is never positive); the exact total
// volume of the stored cells is c^3 times the number of copies; V - E + F - C = 0 from the
// library's counts and from the unique iterators, which agree with each other and with the
// oracle's faces; and the same triangulation for 5 shuffled insertion orders, inserted one by
// one and as a range.

#include "support/p3dt_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <set>
#include <string>
#include <vector>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::triangulation_degenerate_tests {

namespace {

struct Degenerate_set {
  std::string name;
  Domain domain;
  std::vector<Point_3> input;  // as given to insert(): may use the upper faces, may repeat points
  bool degenerate = true;      // expect cospherical facets (decided by the perturbation)
};

// The distinct points of the torus, in order of first occurrence, in the half-open domain.
std::vector<Point_3> distinct_wrapped(const Degenerate_set& s) {
  std::vector<Point_3> out;
  std::set<Point_3> seen;
  for (const Point_3& p : s.input) {
    const Point_3 q = wrap_upper_faces(p, s.domain);
    if (seen.insert(q).second) out.push_back(q);
  }
  return out;
}

// Every check on one triangulation of the set; returns its canonical form.
Canonical_triangulation check_triangulation(const T& t, const Degenerate_set& s, const Point_ids<>& ids,
                                            const Canonical_triangulation& oracle, Local_delaunay_report* rep) {
  EXPECT_TRUE(valid(t));
  EXPECT_EQ(t.number_of_vertices(), ids.size());
  const Canonical_triangulation form = canonical_form(t, ids);
  EXPECT_TRUE(same_as_oracle(form, oracle));
  EXPECT_TRUE(locally_delaunay(t, rep));
  const Exact c(s.domain.c);
  EXPECT_EQ(exact_stored_volume(t), c * c * c * Exact(int(copies_of(t))));
  EXPECT_TRUE(consistent_counts(t));
  EXPECT_TRUE(counts_match_oracle(t, oracle));
  return form;
}

// Five shuffled insertion orders (at least two under P3DT_TEST_SCALE: the first and one
// other), each inserted one by one and as a range. Checking is_valid() after every single
// insertion costs O(n) per insertion (and 27 times more in the covering, with exact arithmetic
// on degenerate sets), so it is done for the first order; the other orders are checked in full
// once complete.
void check_degenerate_set(const Degenerate_set& s, int orders = int(scaled(5, 2))) {
  SCOPED_TRACE(s.name + " in " + s.domain.name());
  const std::vector<Point_3> ref = distinct_wrapped(s);
  const Point_ids<> ids(ref);
  const Canonical_triangulation oracle = oracle_of(ref, s.domain);
  EXPECT_EQ(euler_characteristic(oracle), 0);

  T t(s.domain.iso());
  EXPECT_EQ(t.insert(s.input.begin(), s.input.end()), std::ptrdiff_t(ref.size()));
  Local_delaunay_report rep;
  check_triangulation(t, s, ids, oracle, &rep);
  if (s.degenerate) {
    EXPECT_GT(rep.cospherical, 0u) << "the set was meant to be degenerate";
  }
  std::cout << "  " << s.name << " in " << s.domain.name() << ": " << ref.size() << " points, "
            << t.number_of_cells() << " cells, " << copies_of(t) << " sheet(s) (" << how_reached(t) << "), "
            << rep.cospherical << " of " << rep.facets << " stored facets cospherical" << std::endl;

  for (int order = 0; order < orders; ++order) {
    SCOPED_TRACE("insertion order #" + std::to_string(order));
    const std::vector<Point_3> input = shuffled(s.input, 100u + std::uint32_t(order));
    T one(s.domain.iso());
    if (order == 0) {
      EXPECT_TRUE(insert_one_by_one(one, input));
    } else {
      for (const Point_3& p : input) one.insert(p);
    }
    check_triangulation(one, s, ids, oracle, nullptr);
    T range(s.domain.iso());
    EXPECT_EQ(range.insert(input.begin(), input.end()), std::ptrdiff_t(ref.size()));
    check_triangulation(range, s, ids, oracle, nullptr);
  }
}

std::string grid_name(const char* what, int k) { return std::string(what) + " " + std::to_string(k) + "^3"; }

// Domains where the spacing c/k (and c/(2k)) is exact: spacing 1 around the origin, and a
// dyadic one (the unit cube or [-50,50)^3) when c/k is dyadic there.
std::vector<Domain> exact_grid_domains(int k) {
  std::vector<Domain> d = {Domain{-0.5 * k, double(k)}};
  if ((k & (k - 1)) == 0) d.push_back(unit_cube);
  else if (100 % k == 0) d.push_back(big_cube);
  else d.push_back(Domain{0.0, 0.75});  // k = 3: spacing 1/4
  return d;
}

TEST(Degenerate, CubicGridsSmall) {
  for (int k : {2, 3, 4, 5})
    for (const Domain& d : exact_grid_domains(k)) check_degenerate_set({grid_name("cubic grid", k), d, cubic_grid(k, d)});
}

// The large grids in one domain each (the dyadic one: not the unit spacing).
TEST(Degenerate, CubicGridsLarge) {
  for (int k : {8, 10}) {
    const Domain d = exact_grid_domains(k).back();
    check_degenerate_set({grid_name("cubic grid", k), d, cubic_grid(k, d)});
  }
}

// The Delaunay triangulation of the BCC lattice has no cospherical facets (its Voronoi cells,
// truncated octahedra, are simple), but its points are coplanar in many ways.
TEST(Degenerate, BccLattices) {
  for (int k : {2, 3, 4})
    for (const Domain& d : exact_grid_domains(k)) check_degenerate_set({grid_name("BCC", k), d, bcc_lattice(k, d), false});
}

TEST(Degenerate, FccLattices) {
  for (int k : {2, 3, 4})
    for (const Domain& d : exact_grid_domains(k)) check_degenerate_set({grid_name("FCC", k), d, fcc_lattice(k, d)});
}

// The integer vectors of length 13 (3,4,12), (0,5,12), (0,0,13), all signs and permutations:
// 78 points exactly on a sphere of radius 13/2^10.
const std::vector<std::array<int, 3>> length_13 = {{3, 4, 12}, {0, 5, 12}, {0, 0, 13}};
const double unit = 1.0 / 1024;

TEST(Degenerate, CosphericalCluster) {
  const Point_3 centre(0.5, 0.5, 0.5);
  const std::vector<Point_3> sphere = cospherical_points(centre, unit, length_13);
  ASSERT_EQ(sphere.size(), 78u);
  for (const Point_3& p : sphere)
    ASSERT_EQ(CGAL::squared_distance(p, centre), 169 * unit * unit);  // exact: all dyadic
  check_degenerate_set({"cospherical cluster (78 points)", unit_cube, sphere});

  // The same sphere among 200 background points that all stay out of the ball (so the sphere
  // stays empty and its points stay cospherical Delaunay neighbours).
  std::vector<Point_3> with_background = sphere;
  for (const Point_3& p : random_dyadic_points(400, unit_cube, 77u))
    if (CGAL::squared_distance(p, centre) > 0.01 && with_background.size() < sphere.size() + 200)
      with_background.push_back(p);
  check_degenerate_set({"cospherical cluster + 200 background points", unit_cube, with_background});

  // Only the (3,4,12) orbit: 48 points.
  check_degenerate_set({"cospherical (3,4,12) orbit", big_cube,
                        cospherical_points(Point_3(0.25, -12.5, 30), 1.0 / 8, {{3, 4, 12}})});
}

// A cospherical set around the domain's corner: it is cut by all three pairs of faces, so the
// sphere only exists in the lifted space (the points are translated into the domain).
TEST(Degenerate, CosphericalAcrossTheFaces) {
  for (const Domain& d : {unit_cube, big_cube}) {
    const double scale = d.c * unit;
    std::vector<Point_3> pts;
    for (const Point_3& p : cospherical_points(Point_3(d.a, d.a, d.a), scale, length_13)) {
      auto in = [&](double x) { return x < d.a ? x + d.c : x; };
      pts.emplace_back(in(p.x()), in(p.y()), in(p.z()));
    }
    // The sphere alone (27-sheeted, costly) in the non-dyadic c = 100 only: CosphericalCluster
    // has it in the unit cube, away from the faces.
    if (d.a == big_cube.a) check_degenerate_set({"cospherical around the corner", d, pts});
    // Plus a sparse background far from the corner, which makes it 1-sheeted.
    for (const Point_3& p : random_dyadic_points(200, d, 78u)) {
      auto far = [&](double x) { return x - d.a > 0.1 * d.c && x - d.a < 0.9 * d.c; };
      if (far(p.x()) || far(p.y()) || far(p.z())) pts.push_back(p);
    }
    check_degenerate_set({"cospherical around the corner + background", d, pts});
  }
}

// Points on the faces, edges and corners, some given on the upper faces (coordinate a+c,
// which is the point with coordinate a), some twice.
std::vector<Point_3> points_on_the_boundary(const Domain& d, std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<Point_3> pts;
  for (const Point_3& p : random_dyadic_points(n, d, seed)) {
    std::array<double, 3> x = {p.x(), p.y(), p.z()};
    for (double& xi : x) {
      const unsigned r = rng() % 8;  // a quarter of the coordinates on a face
      if (r == 0) xi = d.a;
      else if (r == 1) xi = d.a + d.c;
    }
    pts.emplace_back(x[0], x[1], x[2]);
    if (rng() % 4 == 0) pts.push_back(wrap_upper_faces(pts.back(), d));  // the same point again
  }
  for (int m = 0; m < 8; ++m)  // the 8 corners: all the same point of the torus
    pts.emplace_back(m & 1 ? d.a + d.c : d.a, m & 2 ? d.a + d.c : d.a, m & 4 ? d.a + d.c : d.a);
  return pts;
}

TEST(Degenerate, PointsOnFacesEdgesAndCorners) {
  for (const Domain& d : {unit_cube, big_cube}) {
    for (std::size_t n : {10, 40, 200}) {
      const std::vector<Point_3> pts = points_on_the_boundary(d, n, 500u + std::uint32_t(n));
      check_degenerate_set({"on faces/edges/corners, " + std::to_string(n) + " draws", d, pts, false});
    }
  }
}

// Nearly degenerate: grids with every coordinate moved by -1, 0 or +1 units of 2^-40 c. Most
// in-sphere and orientation determinants are then tiny but not zero, so the filters fail and
// the exact stage decides; the oracle (CGAL's exact predicates) judges. (Larger grids make
// slivers so flat that the oracle's certificate, which computes circumcentres in double,
// fails: a limit of the oracle, not of p3dt.)
TEST(Degenerate, NearlyDegenerateGrids) {
  for (const auto& kd : {std::make_pair(4, unit_cube), std::make_pair(5, big_cube)}) {
    const int k = kd.first;
    const Domain& d = kd.second;
    std::mt19937 rng(600u + std::uint32_t(k));
    std::vector<Point_3> pts;
    const double eps = d.c * std::ldexp(1.0, -40);
    for (const Point_3& p : cubic_grid(k, d)) {
      std::array<double, 3> x = {p.x(), p.y(), p.z()};
      for (double& xi : x) {
        xi += eps * (int(rng() % 3) - 1);
        if (xi < d.a) xi += d.c;
      }
      pts.emplace_back(x[0], x[1], x[2]);
    }
    check_degenerate_set({grid_name("cubic grid moved by 2^-40 c", k), d, pts, false});
  }
}

// A grid given through the upper faces: index 1..k, so the layer on the faces a+c stands
// for the layer on a.
TEST(Degenerate, GridGivenOnTheUpperFaces) {
  for (int k : {2, 4}) {
    for (const Domain& d : exact_grid_domains(k)) {
      std::vector<Point_3> pts;
      const double s = d.c / k;
      for (int i = 1; i <= k; ++i)
        for (int j = 1; j <= k; ++j)
          for (int l = 1; l <= k; ++l) pts.emplace_back(d.a + s * i, d.a + s * j, d.a + s * l);
      check_degenerate_set({grid_name("cubic grid on the upper faces", k), d, pts});
      // And it is the grid given the usual way.
      T upper(d.iso()), usual(d.iso());
      upper.insert(pts.begin(), pts.end());
      const std::vector<Point_3> grid = cubic_grid(k, d);
      usual.insert(grid.begin(), grid.end());
      ASSERT_TRUE(valid(upper));
      ASSERT_TRUE(valid(usual));
      EXPECT_EQ(canonical_form(upper, grid), canonical_form(usual, grid));
    }
  }
}

}  // namespace

} // namespace p3dt_test::triangulation_degenerate_tests
