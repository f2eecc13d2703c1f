// Tests of include/p3dt/Periodic_3_voronoi_3.h: circumcentres, Voronoi volumes (exact and in
// double), contiguous volumes, Voronoi cells and neighbours, on random, clustered and lattice
// inputs in the 1-sheeted torus and in the 27-sheeted covering.
//
// The sums are checked exactly with CGAL::Exact_rational (Σ Voronoi volumes = the box volume
// c_x·c_y·c_z, Σ contiguous volumes = 4 times that). The double versions are compared with the
// exact ones at a relative tolerance of 1e-9 of the box volume; why that tolerance: see
// doc/analysis.md, "Tolerances".
#include "support/analysis_helpers.h"

#include <p3dt/Periodic_3_voronoi_3.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_rational.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <set>
#include <thread>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::voronoi_tests {

namespace {

using Exact = CGAL::Exact_rational;

constexpr double tolerance = 1e-9; // relative to the box volume, see doc/analysis.md

Exact exact_volume(const Domain& d) { return Exact(d.edge(0)) * Exact(d.edge(1)) * Exact(d.edge(2)); }

class Voronoi_on_inputs : public ::testing::TestWithParam<Analysis_input> {};

TEST_P(Voronoi_on_inputs, StateIsTheExpectedOne) {
  const Analysis_input& in = GetParam();
  T_index t(in.domain.iso());
  triangulate_indexed(t, in.points);
  ASSERT_TRUE(t.is_valid());
  EXPECT_EQ(t.is_1_cover(), in.one_sheet) << in.name;
  EXPECT_EQ(t.number_of_vertices(), in.points.size());
}

TEST_P(Voronoi_on_inputs, ExactVoronoiVolumesSumToTheBoxVolume) {
  const Analysis_input& in = GetParam();
  T_index t(in.domain.iso());
  triangulate_indexed(t, in.points);
  const std::vector<Exact> vol = p3dt::voronoi_volumes<Exact>(t);
  ASSERT_EQ(vol.size(), in.points.size());
  Exact sum(0);
  for (const Exact& v : vol) {
    EXPECT_GT(v, Exact(0));
    sum += v;
  }
  EXPECT_EQ(sum, exact_volume(in.domain)) << in.name;
}

TEST_P(Voronoi_on_inputs, ExactContiguousVolumesSumToFourBoxVolumes) {
  const Analysis_input& in = GetParam();
  T_index t(in.domain.iso());
  triangulate_indexed(t, in.points);
  const std::vector<Exact> vol = p3dt::contiguous_voronoi_volumes<Exact>(t);
  ASSERT_EQ(vol.size(), in.points.size());
  Exact sum(0);
  for (const Exact& v : vol) sum += v;
  EXPECT_EQ(sum, Exact(4) * exact_volume(in.domain)) << in.name;
}

TEST_P(Voronoi_on_inputs, DoubleVolumesAgreeWithExactOnes) {
  const Analysis_input& in = GetParam();
  T_index t(in.domain.iso());
  triangulate_indexed(t, in.points);
  const double box = in.domain.volume();
  const auto exact = p3dt::voronoi_volumes<Exact>(t);
  const auto approx = p3dt::voronoi_volumes(t);
  const auto exact_w = p3dt::contiguous_voronoi_volumes<Exact>(t);
  const auto approx_w = p3dt::contiguous_voronoi_volumes(t);
  double sum = 0, sum_w = 0;
  for (std::size_t i = 0; i < exact.size(); ++i) {
    EXPECT_NEAR(approx[i], CGAL::to_double(exact[i]), tolerance * box) << in.name << " vertex " << i;
    EXPECT_NEAR(approx_w[i], CGAL::to_double(exact_w[i]), tolerance * box) << in.name << " vertex " << i;
    sum += approx[i];
    sum_w += approx_w[i];
  }
  EXPECT_NEAR(sum / box, 1.0, tolerance) << in.name;
  EXPECT_NEAR(sum_w / box, 4.0, tolerance) << in.name;
}

// The cell-by-cell decomposition and the face-by-face one (pyramids over the Voronoi faces,
// built by circulating around each Delaunay edge) are different computations of the same volume.
TEST_P(Voronoi_on_inputs, CellsAndNeighboursAgreeWithVolumes) {
  const Analysis_input& in = GetParam();
  T_index t(in.domain.iso());
  triangulate_indexed(t, in.points);
  const double box = in.domain.volume();
  const auto vol = p3dt::voronoi_volumes(t);
  const auto nb = p3dt::voronoi_neighbors(t);
  ASSERT_EQ(nb.size(), in.points.size());
  std::size_t entries = 0;
  for (auto v : t.unique_vertex_handles()) {
    const std::size_t i = v->info();
    const p3dt::Voronoi_cell<T_index> cell = p3dt::voronoi_cell(t, v);
    EXPECT_EQ(cell.vertex, v);
    EXPECT_NEAR(cell.volume, vol[i], tolerance * box) << in.name << " vertex " << i;
    ASSERT_EQ(cell.faces.size(), nb[i].size()) << in.name << " vertex " << i;
    entries += nb[i].size();
    // Each face is the bisector of v and the neighbour's copy: its corners are equidistant.
    for (const auto& f : cell.faces) {
      EXPECT_GE(f.area, -tolerance * box);
      const Point_3 q = t.construct_point(f.neighbor->point(), f.offset);
      for (const Point_3& x : f.polygon) {
        const double dv = std::sqrt(CGAL::to_double(CGAL::squared_distance(x, v->point())));
        const double dq = std::sqrt(CGAL::to_double(CGAL::squared_distance(x, q)));
        EXPECT_NEAR(dv, dq, 1e-9 * in.domain.longest());
      }
      // The neighbour list has the same face (same neighbour, offset and area).
      bool found = false;
      for (const auto& n : nb[i])
        found |= n.index == f.neighbor->info() && n.offset[0] == f.offset[0] && n.offset[1] == f.offset[1] &&
                 n.offset[2] == f.offset[2] && std::abs(n.area - f.area) <= tolerance * box;
      EXPECT_TRUE(found) << in.name << " vertex " << i;
    }
  }
  EXPECT_EQ(entries, 2 * t.number_of_edges());
}

TEST_P(Voronoi_on_inputs, CircumcentresAreEquidistantAndDualsInTheDomain) {
  const Analysis_input& in = GetParam();
  T_index t(in.domain.iso());
  triangulate_indexed(t, in.points);
  for (auto c : t.unique_cell_handles()) {
    const Point_3 x = p3dt::circumcenter(t, c);
    const double r0 = std::sqrt(CGAL::to_double(CGAL::squared_distance(x, t.point(c, 0))));
    for (int i = 1; i < 4; ++i)
      EXPECT_NEAR(std::sqrt(CGAL::to_double(CGAL::squared_distance(x, t.point(c, i)))), r0, 1e-9 * in.domain.longest());
    const Point_3 y = p3dt::dual(t, c);
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(y[a], in.domain.a);
      EXPECT_LT(y[a], in.domain.a + in.domain.edge(a));
      const double shift = (y[a] - x[a]) / in.domain.edge(a); // an integer number of periods
      EXPECT_NEAR(shift, std::round(shift), 1e-9);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Inputs, Voronoi_on_inputs, ::testing::ValuesIn(analysis_inputs()),
                         [](const auto& info) { return info.param.name; });

// ---- Named exact values ------------------------------------------------------------------------

TEST(Voronoi, CubicGridCellsAreCubes) {
  T_index t(unit_cube.iso());
  triangulate_indexed(t, cubic_grid(4, unit_cube));
  for (const Exact& v : p3dt::voronoi_volumes<Exact>(t)) EXPECT_EQ(v, Exact(1) / Exact(64));
  for (const Exact& v : p3dt::contiguous_voronoi_volumes<Exact>(t)) EXPECT_GT(v, Exact(0));
  // Six faces of area 1/16 (the cube's); every other Delaunay edge of the perturbed cut has
  // an empty dual face (its corners all coincide at a cube corner).
  for (const auto& list : p3dt::voronoi_neighbors(t)) {
    int faces = 0;
    for (const auto& n : list) {
      if (n.area > 0) {
        ++faces;
        EXPECT_DOUBLE_EQ(n.area, 1.0 / 16);
        EXPECT_EQ(std::abs(n.offset[0]) + std::abs(n.offset[1]) + std::abs(n.offset[2]) <= 1, true);
      } else {
        EXPECT_EQ(n.area, 0.0);
      }
    }
    EXPECT_EQ(faces, 6);
  }
}

// A 16^3 grid with every coordinate moved by -1, 0 or 1 units of 2^-51 (about 7e-15 of the
// spacing, as in initial conditions at high redshift): nearly flat cells whose double volume
// rounds badly, or to 0. The double Voronoi volumes and cells must still be finite and agree
// with the exact volumes (they used to be NaN for 16 vertices of a set like this).
TEST(Voronoi, NearlyExactGridHasFiniteDoubleVolumes) {
  std::mt19937 g(3);
  std::vector<Point_3> pts;
  const double ulp = std::ldexp(1.0, -51);
  // 16^3 points; 8^3 when P3DT_TEST_SCALE shrinks the test (a power of two, so that i/side is
  // exact before the ulp is added).
  const int side = scaled_side(16, 8) < 16 ? 8 : 16;
  auto x = [&](int i) {
    double v = i / double(side) + double(int(g() % 3) - 1) * ulp;
    return v < 0 ? v + 1 : v;
  };
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j)
      for (int k = 0; k < side; ++k) pts.emplace_back(x(i), x(j), x(k));
  T_index t(unit_cube.iso());
  triangulate_indexed(t, pts);
  ASSERT_TRUE(t.is_valid());
  const std::vector<Exact> exact = p3dt::voronoi_volumes<Exact>(t);
  const std::vector<double> rounded = p3dt::voronoi_volumes<double>(t);
  Exact sum(0);
  for (const Exact& v : exact) sum += v;
  EXPECT_EQ(sum, Exact(1));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    ASSERT_TRUE(std::isfinite(rounded[i])) << "vertex " << i;
    EXPECT_NEAR(rounded[i], CGAL::to_double(exact[i]), 1e-12) << "vertex " << i;
  }
  for (T_index::Vertex_handle v : t.unique_vertex_handles())
    EXPECT_NEAR(p3dt::voronoi_cell(t, v).volume, CGAL::to_double(exact[std::size_t(v->info())]), 1e-12);
}

