// p3dt time steps: a cosmological particle set followed through time, one bulk update a step.
//
// The particles move on their Zel'dovich trajectories x(z) = q + D(z) psi(q) (zeldovich.h)
// from redshift --from to redshift --to in --steps equal steps of z. The triangulation is
// built once with each particle's index as its vertex info, its cells are put in memory order
// once (spatially_sort_cells()), and each step is one move_points() call: the vertex handles
// and their info survive, so a particle's vertex is found without a search. Each step prints
// its time, how it went (flips, vertices held back, rebuilt instead) and the time of a rebuild
// from scratch of the same points, for comparison.
//
// The program exits with status 1 if a step leaves an invalid triangulation, a vertex whose
// info names another particle, or a triangulation with another number of cells than the
// rebuilt one; CTest runs a small case as example_time_steps.
//
//   time_steps [--particles N] [--box L] [--from Z0] [--to Z1] [--steps K] [--seed S] [--threads T]
//   N particles per side (a power of two; N^3 in all), default 32; L in Mpc/h, default 100.
//   T (0, the default: all) sets the threads of the first triangulation and of the rebuilds
//   (threads.h); move_points() runs on one thread.

#include "options.h"
#include "threads.h"
#include "zeldovich.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <p3dt/Periodic_3_Delaunay_triangulation_3.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <utility>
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

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Point point_of(const std::array<double, 3>& x) { return Point(x[0], x[1], x[2]); }

} // namespace

int main(int argc, char** argv) {
  try {
    const ex::Options opt(argc, argv, {"--particles", "--box", "--from", "--to", "--steps", "--seed", "--threads"},
                          {"--help"});
    if (opt.has("--help")) {
      std::cout << "time_steps [--particles N] [--box L] [--from Z0] [--to Z1] [--steps K] [--seed S] [--threads T]\n";
      return 0;
    }
    // Every option is checked before any work.
    const long long n = opt.integer("--particles", 32, 2, 512);
    if ((n & (n - 1)) != 0) throw std::runtime_error("option --particles must be a power of two, got " + opt.text("--particles"));
    const double box = opt.number("--box", 100.0, 1e-6, 1e6);
    const double z_from = opt.number("--from", 10.0, 0.0, 1000.0);
    const double z_to = opt.number("--to", 2.0, 0.0, 1000.0);
    const long long steps = opt.integer("--steps", 8, 1, 10000);
    const long long seed = opt.integer("--seed", 1, 0, 4294967295LL);
    const ex::Thread_limit threads(opt.integer("--threads", 0, 0, 4096));

    const ex::Cosmology cosmology;
    auto particles_at = [&](double z) { return ex::zeldovich_particles(std::size_t(n), box, z, std::uint32_t(seed), cosmology); };
    const ex::Particles start = particles_at(z_from);
    const std::size_t count = start.position.size();
    std::cout << start.description << ", " << threads.threads() << " thread(s)\n";

    std::vector<std::pair<Point, std::size_t>> indexed;
    for (std::size_t i = 0; i < count; ++i) indexed.emplace_back(point_of(start.position[i]), i);
    auto t0 = std::chrono::steady_clock::now();
    T t(T::Iso_cuboid(0, 0, 0, box, box, box));
    t.insert(indexed.begin(), indexed.end());
    const double built = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    t.spatially_sort_cells();
    std::cout << std::setprecision(3) << "built in " << built << " s (" << t.number_of_cells()
              << " cells), cells sorted in " << seconds_since(t0) << " s\n";

    // The handle of each particle's vertex, found once through the info.
    std::vector<T::Vertex_handle> vertex(count);
    for (T::Vertex_handle v : t.unique_vertex_handles()) vertex[v->info()] = v;

    double total_update = 0, total_rebuild = 0;
    bool ok = true;
    std::vector<std::pair<T::Vertex_handle, Point>> moves(count);
    for (long long s = 1; s <= steps; ++s) {
      const double z = z_from + (z_to - z_from) * double(s) / double(steps);
      const ex::Particles now = particles_at(z);
      for (std::size_t i = 0; i < count; ++i) moves[i] = {vertex[i], point_of(now.position[i])};
      t0 = std::chrono::steady_clock::now();
      t.move_points(moves.begin(), moves.end());
      const double update = seconds_since(t0);
      const T::Motion_statistics& m = t.motion_statistics();
      if (m.rebuilt) t.spatially_sort_cells(); // a rebuild leaves the insertion's order

      std::vector<Point> points;
      for (const auto& x : now.position) points.push_back(point_of(x));
      t0 = std::chrono::steady_clock::now();
      const T rebuilt(points.begin(), points.end(), T::Iso_cuboid(0, 0, 0, box, box, box));
      const double rebuild = seconds_since(t0);
      total_update += update;
      total_rebuild += rebuild;

      bool step_ok = t.number_of_vertices() == count && t.number_of_cells() == rebuilt.number_of_cells();
      for (std::size_t i = 0; step_ok && i < count; ++i)
        step_ok = vertex[i]->info() == i && vertex[i]->point() == t.canonicalize_point(points[i]);
      ok = ok && step_ok;
      std::cout << "step " << s << ": z = " << std::setprecision(4) << z << std::setprecision(3) << ", update "
                << update << " s (" << m.flips_23 + m.flips_32 << " flips, " << m.held_back << " held back"
                << (m.rebuilt ? ", rebuilt" : "") << "), rebuild " << rebuild << " s" << (step_ok ? "" : "  MISMATCH")
                << '\n';
    }
    const bool valid = t.is_valid();
    std::cout << "in all: updates " << total_update << " s, rebuilds " << total_rebuild << " s ("
              << total_rebuild / total_update << "x); final triangulation " << (valid ? "valid" : "INVALID") << '\n';
    return ok && valid ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "time_steps: " << e.what() << '\n';
    return 2;
  }
}
