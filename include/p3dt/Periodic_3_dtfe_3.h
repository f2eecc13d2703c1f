// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// The Delaunay Tessellation Field Estimator (DTFE; Schaap & van de Weygaert, A&A 363, 2000)
// on a periodic triangulation: densities at the particles, linear interpolation of the
// density or of any per-particle field at arbitrary points of the torus, per-tetrahedron
// gradients (velocity divergence, shear, vorticity), and a mass-conserving regular grid.
//
// Fields are arrays indexed by input index, as in Periodic_3_voronoi_3.h (the index map reads
// a vertex's input index, by default `v->info()`). All functions work in the 1-sheeted torus
// and in the 27-sheeted covering. Arithmetic is double, every construction made relative to a
// vertex of the cell (never at the rounded lifted coordinates p + k·c).
//
// Threads: dtfe_densities() and dtfe_grid() run on several threads as the volume functions of
// Periodic_3_voronoi_3.h do (a Parallel_tag data structure), with the same result on any
// number of threads.
#ifndef P3DT_PERIODIC_3_DTFE_3_H
#define P3DT_PERIODIC_3_DTFE_3_H

#include <p3dt/Periodic_3_voronoi_3.h>
#include <p3dt/internal/Analysis_support.h>
#include <p3dt/internal/Dual_geometry.h>
#include <p3dt/internal/Grid_integration.h>

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace p3dt {

// ---- Densities -------------------------------------------------------------------------------

/// The DTFE density at each particle, ρ_i = (D+1)·m_i / V(W_i) with D = 3 and W_i the
/// contiguous Voronoi cell (the star of the vertex), indexed by input index. `masses` has one
/// entry per input index (entries of duplicate points are ignored). Throws
/// std::invalid_argument if a vertex's index is not below masses.size(). Empty on cancel.
/// Σ ρ_i·V(W_i) / 4 = Σ m_i (over the vertices): the density integrates to the mass.
template <class Tr, class Index = Info_index>
std::vector<double> dtfe_densities(const Tr& t, const std::vector<double>& masses, const Index& index = Index(),
                                   const Progress_callback& progress = Progress_callback()) {
  std::vector<double> rho = contiguous_voronoi_volumes<double>(t, index, masses.size(), progress);
  for (std::size_t i = 0; i < rho.size(); ++i) rho[i] = 4 * masses[i] / rho[i]; // NaN stays NaN
  return rho;
}

/// The same with every particle of mass `mass`; `n` as in voronoi_volumes().
template <class Tr, class Index = Info_index>
std::vector<double> dtfe_densities(const Tr& t, double mass, const Index& index = Index(), std::size_t n = 0,
                                   const Progress_callback& progress = Progress_callback()) {
  std::vector<double> rho = contiguous_voronoi_volumes<double>(t, index, n, progress);
  for (double& r : rho) r = 4 * mass / r;
  return rho;
}

// ---- Interpolation ---------------------------------------------------------------------------

/// Where a point of the torus lies: a cell and the point's barycentric coordinates in the
/// lifted tetrahedron (they sum to 1 and are all ≥ 0 up to rounding; the cell itself is found
/// by exact predicates).
template <class Tr>
struct Dtfe_location {
  typename Tr::Cell_handle cell;
  std::array<double, 4> weight;
};

/// Locates x (in the closed domain; throws std::invalid_argument otherwise, as locate()) and
/// returns its barycentric coordinates. `hint`: a cell near x, or null. Pre: t not empty.
template <class Tr>
Dtfe_location<Tr> dtfe_locate(const Tr& t, const typename Tr::Point& x,
                              typename Tr::Cell_handle hint = typename Tr::Cell_handle()) {
  using V = internal::Vec3<double>;
  if (t.number_of_vertices() == 0) throw std::invalid_argument("p3dt: DTFE on an empty triangulation");
  typename Tr::Offset lo;
  typename Tr::Locate_type lt;
  int li, lj;
  const typename Tr::Cell_handle c = t.locate(x, lo, lt, li, lj, hint);
  const V edges = internal::domain_edges<double>(t);
  const auto r = internal::cell_frame<double>(t, c, 0, edges);
  const auto p0 = t.periodic_point(c, 0);
  const V q = internal::lifted_difference(t.canonicalize_point(x), lo, p0.first, p0.second, edges);
  const double det = internal::triple(r[1], r[2], r[3]);
  Dtfe_location<Tr> out;
  out.cell = c;
  out.weight[1] = internal::triple(q, r[2], r[3]) / det;
  out.weight[2] = internal::triple(r[1], q, r[3]) / det;
  out.weight[3] = internal::triple(r[1], r[2], q) / det;
  out.weight[0] = 1 - out.weight[1] - out.weight[2] - out.weight[3];
  return out;
}

/// The linear interpolation at x of a per-particle field (indexed by input index): the DTFE
/// estimate. Value: double, or std::array<double, N> (e.g. a velocity).
template <class Value, class Tr, class Index = Info_index>
Value dtfe_interpolate(const Tr& t, const std::vector<Value>& field, const typename Tr::Point& x,
                       const Index& index = Index(), typename Tr::Cell_handle hint = typename Tr::Cell_handle()) {
  const Dtfe_location<Tr> loc = dtfe_locate(t, x, hint);
  Value out{};
  for (int i = 0; i < 4; ++i) {
    const Value& f = field[index(t.original(loc.cell->vertex(i)))];
    const double w = loc.weight[std::size_t(i)];
    if constexpr (std::is_arithmetic_v<Value>) out += w * f;
    else
      for (std::size_t a = 0; a < out.size(); ++a) out[a] += w * f[a];
  }
  return out;
}

// ---- Gradients -------------------------------------------------------------------------------

namespace internal {
/// The gradient g of the linear function with values f_j at the lifted vertices r_j (r_0 = 0):
/// r_j · g = f_j - f_0 for j = 1..3, solved with the adjugate of the matrix of rows r_j.
inline std::array<double, 3> linear_gradient(const std::array<Vec3<double>, 4>& r, const double (&f)[4]) {
  const Vec3<double> g = (cross(r[2], r[3]) * (f[1] - f[0]) + cross(r[3], r[1]) * (f[2] - f[0]) +
                          cross(r[1], r[2]) * (f[3] - f[0])) /
                         triple(r[1], r[2], r[3]);
  return {g.x, g.y, g.z};
}
} // namespace internal

/// The gradient of the linear interpolation of a scalar field inside cell c (constant there).
template <class Tr, class Index = Info_index>
std::array<double, 3> dtfe_gradient(const Tr& t, typename Tr::Cell_handle c, const std::vector<double>& field,
                                    const Index& index = Index()) {
  const auto r = internal::cell_frame<double>(t, c, 0, internal::domain_edges<double>(t));
  double f[4];
  for (int i = 0; i < 4; ++i) f[i] = field[index(t.original(c->vertex(i)))];
  return internal::linear_gradient(r, f);
}

/// The velocity gradient ∂v_a/∂x_b of a linearly interpolated vector field in one cell, with
/// the decomposition cosmologists use: divergence θ = tr, shear σ = symmetric traceless part,
/// vorticity ω = curl v.
struct Velocity_gradient {
  std::array<std::array<double, 3>, 3> d; ///< d[a][b] = ∂v_a / ∂x_b
  double divergence() const { return d[0][0] + d[1][1] + d[2][2]; }
  std::array<std::array<double, 3>, 3> shear() const {
    std::array<std::array<double, 3>, 3> s;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) s[a][b] = 0.5 * (d[a][b] + d[b][a]) - (a == b ? divergence() / 3 : 0.0);
    return s;
  }
  std::array<double, 3> vorticity() const {
    return {d[2][1] - d[1][2], d[0][2] - d[2][0], d[1][0] - d[0][1]};
  }
};