// In a cuboid the Voronoi cells of a grid are boxes: with spacings (1/4, 1/4, 1/4) in the
// 2:1:1 box, cubes of volume 1/64; with (1/8, 1/8, 1/2) in the 1:1:4 box of edges (1/2, 1/2,
// 2), boxes of 1/128 whose faces have areas 1/16 (four) and 1/64 (two).
TEST(Voronoi, CuboidGridCellsAreBoxes) {
  struct Case {
    Domain d;
    std::array<int, 3> k;
    Exact volume;
    std::multiset<double> areas;
  };
  const std::vector<Case> cases = {
      {Domain{0.0, 1.0, {{2, 1, 1}}}, {{8, 4, 4}}, Exact(1) / Exact(64), {1.0 / 16, 1.0 / 16, 1.0 / 16, 1.0 / 16, 1.0 / 16, 1.0 / 16}},
      {Domain{-1.0, 0.5, {{1, 1, 4}}}, {{4, 4, 4}}, Exact(1) / Exact(128), {1.0 / 64, 1.0 / 64, 1.0 / 16, 1.0 / 16, 1.0 / 16, 1.0 / 16}}};
  for (const Case& c : cases) {
    T_index t(c.d.iso());
    triangulate_indexed(t, box_grid(c.k, c.d));
    ASSERT_TRUE(t.is_valid());
    for (const Exact& v : p3dt::voronoi_volumes<Exact>(t)) EXPECT_EQ(v, c.volume) << c.d.name();
    Exact contiguous(0);
    for (const Exact& v : p3dt::contiguous_voronoi_volumes<Exact>(t)) contiguous += v;
    EXPECT_EQ(contiguous, Exact(4) * exact_volume(c.d)) << c.d.name();
    for (auto v : t.unique_vertex_handles()) {
      const auto cell = p3dt::voronoi_cell(t, v);
      EXPECT_NEAR(cell.volume, CGAL::to_double(c.volume), 1e-15) << c.d.name();
      std::multiset<double> areas;
      for (const auto& f : cell.faces)
        if (f.area > 1e-12) areas.insert(f.area);
      ASSERT_EQ(areas.size(), c.areas.size()) << c.d.name();
      for (auto x = areas.begin(), y = c.areas.begin(); x != areas.end(); ++x, ++y) EXPECT_NEAR(*x, *y, 1e-15);
    }
  }
}

