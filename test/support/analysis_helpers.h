// Shared helpers of the analysis tests (voronoi.cpp, dtfe.cpp, vtk_writer.cpp): a
// triangulation whose vertices carry their input index, and the named inputs every analysis
// check runs on (random, clustered, lattice; cubes and cuboids; 1 sheet and the covering).
#ifndef P3DT_TEST_SUPPORT_ANALYSIS_HELPERS_H
#define P3DT_TEST_SUPPORT_ANALYSIS_HELPERS_H

#include "support/p3dt_helpers.h"

#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <string>
#include <utility>
#include <vector>

namespace p3dt_test {

/// A triangulation with traits G whose vertices remember their input index (`info()`).
template <class G>
using Indexed_triangulation = p3dt::Periodic_3_Delaunay_triangulation_3<
    G, CGAL::Triangulation_data_structure_3<
           CGAL::Triangulation_vertex_base_with_info_3<
               std::size_t, G, CGAL::Triangulation_vertex_base_3<G, p3dt::Periodic_3_triangulation_ds_vertex_base_3<>>>,
           CGAL::Triangulation_cell_base_3<G, p3dt::Periodic_3_triangulation_ds_cell_base_3<>>>>;
/// The same with the tests' traits.
using T_index = Indexed_triangulation<Gt>;

/// The triangulation of pts, each vertex carrying the index of its point.
inline void triangulate_indexed(T_index& t, const std::vector<Point_3>& pts) {
  std::vector<std::pair<Point_3, std::size_t>> in;
  for (std::size_t i = 0; i < pts.size(); ++i) in.emplace_back(pts[i], i);
  t.insert(in.begin(), in.end());
}

/// A named point set with the state its triangulation must end in.
struct Analysis_input {
  std::string name;
  Domain domain;
  std::vector<Point_3> points;
  bool one_sheet; // expected state after the range insertion
};

/// Random, clustered and lattice inputs in both states, in cubes and in cuboids. Lattices are
/// exact (dyadic spacing) and maximally degenerate: every Voronoi vertex is shared by several
/// Delaunay cells.
inline std::vector<Analysis_input> analysis_inputs() {
  std::vector<Analysis_input> in;
  in.push_back({"random_300", unit_cube, random_dyadic_points(300, unit_cube, 11), true});
  in.push_back({"random_300_big_cube", big_cube, random_dyadic_points(300, big_cube, 12), true});
  // Two dense clusters in a sparse background; too sparse a background leaves the
  // triangulation in the covering (its long edges cross the empty regions).
  const auto clustered = [](std::size_t background, std::uint32_t seed) {
    std::vector<Point_3> pts = random_dyadic_points(background, unit_cube, seed);
    const auto a = dyadic_cluster(120, Point_3(0.25, 0.25, 0.25), 1.0 / 16, seed + 1);
    const auto b = dyadic_cluster(120, Point_3(0.75, 0.5, 0.125), 1.0 / 32, seed + 2);
    pts.insert(pts.end(), a.begin(), a.end());
    pts.insert(pts.end(), b.begin(), b.end());
    return pts;
  };
  in.push_back({"clustered_640", unit_cube, clustered(400, 13), true});
  in.push_back({"clustered_300_covering", unit_cube, clustered(60, 13), false});
  in.push_back({"cubic_grid_4", unit_cube, cubic_grid(4, unit_cube), true});
  in.push_back({"bcc_lattice_4", unit_cube, bcc_lattice(4, unit_cube), true});
  in.push_back({"one_point_covering", unit_cube, {Point_3(0.25, 0.5, 0.125)}, false});
  in.push_back({"random_6_covering", unit_cube, random_dyadic_points(6, unit_cube, 16), false});
  in.push_back({"cubic_grid_2_covering", unit_cube, cubic_grid(2, unit_cube), false});
  // Cuboids: every axis has its own period (and the 1:2:3 box its corner at -1/2).
  const Domain box_1_1_4{0.0, 0.5, {{1, 1, 4}}}, box_2_1_1{0.0, 1.0, {{2, 1, 1}}}, box_1_2_3{-0.5, 1.0, {{1, 2, 3}}};
  in.push_back({"random_300_box_1_1_4", box_1_1_4, random_dyadic_points(300, box_1_1_4, 19), true});
  in.push_back({"bcc_lattice_4_box_1_1_4", box_1_1_4, bcc_lattice(4, box_1_1_4), true});
  in.push_back({"cube_grid_8x4x4_box_2_1_1", box_2_1_1, box_grid({8, 4, 4}, box_2_1_1), true});
  in.push_back({"random_400_box_1_2_3_covering", box_1_2_3, random_dyadic_points(400, box_1_2_3, 17), false});
  return in;
}

/// For gtest's messages about parameterised tests.
inline void PrintTo(const Analysis_input& in, std::ostream* os) { *os << in.name; }

} // namespace p3dt_test

#endif // P3DT_TEST_SUPPORT_ANALYSIS_HELPERS_H
