// The per-cell loop of the analysis functions (internal/Cell_terms.h): its terms folded in the
// order of the cells on any number of threads, so that Voronoi volumes, contiguous volumes,
// DTFE densities, the DTFE grid and the Voronoi neighbours of one triangulation are the same,
// bit for bit, on 1, 2, 3 and 8 threads (a tbb::task_arena of that size); the same as the sequential class's up to
// rounding (exactly with CGAL::Exact_rational); cancellation and exceptions on several threads.
#include "support/p3dt_helpers.h"

#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <p3dt/Periodic_3_dtfe_3.h>
#include <p3dt/Periodic_3_voronoi_3.h>
#include <p3dt/internal/Cell_terms.h>

#include <gtest/gtest.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/task_arena.h>
#endif

#include <atomic>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <utility>
#include <vector>

namespace p3dt_test::cell_terms_tests {

namespace {

template <class Tds_tag>
using Indexed = p3dt::Periodic_3_Delaunay_triangulation_3<
    Gt, CGAL::Triangulation_data_structure_3<
            CGAL::Triangulation_vertex_base_with_info_3<
                std::size_t, Gt,
                CGAL::Triangulation_vertex_base_3<Gt, p3dt::Periodic_3_triangulation_ds_vertex_base_3<>>>,
            CGAL::Triangulation_cell_base_3<Gt, p3dt::Periodic_3_triangulation_ds_cell_base_3<>>, Tds_tag>>;
using T_seq = Indexed<CGAL::Sequential_tag>;

template <class Tr>
void triangulate(Tr& t, const std::vector<Point_3>& pts) {
  std::vector<std::pair<Point_3, std::size_t>> in;
  for (std::size_t i = 0; i < pts.size(); ++i) in.emplace_back(pts[i], i);
  t.insert(in.begin(), in.end());
}

// Each cell's terms: its four vertices' indices with the cell's sequence number, so that the
// folded list says in which order the cells and their terms came.
struct Numbering {
  template <class Cell_handle, class Emit>
  void operator()(Cell_handle c, Emit&& emit) const {
    for (int i = 0; i < 4; ++i) emit(c->vertex(i)->info(), double(c->vertex((i + 1) & 3)->info()));
  }
};

template <class Tr>
std::vector<std::pair<std::size_t, double>> folded(const Tr& t) {
  std::vector<std::pair<std::size_t, double>> out;
  p3dt::Progress_callback none;
  p3dt::internal::Progress_reporter report(none, t.number_of_cells());
  EXPECT_TRUE(p3dt::internal::for_each_cell_term<double>(
      t, Numbering(), [&out](std::size_t i, double x) { out.emplace_back(i, x); }, report));
  return out;
}

// Bitwise equality of two double vectors (NaN equal to NaN).
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])))) return false;
  return true;
}

// Voronoi neighbours as they were computed edge by edge over t.unique_edges() (the order the
// per-cell loop must keep).
template <class Tr>
std::vector<std::vector<p3dt::Voronoi_neighbor>> neighbours_by_edges(const Tr& t) {
  std::vector<std::vector<p3dt::Voronoi_neighbor>> out(t.number_of_vertices());
  for (const auto& e : t.unique_edges()) {
    p3dt::internal::Vec3<double> d;
    const auto s = p3dt::internal::dual_face(t, e.first, e.second, e.third, d, nullptr);
    const double area = p3dt::internal::dot(d, s) / (2 * std::sqrt(p3dt::internal::dot(d, d)));
    const std::size_t a = t.original(e.first->vertex(e.second))->info(), b = t.original(e.first->vertex(e.third))->info();
    const auto k = t.get_offset(e.first, e.third) - t.get_offset(e.first, e.second);
    out[a].push_back({b, {k[0], k[1], k[2]}, area});
    out[b].push_back({a, {-k[0], -k[1], -k[2]}, area});
  }
  return out;
}

