// p3dt time-step benchmark: one simulation time step on n uniform points of the unit torus,
// every point displaced by f times the mean inter-particle distance d = n^(-1/3) in a random
// direction (wrapped into the domain), for several f. Three ways to get the new triangulation:
//  * p3dt bulk update: move_points() on the old triangulation (in place, handles kept);
//  * p3dt rebuild: a new triangulation by range insertion of the new points;
//  * CGAL's Periodic_3_Delaunay_triangulation_3::move_point() for every vertex.
// Wall-clock times (std::chrono::steady_clock) around the update only; building the old
// triangulation is not timed. The results are compared: the bulk update's triangulation has
// the rebuild's number of cells (and with --check passes is_valid()). Nothing asserts speed.
//
//   p3dt_timestep_benchmark [--sizes 100000,...] [--displacements 0.01,0.05,0.2,1]
//                           [--no-cgal] [--check] [--seed S] [--repeat R] [--sort-cells]
//                           [--csv FILE] [--markdown FILE] [--append]
// --repeat R: the p3dt update and rebuild are timed R times each and the medians reported.
// --sort-cells: spatially_sort_cells() on the old triangulation before the update (what a
// simulation does once before its time steps); timed apart, in its own column.
// --csv, --markdown: the report (machine, commands, table) as CSV and markdown; stdout gets the
// markdown in any case. --append: merge with the rows of --csv, a new row replacing the one of
// the same n, displacement and cell order, and write the merged CSV and markdown.
// SPDX-License-Identifier: MIT

#include <p3dt/Periodic_3_Delaunay_triangulation_3.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Periodic_3_Delaunay_triangulation_3.h>
#include <CGAL/Periodic_3_Delaunay_triangulation_traits_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/version.h>

#include <sys/utsname.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

// The build describes itself through these (benchmark/CMakeLists.txt); a build outside that
// file still compiles.
#ifndef P3DT_BENCH_REVISION
#define P3DT_BENCH_REVISION "unknown"
#endif
#ifndef P3DT_BENCH_COMPILER
#define P3DT_BENCH_COMPILER "unknown"
#endif
#ifndef P3DT_BENCH_BUILD_TYPE
#define P3DT_BENCH_BUILD_TYPE "unknown"
#endif
#ifndef P3DT_BENCH_FLAGS
#define P3DT_BENCH_FLAGS "unknown"
#endif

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
using Key_values = std::vector<std::pair<std::string, std::string>>;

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

// One row of the table. A time or count that was not measured is NaN (written as an empty
// CSV field and as "—" in the markdown).
struct Row {
  std::size_t n = 0;
  double f = 0;
  bool sorted = false; // spatially_sort_cells() before the update (--sort-cells)
  int runs = 1;
  double sort = NAN, bulk = NAN, rebuild = NAN, cgal = NAN;
  std::size_t bad_facets = 0, held_back = 0, unstuck = 0, flips = 0, one_by_one = 0;
  bool rebuilt = false;
  std::size_t cells = 0;
  std::string status = "ok"; // or what went wrong: a cell-count mismatch, is_valid() false

  std::tuple<std::size_t, double, bool> key() const { return {n, f, sorted}; }
  const char* cell_order() const { return sorted ? "sorted" : "insertion"; }
};

struct Options {
  std::vector<double> sizes = {100000}, fs = {0.01, 0.05, 0.2, 1.0};
  bool with_cgal = true, check = false, sort_cells = false, append = false;
  unsigned seed = 42;
  int repeat = 1;
  std::string csv, markdown;
};

const char* usage =
    "usage: p3dt_timestep_benchmark [--sizes N,...] [--displacements f,...] [--no-cgal] [--check]\n"
    "                               [--seed S] [--repeat R] [--sort-cells]\n"
    "                               [--csv FILE] [--markdown FILE] [--append]\n";

// Returns false (after printing the usage) for --help or an unknown option.
bool parse_options(int argc, char** argv, Options& o, int& exit_status) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument("missing value after " + a);
      return argv[++i];
    };
    if (a == "--sizes") o.sizes = parse_list(next());
    else if (a == "--displacements") o.fs = parse_list(next());
    else if (a == "--no-cgal") o.with_cgal = false;
    else if (a == "--check") o.check = true;
    else if (a == "--seed") o.seed = unsigned(std::stoul(next()));
    else if (a == "--repeat") o.repeat = std::max(1, std::stoi(next()));
    else if (a == "--sort-cells") o.sort_cells = true;
    else if (a == "--csv") o.csv = next();
    else if (a == "--markdown") o.markdown = next();
    else if (a == "--append") o.append = true;
    else {
      std::cout << usage;
      exit_status = a == "--help" ? 0 : 2;
      return false;
    }
  }
  if (o.append && o.csv.empty()) throw std::invalid_argument("--append needs --csv");
  return true;
}