TEST(Voronoi, BccCellsAreTruncatedOctahedra) {
  T_index t(unit_cube.iso());
  triangulate_indexed(t, bcc_lattice(4, unit_cube));
  for (const Exact& v : p3dt::voronoi_volumes<Exact>(t)) EXPECT_EQ(v, Exact(1) / Exact(128));
  for (auto v : t.unique_vertex_handles()) {
    const auto cell = p3dt::voronoi_cell(t, v);
    int faces = 0;
    for (const auto& f : cell.faces) faces += f.area > 1e-12;
    EXPECT_EQ(faces, 14); // 8 hexagons and 6 squares
  }
}

// One point: its Voronoi cell is the whole torus, and each tetrahedron has it four times.
TEST(Voronoi, OnePointOwnsTheTorus) {
  T_index t(big_cube.iso());
  triangulate_indexed(t, {Point_3(3, -7, 12.5)});
  ASSERT_FALSE(t.is_1_cover());
  EXPECT_EQ(p3dt::voronoi_volumes<Exact>(t)[0], exact_volume(big_cube));
  EXPECT_EQ(p3dt::contiguous_voronoi_volumes<Exact>(t)[0], Exact(4) * exact_volume(big_cube));
  const auto cell = p3dt::voronoi_cell(t, t.unique_vertices_begin().base());
  EXPECT_NEAR(cell.volume, 1e6, 1e-3);
  int faces = 0;
  for (const auto& f : cell.faces) {
    EXPECT_EQ(f.neighbor, cell.vertex); // every neighbour is a copy of the point itself
    if (f.area > 1e-9) {
      ++faces;
      EXPECT_NEAR(f.area, 1e4, 1e-6);
    }
  }
  EXPECT_EQ(faces, 6);
}

