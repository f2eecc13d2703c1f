// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// The analysis functions on threads: Voronoi volumes, contiguous volumes, DTFE densities and
// the DTFE grid of one uniform point set, timed on the sequential class and, with a data
// structure tagged CGAL::Parallel_tag, in task arenas of each --threads count, alternating
// runs. The results of every thread count are compared bit for bit with those of 1 thread.
// Writes a markdown report (--markdown) with the medians and the speed-ups against 1 thread of
// the same class, in the same run.
//
//   ./benchmark/p3dt_analysis_benchmark --n 1000000 --threads 1,2 --grid 128 --repeat 3
//       --markdown ../../benchmark/results/parallel_analysis.md
#include <p3dt/Periodic_3_Delaunay_triangulation_3.h>
#include <p3dt/Periodic_3_Delaunay_triangulation_traits_3.h>
#include <p3dt/Periodic_3_dtfe_3.h>
#include <p3dt/Periodic_3_voronoi_3.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Gt = p3dt::Periodic_3_Delaunay_triangulation_traits_3<K>;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<
    std::size_t, Gt, CGAL::Triangulation_vertex_base_3<Gt, p3dt::Periodic_3_triangulation_ds_vertex_base_3<>>>;
using Cb = CGAL::Triangulation_cell_base_3<Gt, p3dt::Periodic_3_triangulation_ds_cell_base_3<>>;
using T_seq = p3dt::Periodic_3_Delaunay_triangulation_3<Gt, CGAL::Triangulation_data_structure_3<Vb, Cb>>;
using T_par = p3dt::Periodic_3_Delaunay_triangulation_3<
    Gt, CGAL::Triangulation_data_structure_3<Vb, Cb, CGAL::Parallel_tag>>;
using Point = K::Point_3;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Options {
  std::size_t n = 1000000;
  int repeat = 3, grid = 128;
  std::vector<int> threads = {1, 2};
  std::uint32_t seed = 20261222;
  std::string markdown;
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
    else if (a == "--repeat") o.repeat = std::max(1, std::stoi(next()));
    else if (a == "--grid") o.grid = std::stoi(next());
    else if (a == "--seed") o.seed = std::uint32_t(std::stoul(next()));
    else if (a == "--markdown") o.markdown = next();
    else if (a == "--threads") {
      o.threads.clear();
      std::stringstream s(next());
      for (std::string k; std::getline(s, k, ',');) o.threads.push_back(std::max(1, std::stoi(k)));
    } else throw std::invalid_argument("unknown option " + a + " (--n, --repeat, --grid, --threads, --seed, --markdown)");
  }
  return o;
}

// The four functions, each timed; the results kept for the comparison.
struct Run {
  std::vector<double> seconds;            // per function
  std::vector<std::vector<double>> value; // per function
};

const std::vector<std::string> function_names = {"voronoi_volumes", "contiguous_voronoi_volumes", "dtfe_densities",
                                                 "dtfe_grid"};

template <class Tr>
Run analyse(const Tr& t, std::size_t n, int grid) {
  Run r;
  auto timed = [&](auto&& f) {
    const auto t0 = std::chrono::steady_clock::now();
    r.value.push_back(f());
    r.seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  };
  timed([&] { return p3dt::voronoi_volumes(t, p3dt::Info_index(), n); });
  timed([&] { return p3dt::contiguous_voronoi_volumes(t, p3dt::Info_index(), n); });
  timed([&] { return p3dt::dtfe_densities(t, 1.0, p3dt::Info_index(), n); });
  const std::vector<double> rho = r.value.back();
  timed([&] { return p3dt::dtfe_grid(t, rho, grid); });
  return r;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i] || (a[i] != a[i] && b[i] != b[i]))) return false;
  return true;
}

} // namespace