// ---- The measurement ----------------------------------------------------------------------

Row measure(std::size_t n, double f, const std::vector<Point>& old_pts, const std::vector<Point>& new_pts,
            const Options& o) {
  Row row;
  row.n = n;
  row.f = f;
  row.sorted = o.sort_cells;
  row.runs = o.repeat;
  auto fail = [&row](const std::string& what) {
    std::cerr << what << '\n';
    row.status = row.status == "ok" ? what : row.status + "; " + what;
  };

  // p3dt bulk update and rebuild, `repeat` times each (the medians are reported; the old
  // triangulation is built again, untimed, before each update).
  std::vector<double> bulk_s, rebuild_s, sort_s;
  for (int r = 0; r < o.repeat; ++r) {
    std::vector<std::pair<Point, std::size_t>> with_info;
    for (std::size_t i = 0; i < n; ++i) with_info.emplace_back(old_pts[i], i);
    T t(T::Iso_cuboid(0, 0, 0, 1, 1, 1));
    t.insert(with_info.begin(), with_info.end());
    if (o.sort_cells) {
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
    if (rb.number_of_cells() != t.number_of_cells() || t.number_of_vertices() != n)
      fail("mismatch: bulk update " + std::to_string(t.number_of_cells()) + " cells, rebuild " +
           std::to_string(rb.number_of_cells()));
    if (o.check && r == 0 && !t.is_valid()) fail("bulk update: is_valid() failed");
  }
  row.bulk = median(bulk_s);
  row.rebuild = median(rebuild_s);
  if (o.sort_cells) row.sort = median(sort_s);

  // CGAL's move_point, vertex by vertex.
  if (o.with_cgal) {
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
    if (ct.number_of_cells() != row.cells)
      fail("mismatch: CGAL has " + std::to_string(ct.number_of_cells()) + " cells, p3dt " +
           std::to_string(row.cells));
  }
  return row;
}

// ---- What the report says about the machine and the build --------------------------------

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

// The value of the first line "key : value" of a /proc file.
std::string proc_field(const char* file, const std::string& key) {
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    const auto colon = line.find(':');
    if (colon != std::string::npos && trim(line.substr(0, colon)) == key) return trim(line.substr(colon + 1));
  }
  return "";
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  return buf;
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  return in >> a >> b >> c ? a + " " + b + " " + c : std::string("unknown");
}

Key_values describe_machine() {
  Key_values m;
  const std::string model = proc_field("/proc/cpuinfo", "model name");
  m.emplace_back("cpu", model.empty() ? "unknown" : model);
  m.emplace_back("cores", std::to_string(std::thread::hardware_concurrency()) +
                              " (hardware_concurrency); the benchmark is single-threaded");
  const std::string mem_kb = proc_field("/proc/meminfo", "MemTotal");
  if (!mem_kb.empty()) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(1) << std::atof(mem_kb.c_str()) / (1024.0 * 1024.0) << " GiB";
    m.emplace_back("memory", s.str());
  }
  utsname u{};
  if (uname(&u) == 0) m.emplace_back("os", std::string(u.sysname) + " " + u.release + " " + u.machine);
  m.emplace_back("p3dt revision", P3DT_BENCH_REVISION);
  m.emplace_back("compiler", P3DT_BENCH_COMPILER);
  m.emplace_back("build type", P3DT_BENCH_BUILD_TYPE);
  m.emplace_back("flags", trim(P3DT_BENCH_FLAGS));
#ifdef NDEBUG
  m.emplace_back("assertions", "off (NDEBUG)");
#else
  m.emplace_back("assertions", "ON (no NDEBUG): timings are not representative");
#endif
  m.emplace_back("cgal", CGAL_VERSION_STR);
  m.emplace_back("kernel", "CGAL::Exact_predicates_inexact_constructions_kernel (double coordinates)");
  m.emplace_back("date", utc_now());
  return m;
}

std::string command_line(int argc, char** argv) {
  std::string c = "./benchmark/p3dt_timestep_benchmark";
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a.find_first_of(" \t'\"$") != std::string::npos) a = "'" + a + "'";
    c += " " + a;
  }
  return c;
}

// ---- CSV ----------------------------------------------------------------------------------

const char* csv_header =
    "n,displacement,cell_order,runs,sort_s,bulk_s,rebuild_s,cgal_move_point_s,rebuild_over_bulk,"
    "cgal_over_bulk,bad_facets,held_back,unstuck,flips,one_by_one,rebuilt,cells,status";