template <class Tr, class Index = Info_index>
Velocity_gradient dtfe_velocity_gradient(const Tr& t, typename Tr::Cell_handle c,
                                         const std::vector<std::array<double, 3>>& velocity,
                                         const Index& index = Index()) {
  Velocity_gradient g;
  const auto r = internal::cell_frame<double>(t, c, 0, internal::domain_edges<double>(t));
  std::size_t k[4];
  for (int i = 0; i < 4; ++i) k[i] = index(t.original(c->vertex(i)));
  for (std::size_t a = 0; a < 3; ++a) {
    const double f[4] = {velocity[k[0]][a], velocity[k[1]][a], velocity[k[2]][a], velocity[k[3]][a]};
    g.d[a] = internal::linear_gradient(r, f);
  }
  return g;
}

// ---- Grid ------------------------------------------------------------------------------------

/// The DTFE field averaged over each voxel of the regular grid of n^3 voxels that tiles the
/// domain: value = (integral of the linear interpolation over the voxel) / (voxel volume),
/// computed by cutting every tetrahedron along the grid planes (internal/Grid_integration.h),
/// not by point sampling. So the grid conserves mass: Σ voxels × voxel volume = Σ ρ_i V(W_i)/4
/// = the total mass, for the density field. Voxel (ix, iy, iz) covers [a_x + ix·h_x, a_x +
/// (ix+1)·h_x) × ... with h_x = c_x/n (and so on: in a cuboid the voxels are boxes of the same
/// proportions) and is stored at ix + n·(iy + n·iz) (x fastest). Throws
/// std::invalid_argument unless n ≥ 1. Empty on cancel.
template <class Tr, class Index = Info_index>
std::vector<double> dtfe_grid(const Tr& t, const std::vector<double>& field, int n, const Index& index = Index(),
                              const Progress_callback& progress = Progress_callback()) {
  if (n < 1) throw std::invalid_argument("p3dt: a DTFE grid needs n >= 1, got " + std::to_string(n));
  const std::size_t nn = std::size_t(n);
  std::vector<double> grid(nn * nn * nn, 0.0);
  const internal::Vec3<double> edges = internal::domain_edges<double>(t);
  internal::Voxel_grid g{{CGAL::to_double(t.domain().xmin()), CGAL::to_double(t.domain().ymin()),
                          CGAL::to_double(t.domain().zmin())},
                         {edges.x / n, edges.y / n, edges.z / n},
                         n};
  auto terms = [&t, &field, &index, &edges, nn, integrate = internal::Voxel_integrator(g)](
                   typename Tr::Cell_handle c, auto&& emit) mutable {
    const auto r = internal::cell_frame<double>(t, c, 0, edges);
    const auto p0 = t.point(c, 0); // the lifted vertex 0; the others relative to it
    const internal::Vec3<double> base(CGAL::to_double(p0.x()), CGAL::to_double(p0.y()), CGAL::to_double(p0.z()));
    internal::Field_tetrahedron tet;
    for (int i = 0; i < 4; ++i) {
      tet.p[std::size_t(i)] = i == 0 ? base : base + r[std::size_t(i)];
      tet.f[std::size_t(i)] = field[index(t.original(c->vertex(i)))];
    }
    integrate(tet, [&](int ix, int iy, int iz, double integral) {
      emit(std::size_t(ix) + nn * (std::size_t(iy) + nn * std::size_t(iz)), integral);
    });
  };
  internal::Progress_reporter report(progress, t.number_of_cells());
  if (!internal::for_each_cell_term<double>(t, terms, [&grid](std::size_t i, double x) { grid[i] += x; }, report))
    return {};
  const double voxel = g.h[0] * g.h[1] * g.h[2];
  for (double& v : grid) v /= voxel;
  return grid;
}

} // namespace p3dt

#endif // P3DT_PERIODIC_3_DTFE_3_H
