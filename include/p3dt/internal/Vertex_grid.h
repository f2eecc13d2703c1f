// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// Where to start a walk when the caller gives no hint: a regular grid over the domain whose
// buckets each remember one vertex inserted there, the one nearest to the bucket's centre (a
// query anywhere in the bucket is then closer to it on average than to a random vertex of the
// bucket, so the walks are shorter). A walk from that vertex is short, so one-by-one insertion in random order and point
// location cost O(1) walking steps on reasonable inputs without a Delaunay hierarchy. The grid
// is a contiguous array (no map), rebuilt with about 4 vertices per bucket when they become
// more than 8 per bucket (32 while the caller gives hints), and only ever holds original
// vertices, which no switch between the covering and the 1-sheeted torus invalidates.
#ifndef P3DT_INTERNAL_VERTEX_GRID_H
#define P3DT_INTERNAL_VERTEX_GRID_H

#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace p3dt {
namespace internal {

template <class Vertex_handle>
class Vertex_grid {
public:
  /// The most vertices per bucket before the grid grows: few while it places the walks of
  /// insertions without a hint, more while the caller's hints do (a range insertion: the grid
  /// then only serves later calls, and its memory stays small).
  static constexpr std::size_t most_per_bucket_unhinted = 8;
  static constexpr std::size_t most_per_bucket_hinted = 32;
  void clear() {
    buckets_.clear();
    per_axis_ = 0;
  }

  /// Sets the domain's lower corner and edge lengths (the grid keeps its size).
  void set_domain(const std::array<double, 3>& lo, const std::array<double, 3>& c) {
    lo_ = lo;
    c_ = c;
  }

  /// Grows the grid for n vertices if they are more than `most` per bucket, to about 4 per
  /// bucket, refilling it from [first, last) (the original vertices). Amortised O(1) per
  /// insertion.
  template <class VertexIt>
  void reserve_for(std::size_t n, std::size_t most, VertexIt first, VertexIt last) {
    if (per_axis_ != 0 && buckets_.size() * most >= n) return;
    const int per_axis = std::max(1, std::min(512, int(std::cbrt(double(n) / 4.0))));
    if (per_axis == per_axis_) return; // too few more points for a finer grid
    // Allocate first: if that throws, the grid is as it was.
    std::vector<Bucket> buckets(std::size_t(per_axis) * std::size_t(per_axis) * std::size_t(per_axis));
    buckets_.swap(buckets);
    per_axis_ = per_axis;
    for (; first != last; ++first)
      if (first->copy_index() == 0) note(first->point(), first);
  }

  /// Refills the grid (same size) after points moved: no allocation.
  template <class VertexIt>
  void renote(VertexIt first, VertexIt last) noexcept {
    std::fill(buckets_.begin(), buckets_.end(), Bucket());
    for (; first != last; ++first)
      if (first->copy_index() == 0) note(first->point(), first);
  }

  /// Offers v, at point p, to its bucket, which keeps the vertex nearest to its centre.
  template <class Point>
  void note(const Point& p, Vertex_handle v) {
    if (per_axis_ == 0) return;
    float d2;
    Bucket& b = buckets_[bucket(p, d2)];
    if (b.vertex == Vertex_handle() || d2 <= b.off_centre) {
      b.vertex = v;
      b.off_centre = d2;
    }
  }

  /// Forgets v (at point p), which is about to be removed or moved.
  template <class Point>
  void forget(const Point& p, Vertex_handle v) {
    if (per_axis_ == 0) return;
    float d2;
    Bucket& b = buckets_[bucket(p, d2)];
    if (b.vertex == v) b = Bucket();
  }

  /// Buckets per axis (0: no grid yet).
  int per_axis() const { return per_axis_; }

  /// A vertex inserted near p, or a null handle.
  template <class Point>
  Vertex_handle near(const Point& p) const {
    float d2;
    return per_axis_ == 0 ? Vertex_handle() : buckets_[bucket(p, d2)].vertex;
  }

private:
  struct Bucket {
    Vertex_handle vertex = Vertex_handle();
    float off_centre = 0; // squared distance of vertex to the centre, in bucket widths
  };

  // The bucket of p, and p's squared distance to its centre in bucket widths (only a choice
  // between vertices depends on it: rounding does no harm).
  template <class Point>
  std::size_t bucket(const Point& p, float& off_centre) const {
    std::size_t index = 0;
    double d2 = 0;
    for (int a = 2; a >= 0; --a) {
      const double t = (CGAL::to_double(p[a]) - lo_[std::size_t(a)]) / c_[std::size_t(a)] * per_axis_;
      int i = int(t);
      i = std::max(0, std::min(per_axis_ - 1, i)); // rounding may push a point to the edge
      const double d = t - double(i) - 0.5;
      d2 += d * d;
      index = index * std::size_t(per_axis_) + std::size_t(i);
    }
    off_centre = float(d2);
    return index;
  }

  std::vector<Bucket> buckets_;
  int per_axis_ = 0;
  std::array<double, 3> lo_{{0, 0, 0}};
  std::array<double, 3> c_{{1, 1, 1}};
};

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_VERTEX_GRID_H
