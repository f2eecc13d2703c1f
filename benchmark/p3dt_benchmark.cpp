// p3dt benchmark: p3dt against CGAL's Periodic_3_Delaunay_triangulation_3 (both insertion
// modes) and CGAL's Delaunay_triangulation_3 (R^3), on the same points, in one process.
//
//   p3dt_benchmark [--sizes 1000,10000,...] [--sets uniform,clustered,cosmo,box500]
//                  [--repeats N] [--codes p3dt,cgal_periodic,cgal_periodic_large,cgal_dt3]
//                  [--one-by-one] [--small] [--csv FILE] [--markdown FILE] [--with-1e7] ...
//
// Run with --help for every option. Each timed run happens in a forked child process, so that
// every code starts from the same heap and its peak memory (VmHWM) is its own. Timings are
// wall-clock (std::chrono::steady_clock) around the whole insertion call, spatial sort
// included. Nothing here asserts anything about speed; the program fails (exit status 1) only
// when a run fails or when the periodic codes disagree on the number of vertices or cells.
// SPDX-License-Identifier: MIT

#include <p3dt/Periodic_3_Delaunay_triangulation_3.h>

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Periodic_3_Delaunay_triangulation_3.h>
#include <CGAL/Periodic_3_Delaunay_triangulation_traits_3.h>
#include <CGAL/Periodic_3_triangulation_ds_cell_base_3.h>
#include <CGAL/Periodic_3_triangulation_ds_vertex_base_3.h>
#include <CGAL/Periodic_3_triangulation_hierarchy_3.h>
#include <CGAL/Triangulation_cell_base_3.h>
#include <CGAL/Triangulation_data_structure_3.h>
#include <CGAL/Triangulation_hierarchy_vertex_base_3.h>
#include <CGAL/Triangulation_vertex_base_3.h>
#include <CGAL/version.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/task_arena.h>
#endif

#include <boost/version.hpp>

#include <sys/utsname.h>
#include <time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <exception>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#ifndef P3DT_BENCH_COMPILER
#define P3DT_BENCH_COMPILER "unknown compiler " __VERSION__
#endif
#ifndef P3DT_BENCH_FLAGS
#define P3DT_BENCH_FLAGS "(not recorded: built outside CMake)"
#endif
#ifndef P3DT_BENCH_REVISION
#define P3DT_BENCH_REVISION "unknown"
#endif
#ifndef P3DT_BENCH_BUILD_TYPE
#define P3DT_BENCH_BUILD_TYPE "(unknown)"
#endif

namespace {

// ---- The triangulations -----------------------------------------------------------------

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;

using P_gt = p3dt::Periodic_3_Delaunay_triangulation_traits_3<K>;
using P_tr = p3dt::Periodic_3_Delaunay_triangulation_3<P_gt>;

using C_gt = CGAL::Periodic_3_Delaunay_triangulation_traits_3<K>;
using C_tr = CGAL::Periodic_3_Delaunay_triangulation_3<C_gt>;

// CGAL's periodic hierarchy needs a vertex base with up/down links.
using C_vb = CGAL::Triangulation_vertex_base_3<C_gt, CGAL::Periodic_3_triangulation_ds_vertex_base_3<>>;
using C_cb = CGAL::Triangulation_cell_base_3<C_gt, CGAL::Periodic_3_triangulation_ds_cell_base_3<>>;
using C_hier_tds = CGAL::Triangulation_data_structure_3<CGAL::Triangulation_hierarchy_vertex_base_3<C_vb>, C_cb>;
using C_hier_tr = CGAL::Periodic_3_triangulation_hierarchy_3<CGAL::Periodic_3_Delaunay_triangulation_3<C_gt, C_hier_tds>>;

using D_tr = CGAL::Delaunay_triangulation_3<K>;
using D_fast_tr = CGAL::Delaunay_triangulation_3<K, CGAL::Default, CGAL::Fast_location>;

#ifdef CGAL_LINKED_WITH_TBB
// The threaded codes (with --threads N): p3dt and CGAL's DT3 over data structures tagged
// CGAL::Parallel_tag, each run inside a tbb::task_arena of N threads.
using P_par_tds = CGAL::Triangulation_data_structure_3<
    CGAL::Triangulation_vertex_base_3<P_gt, p3dt::Periodic_3_triangulation_ds_vertex_base_3<>>,
    CGAL::Triangulation_cell_base_3<P_gt, p3dt::Periodic_3_triangulation_ds_cell_base_3<>>, CGAL::Parallel_tag>;
using P_par_tr = p3dt::Periodic_3_Delaunay_triangulation_3<P_gt, P_par_tds>;
using D_par_tds = CGAL::Triangulation_data_structure_3<CGAL::Triangulation_vertex_base_3<K>,
                                                       CGAL::Delaunay_triangulation_cell_base_3<K>, CGAL::Parallel_tag>;
using D_par_tr = CGAL::Delaunay_triangulation_3<K, D_par_tds>;
#endif
// Threads of the threaded codes (--threads); the others run on one.
int bench_threads = 1;

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// CPU time of this process: next to the wall-clock time, it shows how much a busy machine
// (other processes on the same cores) stretched a run.
double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// ---- Point sets -------------------------------------------------------------------------

// SplitMix64 and our own distributions: the same points with every standard library (the
// Gaussian sets up to the last-bit rounding of std::log, std::sin and std::cos).
class Rng {
public:
  explicit Rng(std::uint64_t seed) : s_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform01() { return double(next() >> 11) * 0x1.0p-53; } // [0, 1)
  double normal() {                                               // Box–Muller
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform01(), u2 = uniform01(); // u1 in (0, 1]
    const double r = std::sqrt(-2.0 * std::log(u1)), a = 6.283185307179586 * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }
  std::size_t below(std::size_t m) { return std::size_t(uniform01() * double(m)) % m; }

private:
  std::uint64_t s_;
  double spare_ = 0;
  bool has_spare_ = false;
};

struct Point_set {
  std::string name;
  double lo = 0, c = 1; // the domain [lo, lo + c)^2 x [lo, lo + z_stretch * c)
  std::vector<Point> points;
  double z_stretch = 1; // 4 for the cuboid set, which only p3dt and CGAL's DT3 can run
};

// x taken into the half-open interval [lo, lo + c) (strictly below the upper face, as CGAL's
// periodic triangulation requires).
double wrap(double x, double lo, double c) {
  double t = std::fmod(x - lo, c);
  if (t < 0) t += c;
  double y = lo + t;
  if (y >= lo + c) y = std::nextafter(lo + c, lo);
  if (y < lo) y = lo;
  return y;
}

void shuffle(std::vector<Point>& v, Rng& rng) {
  for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[rng.below(i)]);
}

const std::vector<std::string> all_sets = {"uniform", "clustered", "cosmo", "box500", "cuboid114"};

std::uint64_t seed_of(const std::string& set, std::size_t n, std::uint64_t base) {
  std::uint64_t h = base ^ 0xcbf29ce484222325ULL;
  for (char ch : set) h = (h ^ std::uint64_t(static_cast<unsigned char>(ch))) * 0x100000001b3ULL;
  return h ^ (std::uint64_t(n) * 0x9e3779b97f4a7c15ULL);
}

