// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// Exact-in-principle integration of a linear field over a tetrahedron, voxel by voxel: the
// tetrahedron is cut into its slabs between consecutive grid planes of each axis in turn, every
// cut splitting a piece into tetrahedra on both sides (a tetrahedron cut by a plane leaves a
// tetrahedron and a prism, or two prisms; a prism is three tetrahedra). Each final piece lies in one voxel, where the
// integral of a linear field is its volume times the mean of its four corner values. The
// pieces tile the tetrahedron, so the integrals over all voxels add up to the integral over
// the tetrahedron (up to rounding: the cut points are rounded once). Used by the
// mass-conserving DTFE grid.
#ifndef P3DT_INTERNAL_GRID_INTEGRATION_H
#define P3DT_INTERNAL_GRID_INTEGRATION_H

#include <p3dt/internal/Dual_geometry.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace p3dt {
namespace internal {

/// A tetrahedron with the values of a linear field at its corners.
struct Field_tetrahedron {
  std::array<Vec3<double>, 4> p;
  std::array<double, 4> f;
};

inline double coordinate(const Vec3<double>& v, int axis) { return axis == 0 ? v.x : axis == 1 ? v.y : v.z; }
inline void set_coordinate(Vec3<double>& v, int axis, double s) { (axis == 0 ? v.x : axis == 1 ? v.y : v.z) = s; }

inline double volume(const Field_tetrahedron& t) {
  return std::abs(triple(t.p[1] - t.p[0], t.p[2] - t.p[0], t.p[3] - t.p[0])) / 6;
}

/// The regular grid: N^3 voxels of edges h[0] × h[1] × h[2] from `origin` (periodic: indices
/// wrap modulo N).
struct Voxel_grid {
  std::array<double, 3> origin;
  std::array<double, 3> h;
  int n;
  /// The voxel index of a coordinate along an axis, wrapped into 0..n-1.
  int index(double x, int axis) const {
    const long i = static_cast<long>(std::floor((x - origin[std::size_t(axis)]) / h[std::size_t(axis)]));
    const long m = ((i % n) + n) % n;
    return static_cast<int>(m);
  }
  double plane(long i, int axis) const { return origin[std::size_t(axis)] + double(i) * h[std::size_t(axis)]; }
};

namespace detail {

struct Corner {
  Vec3<double> p;
  double f;
};

inline Corner cut(const Corner& a, const Corner& b, int axis, double s) {
  // a below s, b at or above: the denominator is positive.
  const double t = (s - coordinate(a.p, axis)) / (coordinate(b.p, axis) - coordinate(a.p, axis));
  Corner x{a.p + (b.p - a.p) * t, a.f + (b.f - a.f) * t};
  set_coordinate(x.p, axis, s); // on the plane exactly, so both sides share the point
  return x;
}

inline Field_tetrahedron tet(const Corner& a, const Corner& b, const Corner& c, const Corner& d) {
  return {{{a.p, b.p, c.p, d.p}}, {{a.f, b.f, c.f, d.f}}};
}

/// The prism with triangles (P, Q, R) and (p, q, r), lateral edges Pp, Qq, Rr, as three
/// tetrahedra with consistent diagonals on the lateral faces.
template <class Out>
void prism(const Corner& P, const Corner& Q, const Corner& R, const Corner& p, const Corner& q,
           const Corner& r, Out& out) {
  out.push_back(tet(P, Q, R, r));
  out.push_back(tet(P, Q, r, q));
  out.push_back(tet(P, p, q, r));
}

} // namespace detail

/// Splits `t` by the plane x_axis = s into the pieces below (x < s) and above.
inline void split(const Field_tetrahedron& t, int axis, double s, std::vector<Field_tetrahedron>& below,
                  std::vector<Field_tetrahedron>& above) {
  using detail::Corner;
  Corner lo[4], hi[4];
  int nl = 0, nh = 0;
  for (int i = 0; i < 4; ++i) {
    const Corner c{t.p[std::size_t(i)], t.f[std::size_t(i)]};
    if (coordinate(c.p, axis) < s) lo[nl++] = c;
    else hi[nh++] = c;
  }
  if (nl == 0) return above.push_back(t);
  if (nh == 0) return below.push_back(t);
  using detail::cut;
  if (nl == 1) {
    const Corner b = cut(lo[0], hi[0], axis, s), c = cut(lo[0], hi[1], axis, s), d = cut(lo[0], hi[2], axis, s);
    below.push_back(detail::tet(lo[0], b, c, d));
    detail::prism(hi[0], hi[1], hi[2], b, c, d, above);
  } else if (nh == 1) {
    const Corner a = cut(lo[0], hi[0], axis, s), b = cut(lo[1], hi[0], axis, s), c = cut(lo[2], hi[0], axis, s);
    above.push_back(detail::tet(hi[0], a, b, c));
    detail::prism(lo[0], lo[1], lo[2], a, b, c, below);
  } else { // two and two: A, B below; C, D above
    const Corner &A = lo[0], &B = lo[1], &C = hi[0], &D = hi[1];
    const Corner ac = cut(A, C, axis, s), ad = cut(A, D, axis, s), bc = cut(B, C, axis, s), bd = cut(B, D, axis, s);
    detail::prism(A, ac, ad, B, bc, bd, below);
    detail::prism(C, ac, bc, D, ad, bd, above);
  }
}

/// Integrates linear fields over the voxels of a grid, tetrahedron by tetrahedron; keeps its
/// buffers between calls (no allocation per tetrahedron once warm).
class Voxel_integrator {
public:
  explicit Voxel_integrator(const Voxel_grid& g) : g_(g) {}