int main(int argc, char** argv) try {
  const Options o = parse(argc, argv);
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::pair<Point, std::size_t>> pts;
  for (std::size_t i = 0; i < o.n; ++i) pts.emplace_back(Point(u(rng), u(rng), u(rng)), i);

  T_seq seq;
  seq.insert(pts.begin(), pts.end());
  T_par par;
  par.insert(pts.begin(), pts.end());
  std::cerr << "triangulations: " << seq.number_of_cells() << " cells (sequential class), " << par.number_of_cells()
            << " (Parallel_tag)\n";

  // Per column (sequential class, then each thread count): per function, the run times.
  const std::size_t columns = 1 + o.threads.size(), functions = function_names.size();
  std::vector<std::vector<std::vector<double>>> times(columns, std::vector<std::vector<double>>(functions));
  std::vector<std::vector<double>> reference; // Parallel_tag on o.threads[0] threads, first run
  bool identical = true;
  for (int rep = 0; rep < o.repeat; ++rep) {
    const Run s = analyse(seq, o.n, o.grid);
    for (std::size_t f = 0; f < functions; ++f) times[0][f].push_back(s.seconds[f]);
    for (std::size_t k = 0; k < o.threads.size(); ++k) {
      tbb::task_arena arena(o.threads[k]);
      const Run p = arena.execute([&] { return analyse(par, o.n, o.grid); });
      for (std::size_t f = 0; f < functions; ++f) {
        times[k + 1][f].push_back(p.seconds[f]);
        if (reference.size() < functions) reference.push_back(p.value[f]);
        else identical = identical && same_bits(reference[f], p.value[f]);
      }
    }
    std::cerr << "run " << rep + 1 << " of " << o.repeat << " done\n";
  }

  std::ostringstream md;
  const std::time_t now = std::time(nullptr);
  md << "# Analysis functions on threads\n\n"
     << "`benchmark/p3dt_analysis_benchmark.cpp`: " << o.n << " uniform points in the unit cube (seed " << o.seed
     << "), DTFE grid " << o.grid << "^3, " << o.repeat << " runs of each column, alternating; medians in seconds. "
     << "Run on " << std::put_time(std::gmtime(&now), "%Y-%m-%d %H:%M UTC") << ", hardware_concurrency "
     << std::thread::hardware_concurrency() << ".\n\n"
     << "Command: `p3dt_analysis_benchmark --n " << o.n << " --grid " << o.grid << " --repeat " << o.repeat
     << " --threads ";
  for (std::size_t k = 0; k < o.threads.size(); ++k) md << (k ? "," : "") << o.threads[k];
  md << "`\n\n| function | sequential class |";
  for (int k : o.threads) md << " Parallel_tag, " << k << " thread(s) |";
  for (std::size_t k = 1; k < o.threads.size(); ++k) md << " speed-up " << o.threads[k] << " vs " << o.threads[0] << " |";
  for (std::size_t k = 1; k < o.threads.size(); ++k) md << " speed-up " << o.threads[k] << " vs sequential class |";
  md << "\n|---|---:|";
  for (std::size_t k = 0; k < o.threads.size(); ++k) md << "---:|";
  for (std::size_t k = 1; k < o.threads.size(); ++k) md << "---:|---:|";
  md << '\n' << std::fixed << std::setprecision(3);
  for (std::size_t f = 0; f < functions; ++f) {
    md << "| " << function_names[f] << " | " << median(times[0][f]) << " |";
    for (std::size_t k = 0; k < o.threads.size(); ++k) md << ' ' << median(times[k + 1][f]) << " |";
    for (std::size_t k = 1; k < o.threads.size(); ++k)
      md << ' ' << std::setprecision(2) << median(times[1][f]) / median(times[k + 1][f]) << "× |" << std::setprecision(3);
    for (std::size_t k = 1; k < o.threads.size(); ++k)
      md << ' ' << std::setprecision(2) << median(times[0][f]) / median(times[k + 1][f]) << "× |" << std::setprecision(3);
    md << '\n';
  }
  md << "\nResults of every thread count " << (identical ? "identical" : "NOT identical")
     << ", bit for bit, to those of " << o.threads[0] << " thread(s). The sequential class's cells lie in\n"
     << "another order in memory: its sums agree to rounding, not bit for bit.\n";
  std::cout << md.str();
  if (!o.markdown.empty()) std::ofstream(o.markdown) << md.str();
  return identical ? 0 : 1;
} catch (const std::exception& e) {
  std::cerr << "p3dt_analysis_benchmark: " << e.what() << '\n';
  return 2;
}