Point_set make_uniform(const std::string& name, std::size_t n, double lo, double c, Rng& rng) {
  Point_set s{name, lo, c, {}};
  s.points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = wrap(lo + c * rng.uniform01(), lo, c);
    const double y = wrap(lo + c * rng.uniform01(), lo, c);
    const double z = wrap(lo + c * rng.uniform01(), lo, c);
    s.points.emplace_back(x, y, z);
  }
  return s;
}

// Gaussian halos with a power-law mass function (dN/dm ~ m^-1.9, from 8 points up to n/20),
// each of the same mean overdensity (sigma ~ m^(1/3)), plus 10% of uniform background; every
// coordinate is wrapped into the domain.
Point_set make_clustered(std::size_t n, Rng& rng) {
  Point_set s{"clustered", 0, 1, {}};
  s.points.reserve(n);
  const std::size_t background = n / 10;
  for (std::size_t i = 0; i < background; ++i)
    s.points.emplace_back(rng.uniform01(), rng.uniform01(), rng.uniform01());
  const double alpha = 1.9, m_min = 8, m_max = std::max(m_min, double(n) / 20);
  const double a = std::pow(m_min, 1 - alpha), b = std::pow(m_max, 1 - alpha);
  std::size_t left = n - background;
  while (left > 0) {
    const double m = std::pow(a + rng.uniform01() * (b - a), 1 / (1 - alpha));
    const std::size_t k = std::min(left, std::max<std::size_t>(1, std::size_t(std::llround(m))));
    const double sigma = 0.07 * s.c * std::cbrt(double(k) / double(n));
    const double cx = rng.uniform01(), cy = rng.uniform01(), cz = rng.uniform01();
    for (std::size_t i = 0; i < k; ++i) {
      const double x = wrap(cx + sigma * rng.normal(), s.lo, s.c);
      const double y = wrap(cy + sigma * rng.normal(), s.lo, s.c);
      const double z = wrap(cz + sigma * rng.normal(), s.lo, s.c);
      s.points.emplace_back(x, y, z);
    }
    left -= k;
  }
  shuffle(s.points, rng);
  return s;
}

// Cosmological initial conditions: an m^3 cubic grid (m = round(n^(1/3)), so the set has m^3
// points), each point displaced by a Gaussian of 1e-6 grid spacings per axis: near-degenerate.
Point_set make_cosmo(std::size_t n, Rng& rng) {
  Point_set s{"cosmo", 0, 1, {}};
  const std::size_t m = std::max<std::size_t>(1, std::size_t(std::llround(std::cbrt(double(n)))));
  const double h = s.c / double(m), eps = 1e-6 * h;
  s.points.reserve(m * m * m);
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = 0; j < m; ++j)
      for (std::size_t k = 0; k < m; ++k)
        s.points.emplace_back(wrap(double(i) * h + eps * rng.normal(), s.lo, s.c),
                              wrap(double(j) * h + eps * rng.normal(), s.lo, s.c),
                              wrap(double(k) * h + eps * rng.normal(), s.lo, s.c));
  shuffle(s.points, rng);
  return s;
}

Point_set make_set(const std::string& set, std::size_t n, std::uint64_t seed) {
  Rng rng(seed_of(set, n, seed));
  if (set == "uniform") return make_uniform(set, n, 0, 1, rng);
  if (set == "clustered") return make_clustered(n, rng);
  if (set == "cosmo") return make_cosmo(n, rng);
  if (set == "box500") return make_uniform(set, n, 0, 500, rng);
  if (set == "cuboid114") {
    Point_set s = make_uniform(set, n, 0, 1, rng); // then stretched to [0,1)^2 x [0,4), exactly
    for (Point& p : s.points) p = Point(p.x(), p.y(), 4 * p.z());
    s.z_stretch = 4;
    return s;
  }
  throw std::invalid_argument("unknown point set '" + set + "' (known: uniform, clustered, cosmo, box500, cuboid114)");
}

// ---- The codes --------------------------------------------------------------------------

struct Counts {
  std::uint64_t vertices = 0, cells = 0; // cells: finite cells for CGAL's DT3
  int sheets = 0;                        // 1 or 3 for the periodic codes, 0 for DT3
};

template <class T>
Counts periodic_counts(const T& t) {
  return {std::uint64_t(t.number_of_vertices()), std::uint64_t(t.number_of_cells()), t.number_of_sheets()[0]};
}
template <class T>
Counts dt3_counts(const T& t) {
  return {std::uint64_t(t.number_of_vertices()), std::uint64_t(t.number_of_finite_cells()), 0};
}

enum class Insertion { range, range_large, one_by_one };

template <class T>
T* make_periodic(const Point_set& s) {
  const double hi = s.lo + s.c;
  return new T(typename T::Iso_cuboid(s.lo, s.lo, s.lo, hi, hi, s.lo + s.z_stretch * s.c));
}

template <class T>
constexpr bool is_dt3() {
#ifdef CGAL_LINKED_WITH_TBB
  if constexpr (std::is_same_v<T, D_par_tr>) return true;
#endif
  return std::is_same_v<T, D_tr> || std::is_same_v<T, D_fast_tr>;
}

template <class T>
void insert_points(T& t, const Point_set& s, Insertion how) {
  if (how == Insertion::one_by_one) {
    for (const Point& p : s.points) t.insert(p); // random order, no hint
  } else if constexpr (is_dt3<T>()) { // CGAL's DT3 has no is_large_point_set argument
    t.insert(s.points.begin(), s.points.end());
  } else {
    t.insert(s.points.begin(), s.points.end(), how == Insertion::range_large);
  }
}

template <class T>
T* make_tr(const Point_set& s) {
#ifdef CGAL_LINKED_WITH_TBB
  if constexpr (std::is_same_v<T, D_par_tr>) {
    // CGAL's lock grid over the points' box (leaked with the triangulation: see Code).
    const double hi = s.lo + s.c;
    auto* locks = new typename D_par_tr::Lock_data_structure(CGAL::Bbox_3(s.lo, s.lo, s.lo, hi, hi, s.lo + s.z_stretch * s.c), 50);
    return new T(locks);
  } else
#endif
  if constexpr (is_dt3<T>()) {
    (void)s;
    return new T();
  } else {
    return make_periodic<T>(s);
  }
}

template <class T>
Counts counts_of(const T& t) {
  if constexpr (is_dt3<T>()) return dt3_counts(t);
  else return periodic_counts(t);
}

// Runs f on the threads a code uses: a task arena of bench_threads for a threaded code.
template <class F>
void on_code_threads(bool threaded, F&& f) {
#ifdef CGAL_LINKED_WITH_TBB
  if (threaded) {
    tbb::task_arena arena(bench_threads);
    arena.execute(f);
    return;
  }
#endif
  (void)threaded;
  f();
}