// ---- Input order, duplicates, errors, progress -------------------------------------------------

TEST(Voronoi, ResultsFollowTheInputOrder) {
  const auto pts = random_dyadic_points(100, unit_cube, 21);
  T_index t(unit_cube.iso());
  triangulate_indexed(t, pts);
  const auto vol = p3dt::voronoi_volumes(t);
  for (auto v : t.unique_vertex_handles()) {
    EXPECT_EQ(v->point(), pts[v->info()]);
    EXPECT_NEAR(p3dt::voronoi_cell(t, v).volume, vol[v->info()], 1e-12);
  }
}

TEST(Voronoi, DuplicateInputIndicesAreMissing) {
  auto pts = random_dyadic_points(50, unit_cube, 22);
  pts.push_back(pts[7]); // index 50 is the same point of the torus as index 7
  T_index t(unit_cube.iso());
  triangulate_indexed(t, pts);
  ASSERT_EQ(t.number_of_vertices(), 50u);
  const auto vol = p3dt::voronoi_volumes(t, p3dt::Info_index(), pts.size());
  ASSERT_EQ(vol.size(), 51u);
  const bool first_kept = !std::isnan(vol[7]);
  EXPECT_NE(first_kept, !std::isnan(vol[50])); // exactly one of the two carries the vertex
  EXPECT_EQ(p3dt::voronoi_volumes<Exact>(t, p3dt::Info_index(), 51)[first_kept ? 50 : 7], Exact(-1));
  double sum = 0;
  for (double v : vol)
    if (!std::isnan(v)) sum += v;
  EXPECT_NEAR(sum, 1.0, tolerance);
}

TEST(Voronoi, TooSmallInputCountThrows) {
  T_index t(unit_cube.iso());
  triangulate_indexed(t, random_dyadic_points(20, unit_cube, 23));
  EXPECT_THROW(p3dt::voronoi_volumes(t, p3dt::Info_index(), 10), std::invalid_argument);
  EXPECT_THROW(p3dt::voronoi_neighbors(t, p3dt::Info_index(), 19), std::invalid_argument);
}

TEST(Voronoi, EmptyTriangulationGivesEmptyArrays) {
  T_index t(unit_cube.iso());
  EXPECT_TRUE(p3dt::voronoi_volumes(t).empty());
  EXPECT_TRUE(p3dt::contiguous_voronoi_volumes(t).empty());
  EXPECT_TRUE(p3dt::voronoi_neighbors(t).empty());
  EXPECT_EQ(p3dt::voronoi_volumes(t, p3dt::Info_index(), 3).size(), 3u);
}

