// voronoi_volumes: per-particle Voronoi volumes and neighbour counts of a periodic particle
// set (granular packings, atomistic configurations, foams), written as a table.
//
// Input (one of):
//   --text FILE --box L      whitespace-separated x y z per line
//   --raw64 FILE --box L     raw float64 triples;  --raw32 FILE --box L: float32 triples
//   --fcc K [--box L]        a face-centred cubic crystal of 4 K^3 atoms (every Voronoi cell
//                            is a rhombic dodecahedron of volume L^3 / (4 K^3), 12 faces)
//   (none)                   --points N uniform random points (default 10000), --seed S
// Output: --out FILE (default voronoi_volumes.txt), one line per input particle:
//   index x y z voronoi_volume voronoi_faces delaunay_neighbours contiguous_volume
// where voronoi_faces counts the faces of positive area (faces below 1e-12·L² are the empty
// faces of cospherical configurations, exactly 0 in exact arithmetic) and delaunay_neighbours
// the Delaunay edges. A duplicate particle gets the row of the particle it coincides with.
// The program prints the checks (Σ volumes = L^3, Σ contiguous volumes = 4 L^3) and a
// histogram of face counts, and exits with status 1 if a check fails. --threads N (0: all)
// sets the threads of the triangulation and the volumes (see threads.h).
#include "options.h"
#include "particle_io.h"
#include "threads.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <p3dt/Periodic_3_Delaunay_triangulation_3.h>
#include <p3dt/Periodic_3_voronoi_3.h>

#include <chrono>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <random>
#include <string>
#include <vector>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Gt = p3dt::Periodic_3_Delaunay_triangulation_traits_3<K>;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<
    std::size_t, Gt, CGAL::Triangulation_vertex_base_3<Gt, p3dt::Periodic_3_triangulation_ds_vertex_base_3<>>>;
using Cb = CGAL::Triangulation_cell_base_3<Gt, p3dt::Periodic_3_triangulation_ds_cell_base_3<>>;
using T = p3dt::Periodic_3_Delaunay_triangulation_3<
    Gt, CGAL::Triangulation_data_structure_3<Vb, Cb, p3dt_examples::Concurrency_tag>>;
using Point = T::Point;

namespace ex = p3dt_examples;