std::string number(double v, int digits = 9) {
  if (std::isnan(v)) return "";
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}

// A status for a CSV field: no commas, no line breaks.
std::string csv_field(std::string s) {
  std::replace(s.begin(), s.end(), ',', ';');
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

void write_csv(const std::string& file, const Key_values& machine, const std::vector<std::string>& commands,
               const std::vector<Row>& rows) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file);
  for (const auto& kv : machine) out << "# " << kv.first << ": " << kv.second << '\n';
  for (const std::string& c : commands) out << "# command: " << c << '\n';
  out << csv_header << '\n';
  for (const Row& r : rows)
    out << r.n << ',' << number(r.f) << ',' << r.cell_order() << ',' << r.runs << ',' << number(r.sort) << ','
        << number(r.bulk) << ',' << number(r.rebuild) << ',' << number(r.cgal) << ','
        << number(r.rebuild / r.bulk, 4) << ',' << number(r.cgal / r.bulk, 4) << ',' << r.bad_facets << ','
        << r.held_back << ',' << r.unstuck << ',' << r.flips << ',' << r.one_by_one << ',' << int(r.rebuilt)
        << ',' << r.cells << ',' << csv_field(r.status) << '\n';
}

// The rows and the "# command:" lines of a CSV that write_csv wrote; nothing if it does not exist.
void read_csv(const std::string& file, std::vector<Row>& rows, std::vector<std::string>& commands) {
  std::ifstream in(file);
  if (!in) return;
  std::vector<std::string> columns;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("# command: ", 0) == 0) {
      commands.push_back(line.substr(11));
      continue;
    }
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields;
    std::istringstream line_in(line);
    for (std::string item; std::getline(line_in, item, ',');) fields.push_back(item);
    if (line.size() && line.back() == ',') fields.emplace_back();
    if (columns.empty()) {
      if (line != csv_header) throw std::runtime_error(file + ": not a CSV of this version of p3dt_timestep_benchmark");
      columns = fields;
      continue;
    }
    auto field = [&](const char* name) -> std::string {
      const std::size_t i = std::size_t(std::find(columns.begin(), columns.end(), name) - columns.begin());
      return i < fields.size() ? fields[i] : std::string();
    };
    auto real = [&](const char* name) {
      const std::string x = field(name);
      return x.empty() ? NAN : std::strtod(x.c_str(), nullptr);
    };
    auto count = [&](const char* name) { return std::size_t(std::strtoull(field(name).c_str(), nullptr, 10)); };
    Row r;
    r.n = count("n");
    r.f = real("displacement");
    r.sorted = field("cell_order") == "sorted";
    r.runs = int(count("runs"));
    r.sort = real("sort_s");
    r.bulk = real("bulk_s");
    r.rebuild = real("rebuild_s");
    r.cgal = real("cgal_move_point_s");
    r.bad_facets = count("bad_facets");
    r.held_back = count("held_back");
    r.unstuck = count("unstuck");
    r.flips = count("flips");
    r.one_by_one = count("one_by_one");
    r.rebuilt = field("rebuilt") == "1";
    r.cells = count("cells");
    r.status = field("status");
    rows.push_back(r);
  }
}

// ---- Markdown -----------------------------------------------------------------------------

// Three significant digits; "—" for what was not measured.
std::string seconds(double s) {
  if (std::isnan(s)) return "—";
  std::ostringstream o;
  o << std::setprecision(3) << s;
  return o.str();
}

// Two significant digits below 100, whole numbers above (no exponent: 1e+02).
std::string ratio(double x) {
  if (std::isnan(x)) return "—";
  std::ostringstream o;
  if (x < 100) o << std::setprecision(2) << x;
  else o << std::fixed << std::setprecision(0) << x;
  return o.str();
}

