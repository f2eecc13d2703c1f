// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// The scaffold of a range insertion into an empty triangulation. Started the paper's way, a
// range first goes through the 27-sheeted covering: a uniform set of a few thousand points
// inserts its first 100–250 points with all their copies before the projection becomes a
// simplicial complex, most of the time of a set of 10^3 points. Instead, the range starts in
// 1 sheet on an m×m×m lattice of dummy points lo + (i/m)·c (m = 4, 64 points), whose Delaunay
// triangulation is known exactly:
//  * every box of the lattice is cut like the first point's lattice cube (Initial_lattice.h):
//    the eight corners of a box are cospherical and nothing else is on or inside their sphere,
//    and the perturbation's decisions depend only on the order of the corners (lexicographic
//    on the lifted coordinates, the same pattern for every box) and on the orientations of
//    corner quadruples (the same for every box of positive edge lengths);
//  * it projects to a simplicial complex of the torus: an edge or a facet joins lattice points
//    that differ by at most one step per axis, so two of them with the same vertices would
//    differ by a lattice vector with a component ±4 steps or more — impossible with m = 4.
// The dummies are removed once the first points of the range are in (all of them for a range
// below scaffold_removal_after points). The perturbed Delaunay triangulation of a point set is
// unique, so the result is the one of the range alone, exactly as without the scaffold; a
// removal that leaves no simplicial complex goes back to the covering as usual. A range point
// on a dummy's point takes that vertex over (it is not removed).
//
// The lattice must be exact: lo + i·c/m is rounded in floating point, and a rounded lattice is
// not degenerate in the same way. The scaffold is used only when every coordinate is exact
// (checked with rationals), as for the usual domains: [0, L)^3 and [−L/2, L/2)^3 with L a
// power of two times an integer of up to 51 bits, e.g. 1, 500, 100.
#ifndef P3DT_INTERNAL_SCAFFOLD_LATTICE_H
#define P3DT_INTERNAL_SCAFFOLD_LATTICE_H

#include <CGAL/Exact_rational.h>
#include <CGAL/NT_converter.h>

#include <array>
#include <cstddef>

namespace p3dt {
namespace internal {

/// Points per axis of the scaffold lattice.
constexpr int scaffold_per_axis = 4;
/// Ranges of fewer points start the paper's way, in the covering (measured: below this the
/// scaffold's 64 removals cost more than the covering phase they save).
constexpr std::size_t scaffold_min_points = 64;
/// The dummies are removed after this many points of the range: enough for a simplicial
/// complex without them in any set spread over the domain, and few enough that the long
/// edges are recounted (once, by the first removal) over a small triangulation.
constexpr std::size_t scaffold_removal_after = 4096;

/// The scaffold's coordinates along each axis, x[a][i] = lo[a] + i·c[a]/m; false when one of
/// them is not exact (then there is no scaffold).
template <class FT>
bool scaffold_coordinates(const std::array<FT, 3>& lo, const std::array<FT, 3>& c,
                          std::array<std::array<FT, scaffold_per_axis>, 3>& x) {
  using Exact = CGAL::Exact_rational;
  const CGAL::NT_converter<FT, Exact> exact;
  for (int a = 0; a < 3; ++a) {
    const FT step = c[a] / FT(scaffold_per_axis);
    for (int i = 0; i < scaffold_per_axis; ++i) {
      x[a][i] = lo[a] + FT(i) * step;
      if (exact(x[a][i]) != exact(lo[a]) + Exact(i) * exact(c[a]) / Exact(scaffold_per_axis))
        return false;
    }
  }
  return true;
}

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_SCAFFOLD_LATTICE_H
