// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// Exact predicates on lifted points (p, k), standing for p + k∘c with p in the domain, k an
// integer vector and c the domain's edge lengths. One generic adaptor lifts a kernel predicate
// to such arguments, in layers:
//  1. all four (or five) lifts equal: the predicates are invariant under translation, so the
//     kernel's own predicate on the untranslated points decides — for EPICK that is its
//     semi-static filter, then intervals, then exact arithmetic (the common case: interior cells
//     of the 1-sheeted torus);
//  2. otherwise interval arithmetic on p + k∘c, each translated coordinate enclosed in an
//     interval (no rounded translate is ever used as if it were exact);
//  3. otherwise exact rationals: p + k∘c computed exactly.
// The lifts are first translated so that the first one is zero: the predicates do not change
// and the intervals stay tight. There is no epsilon anywhere; ties of the in-sphere test are
// broken by the symbolic perturbation of side_of_oriented_sphere_perturbed().
#ifndef P3DT_INTERNAL_LIFTED_PREDICATES_H
#define P3DT_INTERNAL_LIFTED_PREDICATES_H

#include <p3dt/internal/Offset_arithmetic.h>

#include <CGAL/Exact_rational.h>
#include <CGAL/FPU.h>
#include <CGAL/Interval_nt.h>
#include <CGAL/NT_converter.h>
#include <CGAL/Uncertain.h>
#include <CGAL/enum.h>
#include <CGAL/predicates/kernel_ftC3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>

namespace p3dt {
namespace internal {

template <class K>
class Lifted_predicates {
public:
  using Kernel = K;
  using FT = typename K::FT;
  using Point = typename K::Point_3;
  using Interval = CGAL::Interval_nt<false>;
  using Exact = CGAL::Exact_rational;

  Lifted_predicates() { set_edge_lengths({FT(1), FT(1), FT(1)}); }
  explicit Lifted_predicates(const std::array<FT, 3>& c) { set_edge_lengths(c); }

  /// The domain's edge lengths (the translation unit of a lift along each axis).
  void set_edge_lengths(const std::array<FT, 3>& c) {
    c_ = c;
    for (int a = 0; a < 3; ++a) {
      ci_[a] = Interval(CGAL::to_interval(c[a]));
      ce_[a] = CGAL::NT_converter<FT, Exact>()(c[a]);
    }
    const int m = (c[0] <= c[1] && c[0] <= c[2]) ? 0 : (c[1] <= c[2] ? 1 : 2);
    cmin_ = c[m];
    cmin_i_ = ci_[m];
    cmin_e_ = ce_[m];
  }
  const std::array<FT, 3>& edge_lengths() const { return c_; }

  /// Orientation of the lifted tetrahedron (p0,k0)…(p3,k3).
  CGAL::Orientation orientation(const Point& p0, const Offset& k0, const Point& p1, const Offset& k1,
                                const Point& p2, const Offset& k2, const Point& p3,
                                const Offset& k3) const {
    if (k0 == k1 && k0 == k2 && k0 == k3) return K().orientation_3_object()(p0, p1, p2, p3);
    const std::array<const Point*, 4> p = {&p0, &p1, &p2, &p3};
    const std::array<Offset, 4> k = {Offset(), k1 - k0, k2 - k0, k3 - k0};
    if constexpr (std::is_same_v<FT, double>) {
      const int s = semi_static_orientation(p, k);
      if (s != 0) return CGAL::Orientation(s);
    }
    return evaluate(p, k, [](const auto& x) {
      return CGAL::orientationC3(x[0][0], x[0][1], x[0][2], x[1][0], x[1][1], x[1][2], x[2][0],
                                 x[2][1], x[2][2], x[3][0], x[3][1], x[3][2]);
    });
  }

  /// Side of (q,kq) with respect to the sphere through the lifted points, which must be
  /// positively oriented; no perturbation (ON_ORIENTED_BOUNDARY when cospherical).
  CGAL::Oriented_side side_of_oriented_sphere(const Point& p0, const Offset& k0, const Point& p1,
                                              const Offset& k1, const Point& p2, const Offset& k2,
                                              const Point& p3, const Offset& k3, const Point& q,
                                              const Offset& kq) const {
    if (k0 == k1 && k0 == k2 && k0 == k3 && k0 == kq)
      return K().side_of_oriented_sphere_3_object()(p0, p1, p2, p3, q);
    const std::array<const Point*, 5> p = {&p0, &p1, &p2, &p3, &q};
    const std::array<Offset, 5> k = {k0 - kq, k1 - kq, k2 - kq, k3 - kq, Offset()}; // relative to q's
    if constexpr (std::is_same_v<FT, double>) {
      const int s = semi_static_side_of_oriented_sphere(p, k);
      if (s != 0) return CGAL::Oriented_side(s);
    }
    return evaluate(p, k, [](const auto& x) {
      return CGAL::side_of_oriented_sphereC3(x[0][0], x[0][1], x[0][2], x[1][0], x[1][1], x[1][2],
                                             x[2][0], x[2][1], x[2][2], x[3][0], x[3][1], x[3][2],
                                             x[4][0], x[4][1], x[4][2]);
    });
  }