// The queries write nothing: Voronoi cells and volumes computed from several threads at once
// are those of a serial run.
TEST(Voronoi, ConcurrentQueriesAgreeWithSerialOnes) {
  T_index t(unit_cube.iso());
  triangulate_indexed(t, random_dyadic_points(400, unit_cube, 25));
  std::vector<T_index::Vertex_handle> vertices;
  for (auto v : t.unique_vertex_handles()) vertices.push_back(v);
  std::vector<double> serial;
  for (auto v : vertices) serial.push_back(p3dt::voronoi_cell(t, v).volume);
  const auto serial_volumes = p3dt::voronoi_volumes(t);
  std::vector<std::vector<double>> parallel(4, std::vector<double>(vertices.size()));
  std::vector<std::vector<double>> volumes(4);
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < 4; ++k)
    threads.emplace_back([&, k] {
      for (std::size_t i = 0; i < vertices.size(); ++i) parallel[k][i] = p3dt::voronoi_cell(t, vertices[i]).volume;
      volumes[k] = p3dt::voronoi_volumes(t);
    });
  for (auto& th : threads) th.join();
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(parallel[k], serial);
    EXPECT_EQ(volumes[k], serial_volumes);
  }
  EXPECT_TRUE(t.is_valid());
}

TEST(Voronoi, ProgressIsReportedAndCancels) {
  T_index t(unit_cube.iso());
  triangulate_indexed(t, random_dyadic_points(500, unit_cube, 24));
  std::vector<double> seen;
  const auto vol = p3dt::voronoi_volumes(t, p3dt::Info_index(), 0, [&](double f) {
    seen.push_back(f);
    return true;
  });
  EXPECT_EQ(vol.size(), 500u);
  ASSERT_GE(seen.size(), 10u);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_EQ(seen.front(), 0.0);
  EXPECT_EQ(seen.back(), 1.0);
  int calls = 0;
  const auto stop_at_half = [&](double f) {
    ++calls;
    return f < 0.5;
  };
  EXPECT_TRUE(p3dt::voronoi_volumes(t, p3dt::Info_index(), 0, stop_at_half).empty());
  EXPECT_TRUE(p3dt::contiguous_voronoi_volumes(t, p3dt::Info_index(), 0, stop_at_half).empty());
  EXPECT_TRUE(p3dt::voronoi_neighbors(t, p3dt::Info_index(), 0, stop_at_half).empty());
  EXPECT_GT(calls, 3);
  EXPECT_TRUE(t.is_valid()); // the triangulation is untouched
}

// With an exact kernel the exact volumes are those of the points themselves: a coordinate or
// a domain edge that is not a double (1/3) is refused rather than rounded; doubles (dyadic
// here) give the exact volumes, which sum to the box volume.
TEST(Voronoi, ExactVolumesRefuseCoordinatesThatAreNotDoubles) {
  using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;
  using Gt_e = p3dt::Periodic_3_Delaunay_triangulation_traits_3<Epeck>;
  using T_e = Indexed_triangulation<Gt_e>;
  const std::vector<Point_3> pts = random_dyadic_points(200, unit_cube, 25);
  for (const Epeck::FT& c : {Epeck::FT(1), Epeck::FT(1) / 3}) {
    T_e t(Gt_e::Iso_cuboid_3(Epeck::Point_3(0, 0, 0), Epeck::Point_3(c, c, 2 * c)));
    std::vector<std::pair<Epeck::Point_3, std::size_t>> in;
    for (std::size_t i = 0; i < pts.size(); ++i)
      in.emplace_back(Epeck::Point_3(c * pts[i].x(), c * pts[i].y(), 2 * c * pts[i].z()), i);
    t.insert(in.begin(), in.end());
    ASSERT_TRUE(t.is_valid());
    if (c == Epeck::FT(1)) {
      Exact sum(0);
      for (const Exact& v : p3dt::voronoi_volumes<Exact>(t)) sum += v;
      EXPECT_EQ(sum, Exact(2));
    } else {
      EXPECT_THROW(p3dt::voronoi_volumes<Exact>(t), std::invalid_argument);
      EXPECT_THROW(p3dt::contiguous_voronoi_volumes<Exact>(t), std::invalid_argument);
      double sum = 0; // in double, rounding is expected
      for (double v : p3dt::voronoi_volumes(t)) sum += v;
      EXPECT_NEAR(sum, 2.0 / 27, 1e-12);
    }
  }
}

} // namespace

} // namespace p3dt_test::voronoi_tests
