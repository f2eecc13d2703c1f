// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// The scaffold of a range insertion into an empty triangulation. Started the paper's way, a
// range first goes through the 27-sheeted covering: a uniform set of a few thousand points
// inserts its first 100–250 points with all their copies before the projection becomes a
// simplicial complex, most of the time of a set of 10^3 points. Instead, the range starts in
// 1 sheet on a lattice of dummy points lo + (i/m_a)·c_a (m_a = 4 along the shortest axis, and
// proportionally more along longer ones: 64 points for a cube), whose Delaunay triangulation is
// known exactly:
//  * every box of the lattice is cut like the first point's lattice cube (Initial_lattice.h):
//    the eight corners of a box are cospherical and nothing else is on or inside their sphere,
//    and the perturbation's decisions depend only on the order of the corners (lexicographic
//    on the lifted coordinates, the same pattern for every box) and on the orientations of
//    corner quadruples (the same for every box of positive edge lengths);
//  * it projects to a simplicial complex of the torus: an edge or a facet joins lattice points
//    that differ by at most one step per axis, so two of them with the same vertices would
//    differ by a lattice vector with a component of ±m_a ≥ 4 steps — impossible.
// Boxes of about equal sides matter: boxes elongated like a 1:1:4 domain have empty spheres
// wider than the short period, so insertions on them kept failing the 1-sheet check.
// The dummies are removed once the first points of the range are in (all of them for a range
// below scaffold_points_per_dummy points per dummy). The perturbed Delaunay triangulation of a point set is
// unique, so the result is the one of the range alone, exactly as without the scaffold. When
// a removal would leave no simplicial complex in 1 sheet, the dummies left stay a while longer;
// if they still cannot go once the whole range is in, the range starts over the paper's way,
// in the covering. A range point on a dummy's point takes that vertex over (it is not
// removed).
//
// The lattice must be exact: lo + i·c_a/m_a is rounded in floating point, and a rounded lattice is
// not degenerate in the same way. The scaffold is used only when every coordinate is exact
// (tested with rationals), as for the usual domains: [0, L)^3 and [−L/2, L/2)^3 with L a
// power of two times an integer of up to 51 bits, e.g. 1, 500, 100.
#ifndef P3DT_INTERNAL_SCAFFOLD_LATTICE_H
#define P3DT_INTERNAL_SCAFFOLD_LATTICE_H

#include <CGAL/Exact_rational.h>
#include <CGAL/NT_converter.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace p3dt {
namespace internal {

/// Points per axis of the scaffold lattice along the shortest axis; a longer axis gets
/// proportionally more (4·⌈c_a/c_min⌉), so that the lattice boxes are about cubes.
constexpr int scaffold_per_short_axis = 4;
/// At most this many dummies (a very elongated cuboid has no scaffold).
constexpr std::size_t scaffold_max_points = 1024;
/// Ranges of fewer points start the paper's way, in the covering: below this the scaffold's
/// removals cost more than the covering phase they save.
constexpr std::size_t scaffold_min_points = 64;
/// The dummies are removed after this many points of the range per dummy (4096 in a cube, 16
/// times more in a 4:4:1 box, whose short period needs that many more points per volume):
/// enough for a simplicial complex without them in any set spread over the domain, and few
/// enough that the long edges are recounted (once, by the first removal) over a small
/// triangulation. When a removal would leave no simplicial complex yet, the dummies are tried
/// again each time the points in have grown by an eighth.
constexpr std::size_t scaffold_points_per_dummy = 64;
/// When the dummies cannot go even after the last point of a range that had earlier tries (at
/// least scaffold_points_per_dummy points per dummy), the triangulation lifts into the
/// covering and the dummies left are removed there, if it then holds at most this many cells
/// (about 300 MB); otherwise, and for shorter ranges, the range starts over in the covering.
/// The removals in the covering cost about as much as inserting 1000-2000 points there: the
/// lift pays for lone clusters of a few thousand points, the start over for larger ones (which
/// leave the covering early), and the limit sits between (doc/performance.md).
constexpr std::size_t scaffold_lift_max_cells = std::size_t(1) << 22;

/// The scaffold's coordinates along each axis, x[a][i] = lo[a] + i·c[a]/m_a for i < m_a; false
/// when there is none: too many points, or a coordinate that is not exact.
template <class FT>
bool scaffold_coordinates(const std::array<FT, 3>& lo, const std::array<FT, 3>& c,
                          std::array<std::vector<FT>, 3>& x) {
  using Exact = CGAL::Exact_rational;
  const CGAL::NT_converter<FT, Exact> exact;
  const double c_min = std::min({CGAL::to_double(c[0]), CGAL::to_double(c[1]), CGAL::to_double(c[2])});
  std::array<int, 3> m;
  double count = 1;
  for (int a = 0; a < 3; ++a) {
    const double ratio = std::ceil(CGAL::to_double(c[a]) / c_min * (1 - 1e-9)); // 1 for c_min itself
    m[a] = scaffold_per_short_axis * int(std::min(ratio, 1e6));
    count *= double(m[a]);
  }
  if (count > double(scaffold_max_points)) return false;
  for (int a = 0; a < 3; ++a) {
    x[a].assign(std::size_t(m[a]), FT(0));
    const FT step = c[a] / FT(m[a]);
    for (int i = 0; i < m[a]; ++i) {
      x[a][std::size_t(i)] = lo[a] + FT(i) * step;
      if (exact(x[a][std::size_t(i)]) != exact(lo[a]) + Exact(i) * exact(c[a]) / Exact(m[a])) return false;
    }
  }
  return true;
}

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_SCAFFOLD_LATTICE_H