  /// The global order of the symbolic perturbation: lexicographic on the exact lifted
  /// coordinates p + k∘c. Because every p lies in the half-open domain [a, a+c), comparing
  /// a coordinate of two lifts amounts to comparing k first and then p — exact, and
  /// invariant under lattice translations, so all periodic copies of a configuration are
  /// resolved alike and the result does not depend on the insertion order.
  static bool less_lifted(const Point& p, const Offset& kp, const Point& q, const Offset& kq) {
    for (int a = 0; a < 3; ++a) {
      if (kp[a] != kq[a]) return kp[a] < kq[a];
      if (p[a] != q[a]) return p[a] < q[a];
    }
    return false;
  }

  /// In-sphere test made total by the perturbation of Devillers & Teillaud (2003, 2011) on the
  /// order less_lifted(): never returns ON_ORIENTED_BOUNDARY. The points of the cell are
  /// perturbed in decreasing order; the first perturbation whose coefficient (an orientation)
  /// does not vanish decides. p0..p3 must be positively oriented.
  CGAL::Oriented_side side_of_oriented_sphere_perturbed(
      const Point& p0, const Offset& k0, const Point& p1, const Offset& k1, const Point& p2,
      const Offset& k2, const Point& p3, const Offset& k3, const Point& q, const Offset& kq) const {
    const CGAL::Oriented_side s = side_of_oriented_sphere(p0, k0, p1, k1, p2, k2, p3, k3, q, kq);
    if (s != CGAL::ON_ORIENTED_BOUNDARY) return s;

    const std::array<const Point*, 5> p = {&p0, &p1, &p2, &p3, &q};
    const std::array<const Offset*, 5> k = {&k0, &k1, &k2, &k3, &kq};
    std::array<int, 5> rank = {0, 1, 2, 3, 4};
    std::sort(rank.begin(), rank.end(),
              [&](int i, int j) { return less_lifted(*p[i], *k[i], *p[j], *k[j]); });
    // The two largest points suffice (the coefficient of the second one is an orientation of
    // four points that cannot all vanish when p0..p3 are not coplanar).
    for (int r = 4; r > 2; --r) {
      const int i = rank[r];
      if (i == 4) return CGAL::ON_NEGATIVE_SIDE;
      std::array<const Point*, 4> t = {p[0], p[1], p[2], p[3]};
      std::array<const Offset*, 4> tk = {k[0], k[1], k[2], k[3]};
      t[i] = &q;
      tk[i] = &kq;
      const CGAL::Orientation o =
          orientation(*t[0], *tk[0], *t[1], *tk[1], *t[2], *tk[2], *t[3], *tk[3]);
      if (o != CGAL::COPLANAR) return CGAL::Oriented_side(o);
    }
    return CGAL::ON_NEGATIVE_SIDE; // unreachable for a non-degenerate cell
  }

  /// Compares the distances from (q,kq) to (p,kp) and to (r,kr).
  CGAL::Comparison_result compare_distance(const Point& q, const Offset& kq, const Point& p,
                                           const Offset& kp, const Point& r,
                                           const Offset& kr) const {
    if (kq == kp && kq == kr) return K().compare_distance_3_object()(q, p, r);
    const std::array<const Point*, 3> pts = {&q, &p, &r};
    const std::array<Offset, 3> k = {Offset(), kp - kq, kr - kq};
    return evaluate(pts, k, [](const auto& x) {
      return CGAL::cmp_dist_to_pointC3(x[0][0], x[0][1], x[0][2], x[1][0], x[1][1], x[1][2],
                                       x[2][0], x[2][1], x[2][2]);
    });
  }

