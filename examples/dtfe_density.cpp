// dtfe_density: DTFE densities of a cosmological particle set in its periodic box.
//
// Input (one of):
//   --gadget FILE [--type T]   Gadget-2 snapshot, format 1 or 2 (all types, or type T)
//   --hdf5 FILE                HDF5 snapshot, PartType1/Coordinates (if built with HDF5)
//   --text FILE --box L        whitespace-separated x y z per line
//   --raw64 FILE --box L       raw float64 triples;  --raw32 FILE --box L: float32 triples
//   (none)                     a Zel'dovich realisation of a ΛCDM-like spectrum (Eisenstein-Hu
//                              no-wiggle), --particles N per side (power of 2, default 64),
//                              --box L (Mpc/h, default 100), --redshift Z (0), --seed S (1)
// Output, with --out PREFIX (default "dtfe_density"):
//   PREFIX.vtu         the tetrahedra (unwrapped periodic copies) with point data density,
//                      voronoi_volume, input_index (and velocity), cell data volume (and
//                      velocity_divergence); skipped with --no-vtu
//   PREFIX_grid.npy    the mass-conserving DTFE density grid, --grid N per side (default 64),
//                      shape (N, N, N) indexed [z][y][x]
//   PREFIX_slice.png   the interpolated density on the plane z = L/2, --pixels P (default 512)
//                      (if built with libpng)
// It prints the checks (Σ Voronoi volumes = L^3, Σ contiguous volumes = 4 L^3, grid mass =
// total mass) and exits with status 1 if one fails; `--self-test` instead writes a small set in
// every input format, reads each back and compares. --threads N (0, the default: all) sets
// the threads of the triangulation, the volumes and the grid (see threads.h).
#include "options.h"
#include "particle_io.h"
#include "threads.h"
#include "zeldovich.h"
#ifdef P3DT_EXAMPLES_HAVE_PNG
#include "png_slice.h"
#endif

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <p3dt/Periodic_3_Delaunay_triangulation_3.h>
#include <p3dt/Periodic_3_dtfe_3.h>
#include <p3dt/Periodic_3_voronoi_3.h>
#include <p3dt/Vtk_writer.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include <unistd.h>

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

struct Stopwatch {
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); }
};

// A progress report on stderr through the library's callbacks: a line redrawn in place on a
// terminal, else one line per quarter.
p3dt::Progress_callback progress_line(const std::string& what) {
  const bool terminal = isatty(fileno(stderr)) != 0;
  return [what, terminal, shown = -1](double f) mutable {
    const int percent = int(100 * f), step = terminal ? percent : percent / 25 * 25;
    if (step == shown) return true;
    shown = step;
    std::fprintf(stderr, terminal ? "\r  %-28s %3d%%" : "  %-28s %3d%%\n", what.c_str(), step);
    if (terminal && f >= 1) std::fprintf(stderr, "\n");
    return true;
  };
}

// For each input index, the index carried by its vertex: itself, or for a duplicate point (one
// vertex for several inputs) the index the triangulation kept.
std::vector<std::size_t> representatives(const T& t, const std::vector<Point>& points) {
  std::vector<std::size_t> rep(points.size(), std::size_t(-1));
  for (auto v : t.unique_vertex_handles()) rep[v->info()] = v->info();
  T::Cell_handle hint;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (rep[i] != std::size_t(-1)) continue;
    T::Locate_type lt;
    int li, lj;
    hint = t.locate(points[i], lt, li, lj, hint);
    if (lt != T::VERTEX) throw std::logic_error("an input point is neither a vertex nor a duplicate");
    rep[i] = t.original(hint->vertex(li))->info();
  }
  return rep;
}

bool check(const std::string& what, double value, double expected, double tolerance) {
  const double rel = std::abs(value / expected - 1);
  std::cout << "  check " << std::left << std::setw(34) << what << std::setprecision(15) << value << " / "
            << expected << " - 1 = " << std::setprecision(2) << rel << (rel <= tolerance ? "  ok" : "  FAILED") << '\n'
            << std::setprecision(6);
  return rel <= tolerance;
}