std::string render_markdown(const Key_values& machine, const std::vector<std::string>& commands,
                            const std::vector<Row>& rows) {
  std::ostringstream md;
  md << "# p3dt time-step benchmark\n\nMachine and build:\n\n";
  for (const auto& kv : machine) md << "- **" << kv.first << "**: " << kv.second << '\n';
  md << "\nCommands (run from the build directory; when each started, how long it took, the load average "
        "(1, 5, 15 min, this benchmark included) before → after):\n\n";
  for (const std::string& c : commands) {
    const auto tab = c.find('\t');
    md << "- `" << c.substr(0, tab) << '`';
    if (tab != std::string::npos) md << " (" << c.substr(tab + 1) << ')';
    md << '\n';
  }
  md << "\nEvery point of a uniform set of n points is displaced by the given fraction of the mean spacing "
        "n^(-1/3) in a random direction. \"bulk update\" is `move_points()` on the old triangulation "
        "(cells in the order the range insertion left them, or sorted first by `spatially_sort_cells()`, "
        "timed apart); \"rebuild\" a range insertion of the new points; \"CGAL move_point\" CGAL's periodic "
        "`move_point()` on every vertex. Medians of the runs (CGAL: one run). The last four columns are "
        "`motion_statistics()` of the update; \"rebuilt\": it fell back to the handle-keeping rebuild.\n\n";
  md << "| n | displacement (× mean spacing) | cells | cells sorted first (s) | bulk update (s) | p3dt rebuild (s) "
        "| rebuild / bulk | CGAL move_point (s) | CGAL / bulk | facets not locally Delaunay | vertices held back "
        "| flips | vertices moved one by one | status |\n"
        "|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
  for (const Row& r : rows) {
    md << "| " << r.n << " | " << number(r.f, 6) << " | " << r.cell_order() << " | " << seconds(r.sort) << " | "
       << seconds(r.bulk) << " | " << seconds(r.rebuild) << " | " << ratio(r.rebuild / r.bulk) << " | "
       << seconds(r.cgal) << " | " << ratio(r.cgal / r.bulk) << " | " << r.bad_facets << " | " << r.held_back
       << " | ";
    if (r.rebuilt) md << "rebuilt | — | ";
    else md << r.flips << " | " << r.one_by_one << " | ";
    md << r.status << " |\n";
  }
  return md.str();
}

int run(int argc, char** argv) {
  const Clock::time_point run_start = Clock::now();
  Options o;
  int exit_status = 0;
  if (!parse_options(argc, argv, o, exit_status)) return exit_status;
  const Key_values machine = describe_machine();
  std::vector<Row> rows;
  std::vector<std::string> commands;
  if (o.append) read_csv(o.csv, rows, commands);
  const std::string started = utc_now(), load0 = load_average();

  int status = 0;
  std::vector<Row> fresh;
  for (double nd : o.sizes) {
    const std::size_t n = std::size_t(nd);
    std::mt19937 rng(o.seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::vector<Point> old_pts;
    for (std::size_t i = 0; i < n; ++i) old_pts.emplace_back(unit(rng), unit(rng), unit(rng));
    const double d = std::cbrt(1.0 / double(n));
    for (double f : o.fs) {
      std::vector<Point> new_pts;
      for (const Point& p : old_pts) {
        double g[3] = {gauss(rng), gauss(rng), gauss(rng)};
        const double len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
        const double s = f * d / len;
        new_pts.emplace_back(wrap(p.x() + s * g[0]), wrap(p.y() + s * g[1]), wrap(p.z() + s * g[2]));
      }
      const Row row = measure(n, f, old_pts, new_pts, o);
      if (row.status != "ok") status = 1;
      fresh.push_back(row);
      std::cout << std::setprecision(4) << "n=" << n << " f=" << f << ": bulk " << row.bulk << " s ("
                << row.bad_facets << " bad facets, " << row.held_back << " held back (" << row.unstuck
                << " to unstick flips), " << row.flips << " flips, " << row.one_by_one << " moved one by one"
                << (row.rebuilt ? ", rebuilt" : "") << ")";
      if (row.sorted) std::cout << " after sorting the cells in " << row.sort << " s";
      std::cout << ", rebuild " << row.rebuild << " s, CGAL move_point " << seconds(row.cgal)
                << " s, rebuild/bulk " << row.rebuild / row.bulk << std::endl;
    }
  }

  // Merge: a fresh row replaces an old one of the same n, displacement and cell order.
  rows.erase(std::remove_if(rows.begin(), rows.end(),
                            [&](const Row& r) {
                              return std::any_of(fresh.begin(), fresh.end(),
                                                 [&](const Row& x) { return x.key() == r.key(); });
                            }),
             rows.end());
  rows.insert(rows.end(), fresh.begin(), fresh.end());
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.key() < b.key(); });
  std::ostringstream took;
  took << std::fixed << std::setprecision(0) << seconds_since(run_start);
  commands.push_back(command_line(argc, argv) + "\t" + started + ", " + took.str() + " s, load average " + load0 +
                     " → " + load_average());

  const std::string md = render_markdown(machine, commands, rows);
  std::cout << '\n' << md << std::flush;
  if (!o.csv.empty()) write_csv(o.csv, machine, commands, rows);
  if (!o.markdown.empty()) {
    std::ofstream out(o.markdown);
    if (!out) throw std::runtime_error("cannot write " + o.markdown);
    out << md;
  }
  return status;
}

} // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "p3dt_timestep_benchmark: " << e.what() << '\n';
    return 1;
  }
}