bool same_neighbours(const std::vector<std::vector<p3dt::Voronoi_neighbor>>& a,
                     const std::vector<std::vector<p3dt::Voronoi_neighbor>>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].size() != b[i].size()) return false;
    for (std::size_t k = 0; k < a[i].size(); ++k)
      if (a[i][k].index != b[i][k].index || a[i][k].offset != b[i][k].offset || !(a[i][k].area == b[i][k].area))
        return false;
  }
  return true;
}

} // namespace

// voronoi_neighbors() goes cell by cell (so that it can run on threads) and keeps the order,
// and the values, of the loop over unique_edges(): in 1 sheet and in the covering.
TEST(CellTerms, NeighboursInTheOrderOfTheEdges) {
  for (const bool covering : {false, true}) {
    SCOPED_TRACE(covering ? "covering" : "1 sheet");
    T_seq t;
    triangulate(t, random_dyadic_points(covering ? 40 : 600, unit_cube, 10));
    ASSERT_EQ(t.is_1_cover(), !covering);
    EXPECT_TRUE(same_neighbours(p3dt::voronoi_neighbors(t), neighbours_by_edges(t)));
  }
}

// The sequential loop folds every cell's terms in the order of unique_cell_handles().
TEST(CellTerms, SequentialOrderIsTheCellOrder) {
  T_seq t;
  triangulate(t, random_dyadic_points(300, unit_cube, 3));
  std::vector<std::pair<std::size_t, double>> expected;
  for (auto c : t.unique_cell_handles()) Numbering()(c, [&](std::size_t i, double x) { expected.emplace_back(i, x); });
  EXPECT_EQ(folded(t), expected);
  EXPECT_EQ(expected.size(), 4 * t.number_of_cells());
}

#ifdef CGAL_LINKED_WITH_TBB
using T_par = Indexed<CGAL::Parallel_tag>;

template <class F>
auto on_threads(int k, F&& f) {
  tbb::task_arena arena(k);
  return arena.execute(f);
}

// On several threads the terms come in the same order, whatever the thread count, in 1 sheet
// and in the covering (there, of the unique cells only).
TEST(CellTerms, ParallelOrderIsTheCellOrder) {
  for (const bool covering : {false, true}) {
    SCOPED_TRACE(covering ? "covering" : "1 sheet");
    T_par t;
    triangulate(t, covering ? random_dyadic_points(40, unit_cube, 5)
                            : random_dyadic_points(scaled(20000, 4000), unit_cube, 4));
    ASSERT_EQ(t.is_1_cover(), !covering);
    std::vector<std::pair<std::size_t, double>> expected;
    for (auto c : t.unique_cell_handles())
      Numbering()(c, [&](std::size_t i, double x) { expected.emplace_back(i, x); });
    for (const int k : {1, 2, 3, 8}) {
      SCOPED_TRACE(k);
      EXPECT_EQ(on_threads(k, [&] { return folded(t); }), expected);
    }
  }
}