struct Code {
  std::string name, label;
  bool periodic;
  bool threaded; // runs on bench_threads threads
  // Builds the triangulation, timing construction + insertion; leaks it (the child process
  // exits right after, so destruction is never timed nor waited for).
  std::function<Counts(const Point_set&, double& seconds, double& cpu_seconds)> timed_build;
  // Construction + insertion + destruction, for the many-repetition small-set mode.
  std::function<Counts(const Point_set&)> build_and_destroy;
};

template <class T>
Code make_code(const std::string& name, const std::string& label, bool periodic, Insertion how,
               bool threaded = false) {
  Code c{name, label, periodic, threaded, {}, {}};
  c.timed_build = [how, threaded](const Point_set& s, double& seconds, double& cpu_seconds) {
    const double c0 = process_cpu_seconds();
    const Clock::time_point t0 = Clock::now();
    T* t = make_tr<T>(s);
    on_code_threads(threaded, [&] { insert_points(*t, s, how); });
    seconds = seconds_since(t0);
    cpu_seconds = process_cpu_seconds() - c0;
    return counts_of(*t);
  };
  c.build_and_destroy = [how, threaded](const Point_set& s) {
    T* t = make_tr<T>(s);
    on_code_threads(threaded, [&] { insert_points(*t, s, how); });
    const Counts k = counts_of(*t);
    delete t;
    return k;
  };
  return c;
}

const std::vector<Code>& all_codes() {
  static const std::vector<Code> codes = {
      make_code<P_tr>("p3dt", "p3dt (range)", true, Insertion::range),
      make_code<C_tr>("cgal_periodic", "CGAL periodic (range)", true, Insertion::range),
      make_code<C_tr>("cgal_periodic_large", "CGAL periodic (range, large set)", true, Insertion::range_large),
      make_code<D_tr>("cgal_dt3", "CGAL DT3 R^3 (range)", false, Insertion::range),
      make_code<P_tr>("p3dt_1by1", "p3dt (one by one)", true, Insertion::one_by_one),
      make_code<C_tr>("cgal_periodic_1by1", "CGAL periodic (one by one)", true, Insertion::one_by_one),
      make_code<C_hier_tr>("cgal_periodic_hierarchy_1by1", "CGAL periodic hierarchy (one by one)", true,
                           Insertion::one_by_one),
      make_code<D_tr>("cgal_dt3_1by1", "CGAL DT3 R^3 (one by one)", false, Insertion::one_by_one),
      make_code<D_fast_tr>("cgal_dt3_fast_1by1", "CGAL DT3 R^3 Fast_location (one by one)", false,
                           Insertion::one_by_one),
#ifdef CGAL_LINKED_WITH_TBB
      make_code<P_par_tr>("p3dt_parallel", "p3dt (range, Parallel_tag, --threads)", true, Insertion::range, true),
      make_code<D_par_tr>("cgal_dt3_parallel", "CGAL DT3 R^3 (range, Parallel_tag, --threads)", false,
                          Insertion::range, true),
#endif
  };
  return codes;
}

const Code& code_named(const std::string& name) {
  for (const Code& c : all_codes())
    if (c.name == name) return c;
  std::string known;
  for (const Code& c : all_codes()) known += (known.empty() ? "" : ", ") + c.name;
  throw std::invalid_argument("unknown code '" + name + "' (known: " + known + ")");
}

// ---- Memory -----------------------------------------------------------------------------

// A "VmXXX:   1234 kB" field of /proc/self/status, in bytes (-1 if unavailable).
long long status_bytes(const char* field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::size_t len = std::strlen(field);
  while (std::getline(in, line))
    if (line.compare(0, len, field) == 0 && line.size() > len && line[len] == ':')
      return std::atoll(line.c_str() + len + 1) * 1024;
  return -1;
}

// Resets VmHWM to the current RSS (Linux >= 4.0). A forked child otherwise inherits its
// parent's high-water mark.
bool reset_peak_rss() {
  std::ofstream out("/proc/self/clear_refs");
  if (!out) return false;
  out << "5";
  out.flush();
  return bool(out);
}

// ---- Running in a child process ---------------------------------------------------------

struct Child_result {
  int ok = 0;
  double seconds = 0;            // per run, or per call in the small-set mode
  double cpu_seconds = 0;        // the same in CPU time
  double min_seconds = 0, max_seconds = 0; // small-set mode: over the batches
  std::uint64_t vertices = 0, cells = 0;
  int sheets = 0;
  long long rss_before = -1, peak_rss = -1;
  int peak_reset = 0;            // whether VmHWM could be reset in the child
  std::uint64_t calls_per_batch = 0;
  char error[240] = {};
};

Child_result run_in_child(const std::function<void(Child_result&)>& body) {
  int fd[2];
  if (pipe(fd) != 0) throw std::runtime_error("pipe() failed");
  std::cout.flush();
  std::cerr.flush();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork() failed");
  if (pid == 0) {
    close(fd[0]);
    Child_result r;
    try {
      body(r);
      r.ok = 1;
    } catch (const std::exception& e) {
      std::snprintf(r.error, sizeof r.error, "%s", e.what());
    } catch (...) {
      std::snprintf(r.error, sizeof r.error, "unknown exception");
    }
    const char* p = reinterpret_cast<const char*>(&r);
    std::size_t left = sizeof r;
    while (left > 0) {
      const ssize_t w = write(fd[1], p, left);
      if (w <= 0) break;
      p += w;
      left -= std::size_t(w);
    }
    _exit(0);
  }
  close(fd[1]);
  Child_result r;
  char* p = reinterpret_cast<char*>(&r);
  std::size_t got = 0;
  while (got < sizeof r) {
    const ssize_t k = read(fd[0], p + got, sizeof r - got);
    if (k <= 0) break;
    got += std::size_t(k);
  }
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (got != sizeof r) {
    r = Child_result();
    if (WIFSIGNALED(status))
      std::snprintf(r.error, sizeof r.error, "child killed by signal %d (%s)", WTERMSIG(status),
                    strsignal(WTERMSIG(status)));
    else
      std::snprintf(r.error, sizeof r.error, "child exited with status %d without a result",
                    WIFEXITED(status) ? WEXITSTATUS(status) : -1);
  }
  return r;
}

// ---- Results ----------------------------------------------------------------------------

struct Row {
  std::string mode, set, code;
  std::uint64_t n = 0;
  int runs = 0;
  double median_s = NAN, min_s = NAN, max_s = NAN; // per run (per call in the small mode)
  double cpu_median_s = NAN;                         // the same in CPU time
  double ratio_to_p3dt = NAN;                        // median / p3dt's median in the same group
  std::uint64_t vertices = 0, cells = 0;
  int sheets = 0;
  std::string cells_agree; // yes / NO / n/a
  long long peak_rss = -1, rss_before = -1;
  double bytes_per_vertex = NAN;
  std::uint64_t calls_per_batch = 0;
  int threads = 1;
  std::string status = "ok";

