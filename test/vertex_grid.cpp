// The start vertices of the walks without a hint (internal/Vertex_grid.h):
//  * the grid has about n/4 buckets per point count n it was sized for, in any box;
//  * each bucket holds, of the vertices noted in it, the one nearest to its centre, whatever
//    the order of the notes, and near(q) gives it for every q in the bucket (null if none);
//  * forget() empties a bucket only when it holds the vertex forgotten; renote() starts over
//    from the vertices given.
// The buckets and distances are recomputed here from the definition, in exact arithmetic.

#include "support/p3dt_helpers.h"

#include <p3dt/internal/Vertex_grid.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <random>
#include <vector>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::vertex_grid_tests {

namespace {

using Grid = p3dt::internal::Vertex_grid<T::Vertex_handle>;

struct Box {
  std::array<double, 3> lo, c;
};

// The bucket of p (per axis floor((p - lo) / c * m), clamped) and its squared distance to the
// bucket's centre in bucket widths, exactly.
struct Place {
  std::array<int, 3> cell;
  Exact off_centre;
};
Place place(const Point_3& p, const Box& b, int m) {
  Place r{{0, 0, 0}, Exact(0)};
  for (int a = 0; a < 3; ++a) {
    const Exact t = (Exact(p[a]) - Exact(b.lo[std::size_t(a)])) / Exact(b.c[std::size_t(a)]) * Exact(m);
    int i = int(std::floor(CGAL::to_double(t)));
    if (Exact(i) > t) --i; // to_double may round up to the next integer
    if (Exact(i + 1) <= t) ++i;
    i = std::max(0, std::min(m - 1, i));
    r.cell[std::size_t(a)] = i;
    const Exact d = t - Exact(i) - Exact(1, 2);
    r.off_centre += d * d;
  }
  return r;
}

std::vector<Point_3> box_points(std::size_t n, const Box& b, std::uint32_t seed) {
  return random_dyadic_box_points(n, b.lo, b.c, seed);
}

// Every query's near() is the vertex of its bucket nearest to the centre (up to the float the
// grid keeps its distances in), or null when no vertex lies in the bucket.
void expect_nearest_to_centres(const Grid& g, const T& t, const Box& b, std::uint32_t seed) {
  const int m = g.per_axis();
  ASSERT_GT(m, 0);
  std::map<std::array<int, 3>, std::vector<std::pair<Exact, T::Vertex_handle>>> in_bucket;
  for (auto v = t.vertices_begin(); v != t.vertices_end(); ++v) {
    const Place pl = place(v->point(), b, m);
    in_bucket[pl.cell].push_back({pl.off_centre, v});
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (int k = 0; k < 3000; ++k) {
    const Point_3 q(b.lo[0] + b.c[0] * u(rng), b.lo[1] + b.c[1] * u(rng), b.lo[2] + b.c[2] * u(rng));
    const auto it = in_bucket.find(place(q, b, m).cell);
    const T::Vertex_handle got = g.near(q);
    if (it == in_bucket.end()) {
      EXPECT_EQ(got, T::Vertex_handle()) << "a vertex for an empty bucket";
      continue;
    }
    ASSERT_NE(got, T::Vertex_handle()) << "no vertex for a bucket that has " << it->second.size();
    const auto best = std::min_element(it->second.begin(), it->second.end(),
                                       [](const auto& x, const auto& y) { return x.first < y.first; });
    const auto mine = std::find_if(it->second.begin(), it->second.end(),
                                   [&](const auto& x) { return x.second == got; });
    ASSERT_NE(mine, it->second.end()) << "near() gave a vertex of another bucket";
    EXPECT_EQ(float(CGAL::to_double(mine->first)), float(CGAL::to_double(best->first)))
        << "not the vertex nearest to the bucket's centre";
  }
}

TEST(VertexGrid, BucketsKeepTheVertexNearestToTheirCentre) {
  for (const Box& b : {Box{{0, 0, 0}, {1, 1, 1}}, Box{{-50, -50, -50}, {100, 100, 100}},
                       Box{{2, -1, 0.5}, {1, 2, 1.5}}}) {
    for (std::size_t n : {std::size_t(40), std::size_t(3000)}) {
      const std::vector<Point_3> pts = box_points(n, b, 11u + std::uint32_t(n));
      T t(T::Iso_cuboid(b.lo[0], b.lo[1], b.lo[2], b.lo[0] + b.c[0], b.lo[1] + b.c[1], b.lo[2] + b.c[2]));
      t.insert(pts.begin(), pts.end());
      Grid g;
      g.set_domain(b.lo, b.c);
      g.reserve_for(n, Grid::most_per_bucket_unhinted, t.vertices_begin(), t.vertices_end());
      EXPECT_EQ(g.per_axis(), std::max(1, int(std::cbrt(double(n) / 4.0)))) << "grid size for " << n;
      expect_nearest_to_centres(g, t, b, 5u);

      // The same vertices noted in the reverse order: the same choice.
      std::vector<T::Vertex_handle> vs;
      for (auto v = t.vertices_begin(); v != t.vertices_end(); ++v) vs.push_back(v);
      Grid r;
      r.set_domain(b.lo, b.c);
      r.reserve_for(n, Grid::most_per_bucket_unhinted, t.vertices_end(), t.vertices_end()); // sized, empty
      for (auto v = vs.rbegin(); v != vs.rend(); ++v) r.note((*v)->point(), *v);
      expect_nearest_to_centres(r, t, b, 5u);
    }
  }
}

// The grid grows, to about 4 vertices per bucket, only past `most` per bucket, and only when
// that makes it finer; the vertices it is refilled from are noted again.
TEST(VertexGrid, GrowsPastTheMostPerBucket) {
  const Box b{{0, 0, 0}, {1, 1, 1}};
  const std::vector<Point_3> pts = box_points(300, b, 5u);
  T t(T::Iso_cuboid(0, 0, 0, 1, 1, 1));
  t.insert(pts.begin(), pts.end());
  Grid g;
  g.set_domain(b.lo, b.c);
  EXPECT_EQ(g.per_axis(), 0);
  g.reserve_for(36, 8, t.vertices_begin(), t.vertices_end());
  EXPECT_EQ(g.per_axis(), 2); // cbrt(36 / 4)
  g.reserve_for(64, 8, t.vertices_begin(), t.vertices_end());
  EXPECT_EQ(g.per_axis(), 2) << "8 per bucket is not more than 8";
  g.reserve_for(107, 8, t.vertices_begin(), t.vertices_end());
  EXPECT_EQ(g.per_axis(), 2) << "107 points give no finer grid than 2 per axis";
  g.reserve_for(250, 32, t.vertices_begin(), t.vertices_end());
  EXPECT_EQ(g.per_axis(), 2) << "250 points are not more than 32 per bucket";
  g.reserve_for(112, 8, t.vertices_begin(), t.vertices_end());
  EXPECT_EQ(g.per_axis(), 3);
  expect_nearest_to_centres(g, t, b, 5u);
  g.reserve_for(300, 32, t.vertices_begin(), t.vertices_end());
  EXPECT_EQ(g.per_axis(), 3) << "300 points in 27 buckets are fewer than 32 per bucket";
  g.reserve_for(300, 8, t.vertices_begin(), t.vertices_end());
  EXPECT_EQ(g.per_axis(), 4); // cbrt(75)
  expect_nearest_to_centres(g, t, b, 5u);
}

TEST(VertexGrid, ForgetAndRenote) {
  const Box b{{0, 0, 0}, {1, 1, 1}};
  const std::vector<Point_3> pts = box_points(2000, b, 3u);
  T t(T::Iso_cuboid(0, 0, 0, 1, 1, 1));
  t.insert(pts.begin(), pts.end());
  Grid g;
  g.set_domain(b.lo, b.c);
  g.reserve_for(t.number_of_vertices(), Grid::most_per_bucket_unhinted, t.vertices_begin(), t.vertices_end());
  std::size_t held = 0, others = 0;
  for (auto v = t.vertices_begin(); v != t.vertices_end(); ++v) {
    const Point_3 p = v->point();
    const T::Vertex_handle before = g.near(p);
    g.forget(p, v);
    if (before == T::Vertex_handle(v)) {
      ++held;
      EXPECT_EQ(g.near(p), T::Vertex_handle()) << "the holder forgotten, the bucket still answers";
      g.note(p, v);
      EXPECT_EQ(g.near(p), T::Vertex_handle(v)) << "a vertex noted in an empty bucket is not kept";
    } else {
      ++others;
      EXPECT_EQ(g.near(p), before) << "forgetting a vertex the bucket does not hold changed it";
    }
  }
  EXPECT_GT(held, 0u);
  EXPECT_GT(others, 0u);
  // One forget() per vertex reaches every bucket's holder: every bucket is empty then, and
  // renote() fills them again by the same rule.
  for (auto v = t.vertices_begin(); v != t.vertices_end(); ++v) g.forget(v->point(), v);
  for (auto v = t.vertices_begin(); v != t.vertices_end(); ++v)
    EXPECT_EQ(g.near(v->point()), T::Vertex_handle()) << "a forgotten vertex is still held";
  g.renote(t.vertices_begin(), t.vertices_end());
  expect_nearest_to_centres(g, t, b, 9u);
}

} // namespace

} // namespace p3dt_test::vertex_grid_tests
