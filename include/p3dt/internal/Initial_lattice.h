// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// The triangulation of the first point. Its periodic copies form the cubic lattice p + c·Z^3,
// where all eight corners of every lattice cube are cospherical. The symbolic perturbation
// decides how each cube is cut, and since its order is invariant under lattice translations,
// every cube is cut the same way. So it suffices to compute the perturbed Delaunay
// triangulation of the eight corners of one cube — by brute force over the 70 quadruples of
// corners, with the very predicates used afterwards — instead of trusting a table: a table
// that disagreed with the perturbation would leave cells that later insertions keep and that
// the perturbation rejects, making the result depend on the insertion order.
#ifndef P3DT_INTERNAL_INITIAL_LATTICE_H
#define P3DT_INTERNAL_INITIAL_LATTICE_H

#include <p3dt/internal/Offset_arithmetic.h>

#include <CGAL/enum.h>

#include <array>
#include <stdexcept>
#include <utility>
#include <vector>

namespace p3dt {
namespace internal {

/// Corner `d` of the unit cube, d = dx + 2·dy + 4·dz.
inline Offset cube_corner(int d) { return Offset(d & 1, (d >> 1) & 1, (d >> 2) & 1); }

/// The cells of the perturbed Delaunay triangulation of the lifts (p, corner) of one lattice
/// cube, as positively oriented quadruples of corner numbers.
template <class Predicates, class Point>
std::vector<std::array<int, 4>> perturbed_cube_triangulation(const Predicates& pred,
                                                             const Point& p) {
  std::vector<std::array<int, 4>> cells;
  int six_volumes = 0; // the cells must tile the cube: their volumes, times 6, add up to 6
  for (int a = 0; a < 8; ++a)
    for (int b = a + 1; b < 8; ++b)
      for (int c = b + 1; c < 8; ++c)
        for (int d = c + 1; d < 8; ++d) {
          std::array<int, 4> t = {a, b, c, d};
          const CGAL::Orientation o = pred.orientation(p, cube_corner(a), p, cube_corner(b), p,
                                                       cube_corner(c), p, cube_corner(d));
          if (o == CGAL::COPLANAR) continue;
          if (o == CGAL::NEGATIVE) std::swap(t[2], t[3]);
          bool empty = true;
          for (int e = 0; e < 8 && empty; ++e) {
            if (e == a || e == b || e == c || e == d) continue;
            empty = pred.side_of_oriented_sphere_perturbed(
                        p, cube_corner(t[0]), p, cube_corner(t[1]), p, cube_corner(t[2]), p,
                        cube_corner(t[3]), p, cube_corner(e)) == CGAL::ON_NEGATIVE_SIDE;
          }
          if (!empty) continue;
          cells.push_back(t);
          const Offset u = cube_corner(t[1]) - cube_corner(t[0]);
          const Offset v = cube_corner(t[2]) - cube_corner(t[0]);
          const Offset w = cube_corner(t[3]) - cube_corner(t[0]);
          six_volumes += u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
                         u[2] * (v[0] * w[1] - v[1] * w[0]);
        }
  if (six_volumes != 6)
    throw std::logic_error("p3dt: internal error: the perturbed cube cells do not tile the cube");
  return cells;
}

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_INITIAL_LATTICE_H