  /// Calls add(ix, iy, iz, integral) for the integral of t's linear field over each voxel it
  /// meets (indices wrapped periodically).
  template <class Add>
  void operator()(const Field_tetrahedron& t, Add&& add) {
    work_.assign(1, t);
    for (int axis = 0; axis < 3; ++axis) {
      next_.clear();
      for (const Field_tetrahedron& piece : work_) {
        double lo = coordinate(piece.p[0], axis), hi = lo;
        for (int i = 1; i < 4; ++i) {
          lo = std::min(lo, coordinate(piece.p[std::size_t(i)], axis));
          hi = std::max(hi, coordinate(piece.p[std::size_t(i)], axis));
        }
        // The slabs [plane(i), plane(i+1)) the piece meets. Each slab's part is cut from the
        // piece itself (above plane(i), then below plane(i+1)): at most 3 x 3 tetrahedra per
        // slab. Cutting the remainder again and again instead would multiply the pieces by up
        // to 3 per plane.
        long i = static_cast<long>(std::floor((lo - g_.origin[std::size_t(axis)]) / g_.h[std::size_t(axis)]));
        if (!(g_.plane(i + 1, axis) < hi)) {
          next_.push_back(piece); // within one slab
          continue;
        }
        for (bool first = true; g_.plane(i, axis) < hi; ++i, first = false) {
          above_.clear();
          if (first) above_.push_back(piece);
          else {
            discard_.clear();
            split(piece, axis, g_.plane(i, axis), discard_, above_);
          }
          if (g_.plane(i + 1, axis) < hi) {
            discard_.clear();
            for (const auto& a : above_) split(a, axis, g_.plane(i + 1, axis), next_, discard_);
          } else {
            next_.insert(next_.end(), above_.begin(), above_.end());
          }
        }
      }
      work_.swap(next_);
    }
    for (const auto& piece : work_) {
      const double v = volume(piece);
      if (v == 0) continue;
      const Vec3<double> centre = (piece.p[0] + piece.p[1] + piece.p[2] + piece.p[3]) * 0.25;
      add(g_.index(centre.x, 0), g_.index(centre.y, 1), g_.index(centre.z, 2),
          v * (piece.f[0] + piece.f[1] + piece.f[2] + piece.f[3]) * 0.25);
    }
  }

private:
  Voxel_grid g_;
  std::vector<Field_tetrahedron> work_, next_, above_, discard_;
};

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_GRID_INTEGRATION_H
