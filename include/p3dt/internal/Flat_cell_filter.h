// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// A floating-point filter for a pass that asks, of one cell whose four points are at the same
// lift (a "flat" cell: all offsets equal), its orientation and on which side of its
// circumsphere a few query points lie (the bulk update's pass over all cells: each cell tests
// two of its facets on average). What depends on the cell alone is computed once:
//   a, b, c = p1 - p0, p2 - p0, p3 - p0,   O = a·(b×c),
//   N = |a|²(b×c) + |b|²(c×a) + |c|²(a×b)   (so N/(2O) is the circumcentre minus p0),
// and then, for a query q with d = q - p0, F = N·d - O·|d|² has the sign of CGAL's
// side_of_oriented_sphere(p0, p1, p2, p3, q) (positive: inside the sphere of a positively
// oriented cell), and O the sign of orientation(p0, p1, p2, p3).
//
// Error bounds (forward analysis, standard model; u = 2^-53, γ_k = ku/(1-ku)). Expanded in the
// exact coordinate differences, each monomial of O is carried through at most 8 roundings (one
// per difference in it, 5 operations) and each of F through at most 17 (5 + 12), so
// |fl(O) - O| ≤ γ_8·O⁺ and |fl(F) - F| ≤ γ_17·F⁺, where O⁺, F⁺ are the sums of the monomials'
// absolute values. With D ≥ every |difference|, O⁺ ≤ 6D³ and F⁺ ≤ 72D⁵, so the errors are below
// 5.33e-15·D³ and 1.36e-13·D⁵; the filters use 6e-15 and 1.5e-13, which also cover the
// rounding of D (computed from rounded differences) and of its powers. Only 1e-50 < D < 1e50 is
// decided: then nothing overflows, and the absolute error of an underflowing product
// (≤ 2^-1075, times at most 72·max(1, D)⁴ downstream) is negligible against the bounds. A value
// within its bound is reported as 0, "not decided": the caller asks the exact predicate. A
// nonzero answer is exact.
#ifndef P3DT_INTERNAL_FLAT_CELL_FILTER_H
#define P3DT_INTERNAL_FLAT_CELL_FILTER_H

#include <CGAL/number_utils.h>

#include <cmath>

namespace p3dt {
namespace internal {

class Flat_cell_filter {
public:
  /// Takes the cell's four points, whose coordinates must be doubles (the bounds assume exact
  /// inputs).
  template <class Point>
  void set(const Point& p0, const Point& p1, const Point& p2, const Point& p3) {
    for (int j = 0; j < 3; ++j) {
      o_[j] = CGAL::to_double(p0[j]);
      a_[j] = CGAL::to_double(p1[j]) - o_[j];
      b_[j] = CGAL::to_double(p2[j]) - o_[j];
      c_[j] = CGAL::to_double(p3[j]) - o_[j];
    }
    double bc[3], ca[3], ab[3];
    cross(b_, c_, bc);
    cross(c_, a_, ca);
    cross(a_, b_, ab);
    const double la = dot(a_, a_), lb = dot(b_, b_), lc = dot(c_, c_);
    for (int j = 0; j < 3; ++j) n_[j] = la * bc[j] + lb * ca[j] + lc * ab[j];
    vol_ = dot(a_, bc);
    d_ = 0;
    for (int j = 0; j < 3; ++j) d_ = max_abs(max_abs(max_abs(d_, a_[j]), b_[j]), c_[j]);
  }

  /// The largest |coordinate difference| of p1, p2, p3 from p0, as computed (the exact ones are
  /// at most a factor 1 + 2^-52 larger).
  double reach() const { return d_; }

  /// The sign of the cell's orientation, or 0 if the filter cannot tell.
  int orientation() const {
    if (!(d_ > 1e-50 && d_ < 1e50)) return 0;
    const double bound = 6e-15 * (d_ * d_ * d_);
    return vol_ > bound ? 1 : (vol_ < -bound ? -1 : 0);
  }

  /// The sign of side_of_oriented_sphere(p0, p1, p2, p3, q), or 0 if the filter cannot tell.
  template <class Point>
  int side_of_oriented_sphere(const Point& q) const {
    double d[3], m = d_;
    for (int j = 0; j < 3; ++j) {
      d[j] = CGAL::to_double(q[j]) - o_[j];
      m = max_abs(m, d[j]);
    }
    if (!(m > 1e-50 && m < 1e50)) return 0;
    const double f = dot(n_, d) - vol_ * dot(d, d);
    const double m2 = m * m;
    const double bound = 1.5e-13 * (m2 * m2 * m);
    return f > bound ? 1 : (f < -bound ? -1 : 0);
  }

private:
  static void cross(const double* x, const double* y, double* r) {
    r[0] = x[1] * y[2] - x[2] * y[1];
    r[1] = x[2] * y[0] - x[0] * y[2];
    r[2] = x[0] * y[1] - x[1] * y[0];
  }
  // max(m, |x|) without std::fmax, which is a library call (it must handle NaN; there is
  // none here: with a NaN, every comparison below is false and nothing is decided).
  static double max_abs(double m, double x) {
    const double a = std::fabs(x);
    return a > m ? a : m;
  }
  static double dot(const double* x, const double* y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; }

  double o_[3] = {0, 0, 0}, a_[3] = {0, 0, 0}, b_[3] = {0, 0, 0}, c_[3] = {0, 0, 0}, n_[3] = {0, 0, 0};
  double vol_ = 0, d_ = 0;
};

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_FLAT_CELL_FILTER_H