int main(int argc, char** argv) {
  try {
    const ex::Options opt(argc, argv, {"--text", "--raw64", "--raw32", "--box", "--fcc", "--points", "--seed", "--out", "--threads"},
                          {"--help"});
    if (opt.has("--help")) {
      std::cout << "voronoi_volumes [--text F | --raw64 F | --raw32 F] [--box L] [--fcc K] [--points N]"
                   " [--seed S] [--out FILE] [--threads N]\n";
      return 0;
    }
    // Every option is checked before any work.
    const double box = opt.number("--box", 1.0, 1e-300, 1e300);
    const long long fcc = opt.integer("--fcc", 4, 1, 1000);
    const long long points = opt.integer("--points", 10000, 1, 1000000000);
    const long long seed = opt.integer("--seed", 1, 0, 4294967295LL);
    const ex::Thread_limit threads(opt.integer("--threads", 0, 0, 4096));
    const auto start = std::chrono::steady_clock::now();
    ex::Particles in;
    in.box = box;
    if (opt.has("--text")) in = ex::read_text(opt.text("--text"), in.box);
    else if (opt.has("--raw64")) in = ex::read_raw(opt.text("--raw64"), in.box, 8);
    else if (opt.has("--raw32")) in = ex::read_raw(opt.text("--raw32"), in.box, 4);
    else if (opt.has("--fcc")) {
      const int k = int(fcc);
      const double s = in.box / k;
      const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
      for (int i = 0; i < k; ++i)
        for (int j = 0; j < k; ++j)
          for (int l = 0; l < k; ++l)
            for (const auto& b : basis) in.position.push_back({(i + b[0]) * s, (j + b[1]) * s, (l + b[2]) * s});
      in.description = "fcc crystal, " + std::to_string(in.position.size()) + " atoms";
    } else {
      std::mt19937 rng{std::uint32_t(seed)};
      std::uniform_real_distribution<double> u(0, in.box);
      for (long long i = 0; i < points; ++i) in.position.push_back({u(rng), u(rng), u(rng)});
      for (auto& x : in.position)
        for (double& c : x) c = ex::wrap(c, in.box);
      in.description = "uniform random, " + std::to_string(in.position.size()) + " points";
    }
    const double L = in.box, box_volume = L * L * L;
    const std::size_t n = in.position.size();
    if (n == 0) throw std::runtime_error("no particles in the input");
    std::cout << "voronoi_volumes: " << in.description << ", box " << L << '\n';

    std::vector<std::pair<Point, std::size_t>> pts;
    for (std::size_t i = 0; i < n; ++i) pts.emplace_back(Point(in.position[i][0], in.position[i][1], in.position[i][2]), i);
    T t(Gt::Iso_cuboid_3(0, 0, 0, L, L, L));
    t.insert(pts.begin(), pts.end());
    std::cout << "  " << t.number_of_vertices() << " vertices, " << t.number_of_cells() << " cells, "
              << (t.is_1_cover() ? "1 sheet" : "27-sheeted covering") << ", " << threads.threads()
              << " thread(s)\n";

    const auto volume = p3dt::voronoi_volumes(t, p3dt::Info_index(), n);
    const auto contiguous = p3dt::contiguous_voronoi_volumes(t, p3dt::Info_index(), n);
    const auto neighbours = p3dt::voronoi_neighbors(t, p3dt::Info_index(), n);

    // Rows of duplicates: the vertex's (found by locating the point).
    std::vector<std::size_t> row(n);
    T::Cell_handle hint;
    for (std::size_t i = 0; i < n; ++i) {
      row[i] = i;
      if (!std::isnan(volume[i])) continue;
      T::Locate_type lt;
      int li, lj;
      hint = t.locate(pts[i].first, lt, li, lj, hint);
      row[i] = t.original(hint->vertex(li))->info();
    }

    const std::string out = opt.text("--out", "voronoi_volumes.txt");
    std::ofstream f(out);
    f << "# index x y z voronoi_volume voronoi_faces delaunay_neighbours contiguous_volume\n"
      << std::setprecision(17);
    std::map<int, std::size_t> histogram;
    double sum = 0, sum_w = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t r = row[i];
      int faces = 0;
      for (const auto& nb : neighbours[r]) faces += nb.area > 1e-12 * L * L;
      if (r == i) {
        ++histogram[faces];
        sum += volume[i];
        sum_w += contiguous[i];
      }
      f << i << ' ' << in.position[i][0] << ' ' << in.position[i][1] << ' ' << in.position[i][2] << ' ' << volume[r]
        << ' ' << faces << ' ' << neighbours[r].size() << ' ' << contiguous[r] << '\n';
    }
    if (!f) throw std::runtime_error("cannot write '" + out + "'");
    std::cout << "  table of " << n << " rows written to " << out << '\n' << "  Voronoi faces per cell:";
    double mean = 0;
    for (const auto& [faces, count] : histogram) {
      std::cout << ' ' << faces << ':' << count;
      mean += double(faces) * double(count);
    }
    std::cout << "  (mean " << std::setprecision(4) << mean / double(t.number_of_vertices()) << ")\n";
    const double e1 = std::abs(sum / box_volume - 1), e2 = std::abs(sum_w / (4 * box_volume) - 1);
    std::cout << std::setprecision(2) << "  check sum of Voronoi volumes / L^3 - 1 = " << e1 << (e1 < 1e-9 ? "  ok" : "  FAILED")
              << "\n  check sum of contiguous volumes / 4 L^3 - 1 = " << e2 << (e2 < 1e-9 ? "  ok" : "  FAILED") << '\n'
              << std::setprecision(3) << "  total "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() << " s\n";
    return e1 < 1e-9 && e2 < 1e-9 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "voronoi_volumes: " << e.what() << '\n';
    return 2;
  }
}