  /// Six times the signed volume of the lifted tetrahedron, exactly.
  Exact six_times_volume(const Point& p0, const Offset& k0, const Point& p1, const Offset& k1,
                         const Point& p2, const Offset& k2, const Point& p3, const Offset& k3) const {
    const std::array<const Point*, 4> p = {&p0, &p1, &p2, &p3};
    const std::array<Offset, 4> k = {Offset(), k1 - k0, k2 - k0, k3 - k0};
    const auto x = lifted<Exact>(p, k, ce_);
    Exact d[3][3];
    for (int i = 0; i < 3; ++i)
      for (int a = 0; a < 3; ++a) d[i][a] = x[std::size_t(i + 1)][std::size_t(a)] - x[0][std::size_t(a)];
    return d[0][0] * (d[1][1] * d[2][2] - d[1][2] * d[2][1]) - d[0][1] * (d[1][0] * d[2][2] - d[1][2] * d[2][0]) +
           d[0][2] * (d[1][0] * d[2][1] - d[1][1] * d[2][0]);
  }
  /// The domain's edge lengths, exactly.
  const std::array<Exact, 3>& exact_edge_lengths() const { return ce_; }

  /// A quick certificate that no edge of the tetrahedron p0p1p2p3 (all four at the same lift)
  /// is long. First by the reach (below): the squared distances from p0, computed with four
  /// roundings each, are within a factor 1 + 5u of the true ones. Else by the bounding box:
  /// every edge is a diagonal of a sub-box of it, so 6·diag² < c_min² suffices. With u = 2^-53
  /// the computed extents and their sum of squares are within a factor (1 + 12u) of the true
  /// ones; the margin of 64u covers that and the final products. false means "not certified"
  /// (then ask is_long_edge() per edge).
  bool surely_no_long_edge(const Point& p0, const Point& p1, const Point& p2, const Point& p3) const {
    if constexpr (std::is_same_v<FT, double>) {
      constexpr double u = 1.0 / 9007199254740992.0; // 2^-53
      auto squared_distance = [&p0](const Point& q) {
        const double x = q.x() - p0.x(), y = q.y() - p0.y(), z = q.z() - p0.z();
        return x * x + y * y + z * z;
      };
      const double r1 = squared_distance(p1), r2 = squared_distance(p2), r3 = squared_distance(p3);
      const double r = r1 > r2 ? (r1 > r3 ? r1 : r3) : (r2 > r3 ? r2 : r3);
      if (surely_no_long_edge_within(r)) return true; // its margin covers the 5u
      double s = 0;
      for (int a = 0; a < 3; ++a) {
        const double lo = std::min(std::min(p0[a], p1[a]), std::min(p2[a], p3[a]));
        const double hi = std::max(std::max(p0[a], p1[a]), std::max(p2[a], p3[a]));
        s += (hi - lo) * (hi - lo);
      }
      const double rhs = cmin_ * cmin_;
      return rhs > 1e-250 && rhs < 1e250 && 6 * s * (1 + 64 * u) < rhs * (1 - 64 * u);
    } else {
      return false;
    }
  }

  /// A certificate from a bound on the cell's reach: if every vertex lies within distance r
  /// of one of them (r² ≤ r2 exactly), every edge is at most 2r long and 6·|e|² ≤ 24·r2 < c_min²
  /// suffices. The margin (about 45u) covers the rounding of the products and a few roundings
  /// in the caller's r2. false: not certified.
  bool surely_no_long_edge_within(double r2) const {
    if constexpr (std::is_same_v<FT, double>) {
      const double rhs = cmin_ * cmin_;
      return rhs > 1e-250 && rhs < 1e250 && 24 * r2 * (1 + 1e-14) < rhs * (1 - 1e-14);
    } else {
      (void)r2;
      return false;
    }
  }

  /// The same certificate for a cell at any lifts (a cell across the domain's faces): vertex
  /// i's reach from vertex 0 is d = (p_i − p_0) + (k_i − k_0)·c per coordinate, computed with
  /// three roundings as in is_long_edge(), so |d̃| + 4u(|t1| + |t2| + |d̃|) bounds the exact |d|
  /// (and the sum of their squares the squared distance, up to its own roundings).
  bool surely_no_long_edge(const std::array<const Point*, 4>& p, const std::array<Offset, 4>& k) const {
    if constexpr (std::is_same_v<FT, double>) {
      constexpr double u = 1.0 / 9007199254740992.0; // 2^-53
      double r2 = 0;
      for (std::size_t i = 1; i < 4; ++i) {
        double s = 0;
        for (int a = 0; a < 3; ++a) {
          const double t1 = (*p[i])[a] - (*p[0])[a], t2 = double(k[i][a] - k[0][a]) * c_[std::size_t(a)];
          const double d = std::fabs(t1 + t2);
          const double b = d + 4 * u * (std::fabs(t1) + std::fabs(t2) + d);
          s += b * b;
        }
        r2 = s > r2 ? s : r2;
      }
      return surely_no_long_edge_within(r2);
    } else {
      (void)p;
      (void)k;
      return false;
    }
  }

