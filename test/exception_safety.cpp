// Exception safety of insertion: a counting operator new throws std::bad_alloc at every
// allocation index, in turn, inside each operation; afterwards the triangulation must be valid
// and either unchanged or fully updated, as each operation documents. A throwing Info copy is
// checked the same way.
#include "support/p3dt_helpers.h"

// The replaced operator new below is malloc-based and its delete free-based; GCC cannot see
// that they pair up and warns at every inlined new/delete pair of this file.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <p3dt/internal/Tds_access.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/task_arena.h>
#endif

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <map>
#include <new>
#include <optional>
#include <random>

namespace fault {
// -1: no injection. Otherwise the number of allocations still allowed; the next one throws.
std::atomic<long> budget{-1};
std::atomic<bool> fired{false};
} // namespace fault

void* operator new(std::size_t n) {
  if (fault::budget.load(std::memory_order_relaxed) >= 0 && fault::budget.fetch_sub(1) == 0) {
    fault::budget = -1;
    fault::fired = true;
    throw std::bad_alloc();
  }
  if (void* p = std::malloc(n != 0 ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return ::operator new(n); }
// The nothrow forms too (std::stable_sort's buffer uses them): every form allocates with
// malloc here, so that the free() below always matches (AddressSanitizer checks it).
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return ::operator new(n);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return ::operator new(n, t); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::exception_safety_tests {

namespace {


// What a triangulation of the torus is, independently of how it is stored.
struct Snapshot {
  Canonical_triangulation cells;
  std::size_t vertices;
  bool operator==(const Snapshot& o) const { return cells == o.cells && vertices == o.vertices; }
};

template <class Tr>
Snapshot snapshot(const Tr& t, const Point_ids<>& ids) {
  return {canonical_form(t, ids), t.number_of_vertices()};
}

struct Injection_report {
  long points = 0;     // allocation indices that threw
  long unchanged = 0;  // of those, the operation threw and changed nothing
  long completed = 0;  // the operation absorbed the failure and completed
};

// No check beyond the snapshots.
struct No_extra_check {
  template <class Tr>
  bool operator()(const Tr&, bool) const {
    return true;
  }
};

// Runs `op` on a fresh copy of `base` with the k-th allocation failing, for k = 0, stride,
// 2 stride, ... until an operation runs without reaching the failing allocation. After each run:
// valid; if op threw, the same triangulation as `base`; if not, `done(t)` must hold; and
// `extra(t, threw)` in both cases (handles, info, storage).
template <class Tr, class Op, class Done, class Extra = No_extra_check>
Injection_report inject_everywhere(const Tr& base, const Point_ids<>& ids, Op op, Done done,
                                   Extra extra = Extra(), long stride = 1) {
  const Snapshot before = snapshot(base, ids);
  Injection_report r;
  for (long k = 0;; k += stride) {
    Tr t(base);
    fault::fired = false;
    fault::budget = k;
    bool threw = false;
    try {
      op(t);
    } catch (const std::bad_alloc&) {
      threw = true;
    } catch (...) { // anything else is a failure of the test: report it without injection
      fault::budget = -1;
      throw;
    }
    fault::budget = -1;
    const bool fired = fault::fired;
    EXPECT_TRUE(valid(t)) << "allocation #" << k << (threw ? " threw" : " was absorbed");
    EXPECT_TRUE(extra(t, threw)) << "allocation #" << k << (threw ? " threw" : " was absorbed");
    if (threw) {
      EXPECT_TRUE(snapshot(t, ids) == before) << "allocation #" << k << " threw and left a changed triangulation";
      ++r.unchanged;
    } else {
      EXPECT_TRUE(done(t)) << "allocation #" << k << (fired ? " failed, was absorbed," : " (no failure)")
                           << " and the result is not the complete one";
      if (fired) ++r.completed;
    }
    if (!fired) break;
    ++r.points;
    if (::testing::Test::HasFailure()) break; // one diagnosis is enough
  }
  std::cout << "[fault injection] " << ::testing::UnitTest::GetInstance()->current_test_info()->name()
            << ": " << r.points << " failing allocations, " << r.unchanged << " left it unchanged, "
            << r.completed << " absorbed with the operation complete" << std::endl;
  return r;
}

std::vector<Point_3> concat(std::vector<Point_3> a, const std::vector<Point_3>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Insertion of q into base must fail atomically or give `expected`.
void check_single_insertion(const T& base, const std::vector<Point_3>& pts, const Point_3& q,
                            Injection_report* out = nullptr) {
  const Point_ids<> ids(concat(pts, {q}));
  T reference(base);
  reference.insert(q);
  const Snapshot expected = snapshot(reference, ids);
  const Injection_report r = inject_everywhere(
      base, ids, [&](T& t) { t.insert(q); }, [&](const T& t) { return snapshot(t, ids) == expected; });
  EXPECT_GT(r.points, 0);
  if (out != nullptr) *out = r;
}

TEST(ExceptionSafety, FirstPoint) {
  const T empty;
  const Point_3 q(0.25, 0.5, 0.75);
  check_single_insertion(empty, {}, q);
}

TEST(ExceptionSafety, InsertionInTheCovering) {
  const std::vector<Point_3> pts = random_dyadic_points(6, unit_cube, 11);
  const T base(pts.begin(), pts.end());
  ASSERT_FALSE(base.is_1_cover());
  Injection_report r;
  check_single_insertion(base, pts, random_dyadic_points(1, unit_cube, 12)[0], &r);
  // Failures at the later copies are undone by the journal: the 27 copies make many points.
  // (Failures inside the simplicial-complex test that may follow are absorbed.)
  EXPECT_GT(r.unchanged, 27);
}

TEST(ExceptionSafety, InsertionInOneGuaranteedSheet) {
  const std::vector<Point_3> pts = random_dyadic_points(400, unit_cube, 21);
  const T base(pts.begin(), pts.end());
  ASSERT_TRUE(base.is_1_cover_guaranteed());
  check_single_insertion(base, pts, random_dyadic_points(1, unit_cube, 22)[0]);
}

// An insertion that switches the covering to 1 sheet: a failure during the switch is absorbed
// (the point is in, the covering stays); a failure before it undoes the insertion.
TEST(ExceptionSafety, InsertionThatSwitchesToOneSheet) {
  std::vector<Point_3> pts = random_dyadic_points(300, unit_cube, 31);
  T t;
  std::size_t m = 0;
  for (; m < pts.size() && !t.is_1_cover(); ++m) t.insert(pts[m]);
  ASSERT_TRUE(t.is_1_cover());
  pts.resize(m);
  const Point_3 q = pts.back();
  pts.pop_back();
  const T base(pts.begin(), pts.end());
  T one_by_one;
  for (const Point_3& p : pts) one_by_one.insert(p);
  ASSERT_FALSE(one_by_one.is_1_cover());
  Injection_report r;
  check_single_insertion(one_by_one, pts, q, &r);
  EXPECT_GT(r.completed, 0) << "no failure fell inside the switch";
  EXPECT_GT(r.unchanged, 0);
}

// A state reached by the simplicial-complex test (1 sheet, long edges left) and a point whose
// insertion breaks the simplicial complex, so that insertion goes back to the covering.
struct Fallback_case {
  std::vector<Point_3> base;
  Point_3 breaker;
};

std::optional<Fallback_case> find_fallback_case() {
  for (std::uint32_t seed = 1; seed < 200; ++seed) {
    const std::vector<Point_3> pts = random_dyadic_points(20 + seed % 40, unit_cube, seed);
    const T t(pts.begin(), pts.end());
    if (!t.is_1_cover() || t.is_1_cover_guaranteed()) continue;
    for (std::uint32_t j = 0; j < 40; ++j) {
      const Point_3 q = random_dyadic_points(1, unit_cube, 5000 + 97 * seed + j)[0];
      T u(t);
      u.insert(q);
      if (!u.is_1_cover()) return Fallback_case{pts, q};
    }
  }
  return std::nullopt;
}

TEST(ExceptionSafety, InsertionThatGoesBackToTheCovering) {
  const std::optional<Fallback_case> fc = find_fallback_case();
  ASSERT_TRUE(fc.has_value()) << "no checked state with a breaking insertion found";
  const T base(fc->base.begin(), fc->base.end());
  ASSERT_TRUE(base.is_1_cover());
  ASSERT_FALSE(base.is_1_cover_guaranteed());
  Injection_report r;
  check_single_insertion(base, fc->base, fc->breaker, &r);
  EXPECT_GT(r.unchanged, 27);
}

TEST(ExceptionSafety, ExplicitSwitchToOneSheet) {
  // A covering whose projection is already a simplicial complex.
  std::optional<std::vector<Point_3>> found;
  for (std::uint32_t seed = 1; seed < 100 && !found; ++seed) {
    const std::vector<Point_3> pts = random_dyadic_points(40, unit_cube, 700 + seed);
    T t;
    for (const Point_3& p : pts) t.insert(p);
    if (!t.is_1_cover() && t.is_triangulation_in_1_sheet()) found = pts;
  }
  ASSERT_TRUE(found.has_value());
  T base;
  for (const Point_3& p : *found) base.insert(p);
  const Point_ids<> ids(*found);
  const Snapshot expected = snapshot(base, ids);
  const Injection_report r = inject_everywhere(
      base, ids, [](T& t) { t.convert_to_1_sheeted_covering(); },
      [&](const T& t) { return t.is_1_cover() && snapshot(t, ids) == expected; });
  EXPECT_GT(r.unchanged, 0);
}

// Range insertion: each point goes in atomically, so a failure leaves a valid triangulation of
// the points before it (in insertion order) — a subset of the input on top of the old points.
TEST(ExceptionSafety, RangeInsertion) {
  const std::vector<Point_3> old_pts = random_dyadic_points(4, unit_cube, 41);
  const std::vector<Point_3> new_pts = random_dyadic_points(6, unit_cube, 42);
  const std::vector<Point_3> all = concat(old_pts, new_pts);
  const Point_ids<> ids(all);
  const T base(old_pts.begin(), old_pts.end());
  T reference(base);
  reference.insert(new_pts.begin(), new_pts.end());
  const Snapshot expected = snapshot(reference, ids);
  long partial = 0;
  for (long k = 0;; ++k) {
    T t(base);
    fault::fired = false;
    fault::budget = k;
    bool threw = false;
    try {
      t.insert(new_pts.begin(), new_pts.end());
    } catch (const std::bad_alloc&) {
      threw = true;
    }
    fault::budget = -1;
    ASSERT_TRUE(valid(t)) << "allocation #" << k;
    if (threw) {
      // The triangulation of the points it holds: compare with a fresh one of those.
      std::vector<Point_3> held;
      for (auto v = t.unique_vertices_begin(); v != t.unique_vertices_end(); ++v) held.push_back(v.base()->point());
      ASSERT_GE(held.size(), old_pts.size());
      for (const Point_3& p : old_pts)
        ASSERT_NE(std::find(held.begin(), held.end(), p), held.end()) << "allocation #" << k << " lost an old point";
      const T fresh(held.begin(), held.end());
      ASSERT_TRUE(snapshot(t, ids) == snapshot(fresh, ids)) << "allocation #" << k;
      if (held.size() > old_pts.size()) ++partial;
    } else {
      ASSERT_TRUE(snapshot(t, ids) == expected) << "allocation #" << k;
    }
    if (!fault::fired) break;
  }
  EXPECT_GT(partial, 0) << "no failure fell after the first new point";
}

#ifdef CGAL_LINKED_WITH_TBB
// Range insertion on 2 threads (internal/Parallel_insertion.h), an allocation failing at one of
// 40 indices spread over a complete run's allocations, on whichever thread makes it (which one
// that is varies from run to run): the exception reaches the caller, and the triangulation is
// valid and the one of the points it holds.
TEST(ExceptionSafety, ParallelRangeInsertion) {
  using Parallel_tds = CGAL::Triangulation_data_structure_3<
      CGAL::Triangulation_vertex_base_3<Gt, p3dt::Periodic_3_triangulation_ds_vertex_base_3<>>,
      CGAL::Triangulation_cell_base_3<Gt, p3dt::Periodic_3_triangulation_ds_cell_base_3<>>, CGAL::Parallel_tag>;
  using PT = p3dt::Periodic_3_Delaunay_triangulation_3<Gt, Parallel_tds>;
  const std::vector<Point_3> pts = random_dyadic_points(scaled(12000, 10000), unit_cube, 44);
  const Point_ids<> ids(pts);
  const T reference(pts.begin(), pts.end());
  const Snapshot expected = snapshot(reference, ids);
  tbb::task_arena arena(2);
  const long plenty = 1L << 40;
  fault::budget = plenty;
  {
    PT t;
    arena.execute([&] { t.insert(pts.begin(), pts.end()); });
  }
  const long total = plenty - fault::budget;
  fault::budget = -1;
  long threw_partway = 0;
  for (long k = total / 80; k < total; k += total / 40) {
    PT t;
    fault::fired = false;
    fault::budget = k;
    bool threw = false;
    try {
      arena.execute([&] { t.insert(pts.begin(), pts.end()); });
    } catch (const std::bad_alloc&) {
      threw = true;
    }
    fault::budget = -1;
    ASSERT_TRUE(valid(t)) << "allocation #" << k;
    if (!threw) {
      EXPECT_TRUE(snapshot(t, ids) == expected) << "allocation #" << k;
      continue;
    }
    std::vector<Point_3> held;
    for (auto v = t.unique_vertices_begin(); v != t.unique_vertices_end(); ++v) held.push_back(v.base()->point());
    if (held.size() > 4096 && held.size() < pts.size()) ++threw_partway; // past the scaffold: in parallel
    const T fresh(held.begin(), held.end());
    EXPECT_TRUE(snapshot(t, ids) == snapshot(fresh, ids)) << "allocation #" << k;
  }
  std::cout << "  parallel range insertion: " << total << " allocations, " << threw_partway
            << " of 40 failures left a partial triangulation" << std::endl;
  EXPECT_GT(threw_partway, 0);
}
#endif

// A range of pts into the empty triangulation with each allocation failing in turn (every
// injection_stride()-th under P3DT_TEST_SCALE): a run
// that completes gives the reference triangulation, one that throws is valid and goes to
// `after_failure`. Returns the number of failing allocations.
template <class After_failure>
long sweep_range_into_empty(const std::vector<Point_3>& pts, After_failure after_failure) {
  const Point_ids<> ids(pts);
  T reference;
  reference.insert(pts.begin(), pts.end());
  const Snapshot expected = snapshot(reference, ids);
  long failed = 0;
  for (long k = 0;; k += injection_stride()) {
    T t;
    fault::fired = false;
    fault::budget = k;
    bool threw = false;
    try {
      t.insert(pts.begin(), pts.end());
    } catch (const std::bad_alloc&) {
      threw = true;
    }
    fault::budget = -1;
    EXPECT_TRUE(valid(t)) << "allocation #" << k;
    if (threw) {
      ++failed;
      after_failure(t, k);
    } else {
      EXPECT_TRUE(snapshot(t, ids) == expected) << "allocation #" << k;
    }
    if (!fault::fired || ::testing::Test::HasFailure()) break;
  }
  return failed;
}

// Range insertion into the empty triangulation, on the scaffold (internal/Scaffold_lattice.h):
// until the dummies are out, a failure clears the triangulation, which was empty (unchanged).
// Below scaffold_points_per_dummy points per dummy they go out at the end, so every failure
// empties it.
TEST(ExceptionSafety, RangeInsertionOnTheScaffold) {
  const std::vector<Point_3> pts = random_dyadic_points(p3dt::internal::scaffold_min_points + 36, unit_cube, 43);
  const long emptied = sweep_range_into_empty(
      pts, [](const T& t, long k) { EXPECT_EQ(t.number_of_vertices(), 0u) << "allocation #" << k; });
  std::cout << "  range insertion on the scaffold: " << emptied << " failing allocations, each left it empty" << std::endl;
  EXPECT_GT(emptied, 0);
}

// A 64-point cluster: the scaffold's removal fails after the last point and the range, short,
// starts over in the covering (Scaffold.ClusterEndsInTheCovering). A failure while the
// dummies are in leaves the triangulation empty; one after the start over, a valid
// triangulation of some of the points.
TEST(ExceptionSafety, RangeInsertionThatStartsOverInTheCovering) {
  const std::vector<Point_3> pts =
      dyadic_cluster(p3dt::internal::scaffold_min_points, Point_3(0.5, 0.5, 0.5), 1.0 / 32, 95u);
  {
    T reference;
    reference.insert(pts.begin(), pts.end());
    ASSERT_FALSE(reference.is_1_cover());
  }
  long emptied = 0;
  const long failed = sweep_range_into_empty(pts, [&](const T& t, long k) {
    emptied += t.number_of_vertices() == 0;
    for (const auto& v : t.unique_vertex_handles())
      EXPECT_TRUE(std::find(pts.begin(), pts.end(), v->point()) != pts.end()) << "allocation #" << k;
  });
  std::cout << "  range that starts over in the covering: " << failed << " failing allocations, " << emptied
            << " of them left it empty" << std::endl;
  EXPECT_GT(emptied, 0);
  EXPECT_GT(failed, emptied); // some failed in the covering, after the start over
}

// An Info whose copy throws on demand.
std::atomic<long> info_budget{-1};
struct Touchy_info {
  int value = -1;
  Touchy_info() = default;
  explicit Touchy_info(int v) : value(v) {}
  Touchy_info(const Touchy_info& o) : value(o.value) { tick(); }
  Touchy_info& operator=(const Touchy_info& o) {
    tick();
    value = o.value;
    return *this;
  }
  static void tick() {
    if (info_budget.load() >= 0 && info_budget.fetch_sub(1) == 0) {
      info_budget = -1;
      throw std::runtime_error("Touchy_info: copy refused");
    }
  }
};

using Vb_info = CGAL::Triangulation_vertex_base_with_info_3<
    Touchy_info, Gt, CGAL::Triangulation_vertex_base_3<Gt, p3dt::Periodic_3_triangulation_ds_vertex_base_3<>>>;
using Cb = CGAL::Triangulation_cell_base_3<Gt, p3dt::Periodic_3_triangulation_ds_cell_base_3<>>;
using Tds_info = CGAL::Triangulation_data_structure_3<Vb_info, Cb>;
using T_info = p3dt::Periodic_3_Delaunay_triangulation_3<Gt, Tds_info>;

TEST(ExceptionSafety, ThrowingInfoCopy) {
  const std::vector<Point_3> pts = random_dyadic_points(30, unit_cube, 51);
  std::vector<std::pair<Point_3, Touchy_info>> input;
  for (std::size_t i = 0; i < pts.size(); ++i) input.emplace_back(pts[i], Touchy_info(int(i)));
  const Point_ids<> ids(pts);
  long copies_refused_early = 0, assignments_refused = 0;
  for (long k = 0;; ++k) {
    T_info t;
    info_budget = k;
    bool threw = false;
    try {
      t.insert(input.begin(), input.end());
    } catch (const std::runtime_error&) {
      threw = true;
    }
    const bool fired = info_budget.load() < 0 && threw;
    info_budget = -1;
    ASSERT_TRUE(valid(t)) << "copy #" << k;
    if (!threw) {
      ASSERT_EQ(t.number_of_vertices(), pts.size());
      for (auto v = t.unique_vertices_begin(); v != t.unique_vertices_end(); ++v)
        ASSERT_EQ(pts[std::size_t(v.base()->info().value)], v.base()->point());
      break;
    }
    ASSERT_TRUE(fired);
    if (t.number_of_vertices() == 0) {
      ++copies_refused_early; // while the input was being copied: nothing inserted
      continue;
    }
    // The assignment to the last inserted vertex threw: it keeps a default Info; every
    // other vertex has its own.
    ++assignments_refused;
    int defaults = 0;
    for (auto v = t.unique_vertices_begin(); v != t.unique_vertices_end(); ++v) {
      const int value = v.base()->info().value;
      if (value < 0) ++defaults;
      else ASSERT_EQ(pts[std::size_t(value)], v.base()->point());
    }
    ASSERT_EQ(defaults, 1) << "copy #" << k;
  }
  EXPECT_GE(copies_refused_early, long(pts.size())); // the input copies, then any regrowth
  EXPECT_EQ(assignments_refused, long(pts.size()));
}

// ---- Removal and motion -------------------------------------------------------------------

// The original vertex of t at p (a linear search: no allocation).
template <class Tr>
typename Tr::Vertex_handle vertex_at(const Tr& t, const Point_3& p) {
  for (auto v = t.unique_vertices_begin(); v != t.unique_vertices_end(); ++v)
    if (v.base()->point() == p) return v.base();
  return typename Tr::Vertex_handle();
}

// The removal of the vertex at p from base must fail atomically — the same triangulation, in
// the same storage (sheets, guarantee) — or give the reference result.
Injection_report check_removal(const T& base, const std::vector<Point_3>& pts, const Point_3& p) {
  const Point_ids<> ids(pts);
  T reference(base);
  reference.remove(vertex_at(reference, p));
  EXPECT_TRUE(valid(reference));
  const Snapshot expected = snapshot(reference, ids);
  const bool one_sheet = base.is_1_cover(), guaranteed = base.is_1_cover_guaranteed();
  return inject_everywhere(
      base, ids, [&](T& t) { t.remove(vertex_at(t, p)); },
      [&](const T& t) { return snapshot(t, ids) == expected; },
      [&](const T& t, bool threw) {
        return !threw || (t.is_1_cover() == one_sheet && t.is_1_cover_guaranteed() == guaranteed);
      });
}

TEST(ExceptionSafety, RemovalInOneGuaranteedSheet) {
  const std::vector<Point_3> pts = random_dyadic_points(400, unit_cube, 21);
  const T base(pts.begin(), pts.end());
  ASSERT_TRUE(base.is_1_cover_guaranteed());
  const Injection_report r = check_removal(base, pts, pts[17]);
  EXPECT_GT(r.unchanged, 0);
  EXPECT_EQ(r.completed, 0); // nothing to absorb in 1 sheet
}

TEST(ExceptionSafety, RemovalInOneCheckedSheet) {
  const std::vector<Point_3> pts = random_dyadic_points(400, unit_cube, 21);
  T base(pts.begin(), pts.end());
  base.remove(vertex_at(base, pts[3])); // leaves the guarantee for good
  ASSERT_TRUE(base.is_1_cover());
  ASSERT_FALSE(base.is_1_cover_guaranteed());
  const Injection_report r = check_removal(base, pts, pts[17]);
  EXPECT_GT(r.unchanged, 0);
  EXPECT_EQ(r.completed, 0);
}

// The copies go one after the other under the journal: a failure at a later copy puts the
// earlier ones back.
TEST(ExceptionSafety, RemovalInTheCovering) {
  const std::vector<Point_3> pts = random_dyadic_points(6, unit_cube, 11);
  const T base(pts.begin(), pts.end());
  ASSERT_FALSE(base.is_1_cover());
  const Injection_report r = check_removal(base, pts, pts[2]);
  EXPECT_GT(r.unchanged, 27);
}

// A checked 1-sheet state (reached by the simplicial-complex test) and a vertex whose removal
// breaks the simplicial complex, so that the removal goes back to the covering.
struct Removal_case {
  std::vector<Point_3> base;
  Point_3 doomed;
};

std::optional<Removal_case> find_removal_back_to_covering() {
  for (std::uint32_t seed = 1; seed < 200; ++seed) {
    const std::vector<Point_3> pts = random_dyadic_points(20 + seed % 40, unit_cube, seed);
    const T t(pts.begin(), pts.end());
    if (!t.is_1_cover() || t.is_1_cover_guaranteed()) continue;
    for (const Point_3& p : pts) {
      T u(t);
      u.remove(vertex_at(u, p));
      if (!u.is_1_cover()) return Removal_case{pts, p};
    }
  }
  return std::nullopt;
}

// A failure before the lift changes nothing; one after it (in the covering) is undone and the
// covering goes back to 1 sheet: the storage is as before too.
TEST(ExceptionSafety, RemovalThatGoesBackToTheCovering) {
  const std::optional<Removal_case> rc = find_removal_back_to_covering();
  ASSERT_TRUE(rc.has_value()) << "no checked state with a removal that breaks the simplicial complex";
  const T base(rc->base.begin(), rc->base.end());
  ASSERT_TRUE(base.is_1_cover());
  const Injection_report r = check_removal(base, rc->base, rc->doomed);
  EXPECT_GT(r.unchanged, 27);
}

// Range removal: each removal is atomic, so a failure leaves a valid triangulation with the
// removals before it done — in the order of the vertices' addresses, which the range removal
// uses — and the rest not. Every injection_stride()-th allocation fails under P3DT_TEST_SCALE.
void check_range_removal(const T& base, const std::vector<Point_3>& pts, const std::vector<Point_3>& doomed,
                         bool expect_switch = false) {
  const Point_ids<> ids(pts);
  T reference(base);
  {
    std::vector<T::Vertex_handle> h;
    for (const Point_3& p : doomed) h.push_back(vertex_at(reference, p));
    reference.remove(h.begin(), h.end());
  }
  const Snapshot expected = snapshot(reference, ids);
  long points = 0, partial = 0, unchanged = 0, completed = 0;
  for (long k = 0;; k += injection_stride()) {
    T t(base);
    std::vector<T::Vertex_handle> h;
    for (const Point_3& p : doomed) h.push_back(vertex_at(t, p));
    std::vector<T::Vertex_handle> order(h);
    std::sort(order.begin(), order.end(),
              [](const T::Vertex_handle& a, const T::Vertex_handle& b) { return std::less<const void*>()(&*a, &*b); });
    std::vector<Point_3> in_order;
    for (const T::Vertex_handle& v : order) in_order.push_back(v->point());
    fault::fired = false;
    fault::budget = k;
    bool threw = false;
    try {
      t.remove(h.begin(), h.end());
    } catch (const std::bad_alloc&) {
      threw = true;
    }
    fault::budget = -1;
    const bool fired = fault::fired;
    ASSERT_TRUE(valid(t)) << "allocation #" << k;
    if (threw) {
      // Which of the doomed points are gone: a prefix of the address order.
      std::size_t gone = 0;
      while (gone < in_order.size() && vertex_at(t, in_order[gone]) == T::Vertex_handle()) ++gone;
      for (std::size_t i = gone; i < in_order.size(); ++i)
        ASSERT_NE(vertex_at(t, in_order[i]), T::Vertex_handle()) << "allocation #" << k << ": not a prefix";
      ASSERT_EQ(t.number_of_vertices(), base.number_of_vertices() - gone) << "allocation #" << k;
      std::vector<Point_3> held;
      for (auto v = t.unique_vertices_begin(); v != t.unique_vertices_end(); ++v) held.push_back(v.base()->point());
      const T fresh(held.begin(), held.end());
      ASSERT_TRUE(snapshot(t, ids) == snapshot(fresh, ids)) << "allocation #" << k;
      if (gone > 0) ++partial;
      else ++unchanged;
    } else {
      ASSERT_TRUE(snapshot(t, ids) == expected) << "allocation #" << k;
      if (fired) ++completed;
    }
    if (!fired) break;
    ++points;
  }
  std::cout << "[fault injection] " << ::testing::UnitTest::GetInstance()->current_test_info()->name()
            << ": " << points << " failing allocations, " << unchanged << " left it unchanged, " << partial
            << " left a prefix of the removals done, " << completed << " absorbed with the operation complete"
            << std::endl;
  if (doomed.size() > 1) {
    EXPECT_GT(partial, 0) << "no failure fell after the first removal";
  }
  EXPECT_GT(unchanged, 0);
  if (expect_switch) {
    EXPECT_TRUE(reference.is_1_cover());
    EXPECT_GT(completed, 0) << "no failure fell inside the switch to 1 sheet";
  }
}

TEST(ExceptionSafety, RangeRemovalInOneSheet) {
  const std::vector<Point_3> pts = random_dyadic_points(300, unit_cube, 61);
  const T base(pts.begin(), pts.end());
  ASSERT_TRUE(base.is_1_cover());
  check_range_removal(base, pts, {pts[1], pts[40], pts[77], pts[150], pts[299]});
}

// In the covering; the Theorem 2 test at the end may switch to 1 sheet (a failure there is
// absorbed).
TEST(ExceptionSafety, RangeRemovalInTheCovering) {
  const std::vector<Point_3> pts = random_dyadic_points(9, unit_cube, 62);
  const T base(pts.begin(), pts.end());
  ASSERT_FALSE(base.is_1_cover());
  check_range_removal(base, pts, {pts[0], pts[4], pts[7]});
}

// A covering whose projection stays a simplicial complex after the removals: the Theorem 2
// test at the end switches to 1 sheet. A failure inside the switch is absorbed (the points are
// removed, the covering stays). The switch after a single removal (when no long edge is left)
// absorbs a failure the same way, through the code of InsertionThatSwitchesToOneSheet.
TEST(ExceptionSafety, RangeRemovalThatSwitchesToOneSheet) {
  std::optional<std::pair<std::vector<Point_3>, Point_3>> found;
  for (std::uint32_t seed = 1; seed < 60 && !found; ++seed) {
    const std::vector<Point_3> pts = random_dyadic_points(40, unit_cube, 700 + seed);
    T t;
    for (const Point_3& p : pts) t.insert(p);
    if (t.is_1_cover()) continue;
    for (const Point_3& p : pts) {
      T u(t);
      const T::Vertex_handle h[1] = {vertex_at(u, p)};
      u.remove(h, h + 1);
      if (u.is_1_cover()) {
        found.emplace(pts, p);
        break;
      }
    }
  }
  ASSERT_TRUE(found.has_value()) << "no covering state whose range removal switches to 1 sheet";
  T base;
  for (const Point_3& p : found->first) base.insert(p);
  ASSERT_FALSE(base.is_1_cover());
  check_range_removal(base, found->first, {found->second}, true);
}

// move_point(v, q) must fail atomically — v still at its old point — or give the reference,
// v at q; either way v's handle and its info survive.
Injection_report check_motion(const T_info& base, const std::vector<Point_3>& pts, std::size_t moved,
                              const Point_3& q) {
  const Point_3 p = pts[moved];
  const Point_ids<> ids(concat(pts, {q}));
  T_info reference(base);
  reference.move_point(vertex_at(reference, p), q);
  EXPECT_TRUE(valid(reference));
  const Snapshot expected = snapshot(reference, ids);
  const bool one_sheet = base.is_1_cover(), guaranteed = base.is_1_cover_guaranteed();
  T_info::Vertex_handle v, returned;
  return inject_everywhere(
      base, ids,
      [&](T_info& t) {
        v = vertex_at(t, p);
        returned = T_info::Vertex_handle();
        returned = t.move_point(v, q);
      },
      [&](const T_info& t) { return snapshot(t, ids) == expected; },
      [&](const T_info& t, bool threw) {
        if (v->info().value != int(moved)) return false;
        if (threw)
          return v->point() == p && vertex_at(t, p) == v && t.is_1_cover() == one_sheet &&
                 t.is_1_cover_guaranteed() == guaranteed;
        return returned == v && v->point() == q && vertex_at(t, q) == v && vertex_at(t, p) == T_info::Vertex_handle();
      });
}

T_info with_info(const std::vector<Point_3>& pts) {
  std::vector<std::pair<Point_3, Touchy_info>> input;
  for (std::size_t i = 0; i < pts.size(); ++i) input.emplace_back(pts[i], Touchy_info(int(i)));
  return T_info(input.begin(), input.end());
}

TEST(ExceptionSafety, MotionInOneSheet) {
  const std::vector<Point_3> pts = random_dyadic_points(400, unit_cube, 71);
  const T_info base = with_info(pts);
  ASSERT_TRUE(base.is_1_cover_guaranteed());
  const Injection_report r = check_motion(base, pts, 5, random_dyadic_points(1, unit_cube, 72)[0]);
  EXPECT_GT(r.unchanged, 0);
  EXPECT_EQ(r.completed, 0);
}

TEST(ExceptionSafety, MotionInTheCovering) {
  const std::vector<Point_3> pts = random_dyadic_points(6, unit_cube, 73);
  const T_info base = with_info(pts);
  ASSERT_FALSE(base.is_1_cover());
  const Injection_report r = check_motion(base, pts, 2, random_dyadic_points(1, unit_cube, 74)[0]);
  EXPECT_GT(r.unchanged, 2 * 27); // the removed copies, then the inserted ones
}

// A checked 1-sheet state and a motion whose result is not a simplicial complex in 1 sheet.
TEST(ExceptionSafety, MotionThatGoesBackToTheCovering) {
  std::optional<std::pair<std::vector<Point_3>, std::pair<std::size_t, Point_3>>> found;
  for (std::uint32_t seed = 1; seed < 200 && !found; ++seed) {
    const std::vector<Point_3> pts = random_dyadic_points(20 + seed % 40, unit_cube, seed);
    const T t(pts.begin(), pts.end());
    if (!t.is_1_cover() || t.is_1_cover_guaranteed()) continue;
    for (std::uint32_t j = 0; j < 20 && !found; ++j) {
      const Point_3 q = random_dyadic_points(1, unit_cube, 7000 + 31 * seed + j)[0];
      const std::size_t i = j % pts.size();
      T u(t);
      u.move_point(vertex_at(u, pts[i]), q);
      if (!u.is_1_cover()) found.emplace(pts, std::make_pair(i, q));
    }
  }
  ASSERT_TRUE(found.has_value()) << "no checked state with a motion that breaks the simplicial complex";
  const T_info base = with_info(found->first);
  ASSERT_TRUE(base.is_1_cover());
  const Injection_report r = check_motion(base, found->first, found->second.first, found->second.second);
  EXPECT_GT(r.unchanged, 2 * 27);
}

// Onto another vertex: CGAL's meaning, v is removed and that vertex returned.
TEST(ExceptionSafety, MotionOntoAVertex) {
  const std::vector<Point_3> pts = random_dyadic_points(400, unit_cube, 75);
  const T base(pts.begin(), pts.end());
  const Point_ids<> ids(pts);
  T reference(base);
  reference.remove(vertex_at(reference, pts[8]));
  const Snapshot expected = snapshot(reference, ids);
  T::Vertex_handle returned;
  const Injection_report r = inject_everywhere(
      base, ids, [&](T& t) { returned = t.move_point(vertex_at(t, pts[8]), pts[9]); },
      [&](const T& t) { return snapshot(t, ids) == expected && returned == vertex_at(t, pts[9]); });
  EXPECT_GT(r.unchanged, 0);
}

// The one point of a triangulation moves without allocating: its lattice stays.
TEST(ExceptionSafety, MotionOfTheOnlyPoint) {
  const Point_3 p(0.25, 0.5, 0.75), q(0.875, 0.125, 0.0625);
  const std::vector<Point_3> pts{p};
  const T_info base = with_info(pts);
  T_info fresh;
  fresh.insert(q);
  const Point_ids<> ids(std::vector<Point_3>{p, q});
  const Snapshot expected = snapshot(fresh, ids);
  const Injection_report r = inject_everywhere(
      base, ids, [&](T_info& t) { t.move_point(vertex_at(t, p), q); },
      [&](const T_info& t) { return snapshot(t, ids) == expected && vertex_at(t, q)->info().value == 0; });
  EXPECT_EQ(r.points, 0);
}

// Removal and motion never copy or assign an Info: a type whose copies throw cannot make them
// fail.
TEST(ExceptionSafety, RemovalAndMotionCopyNoInfo) {
  const std::vector<Point_3> pts = random_dyadic_points(30, unit_cube, 51);
  for (const std::size_t n : {std::size_t(6), pts.size()}) { // the covering, then 1 sheet
    const std::vector<Point_3> some(pts.begin(), pts.begin() + std::ptrdiff_t(n));
    T_info t = with_info(some);
    const Point_3 q = random_dyadic_points(1, unit_cube, 52)[0];
    info_budget = 0;
    EXPECT_NO_THROW(t.remove(vertex_at(t, some[1])));
    const T_info::Vertex_handle v = vertex_at(t, some[2]);
    EXPECT_NO_THROW(EXPECT_EQ(t.move_point(v, q), v));
    info_budget = -1;
    ASSERT_TRUE(valid(t));
    EXPECT_EQ(v->info().value, 2);
    EXPECT_EQ(v->point(), q);
  }
}

// The bulk update: move_points() on every vertex. Once the points are checked, it fails
// atomically (every vertex at its old point) or gives the reference — whether it ends by
// flips, with held-back vertices advancing in rounds, or by the handle-keeping rebuild. (When
// some vertices would go one by one, each of those moves is atomic on its own: not tested
// here.)
struct Bulk_case {
  std::vector<Point_3> targets; // in the domain, dyadic
  T_info::Motion_statistics stats;
};

Bulk_case bulk_targets(const T_info& base, const std::vector<Point_3>& pts, double delta, std::uint32_t seed) {
  std::mt19937 rng(seed);
  auto r = [&]() { return delta * (double(rng() >> 12) / 1048576.0 * 2 - 1); };
  auto wrap = [](double x) { return x < 0 ? x + 1 : (x >= 1 ? x - 1 : x); };
  Bulk_case b;
  for (const Point_3& p : pts) b.targets.emplace_back(wrap(p.x() + r()), wrap(p.y() + r()), wrap(p.z() + r()));
  T_info reference(base);
  std::vector<std::pair<T_info::Vertex_handle, Point_3>> moves;
  for (std::size_t i = 0; i < pts.size(); ++i) moves.emplace_back(vertex_at(reference, pts[i]), b.targets[i]);
  reference.move_points(moves.begin(), moves.end());
  b.stats = reference.motion_statistics();
  return b;
}

Injection_report check_bulk(const T_info& base, const std::vector<Point_3>& pts, const Bulk_case& b,
                            long stride = 1) {
  const Point_ids<> ids(concat(pts, b.targets));
  T_info reference(base);
  std::vector<std::pair<T_info::Vertex_handle, Point_3>> moves;
  for (std::size_t i = 0; i < pts.size(); ++i) moves.emplace_back(vertex_at(reference, pts[i]), b.targets[i]);
  reference.move_points(moves.begin(), moves.end());
  EXPECT_TRUE(valid(reference));
  const Snapshot expected = snapshot(reference, ids);
  std::vector<T_info::Vertex_handle> handles;
  return inject_everywhere(
      base, ids,
      [&](T_info& t) {
        handles.clear();
        moves.clear();
        for (std::size_t i = 0; i < pts.size(); ++i) {
          handles.push_back(vertex_at(t, pts[i]));
          moves.emplace_back(handles.back(), b.targets[i]);
        }
        t.move_points(moves.begin(), moves.end());
      },
      [&](const T_info& t) { return snapshot(t, ids) == expected; },
      [&](const T_info&, bool threw) {
        for (std::size_t i = 0; i < handles.size(); ++i)
          if (handles[i]->info().value != int(i) || handles[i]->point() != (threw ? pts[i] : b.targets[i])) return false;
        return true;
      },
      stride);
}

TEST(ExceptionSafety, BulkUpdateByFlips) {
  const std::vector<Point_3> pts = random_dyadic_points(400, unit_cube, 81);
  const T_info base = with_info(pts);
  const Bulk_case b = bulk_targets(base, pts, 1.0 / 1024, 82);
  ASSERT_FALSE(b.stats.rebuilt || b.stats.undone);
  ASSERT_GT(b.stats.flips_23 + b.stats.flips_32, 0u);
  ASSERT_EQ(b.stats.one_by_one, 0u);
  const Injection_report r = check_bulk(base, pts, b);
  EXPECT_GT(r.unchanged, 0);
  EXPECT_EQ(r.completed, 0);
}

TEST(ExceptionSafety, BulkUpdateWithHeldBackVertices) {
  const std::vector<Point_3> pts = random_dyadic_points(400, unit_cube, 83);
  const T_info base = with_info(pts);
  std::optional<Bulk_case> found;
  for (std::uint32_t seed = 0; seed < 40 && !found; ++seed) {
    Bulk_case b = bulk_targets(base, pts, 1.0 / 128, 84 + seed);
    if (b.stats.held_back > 0 && b.stats.one_by_one == 0 && !b.stats.rebuilt && !b.stats.undone) found = b;
  }
  ASSERT_TRUE(found.has_value()) << "no update with held-back vertices that all arrive";
  const Injection_report r = check_bulk(base, pts, *found);
  EXPECT_GT(r.unchanged, 0);
  EXPECT_EQ(r.completed, 0);
}

TEST(ExceptionSafety, BulkUpdateByRebuild) {
  const std::vector<Point_3> pts = random_dyadic_points(300, unit_cube, 85);
  const T_info base = with_info(pts);
  const Bulk_case b = bulk_targets(base, pts, 1.0 / 4, 86);
  ASSERT_TRUE(b.stats.rebuilt);
  const Injection_report r = check_bulk(base, pts, b, injection_stride());
  EXPECT_GT(r.unchanged, 0);
  // The rebuild's own range insertion absorbs failures of its covering -> 1 sheet switch (a
  // later insertion switches): those runs complete, with the reference result.
  EXPECT_LT(r.completed, r.points);
}


// Sorting the cells in memory (internal/Cell_layout.h): every allocation comes before the first
// change, so each failure leaves the triangulation as it was, and a run without one gives the
// same triangulation with its cells in order.
TEST(ExceptionSafety, SpatiallySortCells) {
  const std::vector<Point_3> pts = random_dyadic_points(500, unit_cube, 61);
  const T base(pts.begin(), pts.end());
  const Point_ids<> ids(pts);
  const Snapshot expected = snapshot(base, ids);
  const Injection_report r = inject_everywhere(
      base, ids, [](T& t) { t.spatially_sort_cells(); },
      [&](const T& t) { return morton_descents(t) == 0 && snapshot(t, ids) == expected; });
  EXPECT_GT(r.points, 4); // the sort's buffers and the new container's blocks
  EXPECT_EQ(r.unchanged, r.points);
}

// A vertex's star gathered into a vector that must grow (internal/Tds_access.h): a failing
// allocation propagates and leaves no cell marked, so that the next walk finds every cell.
TEST(ExceptionSafety, AppendStarLeavesNoMark) {
  const std::vector<Point_3> pts = random_dyadic_points(500, unit_cube, 65);
  const T t(pts.begin(), pts.end());
  const T::Vertex_handle v = t.tds().vertices_begin();
  std::vector<T::Cell_handle> star;
  p3dt::internal::append_star(v, star);
  const std::size_t size = star.size();
  long failed = 0;
  for (long k = 0;; ++k) {
    std::vector<T::Cell_handle> out;
    fault::fired = false;
    fault::budget = k;
    try {
      p3dt::internal::append_star(v, out);
    } catch (const std::bad_alloc&) {
      ++failed;
    }
    fault::budget = -1;
    for (auto c = t.tds().cells_begin(); c != t.tds().cells_end(); ++c)
      ASSERT_TRUE(c->tds_data().is_clear()) << "allocation #" << k;
    if (!fault::fired) {
      EXPECT_EQ(out.size(), size);
      break;
    }
  }
  EXPECT_GT(failed, 2); // the vector grows several times for a star of a few dozen cells
}

// A cell info whose copy throws: the copies made so far are undone, the cells stay where
// they were, and their infos too.
using Cb_info = CGAL::Triangulation_cell_base_with_info_3<
    Touchy_info, Gt, CGAL::Triangulation_cell_base_3<Gt, p3dt::Periodic_3_triangulation_ds_cell_base_3<>>>;
using Vb_plain = CGAL::Triangulation_vertex_base_3<Gt, p3dt::Periodic_3_triangulation_ds_vertex_base_3<>>;
using T_cell_info = p3dt::Periodic_3_Delaunay_triangulation_3<Gt, CGAL::Triangulation_data_structure_3<Vb_plain, Cb_info>>;

TEST(ExceptionSafety, SpatiallySortCellsWithThrowingCellInfo) {
  const std::vector<Point_3> pts = random_dyadic_points(300, unit_cube, 63);
  T_cell_info t(pts.begin(), pts.end());
  int number = 0;
  std::map<const void*, int> info_of;
  for (auto c = t.tds().cells_begin(); c != t.tds().cells_end(); ++c) {
    c->info().value = number++;
    info_of[&*c] = c->info().value;
  }
  const Point_ids<> ids(pts);
  const Canonical_triangulation before = canonical_form(t, ids);
  for (long k : {0L, 1L, long(t.number_of_cells() / 2), long(t.number_of_cells()) - 1}) {
    info_budget = k;
    EXPECT_THROW(t.spatially_sort_cells(), std::runtime_error) << "copy #" << k;
    info_budget = -1;
    ASSERT_TRUE(valid(t));
    EXPECT_EQ(canonical_form(t, ids), before);
    std::map<const void*, int> now;
    for (auto c = t.tds().cells_begin(); c != t.tds().cells_end(); ++c) now[&*c] = c->info().value;
    EXPECT_EQ(now, info_of) << "copy #" << k << ": the cells moved or lost their info";
  }
  t.spatially_sort_cells(); // and without a failure, every info goes with its cell
  ASSERT_TRUE(valid(t));
  EXPECT_EQ(canonical_form(t, ids), before);
  std::vector<int> seen;
  for (auto c = t.tds().cells_begin(); c != t.tds().cells_end(); ++c) seen.push_back(c->info().value);
  std::sort(seen.begin(), seen.end());
  for (int j = 0; j < number; ++j) ASSERT_EQ(seen[std::size_t(j)], j);
}

} // namespace

} // namespace p3dt_test::exception_safety_tests
