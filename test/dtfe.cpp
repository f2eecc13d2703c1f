// Tests of include/p3dt/Periodic_3_dtfe_3.h: DTFE densities (equal and per-particle masses),
// interpolation through periodic point location, per-cell gradients and the velocity-gradient
// decomposition, and the mass-conserving grid, on the analysis inputs in both states.
//
// Tolerances (see doc/analysis.md, "Tolerances"): 1e-12 relative for sums of positive double
// terms (masses, voxel integrals), 1e-9 for quantities obtained by solving a 3x3 system in a
// cell (barycentric coordinates, gradients), whose conditioning depends on the cell's shape.
#include "support/analysis_helpers.h"

#include <p3dt/Periodic_3_dtfe_3.h>

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::dtfe_tests {

namespace {

class Dtfe_on_inputs : public ::testing::TestWithParam<Analysis_input> {};

std::vector<double> random_masses(std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.5, 2.0);
  std::vector<double> m(n);
  for (double& x : m) x = u(rng);
  return m;
}

TEST_P(Dtfe_on_inputs, DensitiesIntegrateToTheMass) {
  const Analysis_input& in = GetParam();
  T_index t(in.domain.iso());
  triangulate_indexed(t, in.points);
  const auto w = p3dt::contiguous_voronoi_volumes(t);
  const auto masses = random_masses(in.points.size(), 5);
  const auto rho = p3dt::dtfe_densities(t, masses);
  const auto rho_equal = p3dt::dtfe_densities(t, 2.5);
  ASSERT_EQ(rho.size(), in.points.size());
  double mass = 0, total = 0;
  for (std::size_t i = 0; i < rho.size(); ++i) {
    EXPECT_DOUBLE_EQ(rho[i], 4 * masses[i] / w[i]);
    EXPECT_DOUBLE_EQ(rho_equal[i], 4 * 2.5 / w[i]);
    mass += rho[i] * w[i] / 4;
    total += masses[i];
  }
  EXPECT_NEAR(mass / total, 1.0, 1e-12);
}

TEST_P(Dtfe_on_inputs, GridConservesMass) {
  const Analysis_input& in = GetParam();
  T_index t(in.domain.iso());
  triangulate_indexed(t, in.points);
  const auto masses = random_masses(in.points.size(), 6);
  const double total = std::accumulate(masses.begin(), masses.end(), 0.0);
  const auto rho = p3dt::dtfe_densities(t, masses);
  for (int n : {1, 5, 8}) {
    const auto grid = p3dt::dtfe_grid(t, rho, n);
    ASSERT_EQ(grid.size(), std::size_t(n * n * n));
    const double voxel = in.domain.volume() / (n * n * n);
    double mass = 0;
    for (double g : grid) {
      EXPECT_GE(g, 0.0);
      mass += g * voxel;
    }
    EXPECT_NEAR(mass / total, 1.0, 1e-12) << in.name << " n=" << n;
  }
}

// A constant field is reproduced exactly by the interpolation, so every voxel average is the
// constant: the cut pieces tile each voxel (and nothing is counted twice or lost).
TEST_P(Dtfe_on_inputs, GridOfAConstantIsConstant) {
  const Analysis_input& in = GetParam();
  T_index t(in.domain.iso());
  triangulate_indexed(t, in.points);
  const std::vector<double> ones(in.points.size(), 1.0);
  for (double g : p3dt::dtfe_grid(t, ones, 6)) EXPECT_NEAR(g, 1.0, 1e-12) << in.name;
}

TEST_P(Dtfe_on_inputs, LocationWeightsReproduceThePoint) {
  const Analysis_input& in = GetParam();
  T_index t(in.domain.iso());
  triangulate_indexed(t, in.points);
  const auto queries = random_dyadic_points(200, in.domain, 7);
  T_index::Cell_handle hint;
  for (const Point_3& x : queries) {
    const auto loc = p3dt::dtfe_locate(t, x, hint);
    hint = loc.cell;
    double sum = 0;
    std::array<double, 3> y{0, 0, 0};
    for (int i = 0; i < 4; ++i) {
      const double w = loc.weight[std::size_t(i)];
      EXPECT_GE(w, -1e-9);
      sum += w;
      const Point_3 p = t.point(loc.cell, i);
      for (int a = 0; a < 3; ++a) y[std::size_t(a)] += w * p[a];
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
    for (int a = 0; a < 3; ++a) { // y is a lattice translate of x
      const double k = (y[std::size_t(a)] - x[a]) / in.domain.edge(a);
      EXPECT_NEAR(k, std::round(k), 1e-9) << in.name;
    }
  }
}

TEST_P(Dtfe_on_inputs, InterpolationAtParticlesGivesTheirValues) {
  const Analysis_input& in = GetParam();
  T_index t(in.domain.iso());
  triangulate_indexed(t, in.points);
  const auto rho = p3dt::dtfe_densities(t, 1.0);
  std::vector<std::array<double, 3>> vel(in.points.size());
  for (std::size_t i = 0; i < vel.size(); ++i) vel[i] = {double(i), -2.0 * double(i), 0.5};
  for (std::size_t i = 0; i < in.points.size(); ++i) {
    EXPECT_NEAR(p3dt::dtfe_interpolate(t, rho, in.points[i]), rho[i], 1e-9 * rho[i]);
    const auto v = p3dt::dtfe_interpolate(t, vel, in.points[i]);
    EXPECT_NEAR(v[0], double(i), 1e-9 * double(in.points.size()));
    EXPECT_NEAR(v[1], -2.0 * double(i), 1e-9 * double(in.points.size()));
    EXPECT_NEAR(v[2], 0.5, 1e-12);
  }
}

// In each cell, a field that is linear in the cell's (lifted) vertex positions has exactly that
// gradient; for a velocity v = A·x the gradient is A and its decomposition follows.
TEST_P(Dtfe_on_inputs, GradientsOfLinearFieldsPerCell) {
  const Analysis_input& in = GetParam();
  T_index t(in.domain.iso());
  triangulate_indexed(t, in.points);
  const std::array<double, 3> g{1.5, -0.25, 3.0};
  const double A[3][3] = {{0.5, 1.0, -2.0}, {0.25, -1.0, 0.75}, {3.0, 0.0, 2.0}};
  std::vector<double> f(in.points.size(), 0.0);
  std::vector<std::array<double, 3>> vel(in.points.size(), {0, 0, 0});
  int tested = 0;
  for (auto c : t.unique_cell_handles()) {
    std::set<std::size_t> distinct;
    for (int i = 0; i < 4; ++i) distinct.insert(t.original(c->vertex(i))->info());
    if (distinct.size() != 4) continue; // a cell with two copies of one point (covering)
    for (int i = 0; i < 4; ++i) {
      const Point_3 p = t.point(c, i);
      const std::size_t k = t.original(c->vertex(i))->info();
      f[k] = g[0] * p.x() + g[1] * p.y() + g[2] * p.z() + 7.0;
      for (int a = 0; a < 3; ++a) vel[k][std::size_t(a)] = A[a][0] * p.x() + A[a][1] * p.y() + A[a][2] * p.z();
    }
    const double scale = 10 * std::abs(in.domain.a) + in.domain.longest(); // size of the coordinates
    const auto grad = p3dt::dtfe_gradient(t, c, f);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(grad[std::size_t(a)], g[std::size_t(a)], 1e-6 * scale) << in.name;
    const p3dt::Velocity_gradient vg = p3dt::dtfe_velocity_gradient(t, c, vel);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) EXPECT_NEAR(vg.d[std::size_t(a)][std::size_t(b)], A[a][b], 1e-6 * scale);
    EXPECT_NEAR(vg.divergence(), 1.5, 1e-5 * scale);
    const auto w = vg.vorticity();
    EXPECT_NEAR(w[0], A[2][1] - A[1][2], 1e-5 * scale);
    EXPECT_NEAR(w[1], A[0][2] - A[2][0], 1e-5 * scale);
    EXPECT_NEAR(w[2], A[1][0] - A[0][1], 1e-5 * scale);
    const auto s = vg.shear();
    EXPECT_NEAR(s[0][0] + s[1][1] + s[2][2], 0.0, 1e-5 * scale);
    EXPECT_NEAR(s[0][1], 0.5 * (A[0][1] + A[1][0]), 1e-5 * scale);
    EXPECT_EQ(s[0][1], s[1][0]);
    ++tested;
  }
  if (in.points.size() > 1) {
    EXPECT_GT(tested, 0) << in.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Inputs, Dtfe_on_inputs, ::testing::ValuesIn(analysis_inputs()),
                         [](const auto& info) { return info.param.name; });

// The cut of one tetrahedron by a plane (internal/Grid_integration.h), in each case: one, two or
// three corners below, and a corner on the plane. The pieces lie on their side, their volumes
// add up to the tetrahedron's, and so do the integrals of the linear field.
TEST(Dtfe, TetrahedronCutsKeepVolumeAndIntegral) {
  using p3dt::internal::Field_tetrahedron;
  using V = p3dt::internal::Vec3<double>;
  const Field_tetrahedron t{{{V(0, 0, 0), V(1, 0, 0), V(0, 1, 0), V(0.2, 0.3, 1)}}, {{1.0, 2.0, -1.0, 4.0}}};
  const auto integral = [](const Field_tetrahedron& p) {
    return p3dt::internal::volume(p) * (p.f[0] + p.f[1] + p.f[2] + p.f[3]) / 4;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (double s : {-0.5, 0.0, 0.1, 0.25, 0.5, 0.9, 1.0, 1.5}) {
      std::vector<Field_tetrahedron> below, above;
      p3dt::internal::split(t, axis, s, below, above);
      double v = 0, f = 0;
      for (const auto* side : {&below, &above})
        for (const auto& p : *side) {
          v += p3dt::internal::volume(p);
          f += integral(p);
          for (const V& x : p.p) {
            const double c = p3dt::internal::coordinate(x, axis);
            if (side == &below) EXPECT_LE(c, s);
            else EXPECT_GE(c, s);
          }
        }
      EXPECT_NEAR(v, p3dt::internal::volume(t), 1e-15) << "axis " << axis << " plane " << s;
      EXPECT_NEAR(f, integral(t), 1e-15) << "axis " << axis << " plane " << s;
    }
}

// Few points: tetrahedra that cross most of the box, cut into many voxels of a fine grid
// (each slab is cut from the tetrahedron itself, so the number of pieces stays proportional to
// the number of voxels met).
TEST(Dtfe, LargeTetrahedraOnAFineGrid) {
  T_index t(unit_cube.iso());
  triangulate_indexed(t, random_dyadic_points(6, unit_cube, 10));
  ASSERT_FALSE(t.is_1_cover());
  const auto rho = p3dt::dtfe_densities(t, 1.0);
  double mass = 0;
  for (double g : p3dt::dtfe_grid(t, rho, 32)) mass += g / (32.0 * 32.0 * 32.0);
  EXPECT_NEAR(mass, 6.0, 6e-12);
  const std::vector<double> ones(6, 1.0);
  for (double g : p3dt::dtfe_grid(t, ones, 16)) EXPECT_NEAR(g, 1.0, 1e-12);
}

TEST(Dtfe, CubicGridDensitiesHoldTheMass) {
  T_index t(unit_cube.iso());
  triangulate_indexed(t, cubic_grid(4, unit_cube));
  const auto rho = p3dt::dtfe_densities(t, 1.0 / 64);
  for (double r : rho) EXPECT_GT(r, 0.0);
  // The stars of the perturbed cut need not all have the same volume, so the densities need
  // not be equal; the grid still holds the total mass 1.
  double mass = 0;
  for (double g : p3dt::dtfe_grid(t, rho, 4)) mass += g / 64;
  EXPECT_NEAR(mass, 1.0, 1e-12);
}

TEST(Dtfe, BadArgumentsThrow) {
  T_index t(unit_cube.iso());
  EXPECT_THROW(p3dt::dtfe_locate(t, Point_3(0.5, 0.5, 0.5)), std::invalid_argument);
  triangulate_indexed(t, random_dyadic_points(30, unit_cube, 8));
  const auto rho = p3dt::dtfe_densities(t, 1.0);
  EXPECT_THROW(p3dt::dtfe_grid(t, rho, 0), std::invalid_argument);
  EXPECT_THROW(p3dt::dtfe_interpolate(t, rho, Point_3(1.5, 0.5, 0.5)), std::invalid_argument);
  EXPECT_THROW(p3dt::dtfe_densities(t, std::vector<double>(29, 1.0)), std::invalid_argument);
  // A point on an upper face is the point on the lower one.
  EXPECT_DOUBLE_EQ(p3dt::dtfe_interpolate(t, rho, Point_3(1.0, 0.25, 0.5)),
                   p3dt::dtfe_interpolate(t, rho, Point_3(0.0, 0.25, 0.5)));
}

TEST(Dtfe, GridProgressCancels) {
  T_index t(unit_cube.iso());
  triangulate_indexed(t, random_dyadic_points(300, unit_cube, 9));
  const auto rho = p3dt::dtfe_densities(t, 1.0);
  double last = -1;
  bool monotone = true;
  const auto grid = p3dt::dtfe_grid(t, rho, 4, p3dt::Info_index(), [&](double f) {
    monotone &= f >= last;
    last = f;
    return true;
  });
  EXPECT_EQ(grid.size(), 64u);
  EXPECT_TRUE(monotone);
  EXPECT_EQ(last, 1.0);
  EXPECT_TRUE(p3dt::dtfe_grid(t, rho, 4, p3dt::Info_index(), [](double f) { return f < 0.3; }).empty());
  EXPECT_TRUE(p3dt::dtfe_densities(t, 1.0, p3dt::Info_index(), 0, [](double) { return false; }).empty());
}

} // namespace

} // namespace p3dt_test::dtfe_tests
