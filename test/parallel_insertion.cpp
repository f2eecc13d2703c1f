// Range insertion on several threads (internal/Parallel_insertion.h), with the data structure
// tagged CGAL::Parallel_tag: the same cells as the sequential class on 1, 2, 3, 4 and 8
// threads (a tbb::task_arena of that size; 8 oversubscribes a small machine), on uniform,
// clustered, lattice (exactly degenerate), cuboid and small inputs, in 1 sheet and in the
// covering; the infos of duplicate points; progress and cancellation; and the rounds of the
// parallel phase on their own. Built only with TBB (test/CMakeLists.txt links it then).
#include "support/core_helpers.h"
#include "support/p3dt_helpers.h"

#ifdef CGAL_LINKED_WITH_TBB

#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <p3dt/internal/Parallel_insertion.h>
#include <p3dt/internal/Triangulation_core.h>

#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <thread>
#include <utility>
#include <vector>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::parallel_insertion_tests {

namespace {

using Vb = CGAL::Triangulation_vertex_base_3<Gt, p3dt::Periodic_3_triangulation_ds_vertex_base_3<>>;
using Cb = CGAL::Triangulation_cell_base_3<Gt, p3dt::Periodic_3_triangulation_ds_cell_base_3<>>;
using Parallel_tds = CGAL::Triangulation_data_structure_3<Vb, Cb, CGAL::Parallel_tag>;
using PT = p3dt::Periodic_3_Delaunay_triangulation_3<Gt, Parallel_tds>;

using Info_vb = CGAL::Triangulation_vertex_base_with_info_3<std::size_t, Gt, Vb>;
using Info_tds = CGAL::Triangulation_data_structure_3<Info_vb, Cb, CGAL::Parallel_tag>;
using PT_info = p3dt::Periodic_3_Delaunay_triangulation_3<Gt, Info_tds>;
using Seq_info_tds = CGAL::Triangulation_data_structure_3<
    CGAL::Triangulation_vertex_base_with_info_3<std::size_t, Gt, Vb>, Cb>;
using T_info = p3dt::Periodic_3_Delaunay_triangulation_3<Gt, Seq_info_tds>;

// 1, 2, 3, 4 and 8 threads; under P3DT_TEST_SCALE (the sanitizer runs) 2, 3 and 8: one thread
// runs no concurrent code, and four threads no case that three and eight do not.
std::vector<int> thread_counts() {
  return test_scale() == 1 ? std::vector<int>{1, 2, 3, 4, 8} : std::vector<int>{2, 3, 8};
}

// The sets are large enough for the parallel phase (it starts at 4096 vertices in a cube, with
// 2048 points left); under P3DT_TEST_SCALE they keep that.
std::size_t large(std::size_t n) { return scaled(n, 10000); }

template <class F>
void on_threads(int k, F&& f) {
  tbb::task_arena arena(k);
  arena.execute(f);
}

// The triangulation of the distinct points `pts`: the oracle's at full scale, the sequential
// class's under P3DT_TEST_SCALE (see below).
Canonical_triangulation reference_of(const std::vector<Point_3>& pts, const Domain& d) {
  if (test_scale() == 1) return oracle_of(pts, d);
  T t(d.iso());
  t.insert(pts.begin(), pts.end());
  return canonical_form(t, Point_ids<>(pts));
}

// The triangulation of `pts` (distinct) on every thread count, against the sequential class
// (and against the oracle, for a cube, with `oracle`, at full scale: the sanitizer runs, which
// scale, look for races and memory errors, and the oracle costs them most of the time).
void expect_same_on_every_thread_count(const std::vector<Point_3>& pts, const Domain& d, bool oracle) {
  const Point_ids<> ids(pts);
  T sequential(d.iso());
  sequential.insert(pts.begin(), pts.end());
  ASSERT_TRUE(valid(sequential));
  const Canonical_triangulation reference = canonical_form(sequential, ids);
  if (oracle && test_scale() == 1) {
    EXPECT_TRUE(same_as_oracle(reference, oracle_of(pts, d)));
  }
  for (const int k : thread_counts()) {
    SCOPED_TRACE(std::to_string(k) + " threads");
    PT t(d.iso());
    std::ptrdiff_t added = 0;
    on_threads(k, [&] { added = t.insert(pts.begin(), pts.end()); });
    EXPECT_EQ(added, std::ptrdiff_t(pts.size()));
    EXPECT_TRUE(valid(t));
    EXPECT_EQ(t.number_of_sheets(), sequential.number_of_sheets());
    EXPECT_TRUE(canonical_form(t, ids) == reference);
  }
}

TEST(Parallel, UniformSets) {
  for (const Domain& d : {unit_cube, big_cube}) {
    SCOPED_TRACE(d.name());
    expect_same_on_every_thread_count(random_dyadic_points(large(12000), d, 9100u), d, true);
  }
}

// Eight dense clusters over a uniform background: slabs with very unequal work.
TEST(Parallel, ClusteredSet) {
  const Domain d = unit_cube;
  std::vector<Point_3> pts = random_dyadic_points(large(8000), d, 9200u);
  std::set<Point_3> seen(pts.begin(), pts.end());
  for (int k = 0; k < 8; ++k) {
    const Point_3 centre(0.125 + 0.25 * (k & 1), 0.25 + 0.5 * ((k >> 1) & 1), 0.375 + 0.25 * (k >> 2));
    for (const Point_3& p : dyadic_cluster(500, centre, 1.0 / 32, 9300u + std::uint32_t(k)))
      if (seen.insert(p).second) pts.push_back(p);
  }
  expect_same_on_every_thread_count(pts, d, true);
}

// An exactly degenerate set (every Delaunay sphere through eight points): the perturbation
// decides, the same way whatever the order.
TEST(Parallel, CubicLattice) {
  const int k = scaled_side(22, 22);
  const Domain d{-0.5 * k, double(k)};
  expect_same_on_every_thread_count(cubic_grid(k, d), d, true);
}

TEST(Parallel, CuboidDomain) {
  Domain d = unit_cube;
  d.ratio = {1, 2, 0.5};
  expect_same_on_every_thread_count(random_dyadic_points(large(12000), d, 9400u), d, false);
}

// Sets too small or too clustered for the parallel phase: the sequential path, in 1 sheet or
// in the covering, with a parallel data structure.
TEST(Parallel, SmallSetsAndTheCovering) {
  const Domain d = unit_cube;
  const Point_3 centre(0.5, 0.5, 0.5);
  for (const std::vector<Point_3>& pts :
       {random_dyadic_points(1, d, 9501u), random_dyadic_points(100, d, 9502u), random_dyadic_points(3000, d, 9503u),
        dyadic_cluster(40, centre, 1.0 / 64, 9504u)}) {
    SCOPED_TRACE(std::to_string(pts.size()) + " points");
    expect_same_on_every_thread_count(pts, d, true);
  }
}

// A range into a triangulation that already holds points.
TEST(Parallel, IntoANonEmptyTriangulation) {
  const Domain d = unit_cube;
  const std::vector<Point_3> all = random_dyadic_points(large(15000), d, 9600u);
  const auto middle = all.begin() + std::ptrdiff_t(all.size() / 3);
  const Point_ids<> ids(all);
  T sequential(d.iso());
  sequential.insert(all.begin(), middle);
  sequential.insert(middle, all.end());
  const Canonical_triangulation reference = canonical_form(sequential, ids);
  for (const int k : thread_counts()) {
    SCOPED_TRACE(std::to_string(k) + " threads");
    PT t(d.iso());
    on_threads(k, [&] {
      t.insert(all.begin(), middle);
      t.insert(middle, all.end());
    });
    EXPECT_TRUE(valid(t));
    EXPECT_TRUE(canonical_form(t, ids) == reference);
  }
}

// Points given with infos, a tenth of them twice or three times with other infos: every vertex
// keeps the info the sequential class leaves it (the last duplicate in the insertion order).
TEST(Parallel, InfosOfDuplicatePoints) {
  const Domain d = unit_cube;
  const std::vector<Point_3> distinct = random_dyadic_points(large(12000), d, 9700u);
  std::vector<std::pair<Point_3, std::size_t>> input;
  std::mt19937 rng(9701u);
  for (std::size_t i = 0; i < distinct.size(); ++i) {
    input.emplace_back(distinct[i], input.size());
    for (unsigned again = rng() % 30; again < 3; ++again) input.emplace_back(distinct[i], input.size());
  }
  std::shuffle(input.begin(), input.end(), rng);
  T_info sequential(d.iso());
  sequential.insert(input.begin(), input.end());
  std::map<Point_3, std::size_t> reference;
  for (auto v : sequential.unique_vertex_handles()) reference[v->point()] = v->info();
  ASSERT_EQ(reference.size(), distinct.size());
  for (const int k : thread_counts()) {
    SCOPED_TRACE(std::to_string(k) + " threads");
    PT_info t(d.iso());
    on_threads(k, [&] { t.insert(input.begin(), input.end()); });
    EXPECT_TRUE(valid(t));
    std::map<Point_3, std::size_t> infos;
    for (auto v : t.unique_vertex_handles()) infos[v->point()] = v->info();
    EXPECT_TRUE(infos == reference);
  }
}

// Progress is reported on the calling thread, rising to 1; a cancel stops every worker and
// leaves a valid triangulation of a subset of the points, whose size insert() returns.
TEST(Parallel, ProgressAndCancel) {
  const Domain d = unit_cube;
  const std::vector<Point_3> pts = random_dyadic_points(large(12000), d, 9800u);
  for (const int k : {2, 4}) {
    SCOPED_TRACE(std::to_string(k) + " threads");
    const std::thread::id caller = std::this_thread::get_id();
    std::vector<double> seen;
    bool on_caller = true;
    PT full(d.iso());
    on_threads(k, [&] {
      full.insert(pts.begin(), pts.end(), [&](double f) {
        on_caller = on_caller && std::this_thread::get_id() == caller;
        seen.push_back(f);
        return true;
      });
    });
    EXPECT_TRUE(on_caller);
    EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
    ASSERT_FALSE(seen.empty());
    EXPECT_EQ(seen.back(), 1.0);
    EXPECT_EQ(full.number_of_vertices(), pts.size());

    PT part(d.iso());
    std::ptrdiff_t added = 0;
    on_threads(k, [&] { added = part.insert(pts.begin(), pts.end(), [](double f) { return f < 0.5; }); });
    EXPECT_TRUE(valid(part));
    EXPECT_EQ(added, std::ptrdiff_t(part.number_of_vertices()));
    EXPECT_GT(part.number_of_vertices(), 0u);
    EXPECT_LT(part.number_of_vertices(), pts.size());
    const std::set<Point_3> input(pts.begin(), pts.end());
    std::vector<Point_3> in;
    for (auto v : part.unique_vertex_handles()) {
      EXPECT_EQ(input.count(v->point()), 1u);
      in.push_back(v->point());
    }
    EXPECT_TRUE(canonical_form(part, Point_ids<>(in)) == reference_of(in, d));
  }
}

// The rounds on their own (on a core read from a 1-sheet triangulation), on 2 and 3 workers:
// each point is met once or left out, the core holds the triangulation of the points met, and
// most points go in during the rounds.
TEST(Parallel, RoundsLeaveOutOnlyWhatTheyMust) {
  using Core = p3dt::internal::Triangulation_core<Gt, Parallel_tds>;
  const Domain d = unit_cube;
  const std::vector<Point_3> pts = random_dyadic_points(large(16000), d, 9900u);
  const std::size_t first = 5000;
  for (const int workers : {2, 3}) {
    SCOPED_TRACE(std::to_string(workers) + " workers");
    PT t(d.iso());
    t.insert(pts.begin(), pts.begin() + std::ptrdiff_t(first));
    ASSERT_TRUE(t.is_1_cover_guaranteed());
    Core core(t.geom_traits());
    load_core(t, core);
    ASSERT_EQ(core.covering().mode(), p3dt::internal::Covering_mode::one_sheet_guaranteed);
    core.refill_grid();

    std::vector<std::size_t> pending;
    for (std::size_t i = first; i < pts.size(); ++i) pending.push_back(i);
    std::vector<int> met(pts.size(), 0);
    auto on_vertex = [&](std::size_t, std::size_t i, Core::Vertex_handle, bool created) { met[i] += created ? 1 : 100; };
    auto progress = [](double) { return true; };
    p3dt::internal::Parallel_insertion<Core> rounds(core, workers);
    ASSERT_TRUE(rounds.run(pts, pending, on_vertex, progress, 0, pts.size(), 1000));
    EXPECT_TRUE(std::is_sorted(pending.begin(), pending.end()));
    EXPECT_LT(pending.size(), (pts.size() - first) / 20) << "most points go in during the rounds";
    std::vector<Point_3> in(pts.begin(), pts.begin() + std::ptrdiff_t(first));
    for (std::size_t i = first; i < pts.size(); ++i) {
      const bool left = std::binary_search(pending.begin(), pending.end(), i);
      EXPECT_EQ(met[i], left ? 0 : 1) << "point " << i;
      if (!left) in.push_back(pts[i]);
    }
    EXPECT_EQ(core.number_of_vertices(), in.size());
    EXPECT_TRUE(valid_core(core));
    EXPECT_TRUE(canonical_core_cells(core, Point_ids<>(in)) == reference_of(in, d));
  }
}

} // namespace

} // namespace p3dt_test::parallel_insertion_tests

#endif // CGAL_LINKED_WITH_TBB
