// p3dt quick start: the Delaunay triangulation of two built-in point sets in the flat torus
// [0,100)^3, with a short summary of each.
//
//  * 100 000 pseudo-random points: well spread, so the triangulation is stored in 1 sheet,
//    each point once, and every later insertion is guaranteed to stay there;
//  * 10 pseudo-random points: too few for their Delaunay cells to form a simplicial complex
//    of the torus, so the triangulation stays in the 27-sheeted covering (3x3x3 copies of
//    each point), and number_of_sheets() says so.
//
// The program exits with status 1 if a triangulation fails is_valid(), lost a point, or if
// its unique cells do not tile the torus; CTest runs it as the test example_quickstart.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <p3dt/Periodic_3_Delaunay_triangulation_3.h>

#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <random>
#include <string>
#include <vector>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Gt = p3dt::Periodic_3_Delaunay_triangulation_traits_3<K>;
using T = p3dt::Periodic_3_Delaunay_triangulation_3<Gt>;
using Point = T::Point;

namespace {

constexpr double edge = 100.0; // the domain is [0, edge)^3

// n points with coordinates edge * r / 2^32, r a raw 32-bit output of std::mt19937. The raw
// output is the same on every platform, unlike std::uniform_real_distribution's, so every
// machine triangulates the same points; the largest value, edge * (1 - 2^-32), is still < edge.
std::vector<Point> random_points(std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  auto coordinate = [&rng] { return edge * (double(rng()) / 4294967296.0); };
  std::vector<Point> points;
  points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = coordinate();
    const double y = coordinate();
    const double z = coordinate();
    points.emplace_back(x, y, z);
  }
  return points;
}

// The total volume of the cells of the torus, each once (unique iterators), placed in R^3 by
// their offsets. It equals edge^3 up to rounding: the cells tile the torus.
double volume_of_unique_cells(const T& t) {
  double volume = 0;
  for (auto it = t.unique_cells_begin(); it != t.unique_cells_end(); ++it) {
    const T::Cell_handle c = it.base();
    volume += CGAL::to_double(t.tetrahedron(t.periodic_tetrahedron(c)).volume());
  }
  return volume;
}

const char* yes_no(bool b) { return b ? "yes" : "no"; }

// Triangulates `points`, prints the summary, returns whether every check passed.
bool run(const std::string& title, const std::vector<Point>& points) {
  T t(Gt::Iso_cuboid_3(0, 0, 0, edge, edge, edge));

  const auto start = std::chrono::steady_clock::now();
  t.insert(points.begin(), points.end());
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;

  const bool valid = t.is_valid();
  const double volume_ratio = volume_of_unique_cells(t) / (edge * edge * edge);
  const T::Covering_sheets h = t.number_of_sheets();

  std::cout << title << '\n'
            << "  vertices              " << t.number_of_vertices() << '\n'
            << "  cells                 " << t.number_of_cells() << '\n'
            << "  facets                " << t.number_of_facets() << '\n'
            << "  edges                 " << t.number_of_edges() << '\n'
            << "  sheets                " << h[0] << 'x' << h[1] << 'x' << h[2]
            << (t.is_1_cover() ? "  (1-sheeted torus: each point stored once)"
                               : "  (27-sheeted covering: 1 sheet would not be a simplicial "
                                 "complex)")
            << '\n';
  if (!t.is_1_cover())
    std::cout << "  stored cells          " << t.number_of_stored_cells()
              << "  (27 copies of each cell)\n";
  std::cout << "  1-sheet guarantee     " << yes_no(t.is_1_cover_guaranteed()) << '\n'
            << "  is_valid()            " << yes_no(valid) << '\n'
            << "  volume of cells / c^3 " << std::fixed << std::setprecision(9) << volume_ratio
            << '\n'
            << "  insertion time        " << std::setprecision(3) << elapsed.count() << " s\n\n"
            << std::defaultfloat;

  return valid && t.number_of_vertices() == points.size() &&
         std::fabs(volume_ratio - 1.0) < 1e-9;
}

} // namespace

int main() {
  std::cout << "p3dt quickstart: Delaunay triangulations of the flat torus [0,100)^3\n\n";
  bool ok = run("100000 pseudo-random points (std::mt19937, seed 42)", random_points(100000, 42));
  ok = run("10 pseudo-random points (std::mt19937, seed 42)", random_points(10, 42)) && ok;
  if (!ok) {
    std::cerr << "quickstart: a check failed\n";
    return 1;
  }
  return 0;
}