int self_test() {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "p3dt_dtfe_reader_test";
  fs::create_directories(dir);
  ex::Particles p = ex::zeldovich_particles(4, 50.0, 0.0, 3);
  bool ok = true;
  const auto compare = [&](const std::string& name, const ex::Particles& q, double tolerance) {
    bool same = q.position.size() == p.position.size() && q.box == p.box;
    for (std::size_t i = 0; same && i < q.position.size(); ++i)
      for (int a = 0; a < 3; ++a) same &= std::abs(q.position[i][std::size_t(a)] - p.position[i][std::size_t(a)]) <= tolerance;
    std::cout << "  " << std::left << std::setw(24) << name << (same ? "ok" : "FAILED") << "  (" << q.description << ")\n";
    ok &= same;
  };
  // Text and raw.
  {
    std::ofstream f(dir / "p.txt");
    f << std::setprecision(17) << "# x y z\n";
    for (const auto& x : p.position) f << x[0] << ' ' << x[1] << ' ' << x[2] << '\n';
  }
  compare("text", ex::read_text((dir / "p.txt").string(), 50.0), 0);
  {
    std::ofstream f64(dir / "p.f64", std::ios::binary), f32(dir / "p.f32", std::ios::binary);
    for (const auto& x : p.position)
      for (double c : x) {
        const float cf = float(c);
        f64.write(reinterpret_cast<const char*>(&c), 8);
        f32.write(reinterpret_cast<const char*>(&cf), 4);
      }
  }
  compare("raw float64", ex::read_raw((dir / "p.f64").string(), 50.0, 8), 0);
  compare("raw float32", ex::read_raw((dir / "p.f32").string(), 50.0, 4), 1e-5);
  // Gadget-2, formats 1 and 2, native and swapped byte order: the particles as type 1.
  for (int format : {1, 2})
    for (bool swap : {false, true}) {
      const std::string name = "gadget" + std::to_string(format) + (swap ? "_swapped" : "");
      std::ofstream f(dir / name, std::ios::binary);
      const auto put = [&](const void* data, std::size_t n, std::size_t width) { // n items of `width` bytes
        const char* b = static_cast<const char*>(data);
        for (std::size_t i = 0; i < n; ++i) {
          char item[8];
          std::memcpy(item, b + i * width, width);
          if (swap) std::reverse(item, item + width);
          f.write(item, std::streamsize(width));
        }
      };
      const auto record = [&](const std::vector<char>& bytes, std::size_t width) {
        const std::uint32_t n = std::uint32_t(bytes.size());
        put(&n, 1, 4);
        put(bytes.data(), bytes.size() / width, width);
        put(&n, 1, 4);
      };
      const auto label = [&](const char* l, std::uint32_t size) {
        if (format != 2) return;
        std::vector<char> bytes(8);
        std::memcpy(bytes.data(), l, 4);
        const std::uint32_t n = 8;
        put(&n, 1, 4);
        f.write(bytes.data(), 4);
        put(&size, 1, 4);
        put(&n, 1, 4);
      };
      std::vector<char> head(256, 0);
      const std::uint32_t npart[6] = {0, std::uint32_t(p.position.size()), 0, 0, 0, 0};
      const double mass[6] = {0, 2.5, 0, 0, 0, 0}, redshift = 0, box = 50;
      const std::int32_t files = 1;
      std::memcpy(head.data(), npart, 24);
      std::memcpy(head.data() + 24, mass, 48);
      std::memcpy(head.data() + 80, &redshift, 8);
      std::memcpy(head.data() + 96, npart, 24);
      std::memcpy(head.data() + 124, &files, 4);
      std::memcpy(head.data() + 128, &box, 8);
      // The header mixes widths: swap it field by field (4-byte ints, 8-byte doubles).
      label("HEAD", 264);
      const std::uint32_t hn = 256;
      put(&hn, 1, 4);
      put(head.data(), 6, 4);
      put(head.data() + 24, 8, 8);
      put(head.data() + 88, 10, 4);
      put(head.data() + 128, 1, 8);
      f.write(head.data() + 136, 120);
      put(&hn, 1, 4);
      std::vector<char> pos(12 * p.position.size());
      for (std::size_t i = 0; i < p.position.size(); ++i)
        for (int a = 0; a < 3; ++a) {
          const float c = float(p.position[i][std::size_t(a)]);
          std::memcpy(pos.data() + 12 * i + 4 * std::size_t(a), &c, 4);
        }
      label("POS ", std::uint32_t(pos.size() + 8));
      record(pos, 4);
      f.close();
      const ex::Particles q = ex::read_gadget((dir / name).string());
      compare(name, q, 1e-5);
      ok &= q.mass.empty(); // equal masses from the header
    }
#ifdef P3DT_EXAMPLES_HAVE_HDF5
  {
    const std::string file = (dir / "p.hdf5").string();
    const hid_t f = H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hid_t g = H5Gcreate2(f, "PartType1", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t dims[2] = {p.position.size(), 3};
    const hid_t s = H5Screate_simple(2, dims, nullptr);
    const hid_t d = H5Dcreate2(g, "Coordinates", H5T_NATIVE_DOUBLE, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.position.data());
    const hid_t h = H5Gcreate2(f, "Header", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const hid_t as = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(h, "BoxSize", H5T_NATIVE_DOUBLE, as, H5P_DEFAULT, H5P_DEFAULT);
    const double box = 50;
    H5Awrite(a, H5T_NATIVE_DOUBLE, &box);
    H5Aclose(a);
    H5Sclose(as);
    H5Gclose(h);
    H5Dclose(d);
    H5Sclose(s);
    H5Gclose(g);
    H5Fclose(f);
    compare("hdf5", ex::read_hdf5(file), 0);
  }
#else
  std::cout << "  hdf5                    not built (HDF5 not found at configure time)\n";
#endif
  // Errors name the problem.
  const auto refuses = [&](const std::string& what, const std::function<void()>& read, const std::string& expected) {
    try {
      read();
      ok = false;
      std::cout << "  accepts " << what << ": FAILED\n";
    } catch (const std::runtime_error& e) {
      const bool named = std::string(e.what()).find(expected) != std::string::npos;
      ok &= named;
      std::cout << "  refuses " << what << ": " << e.what() << (named ? "" : "  FAILED (expected '" + expected + "')") << '\n';
    }
  };
  const auto write = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(dir / name, std::ios::binary) << bytes;
    return (dir / name).string();
  };
  refuses("a text file as Gadget", [&] { ex::read_gadget((dir / "p.txt").string()); }, "not a Gadget-2 snapshot");
  refuses("a word for a coordinate", [&] { ex::read_text(write("word.txt", "0 0 0\nabc 0.5 0.5\n"), 1); }, "line 2: 'abc' is not a number");
  refuses("a NaN coordinate", [&] { ex::read_text(write("nan.txt", "0.5 nan 0.5\n"), 1); }, "non-finite");
  refuses("a coordinate out of range", [&] { ex::read_text(write("big.txt", "1e999 0.5 0.5\n"), 1); }, "non-finite or out-of-range");
  {
    // The format-2 file with its POS block twice; and a record announcing 4 GB in a tiny file.
    std::ifstream in(dir / "gadget2", std::ios::binary);
    const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t pos_part = 16 + 8 + 12 * p.position.size(); // its label and POS records
    refuses("a second POS block", [&] { ex::read_gadget(write("twice", good + good.substr(good.size() - pos_part))); }, "two POS blocks");
    std::string huge = good.substr(0, good.size() - pos_part + 16);
    const std::uint32_t n = 0xFFFFFFF0u;
    huge.append(reinterpret_cast<const char*>(&n), 4).append(64, '\0');
    refuses("a record longer than the file", [&] { ex::read_gadget(write("huge", huge)); }, "truncated record");
  }
  std::cout << (ok ? "all readers ok\n" : "a reader FAILED\n");
  return ok ? 0 : 1;
}

} // namespace

