// p3dt time-step benchmark: one simulation time step on n uniform points of the unit torus,
// every point displaced by f times the mean inter-particle distance d = n^(-1/3) in a random
// direction (wrapped into the domain), for several f. Three ways to get the new triangulation:
//  * p3dt bulk update: move_points() on the old triangulation (in place, handles kept);
//  * p3dt rebuild: a new triangulation by range insertion of the new points;
//  * CGAL's Periodic_3_Delaunay_triangulation_3::move_point() for every vertex.
// Wall-clock times (std::chrono::steady_clock) around the update only; building the old
// triangulation is not timed. The results are checked: the bulk update's triangulation has
// the rebuild's number of cells (and with --check passes is_valid()). Nothing asserts speed.
//
//   p3dt_timestep_benchmark [--sizes 100000,...] [--displacements 0.01,0.05,0.2,1]
//                           [--no-cgal] [--check] [--seed S] [--repeat R] [--sort-cells]
//                           [--markdown FILE]
// --repeat R: the p3dt update and rebuild are timed R times each and the medians reported.
// --sort-cells: spatially_sort_cells() on the old triangulation before the update (what a
// simulation does once before its time steps); timed apart, in its own column.
// SPDX-License-Identifier: MIT

#include <p3dt/Periodic_3_Delaunay_triangulation_3.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Periodic_3_Delaunay_triangulation_3.h>
#include <CGAL/Periodic_3_Delaunay_triangulation_traits_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Gt = p3dt::Periodic_3_Delaunay_triangulation_traits_3<K>;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<
    std::size_t, Gt, CGAL::Triangulation_vertex_base_3<Gt, p3dt::Periodic_3_triangulation_ds_vertex_base_3<>>>;
using Cb = CGAL::Triangulation_cell_base_3<Gt, p3dt::Periodic_3_triangulation_ds_cell_base_3<>>;
using T = p3dt::Periodic_3_Delaunay_triangulation_3<Gt, CGAL::Triangulation_data_structure_3<Vb, Cb>>;
using Cgal_gt = CGAL::Periodic_3_Delaunay_triangulation_traits_3<K>;
using Cgal_t = CGAL::Periodic_3_Delaunay_triangulation_3<Cgal_gt>;
using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::vector<double> parse_list(const std::string& s) {
  std::vector<double> v;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) v.push_back(std::stod(item));
  return v;
}

double wrap(double x) {
  if (x < 0) x += 1;
  if (x >= 1) x -= 1;
  return x < 1 ? x : 0.0; // -tiny + 1 may round to 1
}

struct Row {
  std::size_t n;
  double f, bulk, rebuild, cgal;
  std::size_t one_by_one, bad_facets, held_back, unstuck, flips;
  bool rebuilt;
  std::size_t cells;
  double sort = -1; // spatially_sort_cells() before the update (--sort-cells), untimed in `bulk`
};

} // namespace