  double us_per_point() const { return n ? median_s / double(n) * 1e6 : NAN; }
  std::string key() const {
    return mode + "|" + set + "|" + std::to_string(n) + "|" + code + "|" + std::to_string(threads);
  }
};

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

std::string clean_field(std::string s) {
  for (char& ch : s)
    if (ch == ',' || ch == '\n' || ch == '\r' || ch == '|') ch = ';';
  return s;
}

// ---- Options ----------------------------------------------------------------------------

struct Options {
  std::vector<std::size_t> sizes = {1000, 10000, 100000, 1000000};
  std::vector<std::string> sets = all_sets;
  std::vector<std::string> codes = {"p3dt", "cgal_periodic", "cgal_periodic_large", "cgal_dt3"};
  int repeats = 3;
  bool range = true;
  bool one_by_one = false;
  std::vector<std::size_t> one_by_one_sizes = {100000};
  std::vector<std::string> one_by_one_sets = {"uniform"};
  std::vector<std::string> one_by_one_codes = {"p3dt",      "p3dt_1by1",
                                               "cgal_periodic_large", "cgal_periodic_hierarchy_1by1",
                                               "cgal_dt3",  "cgal_dt3_fast_1by1"};
  bool small = false;
  std::vector<std::size_t> small_sizes = {1, 10, 100, 1000};
  double small_target_ms = 200;
  int small_batches = 5;
  std::string csv, markdown;
  bool append = false;
  bool with_1e7 = false;
  std::uint64_t seed = 20240611;
};

const char* usage_text =
    "usage: p3dt_benchmark [options]\n"
    "\n"
    "Times p3dt against CGAL's Periodic_3_Delaunay_triangulation_3 (range insert with\n"
    "is_large_point_set = false and = true) and CGAL's Delaunay_triangulation_3 (R^3) on the\n"
    "same points; prints a markdown report on stdout and optionally writes CSV and markdown.\n"
    "\n"
    "Range insertion (the default mode):\n"
    "  --sizes LIST          point counts, e.g. 1000,1e4,100000 (default 1e3,1e4,1e5,1e6)\n"
    "  --with-1e7            add n = 10^7 to --sizes\n"
    "  --sets LIST           uniform,clustered,cosmo,box500,cuboid114 (default: all five;\n"
    "                        cuboid114, [0,1)^2 x [0,4), runs p3dt and CGAL's DT3 only)\n"
    "  --codes LIST          p3dt,cgal_periodic,cgal_periodic_large,cgal_dt3 (default), and\n"
    "                        with TBB the threaded p3dt_parallel, cgal_dt3_parallel\n"
    "  --threads N           threads of the threaded codes (a tbb::task_arena; default 1)\n"
    "  --repeats N           runs per measurement, the median is reported (default 3)\n"
    "  --no-range            skip the range-insertion mode (to run only --one-by-one/--small)\n"
    "One-by-one insertion (random order, no hints):\n"
    "  --one-by-one          run it\n"
    "  --one-by-one-sizes L  default 100000\n"
    "  --one-by-one-sets L   default uniform\n"
    "  --one-by-one-codes L  default p3dt,p3dt_1by1,cgal_periodic_large,\n"
    "                        cgal_periodic_hierarchy_1by1,cgal_dt3,cgal_dt3_fast_1by1\n"
    "                        (also: cgal_periodic_1by1, cgal_dt3_1by1: plain walks, slow)\n"
    "Small sets (fixed start-up cost; per-call time of construct + insert + destroy):\n"
    "  --small               run it (sets: uniform; codes: --codes)\n"
    "  --small-sizes LIST    default 1,10,100,1000\n"
    "  --small-target-ms X   length of one timed batch of calls (default 200)\n"
    "  --small-batches N     batches per measurement, median reported (default 5)\n"
    "Output:\n"
    "  --csv FILE            write the results as CSV\n"
    "  --markdown FILE       write the report as markdown\n"
    "  --append              merge with the rows already in --csv (same mode/set/n/code:\n"
    "                        replaced) and write the merged CSV and markdown\n"
    "  --seed S              base seed of the point sets (default 20240611)\n"
    "  --help                this text\n";

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(s);
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::vector<std::size_t> parse_sizes(const std::string& s) {
  std::vector<std::size_t> out;
  for (const std::string& item : split_list(s)) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (end == item.c_str() || *end != '\0' || !(v >= 1) || v > 1e9 || v != std::floor(v))
      throw std::invalid_argument("bad size '" + item + "'");
    out.push_back(std::size_t(v));
  }
  if (out.empty()) throw std::invalid_argument("empty size list");
  return out;
}

Options parse_options(int argc, char** argv) {
  Options o;
  auto value = [&](int& i) -> std::string {
    if (i + 1 >= argc) throw std::invalid_argument(std::string(argv[i]) + " needs a value");
    return argv[++i];
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << usage_text;
      std::exit(0);
    } else if (a == "--sizes") o.sizes = parse_sizes(value(i));
    else if (a == "--sets") o.sets = split_list(value(i));
    else if (a == "--codes") o.codes = split_list(value(i));
    else if (a == "--threads") bench_threads = std::max(1, std::atoi(value(i).c_str()));
    else if (a == "--repeats") o.repeats = std::max(1, std::atoi(value(i).c_str()));
    else if (a == "--no-range") o.range = false;
    else if (a == "--one-by-one") o.one_by_one = true;
    else if (a == "--one-by-one-sizes") o.one_by_one_sizes = parse_sizes(value(i));
    else if (a == "--one-by-one-sets") o.one_by_one_sets = split_list(value(i));
    else if (a == "--one-by-one-codes") o.one_by_one_codes = split_list(value(i));
    else if (a == "--small") o.small = true;
    else if (a == "--small-sizes") o.small_sizes = parse_sizes(value(i));
    else if (a == "--small-target-ms") o.small_target_ms = std::max(0.01, std::atof(value(i).c_str()));
    else if (a == "--small-batches") o.small_batches = std::max(1, std::atoi(value(i).c_str()));
    else if (a == "--csv") o.csv = value(i);
    else if (a == "--markdown") o.markdown = value(i);
    else if (a == "--append") o.append = true;
    else if (a == "--with-1e7") o.with_1e7 = true;
    else if (a == "--seed") o.seed = std::strtoull(value(i).c_str(), nullptr, 10);
    else throw std::invalid_argument("unknown option '" + a + "' (see --help)");
  }
  if (o.with_1e7 && std::find(o.sizes.begin(), o.sizes.end(), std::size_t(10000000)) == o.sizes.end())
    o.sizes.push_back(10000000);
  for (const auto* list : {&o.sets, &o.one_by_one_sets})
    for (const std::string& s : *list)
      if (std::find(all_sets.begin(), all_sets.end(), s) == all_sets.end())
        throw std::invalid_argument("unknown point set '" + s + "' (known: uniform, clustered, cosmo, box500, cuboid114)");
  for (const auto* list : {&o.codes, &o.one_by_one_codes})
    for (const std::string& c : *list) code_named(c);
  if (o.append && o.csv.empty()) throw std::invalid_argument("--append needs --csv");
  return o;
}

