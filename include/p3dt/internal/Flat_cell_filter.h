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
// rounding of D and of its powers. D is the largest length among a, b, c (and d), from the
// squared lengths the determinants need anyway: it bounds every coordinate, at one square root
// instead of nine absolute values. Only 1e-50 < D < 1e50 is
// decided: then nothing overflows, and the absolute error of an underflowing product
// (≤ 2^-1075, times at most 72·max(1, D)⁴ downstream) is negligible against the bounds. A value
// within its bound is reported as 0, "not decided": the caller asks the exact predicate. A
// nonzero answer is exact.
//
// A cell across the domain's faces (vertices at different lifts k_i, edge lengths c) is taken
// the same way, on the differences of its lifted points: (p_i − p_0) + (k_i − k_0)·c. Along an
// axis where the lifts differ, a difference costs three roundings of terms up to |t1| + |t2|
// (the two summands), not of the difference, so its error E ≤ 4u(|t1| + |t2| + |d̃|) is
// bounded apart; with E on every entry, each monomial of O moves by at most (D+E)³ − D³ ≤
// 3E(D+E)² and each of F by at most 5E(D+E)⁴, and the bounds above grow by 18E(D+E)² and
// 360E(D+E)⁴ (used with 1% to spare for their own rounding). Where the lifts agree, E = 0.
#ifndef P3DT_INTERNAL_FLAT_CELL_FILTER_H
#define P3DT_INTERNAL_FLAT_CELL_FILTER_H

#include <CGAL/number_utils.h>

#include <array>
#include <cmath>
#include <cstddef>

#ifndef P3DT_ALWAYS_INLINE // inline, also where the compiler would keep a call
#if defined(__GNUC__)
#define P3DT_ALWAYS_INLINE inline __attribute__((always_inline))
#elif defined(_MSC_VER)
#define P3DT_ALWAYS_INLINE __forceinline
#else
#define P3DT_ALWAYS_INLINE inline
#endif
#endif

namespace p3dt {
namespace internal {

class Flat_cell_filter {
public:
  /// Without the domain's edge lengths, a query at another lift than the cell's is not decided.
  Flat_cell_filter() = default;
  /// With the domain's edge lengths (doubles, as the coordinates), for cells and queries at
  /// any lifts.
  template <class Edges>
  explicit Flat_cell_filter(const Edges& edge) {
    for (int j = 0; j < 3; ++j) edge_[j] = CGAL::to_double(edge[std::size_t(j)]);
  }

  /// Takes the cell's four points, all at lift 0, whose coordinates must be doubles (the
  /// bounds assume exact inputs).
  template <class Point>
  void set(const Point& p0, const Point& p1, const Point& p2, const Point& p3) {
    for (int j = 0; j < 3; ++j) {
      o_[j] = CGAL::to_double(p0[j]);
      a_[j] = CGAL::to_double(p1[j]) - o_[j];
      b_[j] = CGAL::to_double(p2[j]) - o_[j];
      c_[j] = CGAL::to_double(p3[j]) - o_[j];
      k0_[j] = 0;
    }
    e_ = 0;
    finish();
  }

  /// Takes a cell whose vertex i is p[i] at lift k[i].
  template <class Point, class Offset>
  void set(const std::array<const Point*, 4>& p, const std::array<Offset, 4>& k) {
    for (int j = 0; j < 3; ++j) {
      o_[j] = CGAL::to_double((*p[0])[j]);
      k0_[j] = k[0][j];
    }
    e_ = max(difference(*p[1], k[1], a_), max(difference(*p[2], k[2], b_), difference(*p[3], k[3], c_)));
    finish();
  }

  /// A bound on the squared distances of p1, p2, p3 from p0 (of the lifted points), as
  /// computed: the exact ones are at most a factor 1 + 2^-50 larger.
  double squared_reach() const {
    if (e_ == 0) return d2_;
    const double r = d_ + 1.7321 * e_; // an error e on each coordinate: √3·e on the length
    return r * r;
  }

  /// The sign of the cell's orientation, or 0 if the filter cannot tell.
  int orientation() const {
    if (!(d_ > 1e-50 && d_ < 1e50)) return 0;
    double bound = 6e-15 * (d_ * d_ * d_);
    if (e_ != 0) bound += 18.2 * e_ * ((d_ + e_) * (d_ + e_));
    return vol_ > bound ? 1 : (vol_ < -bound ? -1 : 0);
  }

  /// The sign of side_of_oriented_sphere(p0, p1, p2, p3, q), or 0 if the filter cannot tell
  /// (q at the lift of p0).
  template <class Point>
  int side_of_oriented_sphere(const Point& q) const {
    double d[3];
    for (int j = 0; j < 3; ++j) d[j] = CGAL::to_double(q[j]) - o_[j];
    return side(d, e_);
  }

