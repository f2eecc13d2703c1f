// Smallest possible user of an installed p3dt: triangulate 200 random points
// in the unit cube and check the result.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <p3dt/Periodic_3_Delaunay_triangulation_3.h>

#include <cstddef>
#include <iostream>
#include <random>
#include <vector>

using K  = CGAL::Exact_predicates_inexact_constructions_kernel;
using Gt = p3dt::Periodic_3_Delaunay_triangulation_traits_3<K>;
using T  = p3dt::Periodic_3_Delaunay_triangulation_3<Gt>;

int main()
{
  constexpr std::size_t n = 200;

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

  const bool valid = t.is_valid();
  const std::size_t nv = t.number_of_vertices();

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