// ---- Machine description ----------------------------------------------------------------

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::vector<std::pair<std::string, std::string>> describe_machine() {
  std::vector<std::pair<std::string, std::string>> m;
  std::string model, mhz, cache;
  int logical = 0;
  std::set<std::string> physical_ids;
  int cores_per_socket = 0;
  {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line)) {
      const auto colon = line.find(':');
      if (colon == std::string::npos) continue;
      const std::string k = trim(line.substr(0, colon)), v = trim(line.substr(colon + 1));
      if (k == "processor") ++logical;
      else if (k == "model name" && model.empty()) model = v;
      else if (k == "cpu MHz" && mhz.empty()) mhz = v;
      else if (k == "cache size" && cache.empty()) cache = v;
      else if (k == "physical id") physical_ids.insert(v);
      else if (k == "cpu cores") cores_per_socket = std::atoi(v.c_str());
    }
  }
  m.emplace_back("cpu", model.empty() ? "unknown" : model);
  if (!mhz.empty() || !cache.empty())
    m.emplace_back("cpu details", (mhz.empty() ? "" : mhz + " MHz") + (mhz.empty() || cache.empty() ? "" : ", ") +
                                      (cache.empty() ? "" : "cache " + cache));
  std::ostringstream cores;
  cores << logical << " logical CPUs";
  if (cores_per_socket > 0)
    cores << ", " << cores_per_socket * int(std::max<std::size_t>(1, physical_ids.size())) << " cores";
  cores << " (hardware_concurrency " << std::thread::hardware_concurrency() << "); the codes *_parallel on " << bench_threads << " thread(s) (--threads), the others on one";
  m.emplace_back("cores", cores.str());
  {
    std::ifstream in("/proc/meminfo");
    std::string line;
    while (std::getline(in, line))
      if (line.rfind("MemTotal:", 0) == 0) {
        std::ostringstream s;
        s << std::fixed << std::setprecision(1) << std::atof(line.c_str() + 9) / (1024.0 * 1024.0) << " GiB";
        m.emplace_back("memory", s.str());
        break;
      }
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
  m.emplace_back("boost", std::string(BOOST_LIB_VERSION));
  m.emplace_back("kernel", "CGAL::Exact_predicates_inexact_constructions_kernel (double coordinates)");
  {
    const std::time_t now = std::time(nullptr);
    char buf[64];
    std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
    m.emplace_back("date", buf);
  }
  return m;
}

// ---- CSV --------------------------------------------------------------------------------

const char* csv_header =
    "mode,set,n,code,runs,median_s,min_s,max_s,cpu_median_s,us_per_point,ratio_to_p3dt,vertices,cells,sheets,"
    "cells_agree,peak_rss_bytes,rss_before_bytes,bytes_per_vertex,calls_per_batch,status,threads";

std::string fmt_double(double v, int prec = 6) {
  if (std::isnan(v)) return "";
  std::ostringstream s;
  s << std::setprecision(prec) << v;
  return s.str();
}

void write_csv(const std::string& file, const std::vector<std::pair<std::string, std::string>>& machine,
               const std::vector<std::string>& commands, const std::vector<Row>& rows) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file);
  for (const auto& kv : machine) out << "# " << kv.first << ": " << kv.second << '\n';
  for (const std::string& c : commands) out << "# command: " << c << '\n';
  out << csv_header << '\n';
  for (const Row& r : rows) {
    out << r.mode << ',' << r.set << ',' << r.n << ',' << r.code << ',' << r.runs << ','
        << fmt_double(r.median_s, 9) << ',' << fmt_double(r.min_s, 9) << ',' << fmt_double(r.max_s, 9) << ','
        << fmt_double(r.cpu_median_s, 9) << ',' << fmt_double(r.us_per_point()) << ',' << fmt_double(r.ratio_to_p3dt, 4) << ',' << r.vertices << ','
        << r.cells << ',' << r.sheets << ',' << r.cells_agree << ',' << r.peak_rss << ',' << r.rss_before
        << ',' << fmt_double(r.bytes_per_vertex, 5) << ',' << r.calls_per_batch << ','
        << clean_field(r.status) << ',' << r.threads << '\n';
  }
}

// Reads a CSV written by write_csv: its rows and its "# command:" lines.
void read_csv(const std::string& file, std::vector<Row>& rows, std::vector<std::string>& commands,
              std::string& cpu) {
  std::ifstream in(file);
  if (!in) return;
  std::string line;
  bool header_seen = false;
  std::vector<std::string> columns;
  while (std::getline(in, line)) {
    if (line.rfind("# command: ", 0) == 0) {
      commands.push_back(line.substr(11));
      continue;
    }
    if (line.rfind("# cpu: ", 0) == 0) {
      cpu = line.substr(7);
      continue;
    }
    if (line.empty() || line[0] == '#') continue;
    if (!header_seen) {
      std::istringstream h(line);
      std::string name;
      while (std::getline(h, name, ',')) columns.push_back(name);
      for (const char* needed : {"mode", "set", "n", "code", "median_s"})
        if (std::find(columns.begin(), columns.end(), needed) == columns.end())
          throw std::runtime_error(file + ": not a CSV written by p3dt_benchmark (no column " + needed + ")");
      header_seen = true;
      continue;
    }
    std::vector<std::string> f;
    std::string item;
    std::istringstream line_in(line);
    while (std::getline(line_in, item, ',')) f.push_back(item);
    auto field = [&](const char* name) -> std::string {
      const auto it = std::find(columns.begin(), columns.end(), name);
      const std::size_t i = std::size_t(it - columns.begin());
      return i < f.size() ? f[i] : std::string();
    };
    auto num = [&](const char* name) {
      const std::string x = field(name);
      return x.empty() ? NAN : std::strtod(x.c_str(), nullptr);
    };
    auto count = [&](const char* name) { return std::strtoull(field(name).c_str(), nullptr, 10); };
    auto bytes = [&](const char* name) {
      const std::string x = field(name);
      return x.empty() ? -1LL : std::atoll(x.c_str());
    };
    Row r;
    r.mode = field("mode");
    r.set = field("set");
    r.n = count("n");
    r.code = field("code");
    r.runs = int(count("runs"));
    r.median_s = num("median_s");
    r.min_s = num("min_s");
    r.max_s = num("max_s");
    r.cpu_median_s = num("cpu_median_s");
    r.vertices = count("vertices");
    r.cells = count("cells");
    r.sheets = int(count("sheets"));
    r.peak_rss = bytes("peak_rss_bytes");
    r.rss_before = bytes("rss_before_bytes");
    r.bytes_per_vertex = num("bytes_per_vertex");
    r.calls_per_batch = count("calls_per_batch");
    r.status = field("status").empty() ? "ok" : field("status");
    r.threads = std::max(1, int(count("threads"))); // files from before the column: 1
    rows.push_back(r);
  }
}

// ---- Derived columns: ratios and the cell-count check -----------------------------------

const char* reference_code(const std::string& mode) { return mode == "one_by_one" ? "p3dt_1by1" : "p3dt"; }