  /// The same for the query q at lift kq.
  template <class Point, class Offset>
  int side_of_oriented_sphere(const Point& q, const Offset& kq) const {
    double d[3];
    const double e = difference(q, kq, d);
    return side(d, e > e_ ? e : e_);
  }

private:
  // The rest of set(): what the queries share. Inlined by force: GCC keeps it a call (two
  // set()s use it), and the bulk update's pass runs it once per cell.
  P3DT_ALWAYS_INLINE void finish() {
    double bc[3], ca[3], ab[3];
    cross(b_, c_, bc);
    cross(c_, a_, ca);
    cross(a_, b_, ab);
    const double la = dot(a_, a_), lb = dot(b_, b_), lc = dot(c_, c_);
    for (int j = 0; j < 3; ++j) n_[j] = la * bc[j] + lb * ca[j] + lc * ab[j];
    vol_ = dot(a_, bc);
    d2_ = max(la, max(lb, lc));
    // A NaN entry (lifts without edge lengths) makes vol_ NaN but may be skipped by max: then
    // D is NaN too, and nothing is decided or certified.
    if (!(vol_ == vol_)) d2_ = std::nan("");
    d_ = std::sqrt(d2_);
  }

  // The sign of F for the query's difference d, whose entries (and the cell's) err by at most e.
  int side(const double* d, double e) const {
    const double dd = dot(d, d);
    const double m2 = max(d2_, dd), m = std::sqrt(m2);
    if (!(m > 1e-50 && m < 1e50)) return 0;
    const double f = dot(n_, d) - vol_ * dd;
    double bound = 1.5e-13 * (m2 * m2 * m);
    if (e != 0) {
      const double w = (m + e) * (m + e);
      bound += 364 * e * (w * w);
    }
    return f > bound ? 1 : (f < -bound ? -1 : 0);
  }

  // d = (q − p0) + (kq − k0)·edge, lifted (only along the axes where the lifts differ); returns
  // the bound on its entries' extra error (0 where the lifts agree: that rounding is counted in
  // the γ's).
  template <class Point, class Offset>
  double difference(const Point& q, const Offset& kq, double* d) const {
    constexpr double u = 1.0 / 9007199254740992.0; // 2^-53
    double e = 0;
    for (int j = 0; j < 3; ++j) {
      const double t1 = CGAL::to_double(q[j]) - o_[j];
      const int dk = kq[j] - k0_[j];
      if (dk == 0) {
        d[j] = t1;
        continue;
      }
      const double t2 = double(dk) * edge_[j];
      d[j] = t1 + t2;
      e = max(e, 4 * u * (std::fabs(t1) + std::fabs(t2) + std::fabs(d[j])));
    }
    return e;
  }

  static void cross(const double* x, const double* y, double* r) {
    r[0] = x[1] * y[2] - x[2] * y[1];
    r[1] = x[2] * y[0] - x[0] * y[2];
    r[2] = x[0] * y[1] - x[1] * y[0];
  }
  // Without std::fmax, a library call (for its NaN rules; where a NaN can come, the callers
  // see to it).
  static double max(double x, double y) { return x > y ? x : y; }
  static double dot(const double* x, const double* y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; }

