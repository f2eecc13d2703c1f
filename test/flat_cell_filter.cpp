// The flat-cell filter (internal/Flat_cell_filter.h) against CGAL's exact predicates: on random
// cells, nearly flat cells, points near and exactly on the circumsphere, and at scales from
// 1e-40 to 1e40, every sign it gives is the exact one, and it gives 0 whenever the exact sign
// is 0. It must also decide almost every well-conditioned case (else it would save nothing).
// Its reach() bounds the cell's coordinate differences (the pass's long-edge certificate).
#include <p3dt/internal/Flat_cell_filter.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

namespace {

using Ek = CGAL::Exact_predicates_exact_constructions_kernel;
using P = std::array<double, 3>;

Ek::Point_3 exact(const P& p) { return Ek::Point_3(p[0], p[1], p[2]); }

struct Counts {
  long decided = 0, asked = 0;
};

// Checks both answers of the filter for the cell c[0..3] and the query q against exact signs.
void check(const std::array<P, 4>& c, const P& q, Counts& orient, Counts& sphere) {
  p3dt::internal::Flat_cell_filter f;
  f.set(c[0], c[1], c[2], c[3]);
  // reach() bounds every coordinate difference from c[0] within a factor 1 + 2^-52.
  const Ek::FT bound = Ek::FT(f.reach()) * (1 + Ek::FT(0x1p-52));
  for (std::size_t i = 1; i < 4; ++i)
    for (std::size_t a = 0; a < 3; ++a)
      ASSERT_LE(CGAL::abs(Ek::FT(c[i][a]) - Ek::FT(c[0][a])), bound);
  const int o = f.orientation();
  const int eo = int(CGAL::orientation(exact(c[0]), exact(c[1]), exact(c[2]), exact(c[3])));
  ++orient.asked;
  if (o != 0) {
    ++orient.decided;
    ASSERT_EQ(o, eo);
  }
  const int s = f.side_of_oriented_sphere(q);
  const int es = int(CGAL::side_of_oriented_sphere(exact(c[0]), exact(c[1]), exact(c[2]), exact(c[3]), exact(q)));
  ++sphere.asked;
  if (s != 0) {
    ++sphere.decided;
    ASSERT_EQ(s, es) << "query " << q[0] << " " << q[1] << " " << q[2];
  }
}

TEST(FlatCellFilter, RandomCellsAreDecidedAndRight) {
  std::mt19937 g(1);
  std::uniform_real_distribution<double> u(0, 1);
  Counts orient, sphere;
  for (int t = 0; t < 20000; ++t) {
    std::array<P, 4> c;
    for (P& p : c) p = {u(g), u(g), u(g)};
    const P q = {u(g), u(g), u(g)};
    check(c, q, orient, sphere);
  }
  EXPECT_GT(orient.decided * 1000, orient.asked * 999);
  EXPECT_GT(sphere.decided * 1000, sphere.asked * 999);
}

// Small cells far from the origin, as in a dense simulation box: the differences lose no bits
// that matter, and the filter must still decide them.
TEST(FlatCellFilter, SmallCellsInABigBox) {
  std::mt19937 g(2);
  std::uniform_real_distribution<double> u(0, 1);
  Counts orient, sphere;
  for (int t = 0; t < 20000; ++t) {
    const P base = {500 * u(g), 500 * u(g), 500 * u(g)};
    auto near = [&]() { return P{base[0] + 0.01 * u(g), base[1] + 0.01 * u(g), base[2] + 0.01 * u(g)}; };
    std::array<P, 4> c = {near(), near(), near(), near()};
    check(c, near(), orient, sphere);
  }
  EXPECT_GT(orient.decided * 100, orient.asked * 99);
  EXPECT_GT(sphere.decided * 100, sphere.asked * 99);
}

// Queries a few units in the last place off the circumsphere of a cell whose circumsphere is
// known: the cube's corners are cospherical, and the opposite corner moved by k ulps.
TEST(FlatCellFilter, NearAndOnTheSphere) {
  Counts orient, sphere;
  for (double scale : {1e-40, 1e-20, 1e-3, 1.0, 3.0, 1e5, 1e20, 1e40}) {
    for (double shift : {0.0, 0.125, 1000.0}) {
      const double o = shift * scale;
      const std::array<P, 4> c = {P{o, o, o}, P{o + scale, o, o}, P{o, o + scale, o}, P{o, o, o + scale}};
      const P corner = {o + scale, o + scale, o + scale};
      // Exactly on the sphere: the filter must not decide.
      p3dt::internal::Flat_cell_filter f;
      f.set(c[0], c[1], c[2], c[3]);
      EXPECT_EQ(f.side_of_oriented_sphere(corner), 0) << "scale " << scale << " shift " << shift;
      for (int k = -64; k <= 64; ++k) {
        P q = corner;
        for (int j = 0; j < 3; ++j)
          for (int s = 0; s < std::abs(k); ++s) q[j] = std::nextafter(q[j], k > 0 ? 1e300 : -1e300);
        check(c, q, orient, sphere);
      }
    }
  }
  EXPECT_GT(orient.decided, 0);
}

// Nearly flat cells and nearly cospherical queries from random dyadic perturbations.
TEST(FlatCellFilter, NearlyDegenerateRandomCases) {
  std::mt19937 g(3);
  std::uniform_real_distribution<double> u(0, 1);
  Counts orient, sphere;
  for (int t = 0; t < 20000; ++t) {
    std::array<P, 4> c;
    for (int i = 0; i < 3; ++i) c[i] = {u(g), u(g), u(g)};
    const double eps = std::ldexp(1.0, -int(20 + g() % 33));
    const double a = u(g), b = u(g);
    for (int j = 0; j < 3; ++j) c[3][j] = c[0][j] + a * (c[1][j] - c[0][j]) + b * (c[2][j] - c[0][j]);
    c[3][t % 3] += (g() & 1 ? eps : -eps);
    // A query near the sphere: a vertex of the cell moved by 2^-50 to 1/2 per coordinate.
    P q;
    for (int j = 0; j < 3; ++j) q[j] = c[1][j] + std::ldexp(u(g) - 0.5, -int(g() % 50));
    check(c, q, orient, sphere);
  }
  EXPECT_GT(orient.decided, 0);
  EXPECT_GT(sphere.decided, 0);
}

// Outside 1e-50 < D < 1e50 nothing is decided.
TEST(FlatCellFilter, OutOfRangeIsNotDecided) {
  for (double scale : {1e-60, 1e60}) {
    const std::array<P, 4> c = {P{0, 0, 0}, P{scale, 0, 0}, P{0, scale, 0}, P{0, 0, scale}};
    p3dt::internal::Flat_cell_filter f;
    f.set(c[0], c[1], c[2], c[3]);
    EXPECT_EQ(f.orientation(), 0);
    EXPECT_EQ(f.side_of_oriented_sphere(P{scale / 3, scale / 3, scale / 3}), 0);
  }
}

} // namespace