bool code_is_periodic(const std::string& code) { return code.find("dt3") == std::string::npos; }

// Fills ratio_to_p3dt and cells_agree; returns the descriptions of the disagreements.
std::vector<std::string> derive(std::vector<Row>& rows) {
  std::map<std::string, std::vector<Row*>> groups;
  for (Row& r : rows) groups[r.mode + "|" + r.set + "|" + std::to_string(r.n)].push_back(&r);
  std::vector<std::string> problems;
  for (auto& g : groups) {
    const Row* ref = nullptr;
    const Row* first_periodic = nullptr;
    for (const Row* r : g.second) {
      if (r->code == reference_code(r->mode) && r->status == "ok") ref = r;
      if (code_is_periodic(r->code) && r->status == "ok" && !first_periodic) first_periodic = r;
    }
    // The cell count to agree with: p3dt's (range) if present, else the first periodic code's.
    const Row* base = first_periodic;
    for (const Row* r : g.second)
      if (r->code == "p3dt" && r->status == "ok") base = r;
    for (Row* r : g.second) {
      r->ratio_to_p3dt = (ref && r->status == "ok") ? r->median_s / ref->median_s : NAN;
      if (!code_is_periodic(r->code)) {
        r->cells_agree = "n/a";
      } else if (r->status != "ok" || !base) {
        r->cells_agree = "";
      } else if (r->cells == base->cells && r->vertices == base->vertices) {
        r->cells_agree = "yes";
      } else {
        r->cells_agree = "NO";
        std::ostringstream s;
        s << "mode " << r->mode << ", set " << r->set << ", n = " << r->n << ": " << r->code << " has "
          << r->vertices << " vertices / " << r->cells << " cells (" << r->sheets << " sheets), " << base->code
          << " has " << base->vertices << " vertices / " << base->cells << " cells (" << base->sheets
          << " sheets)";
        problems.push_back(s.str());
      }
    }
  }
  return problems;
}

// ---- Markdown ---------------------------------------------------------------------------

std::string fmt_fixed(double v, int prec) {
  if (std::isnan(v)) return "–";
  std::ostringstream o;
  o << std::fixed << std::setprecision(prec) << v;
  return o.str();
}
// Three significant digits, without an exponent (at most 6 decimals).
std::string fmt_sig(double v) {
  if (std::isnan(v)) return "–";
  const double a = std::fabs(v);
  const int decimals = a > 0 ? std::clamp(2 - int(std::floor(std::log10(a))), 0, 6) : 0;
  return fmt_fixed(v, decimals);
}
std::string fmt_time(double s) {
  if (std::isnan(s)) return "–";
  if (s >= 1) return fmt_fixed(s, 2) + " s";
  if (s >= 1e-3) return fmt_sig(s * 1e3) + " ms";
  return fmt_sig(s * 1e6) + " µs";
}
std::string fmt_mib(long long b) {
  if (b < 0) return "–";
  return fmt_fixed(double(b) / (1024.0 * 1024.0), 1);
}

const Row* find_row(const std::vector<Row>& rows, const std::string& mode, const std::string& set,
                    std::uint64_t n, const std::string& code) {
  for (const Row& r : rows)
    if (r.mode == mode && r.set == set && r.n == n && r.code == code) return &r;
  return nullptr;
}

// Sorted the way the report reads: by mode, set (in the documented order), n, code order.
void sort_rows(std::vector<Row>& rows) {
  auto set_rank = [](const std::string& s) {
    return std::size_t(std::find(all_sets.begin(), all_sets.end(), s) - all_sets.begin());
  };
  auto code_rank = [](const std::string& c) {
    const auto& codes = all_codes();
    std::size_t i = 0;
    for (; i < codes.size(); ++i)
      if (codes[i].name == c) break;
    return i;
  };
  auto mode_rank = [](const std::string& m) { return m == "range" ? 0 : m == "one_by_one" ? 1 : 2; };
  std::stable_sort(rows.begin(), rows.end(), [&](const Row& a, const Row& b) {
    return std::make_tuple(mode_rank(a.mode), set_rank(a.set), a.n, code_rank(a.code)) <
           std::make_tuple(mode_rank(b.mode), set_rank(b.set), b.n, code_rank(b.code));
  });
}

void detail_table(std::ostream& md, const std::vector<Row>& rows, const std::string& mode) {
  const bool small = mode == "small";
  if (small)
    md << "| set | n | code | threads | per call | min | max | CPU per call | × p3dt | calls/batch | batches | "
          "vertices | cells | sheets | agree |\n"
          "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|:-:|\n";
  else
    md << "| set | n | code | threads | median | min | max | CPU | µs/point | × " << reference_code(mode)
       << " | vertices | cells | sheets | agree | peak RSS MiB | B/vertex |\n"
          "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|:-:|---:|---:|\n";
  for (const Row& r : rows) {
    if (r.mode != mode) continue;
    md << "| " << r.set << " | " << r.n << " | " << r.code << " | " << r.threads << " | ";
    if (r.status != "ok") {
      md << "FAILED: " << clean_field(r.status) << " |";
      for (int i = 0; i < (small ? 10 : 11); ++i) md << " |";
      md << '\n';
      continue;
    }
    const std::string sheets = r.sheets ? std::to_string(r.sheets) : "–";
    md << fmt_time(r.median_s) << " | " << fmt_time(r.min_s) << " | " << fmt_time(r.max_s) << " | "
       << fmt_time(r.cpu_median_s) << " | ";
    if (small)
      md << fmt_sig(r.ratio_to_p3dt) << " | " << r.calls_per_batch << " | " << r.runs << " | " << r.vertices
         << " | " << r.cells << " | " << sheets << " | " << r.cells_agree << " |\n";
    else
      md << fmt_sig(r.us_per_point()) << " | " << fmt_sig(r.ratio_to_p3dt) << " | " << r.vertices << " | "
         << r.cells << " | " << sheets << " | " << r.cells_agree << " | " << fmt_mib(r.peak_rss) << " | "
         << fmt_fixed(r.bytes_per_vertex, 0) << " |\n";
  }
  md << '\n';
}

