// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// Small vector algebra for the dual (Voronoi) constructions, templated on the number type so
// the same formulas run in double (fast) and in CGAL::Exact_rational (exact).
//
// Every construction is made in a *translated frame*: the vertices of a lifted cell are
// expressed relative to one of them, r_j = (p_j - p_b) + (k_j - k_b)·c, where (k·c) multiplies
// each axis by its own period (a cuboid's three edges). With exact rationals this is exact (p,
// c are doubles, k integers). In double the differences are small numbers
// whatever the lifts, so the circumcentre formulas below lose no accuracy to large absolute
// coordinates (the lifted point p + k·c is never formed).
#ifndef P3DT_INTERNAL_DUAL_GEOMETRY_H
#define P3DT_INTERNAL_DUAL_GEOMETRY_H

#include <p3dt/Periodic_3_offset_3.h>

#include <CGAL/Exact_rational.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <type_traits>

namespace p3dt {
namespace internal {

template <class NT>
struct Vec3 {
  NT x{0}, y{0}, z{0};

  Vec3() = default;
  Vec3(const NT& a, const NT& b, const NT& c) : x(a), y(b), z(c) {}

  Vec3 operator+(const Vec3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  Vec3 operator-(const Vec3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  Vec3 operator*(const NT& s) const { return {x * s, y * s, z * s}; }
  Vec3 operator/(const NT& s) const { return {x / s, y / s, z / s}; }
  Vec3& operator+=(const Vec3& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  bool operator==(const Vec3& o) const { return x == o.x && y == o.y && z == o.z; }
};

template <class NT>
NT dot(const Vec3<NT>& a, const Vec3<NT>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class NT>
Vec3<NT> cross(const Vec3<NT>& a, const Vec3<NT>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
/// a · (b × c): six times the signed volume of the tetrahedron (0, a, b, c).
template <class NT>
NT triple(const Vec3<NT>& a, const Vec3<NT>& b, const Vec3<NT>& c) {
  return dot(a, cross(b, c));
}

/// The number type NT of a kernel coordinate, through double: exact for CGAL::Exact_rational
/// when the coordinate is a double. An exact NT asked of a coordinate that is not (an exact
/// kernel's 1/3) throws std::invalid_argument rather than give the results of a rounded input.
template <class NT, class FT>
NT to_nt(const FT& x) {
  const double d = CGAL::to_double(x);
  if constexpr (!std::is_same<NT, double>::value && !std::is_same<FT, double>::value)
    if (!(FT(d) == x))
      throw std::invalid_argument("p3dt: exact dual constructions need coordinates and domain edges that are doubles");
  return NT(d);
}

/// (q + kq·c) - (p + kp·c), exact for an exact NT; c holds the domain's three edge lengths.
template <class NT, class Point>
Vec3<NT> lifted_difference(const Point& q, const Periodic_3_offset_3& kq, const Point& p,
                           const Periodic_3_offset_3& kp, const Vec3<NT>& c) {
  return {(to_nt<NT>(q.x()) - to_nt<NT>(p.x())) + NT(kq[0] - kp[0]) * c.x,
          (to_nt<NT>(q.y()) - to_nt<NT>(p.y())) + NT(kq[1] - kp[1]) * c.y,
          (to_nt<NT>(q.z()) - to_nt<NT>(p.z())) + NT(kq[2] - kp[2]) * c.z};
}

/// Circumcentre of the tetrahedron (0, u, v, w), which must not be flat.
template <class NT>
Vec3<NT> tetrahedron_circumcentre(const Vec3<NT>& u, const Vec3<NT>& v, const Vec3<NT>& w) {
  const NT den = NT(2) * triple(u, v, w);
  return (cross(v, w) * dot(u, u) + cross(w, u) * dot(v, v) + cross(u, v) * dot(w, w)) / den;
}

/// Circumcentre of the triangle (0, u, v), which must not be flat.
template <class NT>
Vec3<NT> triangle_circumcentre(const Vec3<NT>& u, const Vec3<NT>& v) {
  const Vec3<NT> n = cross(u, v);
  return (cross(v, n) * dot(u, u) + cross(n, u) * dot(v, v)) / (NT(2) * dot(n, n));
}

/// The lifted vertices of cell c of triangulation t relative to its vertex `base`:
/// r_j = (p_j + k_j·c) - (p_base + k_base·c).
template <class NT, class Tr>
std::array<Vec3<NT>, 4> cell_frame(const Tr& t, typename Tr::Cell_handle c, int base, const Vec3<NT>& edges) {
  std::array<Vec3<NT>, 4> r;
  const auto pb = t.periodic_point(c, base);
  for (int j = 0; j < 4; ++j) {
    if (j == base) continue;
    const auto pj = t.periodic_point(c, j);
    r[std::size_t(j)] = lifted_difference(pj.first, pj.second, pb.first, pb.second, edges);
  }
  return r;
}

/// The domain's edge lengths (c_x, c_y, c_z) in NT.
template <class NT, class Tr>
Vec3<NT> domain_edges(const Tr& t) {
  const auto& d = t.domain();
  return {to_nt<NT>(d.xmax()) - to_nt<NT>(d.xmin()), to_nt<NT>(d.ymax()) - to_nt<NT>(d.ymin()),
          to_nt<NT>(d.zmax()) - to_nt<NT>(d.zmin())};
}

/// The circumcentre of cell c relative to its vertex `base`, given the cell's frame r (from
/// cell_frame<NT>(t, c, base, ...)). In double, for a double kernel, a nearly flat cell is
/// computed exactly and rounded once: one with |r_a·(r_b×r_c)| ≤ 4e-13·D³ (D the longest r),
/// where the double volume may be off by more than about 1.5% (its error bound is 6e-15·D³,
/// Flat_cell_filter.h), or be 0 (a lattice displaced by 1e-14 of its spacing has such cells).
/// Its exact circumcentre, the centre of an empty ball among points spread this densely, lies
/// within about a spacing of the cell. Measured (doc/analysis.md): no such cell in uniform
/// sets or in lattices displaced by 1e-9 of their spacing or more.
template <class NT, class Tr>
Vec3<NT> circumcentre_in_frame([[maybe_unused]] const Tr& t, [[maybe_unused]] typename Tr::Cell_handle c, int base,
                               const std::array<Vec3<NT>, 4>& r) {
  int a[3], n = 0;
  for (int m = 0; m < 4; ++m)
    if (m != base) a[n++] = m;
  const Vec3<NT>&u = r[std::size_t(a[0])], &v = r[std::size_t(a[1])], &w = r[std::size_t(a[2])];
  if constexpr (std::is_same<NT, double>::value && std::is_same<typename Tr::FT, double>::value) {
    const double d2 = std::max({dot(u, u), dot(v, v), dot(w, w)});
    if (!(std::fabs(triple(u, v, w)) > 4e-13 * d2 * std::sqrt(d2))) {
      using E = CGAL::Exact_rational;
      const std::array<Vec3<E>, 4> re = cell_frame<E>(t, c, base, domain_edges<E>(t));
      const Vec3<E> x = tetrahedron_circumcentre(re[std::size_t(a[0])], re[std::size_t(a[1])], re[std::size_t(a[2])]);
      return {CGAL::to_double(x.x), CGAL::to_double(x.y), CGAL::to_double(x.z)};
    }
  }
  return tetrahedron_circumcentre(u, v, w);
}

/// For an edge (i, j) of a positively oriented tetrahedron (0,1,2,3), the other two vertices
/// k, l ordered so that (i, j, k, l) is an even permutation: then (j - i, k - i, l - i) is
/// positively oriented, and turning from k to l is counter-clockwise about the axis i -> j.
inline void even_completion(int i, int j, int& k, int& l) {
  int rest[2], n = 0;
  for (int m = 0; m < 4; ++m)
    if (m != i && m != j) rest[n++] = m;
  k = rest[0];
  l = rest[1];
  // Parity of the permutation (i, j, k, l): count inversions.
  const int p[4] = {i, j, k, l};
  int inversions = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) inversions += p[a] > p[b];
  if (inversions % 2 != 0) {
    k = rest[1];
    l = rest[0];
  }
}

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_DUAL_GEOMETRY_H