  double o_[3] = {0, 0, 0}, a_[3] = {0, 0, 0}, b_[3] = {0, 0, 0}, c_[3] = {0, 0, 0}, n_[3] = {0, 0, 0};
  double vol_ = 0, d_ = 0, d2_ = 0; // D and D²
  double e_ = 0;                    // the lifted differences' extra error (0 if flat)
  // Unknown edge lengths are NaN: a difference across lifts is then NaN and nothing decided.
  double edge_[3] = {std::nan(""), std::nan(""), std::nan("")};
  int k0_[3] = {0, 0, 0};
};

/// The same test for one query, when nothing is shared: the sign of
/// side_of_oriented_sphere(p0, p1, p2, p3, q) (doubles), or 0 if it cannot tell. F is evaluated
/// as la(b×c)·d + lb(c×a)·d + lc(a×b)·d − O·|d|², with the same 17 roundings per monomial at
/// most, so the same bound holds. About 90 flops, 160 instructions in all (callgrind), against
/// 195 for CGAL's semi-static filter, which also sorts the coordinates' ranges.
template <class Point>
int filtered_side_of_oriented_sphere(const Point& p0, const Point& p1, const Point& p2, const Point& p3,
                                     const Point& q) {
  const double ox = CGAL::to_double(p0[0]), oy = CGAL::to_double(p0[1]), oz = CGAL::to_double(p0[2]);
  const double ax = CGAL::to_double(p1[0]) - ox, ay = CGAL::to_double(p1[1]) - oy, az = CGAL::to_double(p1[2]) - oz;
  const double bx = CGAL::to_double(p2[0]) - ox, by = CGAL::to_double(p2[1]) - oy, bz = CGAL::to_double(p2[2]) - oz;
  const double cx = CGAL::to_double(p3[0]) - ox, cy = CGAL::to_double(p3[1]) - oy, cz = CGAL::to_double(p3[2]) - oz;
  const double dx = CGAL::to_double(q[0]) - ox, dy = CGAL::to_double(q[1]) - oy, dz = CGAL::to_double(q[2]) - oz;
  const double la = ax * ax + ay * ay + az * az, lb = bx * bx + by * by + bz * bz;
  const double lc = cx * cx + cy * cy + cz * cz, ld = dx * dx + dy * dy + dz * dz;
  const double bcx = by * cz - bz * cy, bcy = bz * cx - bx * cz, bcz = bx * cy - by * cx;
  const double cax = cy * az - cz * ay, cay = cz * ax - cx * az, caz = cx * ay - cy * ax;
  const double abx = ay * bz - az * by, aby = az * bx - ax * bz, abz = ax * by - ay * bx;
  const double vol = ax * bcx + ay * bcy + az * bcz;
  const double f = la * (bcx * dx + bcy * dy + bcz * dz) + lb * (cax * dx + cay * dy + caz * dz) +
                   lc * (abx * dx + aby * dy + abz * dz) - vol * ld;
  const double x = la > lb ? la : lb, y = lc > ld ? lc : ld;
  const double m2 = x > y ? x : y; // D²
  // |F| > 1.5e-13·D⁵ compared squared (no square root): for 1e-28 < D < 1e30 neither side
  // overflows, the bound stays in the normal range (a square below it may not: it is then
  // below it anyway), and the few roundings of the squares are far inside the bound's 10% of
  // slack (1.36e-13 needed). (Down to D = 1e-30 the bound, 2.25e-26·D¹⁰, would underflow.)
  if (!(m2 > 1e-56 && m2 < 1e60)) return 0; // also NaN
  const double m4 = m2 * m2;
  return f * f > 2.25e-26 * (m4 * m4 * m2) ? (f > 0 ? 1 : -1) : 0;
}

/// The signs of orientation(p with p[j] replaced by e) for j = 0..3 except `skip` (doubles),
/// or 0 where the filter cannot tell (entry `skip` is 0): a flip's test of where the segment
/// from p[skip] to e crosses the plane of each facet through it. With r_m = p[m] − e the four
/// are [r1 r2 r3], −[r0 r2 r3], [r0 r1 r3], −[r0 r1 r2] ([x y z] = x·(y×z), the
/// orientation's determinant translated by −e and expanded along e's row), each evaluated like
/// the cell orientation O above from exact differences, so |error| ≤ 5.33e-15·D³ with D the
/// longest r_m; |[x y z]| > 6e-15·D³ is compared squared, for 1e-28 < D < 1e30 (no overflow,
/// the bound in the normal range).
template <class Point>
std::array<int, 4> filtered_orientations_with_apex(const std::array<const Point*, 4>& p, const Point& e, int skip) {
  double r[4][3];
  double d2 = 0;
  for (int m = 0; m < 4; ++m) {
    for (int j = 0; j < 3; ++j) r[m][j] = CGAL::to_double((*p[m])[j]) - CGAL::to_double(e[j]);
    const double l = r[m][0] * r[m][0] + r[m][1] * r[m][1] + r[m][2] * r[m][2];
    d2 = l > d2 ? l : d2;
  }
  std::array<int, 4> s = {0, 0, 0, 0};
  if (!(d2 > 1e-56 && d2 < 1e60)) return s; // also NaN
  const double bound = 3.6e-29 * (d2 * d2 * d2);
  auto triple = [&](int a, int b, int c) {
    return r[a][0] * (r[b][1] * r[c][2] - r[b][2] * r[c][1]) + r[a][1] * (r[b][2] * r[c][0] - r[b][0] * r[c][2]) +
           r[a][2] * (r[b][0] * r[c][1] - r[b][1] * r[c][0]);
  };
  static constexpr int others[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  for (int j = 0; j < 4; ++j) {
    if (j == skip) continue;
    const double t = (j & 1) ? -triple(others[j][0], others[j][1], others[j][2])
                             : triple(others[j][0], others[j][1], others[j][2]);
    s[std::size_t(j)] = t * t > bound ? (t > 0 ? 1 : -1) : 0;
  }
  return s;
}

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_FLAT_CELL_FILTER_H