std::string render_markdown(const std::vector<std::pair<std::string, std::string>>& machine,
                            const std::vector<std::string>& commands, const std::vector<Row>& rows,
                            const std::vector<std::string>& problems) {
  std::ostringstream md;
  md << "# p3dt benchmark\n\n";
  md << "Machine and build:\n\n";
  for (const auto& kv : machine) md << "- **" << kv.first << "**: " << kv.second << '\n';
  md << "\nCommands (run from the build directory; when each started, how long it took, the load average "
        "(1, 5, 15 min, this benchmark included) before → after):\n\n";
  for (const std::string& c : commands) {
    const auto tab = c.find('\t');
    md << "- `" << c.substr(0, tab) << "`";
    if (tab != std::string::npos) md << " (" << c.substr(tab + 1) << ")";
    md << '\n';
  }
  md << '\n';
  if (problems.empty())
    md << "Cell-count check: every periodic code agrees with p3dt on the number of vertices and cells "
          "in every row.\n\n";
  else {
    md << "**Cell-count check FAILED** (a library bug in one of the codes):\n\n";
    for (const std::string& p : problems) md << "- " << p << '\n';
    md << '\n';
  }

  std::set<std::string> modes;
  for (const Row& r : rows) modes.insert(r.mode);

  if (modes.count("range")) {
    md << "## Range insertion\n\n"
          "Time of `T t(domain); t.insert(first, last)` (spatial sort included; CGAL's periodic "
          "triangulation with `is_large_point_set` = false and = true; CGAL's `Delaunay_triangulation_3` "
          "of the same points in R^3, for reference), median of the runs. "
          "\"CGAL / p3dt\" = CGAL's time divided by p3dt's, wall clock and (in parentheses) CPU time: "
          "above 1, p3dt is faster. A CPU time well below the wall-clock time means the machine was busy "
          "with other work during the run.\n\n";
    md << "| set | n | p3dt | CGAL periodic | CGAL periodic large | CGAL DT3 | CGAL periodic / p3dt | "
          "CGAL periodic large / p3dt | CGAL DT3 / p3dt | cells p3dt | cells CGAL periodic | agree | "
          "DT3 finite cells |\n"
          "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|:-:|---:|\n";
    std::vector<std::pair<std::string, std::uint64_t>> groups;
    for (const Row& r : rows)
      if (r.mode == "range" && std::find(groups.begin(), groups.end(), std::make_pair(r.set, r.n)) == groups.end())
        groups.emplace_back(r.set, r.n);
    for (const auto& g : groups) {
      const Row* p = find_row(rows, "range", g.first, g.second, "p3dt");
      const Row* cp = find_row(rows, "range", g.first, g.second, "cgal_periodic");
      const Row* cl = find_row(rows, "range", g.first, g.second, "cgal_periodic_large");
      const Row* d = find_row(rows, "range", g.first, g.second, "cgal_dt3");
      auto t = [](const Row* r) { return r && r->status == "ok" ? fmt_time(r->median_s) : std::string("–"); };
      // Wall-clock ratio, and in parentheses the CPU-time ratio.
      auto ratio = [p](const Row* r) {
        if (!r || r->status != "ok" || !p || p->status != "ok") return std::string("–");
        return fmt_sig(r->ratio_to_p3dt) + " (" + fmt_sig(r->cpu_median_s / p->cpu_median_s) + ")";
      };
      auto cells = [](const Row* r) {
        return r && r->status == "ok" ? std::to_string(r->cells) : std::string("–");
      };
      std::string agree = "–";
      if (p && p->status == "ok") {
        agree = "yes";
        for (const Row* r : {cp, cl})
          if (r && r->cells_agree == "NO") agree = "NO";
      }
      const Row* cref = cp ? cp : cl;
      md << "| " << g.first << " | " << g.second << " | " << t(p) << " | " << t(cp) << " | " << t(cl) << " | "
         << t(d) << " | " << ratio(cp) << " | " << ratio(cl) << " | " << ratio(d) << " | " << cells(p) << " | "
         << cells(cref) << " | " << agree << " | " << cells(d) << " |\n";
    }
    md << "\nAll runs (peak RSS: VmHWM of the forked child that ran the code; B/vertex: (peak RSS − RSS "
          "before the run) / n, the input points' own copy inside `insert` included; sheets: 1 for the "
          "1-sheeted torus, 3 for the 27-sheeted covering):\n\n";
    detail_table(md, rows, "range");
  }
  if (modes.count("one_by_one")) {
    md << "## One-by-one insertion\n\n"
          "`t.insert(p)` for each point, in the (random) order of generation, without hints, against the "
          "range insertion of the same points. CGAL's periodic triangulation one by one uses "
          "`Periodic_3_triangulation_hierarchy_3`; CGAL's DT3 uses `Fast_location` (its hierarchy). "
          "\"× p3dt_1by1\" = time divided by p3dt's one-by-one time.\n\n";
    detail_table(md, rows, "one_by_one");
  }
  if (modes.count("small")) {
    md << "## Small sets\n\n"
          "Per-call time of construction + range insertion + destruction, for tiny inputs where the "
          "fixed start-up cost dominates: batches of calls (calls/batch chosen so a batch lasts about "
          "the target time), median over the batches. \"× p3dt\" = time divided by p3dt's.\n\n";
    detail_table(md, rows, "small");
  }
  return md.str();
}

// ---- The measurements -------------------------------------------------------------------

Row measure(const std::string& mode, const Point_set& s, const Code& code, int repeats, bool& peak_reset_ok) {
  Row row;
  row.mode = mode;
  row.set = s.name;
  row.n = s.points.size();
  row.code = code.name;
  row.threads = code.threaded ? bench_threads : 1;
  std::vector<double> times, cpu_times, bpv;
  std::vector<long long> peaks, befores;
  for (int rep = 0; rep < repeats; ++rep) {
    const Child_result r = run_in_child([&](Child_result& out) {
      out.peak_reset = reset_peak_rss();
      out.rss_before = status_bytes("VmRSS");
      double sec = 0, cpu = 0;
      const Counts k = code.timed_build(s, sec, cpu);
      out.peak_rss = status_bytes("VmHWM");
      out.seconds = sec;
      out.cpu_seconds = cpu;
      out.vertices = k.vertices;
      out.cells = k.cells;
      out.sheets = k.sheets;
    });
    if (!r.ok) {
      row.status = std::string("failed: ") + r.error;
      std::cerr << "    " << code.name << " run " << rep + 1 << ": FAILED: " << r.error << std::endl;
      return row;
    }
    if (!r.peak_reset) peak_reset_ok = false;
    times.push_back(r.seconds);
    cpu_times.push_back(r.cpu_seconds);
    peaks.push_back(r.peak_rss);
    befores.push_back(r.rss_before);
    if (r.peak_rss >= 0 && r.rss_before >= 0 && row.n)
      bpv.push_back(double(r.peak_rss - r.rss_before) / double(row.n));
    row.vertices = r.vertices;
    row.cells = r.cells;
    row.sheets = r.sheets;
    std::cerr << "    " << std::left << std::setw(30) << code.name << " run " << rep + 1 << "/" << repeats << ": "
              << std::right << std::setw(10) << fmt_time(r.seconds) << " (cpu " << fmt_time(r.cpu_seconds) << ")  cells " << r.cells << "  sheets "
              << r.sheets << "  peak " << fmt_mib(r.peak_rss) << " MiB" << std::endl;
  }
  row.runs = repeats;
  row.median_s = median(times);
  row.min_s = *std::min_element(times.begin(), times.end());
  row.max_s = *std::max_element(times.begin(), times.end());
  row.cpu_median_s = median(cpu_times);
  std::vector<double> pk(peaks.begin(), peaks.end()), bf(befores.begin(), befores.end());
  row.peak_rss = (long long)median(pk);
  row.rss_before = (long long)median(bf);
  row.bytes_per_vertex = median(bpv);
  return row;
}