  /// The paper's long edge: |(q,kq) − (p,kp)| ≥ c_min/√6, decided exactly as 6·|d|² ≥ c_min²
  /// (an edge of length exactly c_min/√6 is not "shorter than" the threshold, so it is long).
  bool is_long_edge(const Point& p, const Offset& kp, const Point& q, const Offset& kq) const {
    if constexpr (std::is_same_v<FT, double>) {
      // Semi-static filter. With u = 2^-53, each difference d_a = (q_a - p_a) + dk_a·c_a is
      // computed with three roundings, so |d̃_a − d_a| ≤ e_a = 4u(|q_a − p_a| + |dk_a·c_a| + |d̃_a|).
      // Then |Σd̃² − Σd²| ≤ Σ(2|d̃_a|e_a + e_a²), and the final products and sum add at most
      // 8u(6Σd̃² + c_min²) to the comparison. Outside that margin the double answer is exact.
      constexpr double u = 1.0 / 9007199254740992.0; // 2^-53
      double s = 0, e = 0;
      for (int a = 0; a < 3; ++a) {
        const double t1 = q[a] - p[a], t2 = double(kq[a] - kp[a]) * c_[a], d = t1 + t2;
        const double ea = 4 * u * (std::fabs(t1) + std::fabs(t2) + std::fabs(d));
        s += d * d;
        e += 2 * std::fabs(d) * ea + ea * ea;
      }
      const double lhs = 6 * s, rhs = cmin_ * cmin_;
      const double margin = 6 * e + 8 * u * (lhs + rhs);
      const bool in_range = rhs > 1e-250 && rhs < 1e250 && lhs < 1e250; // no under/overflow
      if (in_range && lhs - rhs > margin) return true;
      if (in_range && rhs - lhs > margin) return false;
    }
    const std::array<const Point*, 2> pts = {&p, &q};
    const std::array<Offset, 2> k = {Offset(), kq - kp};
    {
      CGAL::Protect_FPU_rounding<true> guard;
      const auto x = lifted<Interval>(pts, k, ci_);
      const CGAL::Uncertain<bool> r = squared_length_times_six(x) >= cmin_i_ * cmin_i_;
      if (CGAL::is_certain(r)) return CGAL::get_certain(r);
    }
    const auto x = lifted<Exact>(pts, k, ce_);
    return squared_length_times_six(x) >= cmin_e_ * cmin_e_;
  }

private:
  // ---- Semi-static filters for lifts that differ (double coordinates only) ----------------
  //
  // With u = 2^-53, a difference of lifted points d = (p_i − p_j) + (k_i − k_j)·c costs three
  // roundings, so the computed d̃ is within e = 2.0001·u·(|p_i − p_j| + |(k_i − k_j)·c|) of
  // the exact d (each rounding errs by at most u times its result, and the result of the last
  // one is at most the sum of the two magnitudes). With D ≥ |d̃| and E ≥ e over all entries:
  //  * orientation = det(d1, d2, d3). Each of the 6 products of its expansion moves by at most
  //    (D+E)^3 − D^3 when the entries move by E, and evaluating it in double errs by at most
  //    16·u·D^3 (a generous count of the roundings of a 3×3 cofactor expansion);
  //  * in-sphere = the 4×4 determinant of rows (d, |d|²), d relative to the query, in CGAL's row
  //    order. With W ≥ |d̃|² and Ew bounding the error of the last column (perturbation
  //    3(2DE + E²) plus 4u·W for its own roundings), each of the 24 products moves by at most
  //    (D+E)^3(W+Ew) − D^3·W, and the evaluation errs by at most 12·u·24·D^3·W.
  // The bound itself is computed with a few roundings, covered by a final factor (1 + 16u).
  // Outside [1e-60, 1e60] for D no filter is tried (no underflow or overflow in the bound).
  // Returns the certain sign, or 0 for "undecided" (then intervals, then exact arithmetic).
  static constexpr double unit_roundoff = 1.0 / 9007199254740992.0; // 2^-53

  // d[i] = lift i − lift ref, for lifts k relative to ref's (k[ref] = 0).
  template <std::size_t N>
  int lifted_differences(const std::array<const Point*, N>& p, const std::array<Offset, N>& k,
                         std::size_t ref, std::array<std::array<double, 3>, N>& d, double& D,
                         double& E) const {
    D = 0;
    double S = 0; // the largest |t1| + |t2|; E = 2.0001·u·S (monotone, so the same as the max)
    const Point& r = *p[ref];
    for (std::size_t i = 0; i < N; ++i) {
      if (i == ref) continue;
      for (int a = 0; a < 3; ++a) {
        const double t1 = (*p[i])[a] - r[a];
        const double t2 = double(k[i][a]) * c_[std::size_t(a)];
        const double v = t1 + t2;
        d[i][std::size_t(a)] = v;
        D = std::max(D, std::fabs(v));
        S = std::max(S, std::fabs(t1) + std::fabs(t2));
      }
    }
    E = 2.0001 * unit_roundoff * S;
    return (D > 1e-60 && D < 1e60) ? 1 : 0;
  }

