// The flat-cell filter (internal/Flat_cell_filter.h) against CGAL's exact predicates: on random
// cells, nearly flat cells, points near and exactly on the circumsphere, cells across the
// domain's faces (at lifts), and at scales from 1e-40 to 1e40, every sign it gives is the
// exact one, and it gives 0 whenever the exact sign is 0. It must also decide almost every
// well-conditioned case (else it would save nothing). Its squared_reach() bounds the cell's
// squared distances from p0 (the pass's long-edge certificate). The one-shot
// filtered_side_of_oriented_sphere is checked on the same cases.
#include <p3dt/internal/Flat_cell_filter.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::flat_cell_filter_tests {

namespace {

using Ek = CGAL::Exact_predicates_exact_constructions_kernel;
using P = std::array<double, 3>;

Ek::Point_3 exact(const P& p) { return Ek::Point_3(p[0], p[1], p[2]); }

struct Counts {
  long decided = 0, asked = 0;
};

// Checks both answers of the filter for the cell c[0..3] and the query q against exact signs.
void check(const std::array<P, 4>& c, const P& q, Counts& orient, Counts& sphere, Counts* one_shot = nullptr) {
  p3dt::internal::Flat_cell_filter f;
  f.set(c[0], c[1], c[2], c[3]);
  // squared_reach() bounds every squared distance from c[0] within a factor 1 + 2^-50.
  const Ek::FT bound = Ek::FT(f.squared_reach()) * (1 + Ek::FT(0x1p-50));
  for (std::size_t i = 1; i < 4; ++i)
    ASSERT_LE(CGAL::squared_distance(exact(c[i]), exact(c[0])), bound);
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
  // The one-shot form (filtered_side_of_oriented_sphere): every sign it gives is exact too.
  const int one = p3dt::internal::filtered_side_of_oriented_sphere(c[0], c[1], c[2], c[3], q);
  if (one_shot != nullptr) ++one_shot->asked;
  if (one != 0) {
    if (one_shot != nullptr) ++one_shot->decided;
    ASSERT_EQ(one, es) << "one-shot, query " << q[0] << " " << q[1] << " " << q[2];
  }
}

TEST(FlatCellFilter, RandomCellsAreDecidedAndRight) {
  std::mt19937 g(1);
  std::uniform_real_distribution<double> u(0, 1);
  Counts orient, sphere, one_shot;
  for (int t = 0; t < 20000; ++t) {
    std::array<P, 4> c;
    for (P& p : c) p = {u(g), u(g), u(g)};
    const P q = {u(g), u(g), u(g)};
    check(c, q, orient, sphere, &one_shot);
  }
  EXPECT_GT(orient.decided * 1000, orient.asked * 999);
  EXPECT_GT(sphere.decided * 1000, sphere.asked * 999);
  EXPECT_GT(one_shot.decided * 1000, one_shot.asked * 999);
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

// Cells across the domain's faces, given by points in [0, c)³ and their lifts: the signs are
// those of the exact lifted points p + k·c. Small cells around a corner of the domain (so that
// lifts differ along one to three axes), in boxes of several sizes; queries at random and a few
// ulps off the circumsphere of cube-corner cells. Without the edge lengths, a query at another
// lift is not decided.
TEST(FlatCellFilter, LiftedCellsAcrossTheFaces) {
  using Offset = std::array<int, 3>;
  std::mt19937 g(4);
  std::uniform_real_distribution<double> u(0, 1);
  Counts orient, sphere, orient_near, sphere_near;
  for (const double len : {1.0, 3.0, 500.0, 0x1p-30, 0x1p40}) {
    const std::array<double, 3> edge = {len, len, len};
    const p3dt::internal::Flat_cell_filter with_edges(edge);
    // A lifted point x (double, near the domain) as a point in [0, len)³ and its lift.
    auto wrap = [&](const P& x, P& p, Offset& k) {
      for (int j = 0; j < 3; ++j) {
        k[j] = int(std::floor(x[j] / len));
        p[j] = x[j] - k[j] * len;
        if (p[j] >= len || p[j] < 0) p[j] = 0; // rounding: some point of the domain
      }
    };
    auto lifted = [&](const P& p, const Offset& k) {
      return Ek::Point_3(Ek::FT(p[0]) + k[0] * Ek::FT(len), Ek::FT(p[1]) + k[1] * Ek::FT(len),
                         Ek::FT(p[2]) + k[2] * Ek::FT(len));
    };
    auto compare = [&](p3dt::internal::Flat_cell_filter f, const std::array<P, 4>& p,
                       const std::array<Offset, 4>& k, const P& q, const Offset& kq, Counts& orient,
                       Counts& sphere) {
      const std::array<const P*, 4> pp = {&p[0], &p[1], &p[2], &p[3]};
      f.set(pp, k);
      const std::array<Ek::Point_3, 4> x = {lifted(p[0], k[0]), lifted(p[1], k[1]), lifted(p[2], k[2]), lifted(p[3], k[3])};
      for (std::size_t i = 1; i < 4; ++i)
        ASSERT_LE(CGAL::squared_distance(x[i], x[0]), Ek::FT(f.squared_reach()) * (1 + Ek::FT(0x1p-50)));
      const int o = f.orientation();
      ++orient.asked;
      if (o != 0) {
        ++orient.decided;
        ASSERT_EQ(o, int(CGAL::orientation(x[0], x[1], x[2], x[3]))) << "box " << len;
      }
      const int sq = f.side_of_oriented_sphere(q, kq);
      ++sphere.asked;
      if (sq != 0) {
        ++sphere.decided;
        ASSERT_EQ(sq, int(CGAL::side_of_oriented_sphere(x[0], x[1], x[2], x[3], lifted(q, kq)))) << "box " << len;
      }
    };
    for (int t = 0; t < 4000; ++t) {
      // Around the corner (len, len, len) of the domain, shifted by whole periods.
      const Offset period = {int(g() % 3) - 1, int(g() % 3) - 1, int(g() % 3) - 1};
      const double size = len * 0.05;
      auto around = [&]() {
        P x;
        for (int j = 0; j < 3; ++j) x[j] = (1 + period[j]) * len + (u(g) - 0.5) * size;
        return x;
      };
      std::array<P, 4> p;
      std::array<Offset, 4> k;
      for (std::size_t i = 0; i < 4; ++i) wrap(around(), p[i], k[i]);
      P q;
      Offset kq;
      wrap(around(), q, kq);
      compare(with_edges, p, k, q, kq, orient, sphere);
      // A cube-corner cell straddling the corner, queried a few ulps off its circumsphere.
      const double h = size * (0.25 + 0.5 * u(g));
      P o = {len - h / 2, len - h / 2, len - h / 2};
      const std::array<P, 4> corners = {o, P{o[0] + h, o[1], o[2]}, P{o[0], o[1] + h, o[2]}, P{o[0], o[1], o[2] + h}};
      for (std::size_t i = 0; i < 4; ++i) wrap(corners[i], p[i], k[i]);
      P far = {o[0] + h, o[1] + h, o[2] + h};
      const int ulps = int(g() % 9) - 4;
      for (int j = 0; j < 3; ++j)
        for (int s = 0; s < std::abs(ulps); ++s) far[j] = std::nextafter(far[j], ulps > 0 ? 1e300 : -1e300);
      wrap(far, q, kq);
      compare(with_edges, p, k, q, kq, orient_near, sphere_near);
    }
    // Without the edge lengths: lifts that differ are not decided.
    p3dt::internal::Flat_cell_filter without;
    std::array<P, 4> p = {P{0.9 * len, 0.1 * len, 0.1 * len}, P{0.1 * len, 0.1 * len, 0.1 * len},
                          P{0.9 * len, 0.3 * len, 0.1 * len}, P{0.9 * len, 0.1 * len, 0.3 * len}};
    const std::array<const P*, 4> pp = {&p[0], &p[1], &p[2], &p[3]};
    without.set(pp, std::array<Offset, 4>{Offset{0, 0, 0}, Offset{1, 0, 0}, Offset{0, 0, 0}, Offset{0, 0, 0}});
    EXPECT_EQ(without.orientation(), 0);
    EXPECT_FALSE(without.squared_reach() < 1e300);
    p3dt::internal::Flat_cell_filter flat;
    flat.set(p[0], p[2], p[3], P{0.95 * len, 0.2 * len, 0.2 * len});
    EXPECT_EQ(flat.side_of_oriented_sphere(P{0.1 * len, 0.2 * len, 0.2 * len}, Offset{1, 0, 0}), 0);
  }
  EXPECT_GT(orient.decided * 1000, orient.asked * 999);
  EXPECT_GT(sphere.decided * 1000, sphere.asked * 999);
  EXPECT_GT(orient_near.decided * 1000, orient_near.asked * 999); // the cube-corner cells are fat
  EXPECT_GT(sphere_near.asked, 0);
}

// The flip's orientations with an apex (filtered_orientations_with_apex): each sign it gives is
// that of the exact orientation of the cell with vertex j replaced by e, entry `skip` is 0, and
// well-conditioned cases are decided. Apexes at random, on and a few ulps off the planes of the
// facets through p[skip] (there the exact sign is 0 or tiny), at several scales.
TEST(FlatCellFilter, OrientationsWithAnApex) {
  std::mt19937 g(5);
  std::uniform_real_distribution<double> u(0, 1);
  long asked = 0, decided = 0, degenerate = 0;
  for (int t = 0; t < 20000; ++t) {
    const double scale = std::ldexp(1.0, int(g() % 120) - 60); // 2^-60 .. 2^59
    // Dyadic coordinates (10 bits), so that an apex on a plane is exactly on it.
    auto coordinate = [&]() { return scale * double(g() % 1024) / 1024; };
    std::array<P, 4> c;
    for (P& p : c) p = {coordinate(), coordinate(), coordinate()};
    const int skip = int(g() % 4);
    P e = {coordinate(), coordinate(), coordinate()};
    if (t % 2 == 1) { // e on (or a few ulps off) the plane through p[skip] and two other vertices
      const int a = (skip + 1 + int(g() % 3)) % 4, b = (a == (skip + 1) % 4) ? (skip + 2) % 4 : (skip + 1) % 4;
      const double x = double(g() % 16) / 8 - 0.5, y = double(g() % 16) / 8 - 0.5; // exact
      for (int j = 0; j < 3; ++j)
        e[std::size_t(j)] = c[std::size_t(skip)][std::size_t(j)] + x * (c[std::size_t(a)][std::size_t(j)] - c[std::size_t(skip)][std::size_t(j)]) +
                            y * (c[std::size_t(b)][std::size_t(j)] - c[std::size_t(skip)][std::size_t(j)]);
      const int ulps = int(g() % 9) - 4;
      for (int s = 0; s < std::abs(ulps); ++s) e[0] = std::nextafter(e[0], ulps > 0 ? 1e300 : -1e300);
    }
    const std::array<const P*, 4> p = {&c[0], &c[1], &c[2], &c[3]};
    const std::array<int, 4> f = p3dt::internal::filtered_orientations_with_apex(p, e, skip);
    ASSERT_EQ(f[std::size_t(skip)], 0);
    for (int j = 0; j < 4; ++j) {
      if (j == skip) continue;
      std::array<Ek::Point_3, 4> q = {exact(c[0]), exact(c[1]), exact(c[2]), exact(c[3])};
      q[std::size_t(j)] = exact(e);
      const int exact_sign = int(CGAL::orientation(q[0], q[1], q[2], q[3]));
      degenerate += exact_sign == 0;
      ++asked;
      if (f[std::size_t(j)] != 0) {
        ++decided;
        ASSERT_EQ(f[std::size_t(j)], exact_sign) << "t " << t << " j " << j;
      }
    }
  }
  EXPECT_GT(degenerate, 0);            // the test reaches the planes
  EXPECT_GT(decided * 10, asked * 6); // and the filter decides the rest (half are near a plane)
  // Outside 1e-28 < D < 1e30 nothing is decided.
  for (double scale : {1e-29, 1e31}) {
    const std::array<P, 4> c = {P{0, 0, 0}, P{scale, 0, 0}, P{0, scale, 0}, P{0, 0, scale}};
    const P e{scale / 3, scale / 3, scale / 3};
    const std::array<int, 4> f = p3dt::internal::filtered_orientations_with_apex(
        std::array<const P*, 4>{&c[0], &c[1], &c[2], &c[3]}, e, 0);
    EXPECT_EQ(f, (std::array<int, 4>{0, 0, 0, 0})) << scale;
  }
  const std::array<P, 4> c = {P{0, 0, 0}, P{1, 0, 0}, P{0, 1, 0}, P{0, 0, 1}};
  const P e{0.25, 0.25, 0.25}; // inside: each replacement keeps the orientation positive
  EXPECT_EQ(p3dt::internal::filtered_orientations_with_apex(std::array<const P*, 4>{&c[0], &c[1], &c[2], &c[3]}, e, 2),
            (std::array<int, 4>{1, 1, 0, 1}));
}

// Outside 1e-50 < D < 1e50 nothing is decided (the one-shot form: 1e-28 < D < 1e30).
TEST(FlatCellFilter, OutOfRangeIsNotDecided) {
  for (double scale : {1e-60, 1e60}) {
    const std::array<P, 4> c = {P{0, 0, 0}, P{scale, 0, 0}, P{0, scale, 0}, P{0, 0, scale}};
    p3dt::internal::Flat_cell_filter f;
    f.set(c[0], c[1], c[2], c[3]);
    EXPECT_EQ(f.orientation(), 0);
    EXPECT_EQ(f.side_of_oriented_sphere(P{scale / 3, scale / 3, scale / 3}), 0);
  }
  // The one-shot form compares squares: it decides 1e-28 < D < 1e30 only (below, its bound
  // would leave the normal range).
  for (double scale : {1e-29, 1e31, 1e-60, 1e60}) {
    const P a{0, 0, 0}, b{scale, 0, 0}, c{0, scale, 0}, d{0, 0, scale};
    EXPECT_EQ(p3dt::internal::filtered_side_of_oriented_sphere(a, b, c, d, P{scale / 3, scale / 3, scale / 3}), 0) << scale;
  }
  for (double scale : {1e-27, 1e29}) {
    const P a{0, 0, 0}, b{scale, 0, 0}, c{0, scale, 0}, d{0, 0, scale};
    EXPECT_EQ(p3dt::internal::filtered_side_of_oriented_sphere(a, b, c, d, P{scale / 3, scale / 3, scale / 3}), 1) << scale;
  }
}

} // namespace

} // namespace p3dt_test::flat_cell_filter_tests
