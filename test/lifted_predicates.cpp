// Differential test of the filtered lifted predicates (internal/Lifted_predicates.h): with
// double coordinates (EPICK) every filter stage — semi-static, intervals — must give the sign
// that exact arithmetic gives (EPECK, whose lifted coordinates are exact rationals), on random,
// near-coplanar and near-cospherical inputs, for lifts anywhere in -2..2 and several domains.
#include <p3dt/internal/Lifted_predicates.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::lifted_predicates_tests {

namespace {

using Ik = CGAL::Exact_predicates_inexact_constructions_kernel;
using Ek = CGAL::Exact_predicates_exact_constructions_kernel;
using Offset = p3dt::Periodic_3_offset_3;

struct Sample {
  Ik::Point_3 p[5];
  Ek::Point_3 q[5];
  Offset k[5];
};

// Five lifted points in [0, c)^3; kind 1 puts the last point within a relative 2^-40 or 2^-45
// of the plane of three others (translated by lattice vectors), kind 2 within a relative 2^-45
// of the first point's position, which makes spheres nearly degenerate.
Sample sample(std::mt19937& g, double c, int kind) {
  std::uniform_real_distribution<double> u(0, 1);
  std::uniform_int_distribution<int> lift(-2, 2);
  Sample s;
  auto inside = [c](double x) { return x >= c ? 0.0 : (x < 0 ? 0.0 : x); };
  for (int i = 0; i < 5; ++i) {
    double x = u(g) * c, y = u(g) * c, z = u(g) * c;
    if (kind == 1 && i == 4) {
      const double t = u(g), eps = (g() & 1) ? 0x1p-40 : 0x1p-45;
      x = s.p[0].x() + t * (s.p[1].x() - s.p[0].x()) + eps * c;
      y = s.p[0].y() + t * (s.p[1].y() - s.p[0].y());
      z = s.p[0].z() + t * (s.p[1].z() - s.p[0].z());
    }
    if (kind == 2 && i >= 3) {
      x = s.p[i - 3].x() * (1 + 0x1p-45);
      y = s.p[i - 3].y();
      z = s.p[i - 3].z();
    }
    s.p[i] = Ik::Point_3(inside(x), inside(y), inside(z));
    s.q[i] = Ek::Point_3(s.p[i].x(), s.p[i].y(), s.p[i].z());
    s.k[i] = Offset(lift(g), lift(g), lift(g));
  }
  if (kind == 1) s.k[4] = s.k[0];
  return s;
}

TEST(LiftedPredicates, FilteredStagesAgreeWithExactArithmetic) {
  std::mt19937 g(20261212u);
  long calls = 0;
  for (const double c : {1.0, 100.0, 3.0, 0x1p-30, 0x1p40}) {
    const p3dt::internal::Lifted_predicates<Ik> fast({c, c, c});
    const p3dt::internal::Lifted_predicates<Ek> exact({Ek::FT(c), Ek::FT(c), Ek::FT(c)});
    for (int it = 0; it < 12000; ++it) {
      const Sample s = sample(g, c, it % 3);
      const auto o = fast.orientation(s.p[0], s.k[0], s.p[1], s.k[1], s.p[2], s.k[2], s.p[3], s.k[3]);
      ASSERT_EQ(o, exact.orientation(s.q[0], s.k[0], s.q[1], s.k[1], s.q[2], s.k[2], s.q[3], s.k[3]));
      ++calls;
      const auto o4 = fast.orientation(s.p[0], s.k[0], s.p[1], s.k[1], s.p[2], s.k[2], s.p[4], s.k[4]);
      ASSERT_EQ(o4, exact.orientation(s.q[0], s.k[0], s.q[1], s.k[1], s.q[2], s.k[2], s.q[4], s.k[4]));
      ++calls;
      if (o == CGAL::POSITIVE) {
        ASSERT_EQ(fast.side_of_oriented_sphere(s.p[0], s.k[0], s.p[1], s.k[1], s.p[2], s.k[2], s.p[3], s.k[3],
                                               s.p[4], s.k[4]),
                  exact.side_of_oriented_sphere(s.q[0], s.k[0], s.q[1], s.k[1], s.q[2], s.k[2], s.q[3], s.k[3],
                                                s.q[4], s.k[4]));
        ++calls;
      }
      ASSERT_EQ(fast.is_long_edge(s.p[0], s.k[0], s.p[1], s.k[1]), exact.is_long_edge(s.q[0], s.k[0], s.q[1], s.k[1]));
      ASSERT_EQ(fast.compare_distance(s.p[0], s.k[0], s.p[1], s.k[1], s.p[2], s.k[2]),
                exact.compare_distance(s.q[0], s.k[0], s.q[1], s.k[1], s.q[2], s.k[2]));
      calls += 2;
    }
  }
  std::cout << "  [lifted predicates] " << calls << " calls, all equal to exact arithmetic\n";
}

// An edge of length exactly c/sqrt(6) is long (Lemma 4 needs edges strictly shorter), and the
// boundary case is decided exactly.
TEST(LiftedPredicates, LongEdgeThresholdIsExact) {
  const p3dt::internal::Lifted_predicates<Ik> pred({1.0, 1.0, 1.0});
  const Ik::Point_3 o(0, 0, 0), at(1.0 / 6, 1.0 / 6, 2.0 / 6);
  // 1/6 and 2/6 are not exact in double: the stored point is within an ulp of the threshold on
  // one side or the other, and the answer must match exact arithmetic on the stored doubles.
  const p3dt::internal::Lifted_predicates<Ek> exact({Ek::FT(1), Ek::FT(1), Ek::FT(1)});
  EXPECT_EQ(pred.is_long_edge(o, Offset(), at, Offset()),
            exact.is_long_edge(Ek::Point_3(0, 0, 0), Offset(), Ek::Point_3(at.x(), at.y(), at.z()), Offset()));
  // Exactly on the threshold with exact coordinates: c = 3 and d = (0.5, 0.5, 1) give
  // 6·|d|² = 6·1.5 = 9 = c²; one ulp shorter is short.
  const p3dt::internal::Lifted_predicates<Ik> three({3.0, 3.0, 3.0});
  EXPECT_TRUE(three.is_long_edge(Ik::Point_3(0, 0, 0), Offset(), Ik::Point_3(0.5, 0.5, 1.0), Offset()));
  EXPECT_FALSE(three.is_long_edge(Ik::Point_3(0, 0, 0), Offset(), Ik::Point_3(0.5, 0.5, std::nextafter(1.0, 0.0)), Offset()));
  // The same edge through a lattice translation: (2.5, 0.5, 1) + (-1, 0, 0)·3 = (-0.5, 0.5, 1).
  EXPECT_TRUE(three.is_long_edge(Ik::Point_3(0, 0, 0), Offset(), Ik::Point_3(2.5, 0.5, 1.0), Offset(-1, 0, 0)));
}

// The cell certificates of "no long edge" (surely_no_long_edge at one lift, at any lifts, and
// from a reach bound) must never say so of a cell with a long edge, decided edge by edge in
// exact arithmetic; and they must certify the short cells. Cells of edge about c/√6 · 0.5..1.5,
// straddling the threshold, and cells exactly at it (c = 3: the edge (0.5, 0.5, 1) has
// 6·|e|² = c²), at lifts -2..2 and in boxes of very different sizes.
TEST(LiftedPredicates, NoLongEdgeCertificatesAreSound) {
  std::mt19937 g(20261213u);
  std::uniform_real_distribution<double> u(0, 1);
  std::uniform_int_distribution<int> lift(-2, 2);
  long certified = 0, short_cells = 0, short_certified = 0;
  for (const double c : {1.0, 3.0, 500.0, 0x1p-30, 0x1p40}) {
    const p3dt::internal::Lifted_predicates<Ik> fast({c, c, c});
    const p3dt::internal::Lifted_predicates<Ek> exact({Ek::FT(c), Ek::FT(c), Ek::FT(c)});
    for (int it = 0; it < 20000; ++it) {
      // Vertex 0 anywhere; the others within `size` of its lift, lifted back into the box.
      const double size = c / std::sqrt(6.0) * (it % 2 == 0 ? 0.5 + u(g) : 0.01 + 0.3 * u(g));
      std::array<Ik::Point_3, 4> p;
      std::array<Offset, 4> k;
      const bool same_lift = it % 3 == 0;
      const Offset k0(lift(g), lift(g), lift(g));
      double x0[3] = {u(g) * c, u(g) * c, u(g) * c};
      for (std::size_t i = 0; i < 4; ++i) {
        double x[3];
        int m[3];
        for (int a = 0; a < 3; ++a) {
          x[a] = i == 0 ? x0[a] : x0[a] + (u(g) - 0.5) * size;
          m[a] = int(std::floor(x[a] / c)); // the lift of the wrapped coordinate
          if (!same_lift) x[a] -= m[a] * c;
          if (x[a] >= c || x[a] < 0) x[a] = same_lift ? x[a] : 0.0;
        }
        p[i] = Ik::Point_3(x[0], x[1], x[2]);
        k[i] = same_lift ? k0 : k0 + Offset(m[0], m[1], m[2]);
      }
      bool any_long = false;
      for (std::size_t i = 0; i < 4; ++i)
        for (std::size_t j = i + 1; j < 4; ++j)
          any_long = any_long || exact.is_long_edge(Ek::Point_3(p[i].x(), p[i].y(), p[i].z()), k[i],
                                                    Ek::Point_3(p[j].x(), p[j].y(), p[j].z()), k[j]);
      const std::array<const Ik::Point_3*, 4> pp = {&p[0], &p[1], &p[2], &p[3]};
      const bool by_lifts = fast.surely_no_long_edge(pp, k);
      const bool by_box = same_lift && fast.surely_no_long_edge(p[0], p[1], p[2], p[3]);
      ASSERT_FALSE(any_long && (by_lifts || by_box)) << "a long edge certified absent, c = " << c;
      certified += by_lifts || by_box;
      if (size < 0.32 * c / std::sqrt(6.0)) {
        ++short_cells;
        short_certified += by_lifts;
      }
    }
    // At the threshold itself: one edge exactly c/√6 long (long), and one ulp shorter (not).
    if (c == 3.0) {
      const Ik::Point_3 o(0, 0, 0), at(0.5, 0.5, 1.0), in(0.5, 0.5, std::nextafter(1.0, 0.0));
      const std::array<const Ik::Point_3*, 4> on = {&o, &at, &o, &o}, below = {&o, &in, &o, &o};
      EXPECT_FALSE(fast.surely_no_long_edge(on, {Offset(), Offset(), Offset(), Offset()}));
      EXPECT_FALSE(fast.surely_no_long_edge(below, {Offset(), Offset(), Offset(), Offset()})); // too close to tell
      // Within r of a vertex: edges up to 2r, certified while 24·r² < c² = 9.
      EXPECT_FALSE(fast.surely_no_long_edge_within(0.376));
      EXPECT_TRUE(fast.surely_no_long_edge_within(0.37));
    }
  }
  EXPECT_GT(certified, 0);
  EXPECT_EQ(short_certified, short_cells) << "a short cell (edges below a third of the threshold) not certified";
}

} // namespace

} // namespace p3dt_test::lifted_predicates_tests