  static double det3(const std::array<double, 3>& a, const std::array<double, 3>& b,
                     const std::array<double, 3>& c) {
    return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
           a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  static int sign_if_above(double value, double bound) {
    bound *= 1.0 + 16 * unit_roundoff;
    return value > bound ? 1 : (value < -bound ? -1 : 0);
  }

  int semi_static_orientation(const std::array<const Point*, 4>& p,
                              const std::array<Offset, 4>& k) const {
    std::array<std::array<double, 3>, 4> d;
    double D, E;
    if (!lifted_differences(p, k, 0, d, D, E)) return 0;
    const double det = det3(d[1], d[2], d[3]);
    const double bound = 16 * unit_roundoff * D * D * D + 6 * ((D + E) * (D + E) * (D + E) - D * D * D);
    return sign_if_above(det, bound);
  }

  int semi_static_side_of_oriented_sphere(const std::array<const Point*, 5>& p,
                                          const std::array<Offset, 5>& k) const {
    std::array<std::array<double, 3>, 5> d;
    double D, E;
    if (!lifted_differences(p, k, 4, d, D, E)) return 0; // relative to the query, as CGAL
    // CGAL's row order: p0, p2, p1, p3.
    const std::array<const std::array<double, 3>*, 4> r = {&d[0], &d[2], &d[1], &d[3]};
    double w[4];
    for (int i = 0; i < 4; ++i) {
      const auto& v = *r[std::size_t(i)];
      w[i] = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    }
    // Expansion along the last column: det = −w0·M0 + w1·M1 − w2·M2 + w3·M3.
    const double det = -w[0] * det3(*r[1], *r[2], *r[3]) + w[1] * det3(*r[0], *r[2], *r[3]) -
                       w[2] * det3(*r[0], *r[1], *r[3]) + w[3] * det3(*r[0], *r[1], *r[2]);
    const double W = 3 * D * D;
    const double Ew = 3 * (2 * D * E + E * E) + 4 * unit_roundoff * W;
    const double DE3 = (D + E) * (D + E) * (D + E);
    const double bound = 12 * unit_roundoff * 24 * D * D * D * W + 24 * (DE3 * (W + Ew) - D * D * D * W);
    return sign_if_above(det, bound);
  }

  template <class NT, std::size_t N>
  static std::array<std::array<NT, 3>, N> lifted(const std::array<const Point*, N>& p,
                                                 const std::array<Offset, N>& k,
                                                 const std::array<NT, 3>& c) {
    std::array<std::array<NT, 3>, N> x;
    for (std::size_t i = 0; i < N; ++i)
      for (int a = 0; a < 3; ++a) {
        NT t = to<NT>((*p[i])[a]);
        if (k[i][a] != 0) t += NT(k[i][a]) * c[a];
        x[i][a] = t;
      }
    return x;
  }

  template <class NT>
  static NT to(const FT& v) {
    if constexpr (std::is_same_v<NT, Interval>)
      return Interval(CGAL::to_interval(v));
    else
      return CGAL::NT_converter<FT, Exact>()(v);
  }

  template <class NT>
  static NT squared_length_times_six(const std::array<std::array<NT, 3>, 2>& x) {
    NT s(0);
    for (int a = 0; a < 3; ++a) {
      const NT d = x[1][a] - x[0][a];
      s += d * d;
    }
    return NT(6) * s;
  }

  // Interval stage, then exact stage; the rounding mode is restored before exact arithmetic.
  template <std::size_t N, class Eval>
  auto evaluate(const std::array<const Point*, N>& p, const std::array<Offset, N>& k,
                Eval eval) const {
    {
      CGAL::Protect_FPU_rounding<true> guard;
      const auto r = eval(lifted<Interval>(p, k, ci_));
      if (CGAL::is_certain(r)) return CGAL::get_certain(r);
    }
    return eval(lifted<Exact>(p, k, ce_));
  }

  std::array<FT, 3> c_;
  std::array<Interval, 3> ci_;
  std::array<Exact, 3> ce_;
  FT cmin_;
  Interval cmin_i_;
  Exact cmin_e_;
};

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_LIFTED_PREDICATES_H