Row measure_small(const Point_set& s, const Code& code, double target_ms, int batches) {
  Row row;
  row.mode = "small";
  row.set = s.name;
  row.n = s.points.size();
  row.code = code.name;
  const Child_result r = run_in_child([&](Child_result& out) {
    // Calibrate: double the batch until it lasts a tenth of the target, then scale.
    std::uint64_t calls = 1;
    double t = 0;
    Counts k;
    for (;;) {
      const Clock::time_point t0 = Clock::now();
      for (std::uint64_t i = 0; i < calls; ++i) k = code.build_and_destroy(s);
      t = seconds_since(t0);
      if (t >= target_ms * 1e-4 || calls >= (std::uint64_t(1) << 40)) break;
      calls *= 2;
    }
    calls = std::max<std::uint64_t>(1, std::uint64_t(double(calls) * target_ms * 1e-3 / std::max(t, 1e-9)));
    std::vector<double> per_call, cpu_per_call;
    for (int b = 0; b < batches; ++b) {
      const double c0 = process_cpu_seconds();
      const Clock::time_point t0 = Clock::now();
      for (std::uint64_t i = 0; i < calls; ++i) k = code.build_and_destroy(s);
      per_call.push_back(seconds_since(t0) / double(calls));
      cpu_per_call.push_back((process_cpu_seconds() - c0) / double(calls));
    }
    out.seconds = median(per_call);
    out.cpu_seconds = median(cpu_per_call);
    out.min_seconds = *std::min_element(per_call.begin(), per_call.end());
    out.max_seconds = *std::max_element(per_call.begin(), per_call.end());
    out.calls_per_batch = calls;
    out.vertices = k.vertices;
    out.cells = k.cells;
    out.sheets = k.sheets;
  });
  if (!r.ok) {
    row.status = std::string("failed: ") + r.error;
    std::cerr << "    " << code.name << ": FAILED: " << r.error << std::endl;
    return row;
  }
  row.runs = batches;
  row.median_s = r.seconds;
  row.min_s = r.min_seconds;
  row.max_s = r.max_seconds;
  row.cpu_median_s = r.cpu_seconds;
  row.vertices = r.vertices;
  row.cells = r.cells;
  row.sheets = r.sheets;
  row.calls_per_batch = r.calls_per_batch;
  std::cerr << "    " << std::left << std::setw(30) << code.name << std::right << std::setw(10) << fmt_time(r.seconds)
            << " per call (" << r.calls_per_batch << " calls/batch)  cells " << r.cells << "  sheets " << r.sheets
            << std::endl;
  return row;
}

std::string command_line(int argc, char** argv) {
  std::string c = "./benchmark/p3dt_benchmark";
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a.find_first_of(" \t'\"$") != std::string::npos) a = "'" + a + "'";
    c += " " + a;
  }
  return c;
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  return in >> a >> b >> c ? a + " " + b + " " + c : std::string("unknown");
}

std::string machine_value(const std::vector<std::pair<std::string, std::string>>& m, const std::string& key) {
  for (const auto& kv : m)
    if (kv.first == key) return kv.second;
  return "";
}

std::string format_seconds(double s) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(0) << s << " s";
  return o.str();
}

int run(int argc, char** argv) {
  const Clock::time_point run_start = Clock::now();
  const Options o = parse_options(argc, argv);
  const auto machine = describe_machine();
  std::vector<Row> rows;
  std::vector<std::string> commands;
  if (o.append) {
    std::string old_cpu;
    read_csv(o.csv, rows, commands, old_cpu);
    const std::string cpu = machine.front().second;
    if (!old_cpu.empty() && old_cpu != cpu)
      std::cerr << "warning: " << o.csv << " was measured on '" << old_cpu << "', this machine is '" << cpu
                << "'; the merged report names only this one\n";
  }
  const std::string started = machine_value(machine, "date"), load0 = load_average();

  std::vector<Row> fresh;
  bool peak_reset_ok = true;
  auto run_mode = [&](const std::string& mode, const std::vector<std::string>& sets,
                      const std::vector<std::size_t>& sizes, const std::vector<std::string>& codes) {
    for (const std::string& set : sets)
      for (std::size_t n : sizes) {
        const Clock::time_point t0 = Clock::now();
        const Point_set s = make_set(set, n, o.seed);
        std::cerr << "[" << mode << "] " << set << ", n = " << s.points.size() << " (generated in "
                  << fmt_time(seconds_since(t0)) << ")" << std::endl;
        for (const std::string& c : codes) {
          // CGAL's periodic triangulation needs a cube: on a cuboid, p3dt meets CGAL's DT3 only.
          if (s.z_stretch != 1 && code_is_periodic(c) && c.rfind("p3dt", 0) != 0) continue;
          if (mode == "small")
            fresh.push_back(measure_small(s, code_named(c), o.small_target_ms, o.small_batches));
          else
            fresh.push_back(measure(mode, s, code_named(c), o.repeats, peak_reset_ok));
        }
      }
  };
  if (o.range) run_mode("range", o.sets, o.sizes, o.codes);
  if (o.one_by_one) run_mode("one_by_one", o.one_by_one_sets, o.one_by_one_sizes, o.one_by_one_codes);
  if (o.small) run_mode("small", {"uniform"}, o.small_sizes, o.codes);

  // Merge: a fresh row replaces an old one with the same mode, set, n and code.
  std::set<std::string> fresh_keys;
  for (const Row& r : fresh) fresh_keys.insert(r.key());
  rows.erase(std::remove_if(rows.begin(), rows.end(), [&](const Row& r) { return fresh_keys.count(r.key()) != 0; }),
             rows.end());
  rows.insert(rows.end(), fresh.begin(), fresh.end());
  sort_rows(rows);
  const std::vector<std::string> problems = derive(rows);

  auto machine_out = machine;
  commands.push_back(command_line(argc, argv) + "\t" + started + ", " + format_seconds(seconds_since(run_start)) +
                     ", load average " + load0 + " → " + load_average());
  if (!peak_reset_ok)
    machine_out.emplace_back("peak memory", "VmHWM could not be reset in the children (no /proc/self/clear_refs): "
                                            "peaks may include the parent's");
  const std::string md = render_markdown(machine_out, commands, rows, problems);
  std::cout << md << std::flush;
  if (!o.csv.empty()) write_csv(o.csv, machine_out, commands, rows);
  if (!o.markdown.empty()) {
    std::ofstream out(o.markdown);
    if (!out) throw std::runtime_error("cannot write " + o.markdown);
    out << md;
  }

  bool failed = false;
  for (const Row& r : fresh)
    if (r.status != "ok") failed = true;
  for (const std::string& p : problems) std::cerr << "CELL COUNT MISMATCH: " << p << '\n';
  if (failed) std::cerr << "p3dt_benchmark: some runs failed (see the report)\n";
  return failed || !problems.empty() ? 1 : 0;
}

} // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "p3dt_benchmark: " << e.what() << '\n';
    return 1;
  }
}