// The analysis functions of one triangulation: the same bits on every thread count; the same
// values as the sequential class's up to rounding (the cells lie in another order in memory, so
// the sums are formed in another order), exactly with Exact_rational.
TEST(CellTerms, AnalysisIsTheSameOnEveryThreadCount) {
  const std::vector<Point_3> pts = random_dyadic_points(scaled(20000, 4000), unit_cube, 6);
  T_par t;
  triangulate(t, pts);
  T_seq s;
  triangulate(s, pts);
  const std::vector<double> masses(pts.size(), 1.0);
  auto all = [&](const auto& tr) {
    std::vector<std::vector<double>> r;
    r.push_back(p3dt::voronoi_volumes(tr));
    r.push_back(p3dt::contiguous_voronoi_volumes(tr));
    r.push_back(p3dt::dtfe_densities(tr, masses));
    r.push_back(p3dt::dtfe_grid(tr, r.back(), 16));
    return r;
  };
  const auto one = on_threads(1, [&] { return all(t); });
  // Under P3DT_TEST_SCALE (the sanitizer runs) 2 and 8 threads only.
  for (const int k : test_scale() == 1 ? std::vector<int>{2, 3, 8} : std::vector<int>{2, 8}) {
    SCOPED_TRACE(k);
    const auto many = on_threads(k, [&] { return all(t); });
    for (std::size_t f = 0; f < one.size(); ++f) EXPECT_TRUE(same_bits(one[f], many[f])) << "function " << f;
  }
  const auto neighbours = on_threads(1, [&] { return p3dt::voronoi_neighbors(t); });
  EXPECT_TRUE(same_neighbours(neighbours, neighbours_by_edges(t)));
  for (const int k : {2, 3})
    EXPECT_TRUE(same_neighbours(on_threads(k, [&] { return p3dt::voronoi_neighbors(t); }), neighbours)) << k;
  const auto seq = all(s);
  for (std::size_t f = 0; f < one.size(); ++f) {
    ASSERT_EQ(one[f].size(), seq[f].size());
    for (std::size_t i = 0; i < seq[f].size(); ++i)
      EXPECT_NEAR(one[f][i], seq[f][i], 1e-9 * std::abs(seq[f][i])) << "function " << f << ", entry " << i;
  }
  // Exactly, on a smaller set (still more than two blocks of cells: the parallel loop runs).
  const std::vector<Point_3> few = random_dyadic_points(700, unit_cube, 9);
  T_par tp;
  triangulate(tp, few);
  T_seq ts;
  triangulate(ts, few);
  ASSERT_GT(tp.number_of_cells(), 2 * p3dt::internal::cell_terms_block);
  const auto exact_par = on_threads(2, [&] { return p3dt::voronoi_volumes<CGAL::Exact_rational>(tp); });
  EXPECT_TRUE(exact_par == p3dt::voronoi_volumes<CGAL::Exact_rational>(ts));
  CGAL::Exact_rational sum(0);
  for (const auto& v : exact_par) sum += v;
  EXPECT_EQ(sum, CGAL::Exact_rational(1));
}

// A cancel through the progress callback stops the parallel loop: empty result, and the
// callback is not called again after it said stop.
TEST(CellTerms, CancelOnSeveralThreads) {
  T_par t;
  triangulate(t, random_dyadic_points(scaled(20000, 4000), unit_cube, 7));
  int calls_after_stop = 0;
  bool stopped = false;
  const std::vector<double> v = on_threads(2, [&] {
    return p3dt::voronoi_volumes(t, p3dt::Info_index(), 0, [&](double f) {
      if (stopped) ++calls_after_stop;
      if (f > 0) stopped = true;
      return !stopped;
    });
  });
  EXPECT_TRUE(stopped);
  EXPECT_TRUE(v.empty());
  EXPECT_EQ(calls_after_stop, 0);
}

// An exception in one thread's terms (here the index map's) reaches the caller, after every
// thread has stopped; the triangulation is untouched and the next call works.
TEST(CellTerms, ExceptionOnSeveralThreads) {
  T_par t;
  const std::vector<Point_3> pts = random_dyadic_points(scaled(20000, 4000), unit_cube, 8);
  triangulate(t, pts);
  const std::size_t cells = t.number_of_cells();
  // The index map is called once per vertex before the loop too; make it throw in the loop.
  std::atomic<int> calls{0};
  auto late_throw = [&calls, n = pts.size()](T_par::Vertex_handle v) -> std::size_t {
    if (++calls > int(2 * n) && v->info() % 7 == 3) throw std::runtime_error("index map");
    return v->info();
  };
  EXPECT_THROW(on_threads(2, [&] { return p3dt::voronoi_volumes(t, late_throw, pts.size()); }), std::runtime_error);
  EXPECT_EQ(t.number_of_cells(), cells);
  EXPECT_TRUE(t.is_valid());
  const std::vector<double> v = on_threads(2, [&] { return p3dt::voronoi_volumes(t); });
  double sum = 0;
  for (double x : v) sum += x;
  EXPECT_NEAR(sum, 1.0, 1e-12);
}
#endif

} // namespace p3dt_test::cell_terms_tests