int main(int argc, char** argv) {
  std::vector<double> sizes = {100000}, fs = {0.01, 0.05, 0.2, 1.0};
  bool with_cgal = true, check = false, sort_cells = false;
  unsigned seed = 42;
  int repeat = 1;
  std::string markdown;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument("missing value after " + a);
      return argv[++i];
    };
    if (a == "--sizes") sizes = parse_list(next());
    else if (a == "--displacements") fs = parse_list(next());
    else if (a == "--no-cgal") with_cgal = false;
    else if (a == "--check") check = true;
    else if (a == "--seed") seed = unsigned(std::stoul(next()));
    else if (a == "--repeat") repeat = std::max(1, std::stoi(next()));
    else if (a == "--markdown") markdown = next();
    else if (a == "--sort-cells") sort_cells = true;
    else {
      std::cout << "usage: p3dt_timestep_benchmark [--sizes N,...] [--displacements f,...] [--no-cgal] "
                   "[--check] [--seed S] [--repeat R] [--sort-cells] [--markdown FILE]\n";
      return a == "--help" ? 0 : 2;
    }
  }
  int status = 0;
  std::vector<Row> rows;
  for (double nd : sizes) {
    const std::size_t n = std::size_t(nd);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::vector<Point> old_pts;
    for (std::size_t i = 0; i < n; ++i) old_pts.emplace_back(unit(rng), unit(rng), unit(rng));
    const double d = std::cbrt(1.0 / double(n));
    for (double f : fs) {
      std::vector<Point> new_pts;
      for (const Point& p : old_pts) {
        double g[3] = {gauss(rng), gauss(rng), gauss(rng)};
        const double len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
        const double s = f * d / len;
        new_pts.emplace_back(wrap(p.x() + s * g[0]), wrap(p.y() + s * g[1]), wrap(p.z() + s * g[2]));
      }
      Row row{n, f, 0, 0, -1, 0, 0, 0, 0, 0, false, 0};

      // p3dt bulk update and rebuild, `repeat` times each (the medians are reported; the old
      // triangulation is built again, untimed, before each update).
      std::vector<double> bulk_s, rebuild_s, sort_s;
      for (int r = 0; r < repeat; ++r) {
        std::vector<std::pair<Point, std::size_t>> with_info;
        for (std::size_t i = 0; i < n; ++i) with_info.emplace_back(old_pts[i], i);
        T t(T::Iso_cuboid(0, 0, 0, 1, 1, 1));
        t.insert(with_info.begin(), with_info.end());
        if (sort_cells) {
          const Clock::time_point ts = Clock::now();
          t.spatially_sort_cells();
          sort_s.push_back(seconds_since(ts));
        }
        std::vector<std::pair<T::Vertex_handle, Point>> moves(n);
        for (T::Vertex_handle v : t.unique_vertex_handles()) moves[v->info()] = {v, new_pts[v->info()]};
        const Clock::time_point t0 = Clock::now();
        t.move_points(moves.begin(), moves.end());
        bulk_s.push_back(seconds_since(t0));
        const T::Motion_statistics& ms = t.motion_statistics();
        row.one_by_one = ms.one_by_one;
        row.bad_facets = ms.bad_facets;
        row.held_back = ms.held_back;
        row.unstuck = ms.unstuck;
        row.flips = ms.flips_23 + ms.flips_32;
        row.rebuilt = ms.rebuilt;

        const Clock::time_point t1 = Clock::now();
        T rb(new_pts.begin(), new_pts.end(), T::Iso_cuboid(0, 0, 0, 1, 1, 1));
        rebuild_s.push_back(seconds_since(t1));
        row.cells = rb.number_of_cells();
        if (rb.number_of_cells() != t.number_of_cells() || t.number_of_vertices() != n) {
          std::cerr << "mismatch: bulk update " << t.number_of_cells() << " cells, rebuild " << rb.number_of_cells()
                    << '\n';
          status = 1;
        }
        if (check && r == 0 && !t.is_valid()) {
          std::cerr << "bulk update: is_valid() failed\n";
          status = 1;
        }
      }
      row.bulk = median(bulk_s);
      row.rebuild = median(rebuild_s);
      row.sort = sort_cells ? median(sort_s) : -1;
      // CGAL's move_point, vertex by vertex.
      if (with_cgal) {
        Cgal_t ct(Cgal_t::Iso_cuboid(0, 0, 0, 1, 1, 1));
        ct.insert(old_pts.begin(), old_pts.end(), true);
        std::map<Point, std::size_t> id;
        for (std::size_t i = 0; i < n; ++i) id.emplace(old_pts[i], i);
        std::vector<std::pair<Cgal_t::Vertex_handle, std::size_t>> vs;
        for (auto v = ct.unique_vertices_begin(); v != ct.unique_vertices_end(); ++v)
          vs.emplace_back(v, id.at(v->point()));
        const Clock::time_point t0 = Clock::now();
        for (const auto& v : vs) ct.move_point(v.first, new_pts[v.second]);
        row.cgal = seconds_since(t0);
        if (ct.number_of_cells() != row.cells) {
          std::cerr << "mismatch: CGAL has " << ct.number_of_cells() << " cells, p3dt " << row.cells << '\n';
          status = 1;
        }
      }
      rows.push_back(row);
      std::cout << std::setprecision(4) << "n=" << n << " f=" << f << ": bulk " << row.bulk << " s ("
                << row.bad_facets << " bad facets, " << row.held_back << " held back (" << row.unstuck << " to unstick flips), " << row.flips << " flips, " << row.one_by_one << " moved one by one"
                << (row.rebuilt ? ", rebuilt" : "") << ")";
      if (row.sort >= 0) std::cout << " after sorting the cells in " << row.sort << " s";
      std::cout << ", rebuild " << row.rebuild << " s, CGAL move_point " << row.cgal
                << " s, rebuild/bulk " << row.rebuild / row.bulk << std::endl;
    }
  }
  std::ostringstream md;
  md << "| n | displacement (× mean spacing) | " << (sort_cells ? "cells sorted first (s) | " : "")
     << "p3dt bulk update (s) | facets not locally Delaunay | "
        "vertices held back | flips | vertices moved one by one | p3dt rebuild (s) | CGAL move_point (s) | rebuild / bulk | CGAL / bulk |\n"
        "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
     << (sort_cells ? "---:|" : "") << "\n";
  for (const Row& r : rows) {
    md << std::setprecision(3) << "| " << r.n << " | " << r.f << " | ";
    if (sort_cells) md << r.sort << " | ";
    md << r.bulk << " | ";
    md << r.bad_facets << " | " << r.held_back << " | ";
    if (r.rebuilt) md << "rebuilt | — | ";
    else md << r.flips << " | " << r.one_by_one << " | ";
    md << r.rebuild << " | ";
    if (r.cgal >= 0) md << r.cgal << " | "; else md << "— | ";
    // Two significant digits below 100, whole numbers above (no exponent: 1e+02).
    auto ratio = [&md](double x) { md << std::setprecision(x < 100 ? 2 : 0) << (x < 100 ? std::defaultfloat : std::fixed) << x << std::defaultfloat; };
    ratio(r.rebuild / r.bulk);
    md << " | ";
    if (r.cgal >= 0) ratio(r.cgal / r.bulk);
    else md << "—";
    md << " |\n";
  }
  std::cout << '\n' << md.str();
  if (!markdown.empty()) std::ofstream(markdown) << md.str();
  return status;
}
