// Smallest possible user of an installed p3dt: triangulate 200 random points
// in the unit cube and check the result. Built with P3DT_CONSUMER_PARALLEL (the component
// "parallel"), it triangulates 20000 points with a data structure tagged CGAL::Parallel_tag,
// on the threads TBB allows, and checks them against the sequential class.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <p3dt/Periodic_3_Delaunay_triangulation_3.h>

#include <cstddef>
#include <iostream>
#include <random>
#include <vector>

using K  = CGAL::Exact_predicates_inexact_constructions_kernel;
using Gt = p3dt::Periodic_3_Delaunay_triangulation_traits_3<K>;
#ifdef P3DT_CONSUMER_PARALLEL
using Tds = CGAL::Triangulation_data_structure_3<
    CGAL::Triangulation_vertex_base_3<Gt, p3dt::Periodic_3_triangulation_ds_vertex_base_3<>>,
    CGAL::Triangulation_cell_base_3<Gt, p3dt::Periodic_3_triangulation_ds_cell_base_3<>>, CGAL::Parallel_tag>;
using T  = p3dt::Periodic_3_Delaunay_triangulation_3<Gt, Tds>;
constexpr std::size_t n = 20000;
#else
using T  = p3dt::Periodic_3_Delaunay_triangulation_3<Gt>;
constexpr std::size_t n = 200;
#endif

int main()
{
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> coord(0.0, 1.0);

  std::vector<K::Point_3> pts;
  pts.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = coord(rng);
    const double y = coord(rng);
    const double z = coord(rng);
    pts.emplace_back(x, y, z);
  }

  T t(Gt::Iso_cuboid_3(0, 0, 0, 1, 1, 1));
  t.insert(pts.begin(), pts.end());

  bool valid = t.is_valid();
  const std::size_t nv = t.number_of_vertices();
#ifdef P3DT_CONSUMER_PARALLEL
  p3dt::Periodic_3_Delaunay_triangulation_3<Gt> sequential(Gt::Iso_cuboid_3(0, 0, 0, 1, 1, 1));
  sequential.insert(pts.begin(), pts.end());
  valid = valid && t.number_of_cells() == sequential.number_of_cells();
#endif

  if (!valid || nv != n) {
    std::cerr << "consumer: FAILED:";
    if (!valid)
      std::cerr << " triangulation is not valid;";
    if (nv != n)
      std::cerr << " expected " << n << " vertices, got " << nv << ';';
    std::cerr << '\n';
    return 1;
  }

  std::cout << "consumer: OK, " << nv << " vertices, valid triangulation\n";
  return 0;
}