int main(int argc, char** argv) {
  try {
    const ex::Options opt(argc, argv,
                          {"--gadget", "--type", "--hdf5", "--text", "--raw64", "--raw32", "--particles", "--box",
                           "--redshift", "--seed", "--grid", "--pixels", "--out", "--threads"},
                          {"--no-vtu", "--self-test", "--help"});
    if (opt.has("--help")) {
      std::cout << "dtfe_density [--gadget F [--type T] | --hdf5 F | --text F --box L | --raw64 F --box L | --raw32 F --box L]\n"
                   "             [--particles N] [--box L] [--redshift Z] [--seed S] [--grid N] [--pixels P]\n"
                   "             [--out PREFIX] [--no-vtu] [--self-test] [--threads N]\n";
      return 0;
    }
    if (opt.has("--self-test")) return self_test();
    // Every option is checked before any work.
    const double box_option = opt.number("--box", 0, 1e-300, 1e300);
    const int type = int(opt.integer("--type", -1, -1, 5));
    const long long particles = opt.integer("--particles", 64, 1, 1024);
    const double redshift = opt.number("--redshift", 0, 0, 1e4);
    const long long seed = opt.integer("--seed", 1, 0, 4294967295LL);
    const int grid_n = int(opt.integer("--grid", 64, 1, 4096)), pixels = int(opt.integer("--pixels", 512, 1, 16384));
    const std::string prefix = opt.text("--out", "dtfe_density");
    const ex::Thread_limit threads(opt.integer("--threads", 0, 0, 4096));
    Stopwatch total;
    ex::Particles in;
    if (opt.has("--gadget")) in = ex::read_gadget(opt.text("--gadget"), type);
#ifdef P3DT_EXAMPLES_HAVE_HDF5
    else if (opt.has("--hdf5")) in = ex::read_hdf5(opt.text("--hdf5"));
#else
    else if (opt.has("--hdf5")) throw std::runtime_error("this build has no HDF5 support");
#endif
    else if (opt.has("--text") || opt.has("--raw64") || opt.has("--raw32")) {
      if (!(box_option > 0)) throw std::runtime_error("--text/--raw64/--raw32 need --box L");
      in = opt.has("--text") ? ex::read_text(opt.text("--text"), box_option)
                             : ex::read_raw(opt.has("--raw64") ? opt.text("--raw64") : opt.text("--raw32"), box_option,
                                            opt.has("--raw64") ? 8 : 4);
    } else {
      in = ex::zeldovich_particles(std::size_t(particles), box_option > 0 ? box_option : 100.0, redshift,
                                   std::uint32_t(seed));
    }
    const double L = in.box, box_volume = L * L * L;
    const std::size_t n = in.position.size();
    if (n == 0) throw std::runtime_error("no particles in the input");
    std::cout << "dtfe_density: " << in.description << ", " << threads.threads() << " thread(s)\n";

    std::vector<std::pair<Point, std::size_t>> pts;
    std::vector<Point> points;
    for (std::size_t i = 0; i < n; ++i) {
      points.emplace_back(in.position[i][0], in.position[i][1], in.position[i][2]);
      pts.emplace_back(points.back(), i);
    }
    T t(Gt::Iso_cuboid_3(0, 0, 0, L, L, L));
    Stopwatch clock;
    t.insert(pts.begin(), pts.end(), progress_line("triangulation"));
    std::cout << "  triangulation: " << t.number_of_vertices() << " vertices, " << t.number_of_cells() << " cells, "
              << t.number_of_sheets()[0] << "x" << t.number_of_sheets()[1] << "x" << t.number_of_sheets()[2]
              << " sheets, " << std::setprecision(3) << clock.seconds() << " s\n";

    // Masses: duplicates (several inputs at one point of the torus) give their mass to the vertex.
    const std::vector<std::size_t> rep = representatives(t, points);
    std::vector<double> mass(n, 0.0);
    const double total_mass_input = in.mass.empty() ? double(n) : std::accumulate(in.mass.begin(), in.mass.end(), 0.0);
    for (std::size_t i = 0; i < n; ++i) mass[rep[i]] += in.mass.empty() ? 1.0 : in.mass[i];
    if (t.number_of_vertices() != n) std::cout << "  " << n - t.number_of_vertices() << " duplicate points merged\n";

    clock = Stopwatch();
    const auto vol = p3dt::voronoi_volumes(t, p3dt::Info_index(), n, progress_line("Voronoi volumes"));
    const auto w = p3dt::contiguous_voronoi_volumes(t, p3dt::Info_index(), n, progress_line("contiguous volumes"));
    std::vector<double> rho(n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      if (rep[i] == i) rho[i] = 4 * mass[i] / w[i]; // the DTFE density (dtfe_densities() for unit masses)
    const double mean_density = total_mass_input / box_volume;
    std::cout << "  volumes and densities: " << std::setprecision(3) << clock.seconds() << " s\n";

    double sum_v = 0, sum_w = 0, mass_w = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (rep[i] == i) {
        sum_v += vol[i];
        sum_w += w[i];
        mass_w += rho[i] * w[i] / 4;
      }

    clock = Stopwatch();
    const auto grid = p3dt::dtfe_grid(t, rho, grid_n, p3dt::Info_index(), progress_line("density grid"));
    const double voxel = std::pow(L / grid_n, 3);
    const double grid_mass = std::accumulate(grid.begin(), grid.end(), 0.0) * voxel;
    ex::write_npy(prefix + "_grid.npy", grid, {std::size_t(grid_n), std::size_t(grid_n), std::size_t(grid_n)});
    std::cout << "  grid " << grid_n << "^3 written to " << prefix << "_grid.npy, " << std::setprecision(3)
              << clock.seconds() << " s\n";

#ifdef P3DT_EXAMPLES_HAVE_PNG
    clock = Stopwatch();
    std::vector<double> slice(std::size_t(pixels) * std::size_t(pixels));
    T::Cell_handle hint;
    for (int y = 0; y < pixels; ++y)
      for (int x = 0; x < pixels; ++x) {
        const Point q((x + 0.5) * L / pixels, (pixels - y - 0.5) * L / pixels, 0.5 * L);
        const auto loc = p3dt::dtfe_locate(t, q, hint);
        hint = loc.cell;
        double v = 0;
        for (int i = 0; i < 4; ++i) v += loc.weight[std::size_t(i)] * rho[t.original(loc.cell->vertex(i))->info()];
        slice[std::size_t(y) * std::size_t(pixels) + std::size_t(x)] = v;
      }
    ex::write_log_png(prefix + "_slice.png", slice, pixels, pixels, mean_density, -1.0, 2.0);
    std::cout << "  slice z = L/2, " << pixels << "x" << pixels << " px, log10(rho/mean) in [-1, 2], written to "
              << prefix << "_slice.png, " << std::setprecision(3) << clock.seconds() << " s\n";
#endif

    if (!opt.has("--no-vtu")) {
      clock = Stopwatch();
      p3dt::Periodic_vtk_grid mesh = p3dt::delaunay_vtk_grid(t);
      mesh.add_vertex_data_to_points("density", rho);
      mesh.add_vertex_data_to_points("voronoi_volume", vol);
      if (!in.velocity.empty()) {
        std::vector<double> flat;
        for (const auto& v : in.velocity) flat.insert(flat.end(), v.begin(), v.end());
        mesh.add_vertex_data_to_points("velocity", flat, 3);
        std::vector<double> divergence;
        for (auto c : t.unique_cell_handles()) divergence.push_back(p3dt::dtfe_velocity_gradient(t, c, in.velocity).divergence());
        mesh.grid.add_cell_data("velocity_divergence", divergence);
      }
      mesh.grid.write(prefix + ".vtu");
      std::cout << "  " << mesh.grid.number_of_cells() << " tetrahedra written to " << prefix << ".vtu, "
                << std::setprecision(3) << clock.seconds() << " s\n";
    }

    bool ok = true;
    ok &= check("sum of Voronoi volumes / L^3", sum_v, box_volume, 1e-9);
    ok &= check("sum of contiguous volumes / 4 L^3", sum_w, 4 * box_volume, 1e-9);
    ok &= check("mass of the DTFE densities", mass_w, total_mass_input, 1e-12);
    ok &= check("mass of the grid", grid_mass, total_mass_input, 1e-12);
    std::cout << "  total " << std::setprecision(3) << total.seconds() << " s\n";
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "dtfe_density: " << e.what() << '\n';
    return 2;
  }
}
