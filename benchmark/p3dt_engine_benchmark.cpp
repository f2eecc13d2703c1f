// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// The engine's four hot paths on one uniform point set, for comparing two versions of the
// headers (build this file against each, run them alternately): range insertion, one-by-one
// insertion in random order without hints, one move_points() time step at a given displacement
// (cells sorted first, as a run of time steps does), and the Voronoi volumes. Prints one line
// per run and a markdown row of medians; with --csv, appends the medians to a file.
//
//   ./benchmark/p3dt_engine_benchmark --n 1000000 --repeat 3 --displacement 0.05
#include <p3dt/Periodic_3_Delaunay_triangulation_3.h>
#include <p3dt/Periodic_3_Delaunay_triangulation_traits_3.h>
#include <p3dt/Periodic_3_triangulation_ds_vertex_base_3.h>
#include <p3dt/Periodic_3_voronoi_3.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Gt = p3dt::Periodic_3_Delaunay_triangulation_traits_3<K>;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<
    std::size_t, Gt, CGAL::Triangulation_vertex_base_3<Gt, p3dt::Periodic_3_triangulation_ds_vertex_base_3<>>>;
using Cb = CGAL::Triangulation_cell_base_3<Gt, p3dt::Periodic_3_triangulation_ds_cell_base_3<>>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using T = p3dt::Periodic_3_Delaunay_triangulation_3<Gt, Tds>;
using Point = K::Point_3;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Options {
  std::size_t n = 1000000;
  int repeat = 3;
  double displacement = 0.05;
  std::uint32_t seed = 20261222;
  std::string label = "p3dt", csv;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument("missing value after " + a);
      return argv[++i];
    };
    if (a == "--n") o.n = std::size_t(std::stod(next()));
    else if (a == "--repeat") o.repeat = std::stoi(next());
    else if (a == "--displacement") o.displacement = std::stod(next());
    else if (a == "--seed") o.seed = std::uint32_t(std::stoul(next()));
    else if (a == "--label") o.label = next();
    else if (a == "--csv") o.csv = next();
    else throw std::invalid_argument("unknown option " + a + " (--n, --repeat, --displacement, --seed, --label, --csv)");
  }
  return o;
}

} // namespace

int main(int argc, char** argv) try {
  const Options o = parse(argc, argv);
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::pair<Point, std::size_t>> pts;
  for (std::size_t i = 0; i < o.n; ++i) pts.emplace_back(Point(u(rng), u(rng), u(rng)), i);
  // The time step: each point moves by up to `displacement` of the mean spacing, in each axis.
  const double step = o.displacement * std::cbrt(1.0 / double(o.n));
  std::vector<Point> target;
  for (const auto& p : pts) {
    auto wrap = [](double x) { return x - std::floor(x); };
    target.emplace_back(wrap(p.first.x() + step * (2 * u(rng) - 1)), wrap(p.first.y() + step * (2 * u(rng) - 1)),
                        wrap(p.first.z() + step * (2 * u(rng) - 1)));
  }
  std::vector<Point> shuffled;
  for (const auto& p : pts) shuffled.push_back(p.first);
  std::shuffle(shuffled.begin(), shuffled.end(), rng);

  std::vector<double> range_s, one_s, step_s, voronoi_s;
  double volume_sum = 0;
  std::size_t cells = 0;
  for (int r = 0; r < o.repeat; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    T t;
    t.insert(pts.begin(), pts.end());
    range_s.push_back(seconds_since(t0));
    cells = t.number_of_cells();

    t0 = std::chrono::steady_clock::now();
    const std::vector<double> vol = p3dt::voronoi_volumes(t, p3dt::Info_index(), o.n);
    voronoi_s.push_back(seconds_since(t0));
    volume_sum = 0;
    for (double v : vol) volume_sum += v;

    t.spatially_sort_cells();
    std::vector<std::pair<T::Vertex_handle, Point>> moves;
    for (auto v : t.unique_vertex_handles()) moves.emplace_back(v, target[v->info()]);
    t0 = std::chrono::steady_clock::now();
    t.move_points(moves.begin(), moves.end());
    step_s.push_back(seconds_since(t0));

    t0 = std::chrono::steady_clock::now();
    T t1;
    for (const Point& p : shuffled) t1.insert(p);
    one_s.push_back(seconds_since(t0));
    std::cout << o.label << " run " << r + 1 << ": range " << range_s.back() << " s, one by one " << one_s.back()
              << " s, step " << step_s.back() << " s, voronoi " << voronoi_s.back() << " s (" << cells
              << " cells, volume sum " << volume_sum << ")" << std::endl;
  }
  std::cout << "| " << o.label << " | " << o.n << " | " << median(range_s) << " | " << median(one_s) << " | "
            << median(step_s) << " | " << median(voronoi_s) << " |\n";
  if (!o.csv.empty()) {
    std::ofstream f(o.csv, std::ios::app);
    f << o.label << ',' << o.n << ',' << o.displacement << ',' << median(range_s) << ',' << median(one_s) << ','
      << median(step_s) << ',' << median(voronoi_s) << '\n';
  }
  return 0;
} catch (const std::exception& e) {
  std::cerr << "p3dt_engine_benchmark: " << e.what() << '\n';
  return 2;
}
