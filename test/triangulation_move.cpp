// Moving points: move_point() and the bulk update move_points(). is_valid() after every
// operation; the final state against the oracle for the surviving points. Covers wrapping
// across the domain boundary, moves onto an existing point, random sequences of insertions,
// removals and moves that force 1 -> 27 sheets and back, lattices, and handle/info survival.

#include "support/p3dt_helpers.h"

#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>
#include <vector>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::triangulation_move_tests {

namespace {

// A dyadic point near p: p + delta·(random in [-1,1)^3), delta = c·2^-b, unwrapped (it may
// leave the domain; the library wraps it).
Point_3 jitter(const Point_3& p, double delta, std::mt19937& rng) {
  auto r = [&]() { return delta * (double(rng() >> 12) / 1048576.0 * 2 - 1); };
  return Point_3(p.x() + r(), p.y() + r(), p.z() + r());
}
// The representative in [a, a+c)^3 (exact for the dyadic values used here).
Point_3 wrapped(const Point_3& p, const Domain& d) {
  auto w = [&](double x) {
    while (x < d.a) x += d.c;
    while (x >= d.a + d.c) x -= d.c;
    return x;
  };
  return Point_3(w(p.x()), w(p.y()), w(p.z()));
}

// Current points of an info triangulation, by info (the point ids).
std::vector<Point_3> points_by_info(const Ti& t, std::size_t n) {
  std::vector<Point_3> pts(n);
  for (Ti::Vertex_handle v : t.unique_vertex_handles()) pts[std::size_t(v->info())] = v->point();
  return pts;
}

TEST(Move, MovePointKeepsHandleAndInfoAndWraps) {
  const std::vector<Point_3> pts = random_dyadic_points(200, unit_cube, 3);
  Ti t(unit_cube.iso());
  std::vector<Ti::Vertex_handle> h;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    h.push_back(t.insert(pts[i]));
    h.back()->info() = int(i);
  }
  std::mt19937 rng(4);
  std::vector<Point_3> now = pts;
  for (int step = 0; step < 300; ++step) {
    const std::size_t i = rng() % pts.size();
    // Large jumps every fifth step; otherwise small moves that often cross a face.
    const Point_3 target = step % 5 == 0 ? random_dyadic_points(1, unit_cube, 1000u + unsigned(step))[0]
                                         : jitter(now[i], 1.0 / 64, rng);
    const Ti::Vertex_handle v = t.move_point(h[i], target);
    ASSERT_EQ(v, h[i]);
    ASSERT_EQ(v->info(), int(i));
    now[i] = wrapped(target, unit_cube);
    ASSERT_EQ(v->point(), now[i]);
    ASSERT_TRUE(t.is_valid()) << "step " << step;
  }
  EXPECT_EQ(t.number_of_vertices(), pts.size());
  EXPECT_TRUE(same_as_oracle(canonical_form(t, Point_ids<>(points_by_info(t, pts.size()))), oracle_of(now, unit_cube)));
}

TEST(Move, OntoAnExistingPointRemovesTheMover) {
  const std::vector<Point_3> pts = random_dyadic_points(30, big_cube, 8);
  T t(big_cube.iso());
  t.insert(pts.begin(), pts.end());
  T::Vertex_handle a, b;
  for (T::Vertex_handle v : t.unique_vertex_handles()) {
    if (v->point() == pts[0]) a = v;
    if (v->point() == pts[1]) b = v;
  }
  EXPECT_EQ(t.move_point(a, pts[0]), a); // not moved
  // pts[1] shifted by a period is the same point of the torus.
  const Point_3 same(pts[1].x() + 100, pts[1].y() - 100, pts[1].z());
  EXPECT_EQ(t.move_point(a, same), b);
  ASSERT_TRUE(valid(t));
  const std::vector<Point_3> left(pts.begin() + 1, pts.end());
  EXPECT_TRUE(same_as_oracle(canonical_form(t, left), oracle_of(left, big_cube)));
  EXPECT_THROW(t.move_point(b, Point_3(std::nan(""), 0, 0)), std::invalid_argument);
  EXPECT_TRUE(valid(t));
}

// Random sequences of insertions, removals and moves from few points (the covering) to many
// (1 sheet) and back, with is_valid() after each operation and the oracle at checkpoints.
TEST(Move, RandomSequencesThroughBothPhases) {
  const std::uint32_t seeds = std::uint32_t(scaled(2, 1));  // random sequences, at least one
  for (std::uint32_t seed = 1; seed <= seeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    Ti t(big_cube.iso());
    std::vector<Ti::Vertex_handle> h; // by id; null once removed
    std::vector<Point_3> now;
    bool saw_covering = false, saw_one_sheet = false, saw_back_to_covering = false;
    const std::vector<Point_3> pool = random_dyadic_points(400, big_cube, 500 + seed);
    std::size_t next = 0;
    for (int op = 0; op < 520; ++op) {
      const std::size_t alive = t.number_of_vertices();
      // Phase: grow for 200 ops, shrink for 200, grow again.
      const bool grow = op < 200 || op >= 400;
      const unsigned dice = rng() % 10;
      if (alive == 0 || (grow && dice < 5) || (!grow && dice < 1)) {
        if (next == pool.size()) continue;
        const Ti::Vertex_handle v = t.insert(pool[next]);
        v->info() = int(h.size());
        h.push_back(v);
        now.push_back(pool[next++]);
      } else {
        std::size_t i;
        do i = rng() % h.size(); while (h[i] == Ti::Vertex_handle());
        if ((!grow && dice < 8) || (grow && dice < 6)) {
          t.remove(h[i]);
          h[i] = Ti::Vertex_handle();
        } else {
          const Point_3 target = jitter(now[i], 12.5, rng);
          ASSERT_EQ(t.move_point(h[i], target), h[i]);
          now[i] = wrapped(target, big_cube);
        }
      }
      ASSERT_TRUE(t.is_valid()) << "op " << op;
      if (t.number_of_vertices() == 0) continue;
      if (!t.is_1_cover()) saw_covering = true;
      if (t.is_1_cover()) saw_one_sheet = true;
      if (saw_one_sheet && !t.is_1_cover()) saw_back_to_covering = true;
      if (op % 100 == 99) {
        std::vector<Point_3> live;
        Point_ids<> ids;
        for (std::size_t i = 0; i < h.size(); ++i)
          if (h[i] != Ti::Vertex_handle()) {
            ids.add(now[i], int(live.size()));
            live.push_back(now[i]);
          }
        ASSERT_TRUE(same_as_oracle(canonical_form(t, ids), oracle_of(live, big_cube))) << "op " << op;
      }
    }
    EXPECT_TRUE(saw_covering);
    EXPECT_TRUE(saw_one_sheet);
    EXPECT_TRUE(saw_back_to_covering);
  }
}

// How a bulk update is expected to go (Motion_statistics), checked on the first step.
enum class Path { any, flips, rounds, rebuild };
struct Paths_seen {
  int flipped = 0, rounds = 0, rebuilt = 0, undone = 0, covering = 0;
};

// Bulk update of a whole time step, at several displacement scales, including points that
// cross the boundary; handles and info survive; the result is the oracle's.
// Counts in `seen` which way each update went (what ran, not what it was asked).
void bulk_steps(const Domain& d, const std::vector<Point_3>& pts, double displacement, std::uint32_t seed,
                Path path = Path::any, int steps = 3, Paths_seen* seen_out = nullptr) {
  Paths_seen dummy;
  Paths_seen& seen = seen_out ? *seen_out : dummy;
  const std::size_t n = pts.size();
  SCOPED_TRACE(d.name() + ", n = " + std::to_string(n) + ", displacement " + std::to_string(displacement));
  Ti t(d.iso());
  std::vector<std::pair<Point_3, int>> with_info;
  for (std::size_t i = 0; i < n; ++i) with_info.emplace_back(pts[i], int(i));
  t.insert(with_info.begin(), with_info.end());
  std::vector<Ti::Vertex_handle> h(n);
  for (Ti::Vertex_handle v : t.unique_vertex_handles()) h[std::size_t(v->info())] = v;
  std::mt19937 rng(seed + 1);
  std::vector<Point_3> now = pts;
  for (int step = 0; step < steps; ++step) {
    std::vector<std::pair<Ti::Vertex_handle, Point_3>> moves;
    for (std::size_t i = 0; i < n; ++i) {
      const Point_3 target = jitter(now[i], displacement, rng);
      moves.emplace_back(h[i], target);
      now[i] = wrapped(target, d);
    }
    const bool was_1_sheet = t.is_1_cover();
    const std::size_t one_by_one = t.move_points(moves.begin(), moves.end());
    const Ti::Motion_statistics& ms = t.motion_statistics();
    EXPECT_EQ(ms.moved, n);
    if (!was_1_sheet) ++seen.covering;
    else if (ms.rebuilt) ++seen.rebuilt;
    else if (ms.undone) ++seen.undone;
    else ++seen.flipped;
    if (was_1_sheet && ms.held_back > 0 && !ms.rebuilt && !ms.undone) ++seen.rounds;
    if (step == 0 && was_1_sheet && (path == Path::flips || path == Path::rounds)) {
      if (path == Path::rounds) {
        EXPECT_GT(ms.held_back, 0u);
      }
      EXPECT_FALSE(ms.rebuilt);
      EXPECT_GT(ms.flips_23 + ms.flips_32, 0u);
      EXPECT_LE(ms.flips_23 + ms.flips_32, 4 * ms.bad_facets + 4 * n);
      EXPECT_EQ(one_by_one, ms.one_by_one);
      EXPECT_LT(one_by_one * 50, n);
    }
    if (step == 0 && was_1_sheet && path == Path::rebuild) {
      EXPECT_TRUE(ms.rebuilt);
    }
    ASSERT_TRUE(valid(t)) << "step " << step;
    ASSERT_EQ(t.number_of_vertices(), n);
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(h[i]->info(), int(i));
      ASSERT_EQ(h[i]->point(), now[i]);
    }
    ASSERT_TRUE(same_as_oracle(canonical_form(t, Point_ids<>(points_by_info(t, n))), oracle_of(now, d))) << "step " << step;
  }
}
void bulk_step(const Domain& d, std::size_t n, double displacement, std::uint32_t seed, Path path = Path::any,
               Paths_seen* seen = nullptr) {
  bulk_steps(d, random_dyadic_points(n, d, seed), displacement, seed, path, 3, seen);
}

// Spacing of n uniform points in the unit cube: n^(-1/3). 2000 points: about 1/12.6.
TEST(Move, BulkTinyDisplacementsAreFlipped) { bulk_step(unit_cube, 2000, 1.0 / 65536, 70, Path::flips); }
TEST(Move, BulkSmallDisplacementsAreFlipped) { bulk_step(unit_cube, 2000, 1.0 / 512, 75, Path::flips); }
// About 5% of the spacing: cells turn over, their vertices get there in several rounds.
TEST(Move, BulkTurnedCellsAdvanceInRounds) { bulk_step(big_cube, 2000, 100.0 / 256, 76, Path::rounds); }
TEST(Move, BulkSmallDisplacements) { bulk_step(unit_cube, 400, 1.0 / 1024, 71); }
TEST(Move, BulkMediumDisplacements) { bulk_step(big_cube, 400, 100.0 / 64, 72); }
TEST(Move, BulkLargeDisplacements) { bulk_step(unit_cube, 300, 1.0 / 4, 73, Path::rebuild); }
TEST(Move, BulkInTheCovering) { bulk_step(big_cube, 8, 100.0 / 8, 74); }

// A bulk update by flips that gives a triangulation without long edges some (a sparse set,
// about 0.4 of the period c/√6 between neighbours): the update then counts them instead of
// taking the shortcut of an update that leaves none (is_valid() recounts every cell's mask).
// Among the seeds tried, some must go that way, or the test says so.
TEST(Move, BulkUpdateThatCreatesLongEdgesCountsThem) {
  int created = 0;
  for (std::uint32_t seed = 1; seed <= 40; ++seed)
    for (double displacement : {1.0 / 256, 1.0 / 128}) {
      SCOPED_TRACE("seed " + std::to_string(seed) + ", displacement " + std::to_string(displacement));
      const std::vector<Point_3> pts = random_dyadic_points(200, unit_cube, seed);
      T t(pts.begin(), pts.end());
      if (!t.is_1_cover() || t.number_of_too_long_edge_incidences() != 0) continue;
      std::mt19937 rng(seed);
      std::vector<std::pair<T::Vertex_handle, Point_3>> moves;
      std::vector<Point_3> now;
      for (T::Vertex_handle v : t.unique_vertex_handles()) {
        moves.emplace_back(v, jitter(v->point(), displacement, rng));
        now.push_back(wrapped(moves.back().second, unit_cube));
      }
      t.move_points(moves.begin(), moves.end());
      ASSERT_TRUE(valid(t));
      ASSERT_TRUE(same_as_oracle(canonical_form(t, now), oracle_of(now, unit_cube)));
      const T::Motion_statistics& ms = t.motion_statistics();
      if (t.is_1_cover() && !ms.rebuilt && !ms.undone && t.number_of_too_long_edge_incidences() != 0) ++created;
    }
  EXPECT_GT(created, 0) << "no update by flips created a long edge: the test does not test it";
}

// Updates where the pass sees no long edge and a 2→3 flip creates one: only the flips' own
// test of each new edge tells the update to count them (found by searching seeds with that
// test disabled, which makes is_valid() fail on each of these; the masks it recounts differ).
TEST(Move, BulkUpdateWhoseFlipsCreateALongEdge) {
  struct Case {
    std::size_t n;
    double displacement;
    std::uint32_t seed;
  };
  for (const Case& k : {Case{200, 1.0 / 128, 101}, Case{300, 1.0 / 512, 20}, Case{300, 1.0 / 128, 57}}) {
    SCOPED_TRACE("n " + std::to_string(k.n) + ", seed " + std::to_string(k.seed));
    const std::vector<Point_3> pts = random_dyadic_points(k.n, unit_cube, k.seed);
    T t(pts.begin(), pts.end());
    ASSERT_TRUE(t.is_1_cover());
    ASSERT_EQ(t.number_of_too_long_edge_incidences(), 0u);
    std::mt19937 rng(k.seed);
    std::vector<std::pair<T::Vertex_handle, Point_3>> moves;
    std::vector<Point_3> now;
    for (T::Vertex_handle v : t.unique_vertex_handles()) {
      moves.emplace_back(v, jitter(v->point(), k.displacement, rng));
      now.push_back(wrapped(moves.back().second, unit_cube));
    }
    t.move_points(moves.begin(), moves.end());
    const T::Motion_statistics& ms = t.motion_statistics();
    EXPECT_FALSE(ms.rebuilt || ms.undone);
    EXPECT_GT(ms.flips_23, 0u);
    EXPECT_NE(t.number_of_too_long_edge_incidences(), 0u);
    ASSERT_TRUE(valid(t));
    EXPECT_TRUE(same_as_oracle(canonical_form(t, now), oracle_of(now, unit_cube)));
  }
}

// A cubic lattice moved by tiny dyadic steps: every facet starts cospherical and many
// flips meet coplanar configurations (4-4 flips, which are not done): the perturbation
// decides, stuck flips fall back, and the result is still the oracle's.
TEST(Move, BulkPerturbedLattice) {
  bulk_steps(unit_cube, cubic_grid(8, unit_cube), 1.0 / 1048576, 77, Path::any, 2);
  std::vector<Point_3> jittered;
  std::mt19937 rng(78);
  for (const Point_3& p : cubic_grid(8, unit_cube)) jittered.push_back(wrapped(jitter(p, 1.0 / 4096, rng), unit_cube));
  bulk_steps(unit_cube, jittered, 1.0 / 2048, 79, Path::any, 2);
}

// Every point of a lattice goes to its lattice point moved by -1, 0 or +1 steps of a finer
// lattice per coordinate (a new choice at each step, so two points never meet): the moved
// points are as degenerate as points get (coplanar and cospherical sets everywhere, many flips
// refused as 4-4, ties decided by the perturbation), over several steps. (When written, the
// large steps went to the rebuild, some after thousands of flips that got stuck; the small
// steps on the BCC lattice changed no certificate at all.) Some steps get the flips stuck:
// vertices are then held back to free them (when written, every such update still ended in
// the rebuild: the stuck facets held back more than one vertex in 16); the test
// requires that this path is taken at least once, and checks the result as always.
TEST(Move, BulkMovesOnAFinerLattice) {
  int tried_to_free = 0;
  for (const double step_size : {1.0 / 32, 1.0 / 1024})
  for (const std::vector<Point_3>& lattice : {cubic_grid(8, unit_cube), bcc_lattice(4, unit_cube)}) {
    const std::size_t n = lattice.size();
    Ti t(unit_cube.iso());
    for (std::size_t i = 0; i < n; ++i) t.insert(lattice[i])->info() = int(i);
    std::vector<Ti::Vertex_handle> h(n);
    for (Ti::Vertex_handle v : t.unique_vertex_handles()) h[std::size_t(v->info())] = v;
    std::mt19937 rng(101);
    std::vector<Point_3> now = lattice;
    for (int step = 0; step < 4; ++step) {
      std::vector<std::pair<Ti::Vertex_handle, Point_3>> moves;
      for (std::size_t i = 0; i < n; ++i) {
        auto d = [&]() { return double(int(rng() % 3) - 1) * step_size; };
        const Point_3 target(lattice[i].x() + d(), lattice[i].y() + d(), lattice[i].z() + d());
        moves.emplace_back(h[i], target);
        now[i] = wrapped(target, unit_cube);
      }
      t.move_points(moves.begin(), moves.end());
      const Ti::Motion_statistics& ms = t.motion_statistics();
      if (ms.unstuck > 0) ++tried_to_free;
      ASSERT_TRUE(valid(t)) << "step " << step;
      ASSERT_EQ(t.number_of_vertices(), n);
      for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(h[i]->point(), now[i]);
      ASSERT_TRUE(same_as_oracle(canonical_form(t, Point_ids<>(points_by_info(t, n))), oracle_of(now, unit_cube)))
          << "step " << step;
    }
  }
  EXPECT_GT(tried_to_free, 0) << "no update got its flips stuck: the test does not test their freeing";
}

// Every vertex moves onto the point another one leaves, all at once: a lattice shifted by one
// spacing (the covering with 2^3 points, 1 sheet with 4^3), and two vertices that swap. No
// vertex may merge with one that is leaving: all of them survive, each at its new point.
void shift_all(const std::vector<Point_3>& pts, const std::vector<Point_3>& targets) {
  const std::size_t n = pts.size();
  Ti t(unit_cube.iso());
  for (std::size_t i = 0; i < n; ++i) t.insert(pts[i])->info() = int(i);
  std::vector<Ti::Vertex_handle> h(n);
  for (Ti::Vertex_handle v : t.unique_vertex_handles()) h[std::size_t(v->info())] = v;
  std::vector<std::pair<Ti::Vertex_handle, Point_3>> moves;
  for (std::size_t i = 0; i < n; ++i) moves.emplace_back(h[i], targets[i]);
  t.move_points(moves.begin(), moves.end());
  ASSERT_TRUE(valid(t));
  ASSERT_EQ(t.number_of_vertices(), n);
  std::vector<Point_3> now(n);
  for (std::size_t i = 0; i < n; ++i) {
    now[i] = wrapped(targets[i], unit_cube);
    ASSERT_EQ(h[i]->point(), now[i]) << i;
    ASSERT_EQ(h[i]->info(), int(i));
  }
  EXPECT_TRUE(same_as_oracle(canonical_form(t, Point_ids<>(points_by_info(t, n))), oracle_of(now, unit_cube)));
}
TEST(Move, BulkOntoPointsBeingLeft) {
  for (const int k : {2, 4}) {
    SCOPED_TRACE("lattice " + std::to_string(k) + "^3");
    const std::vector<Point_3> grid = cubic_grid(k, unit_cube);
    std::vector<Point_3> shifted;
    for (const Point_3& p : grid) shifted.emplace_back(p.x() + 1.0 / k, p.y() + 1.0 / k, p.z());
    shift_all(grid, shifted);
  }
  for (const std::size_t n : {std::size_t(5), std::size_t(200)}) { // the covering, 1 sheet
    SCOPED_TRACE("swap among " + std::to_string(n));
    const std::vector<Point_3> pts = random_dyadic_points(n, unit_cube, 110);
    std::vector<Point_3> targets = pts;
    std::swap(targets[0], targets[1]);
    shift_all(pts, targets);
  }
}

// Small sets with large motions: some updates end where 1 sheet is impossible (rebuild
// refused, flips undone, every vertex moved one by one), some go through the covering.
TEST(Move, BulkSmallSetsLargeMotions) {
  Paths_seen all;
  for (std::uint32_t seed = 0; seed < 6; ++seed) bulk_step(big_cube, 60 + 10 * seed, 100.0 / 4, 90 + seed, Path::any, &all);
  // These seeds reach each of the ways out at least once (counts when written: 13 rebuilt,
  // 2 undone, 3 in the covering).
  EXPECT_GT(all.rebuilt, 0);
  EXPECT_GT(all.undone, 0);
  EXPECT_GT(all.covering, 0);
}

// Most vertices fail their certificates (large motion): the handle-preserving rebuild. Two
// vertices sent to the same point merge: the one listed first survives, with its info. A
// vertex sent onto the point of one that stays (not listed, or listed at its own point) is
// removed, as in move_point: the one that stays keeps its handle.
TEST(Move, BulkRebuildMergesCoincidentPoints) {
  const std::size_t n = 300;
  const std::vector<Point_3> pts = random_dyadic_points(n, unit_cube, 81);
  Ti t(unit_cube.iso());
  for (std::size_t i = 0; i < n; ++i) t.insert(pts[i])->info() = int(i);
  std::vector<Ti::Vertex_handle> h(n);
  for (Ti::Vertex_handle v : t.unique_vertex_handles()) h[std::size_t(v->info())] = v;
  std::mt19937 rng(82);
  std::vector<std::pair<Ti::Vertex_handle, Point_3>> moves;
  std::vector<Point_3> now(n);
  for (std::size_t i = 0; i < n; ++i) {
    moves.emplace_back(h[i], jitter(pts[i], 1.0 / 8, rng));
    now[i] = wrapped(moves.back().second, unit_cube);
  }
  moves[7].second = moves[3].second; // 3 is listed first
  now[7] = now[3];
  moves[12].second = pts[11]; // onto 11, which stays: not listed
  now[12] = now[11] = pts[11];
  moves[13].second = pts[14]; // onto 14, listed at its own point
  now[13] = now[14] = pts[14];
  moves[14].second = pts[14];
  moves.erase(moves.begin() + 11);
  t.move_points(moves.begin(), moves.end());
  EXPECT_TRUE(t.motion_statistics().rebuilt);
  ASSERT_TRUE(valid(t));
  ASSERT_EQ(t.number_of_vertices(), n - 3);
  std::vector<Point_3> live;
  Point_ids<> ids;
  std::vector<char> alive(n, 0);
  for (Ti::Vertex_handle v : t.unique_vertex_handles()) {
    const std::size_t i = std::size_t(v->info());
    ASSERT_EQ(v->point(), now[i]);
    ASSERT_EQ(v, h[i]);
    alive[i] = 1;
    ids.add(now[i], int(live.size()));
    live.push_back(now[i]);
  }
  EXPECT_TRUE(alive[3] && !alive[7]);
  EXPECT_TRUE(alive[11] && !alive[12]);
  EXPECT_TRUE(alive[14] && !alive[13]);
  EXPECT_TRUE(same_as_oracle(canonical_form(t, ids), oracle_of(live, unit_cube)));
}

// The same rule one by one (a small set: the covering): of two vertices sent to one new point
// the one listed first stays, and a vertex sent onto the point of one not listed is removed.
TEST(Move, BulkOneByOneMergesIntoTheFirstListed) {
  const std::size_t n = 8;
  const std::vector<Point_3> pts = random_dyadic_points(n, big_cube, 83);
  Ti t(big_cube.iso());
  for (std::size_t i = 0; i < n; ++i) t.insert(pts[i])->info() = int(i);
  ASSERT_FALSE(t.is_1_cover());
  std::vector<Ti::Vertex_handle> h(n);
  for (Ti::Vertex_handle v : t.unique_vertex_handles()) h[std::size_t(v->info())] = v;
  const Point_3 x(37.5, 12.25, -19.875);
  const std::vector<std::pair<Ti::Vertex_handle, Point_3>> moves = {{h[3], x}, {h[5], x}, {h[6], pts[1]}};
  t.move_points(moves.begin(), moves.end());
  ASSERT_TRUE(valid(t));
  ASSERT_EQ(t.number_of_vertices(), n - 2);
  std::vector<char> alive(n, 0);
  for (Ti::Vertex_handle v : t.unique_vertex_handles()) alive[std::size_t(v->info())] = 1;
  EXPECT_TRUE(alive[3] && !alive[5]);
  EXPECT_TRUE(alive[1] && !alive[6]);
  EXPECT_EQ(h[3]->point(), x);
  EXPECT_EQ(h[1]->point(), pts[1]);
}

// A lattice moved rigidly by a dyadic translation is the same lattice shifted: every
// certificate is a tie decided by the perturbation. And a partial update (some vertices only).
TEST(Move, BulkTranslatedLatticeAndPartialUpdate) {
  const std::vector<Point_3> pts = cubic_grid(4, unit_cube);
  Ti t(unit_cube.iso());
  for (std::size_t i = 0; i < pts.size(); ++i) t.insert(pts[i])->info() = int(i);
  std::vector<Ti::Vertex_handle> h(pts.size());
  for (Ti::Vertex_handle v : t.unique_vertex_handles()) h[std::size_t(v->info())] = v;
  std::vector<Point_3> now(pts.size());
  std::vector<std::pair<Ti::Vertex_handle, Point_3>> moves;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Point_3 target(pts[i].x() + 1.0 / 32, pts[i].y() - 1.0 / 64, pts[i].z() + 0.125);
    moves.emplace_back(h[i], target);
    now[i] = wrapped(target, unit_cube);
  }
  t.move_points(moves.begin(), moves.end());
  ASSERT_TRUE(valid(t));
  EXPECT_TRUE(same_as_oracle(canonical_form(t, Point_ids<>(points_by_info(t, pts.size()))), oracle_of(now, unit_cube)));
  // Partial: every third vertex, by a small random step.
  std::mt19937 rng(12);
  moves.clear();
  for (std::size_t i = 0; i < pts.size(); i += 3) {
    const Point_3 target = jitter(now[i], 1.0 / 32, rng);
    moves.emplace_back(h[i], target);
    now[i] = wrapped(target, unit_cube);
  }
  t.move_points(moves.begin(), moves.end());
  ASSERT_TRUE(valid(t));
  EXPECT_TRUE(same_as_oracle(canonical_form(t, Point_ids<>(points_by_info(t, pts.size()))), oracle_of(now, unit_cube)));
  // A bad point anywhere in the range: nothing changes.
  const std::vector<Point_3> before = points_by_info(t, pts.size());
  moves.assign({{h[0], Point_3(0.5, 0.5, 0.5)}, {h[1], Point_3(0.25, INFINITY, 0)}});
  EXPECT_THROW(t.move_points(moves.begin(), moves.end()), std::invalid_argument);
  EXPECT_EQ(points_by_info(t, pts.size()), before);
  EXPECT_TRUE(valid(t));
}

// A few vertices jumping far (a particle re-inserted elsewhere): their cells turn over, which
// in a small triangulation is reason enough to give up the update in place; the few movers
// then go one by one instead of a rebuild of every point.
TEST(Move, BulkFewFarMoversGoOneByOne) {
  for (const std::size_t n : {std::size_t(300), std::size_t(2000)}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const std::vector<Point_3> pts = random_dyadic_points(n, unit_cube, 130);
    Ti t(unit_cube.iso());
    std::vector<std::pair<Point_3, int>> with_info;
    for (std::size_t i = 0; i < n; ++i) with_info.emplace_back(pts[i], int(i));
    t.insert(with_info.begin(), with_info.end());
    ASSERT_TRUE(t.is_1_cover());
    std::vector<Ti::Vertex_handle> h(n);
    for (Ti::Vertex_handle v : t.unique_vertex_handles()) h[std::size_t(v->info())] = v;
    const std::size_t k = n / 100;
    const std::vector<Point_3> far = random_dyadic_points(k, unit_cube, 131);
    std::vector<Point_3> now = pts;
    std::vector<std::pair<Ti::Vertex_handle, Point_3>> moves;
    for (std::size_t j = 0; j < k; ++j) {
      moves.emplace_back(h[7 * j], far[j]);
      now[7 * j] = far[j];
    }
    EXPECT_EQ(t.move_points(moves.begin(), moves.end()), k);
    const Ti::Motion_statistics& ms = t.motion_statistics();
    EXPECT_EQ(ms.moved, k);
    EXPECT_FALSE(ms.rebuilt);
    EXPECT_EQ(ms.one_by_one, k);
    ASSERT_TRUE(valid(t));
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(h[i]->info(), int(i));
      ASSERT_EQ(h[i]->point(), now[i]);
    }
    EXPECT_TRUE(same_as_oracle(canonical_form(t, Point_ids<>(points_by_info(t, n))), oracle_of(now, unit_cube)));
  }
}

// The range names vertices by handle: one of another triangulation is an error (nothing
// changes), and a vertex named twice goes to its last target and is counted once.
TEST(Move, BulkRejectsForeignHandlesAndTakesTheLastTarget) {
  const std::vector<Point_3> pts = random_dyadic_points(400, unit_cube, 120);
  Ti t(unit_cube.iso());
  for (std::size_t i = 0; i < pts.size(); ++i) t.insert(pts[i])->info() = int(i);
  ASSERT_TRUE(t.is_1_cover());
  std::vector<Ti::Vertex_handle> h(pts.size());
  for (Ti::Vertex_handle v : t.unique_vertex_handles()) h[std::size_t(v->info())] = v;
  Ti other(unit_cube.iso());
  const Ti::Vertex_handle stranger = other.insert(Point_3(0.3125, 0.3125, 0.3125));
  std::vector<std::pair<Ti::Vertex_handle, Point_3>> moves = {{h[0], Point_3(0.5, 0.5, 0.5)},
                                                                {stranger, Point_3(0.25, 0.25, 0)}};
  EXPECT_THROW(t.move_points(moves.begin(), moves.end()), std::invalid_argument);
  EXPECT_EQ(points_by_info(t, pts.size()), pts);
  EXPECT_TRUE(valid(t));
  std::mt19937 rng(121);
  std::vector<Point_3> now = pts;
  const Point_3 first = jitter(pts[7], 1.0 / 64, rng), last = jitter(pts[7], 1.0 / 64, rng);
  moves.assign({{h[7], first}, {h[9], jitter(pts[9], 1.0 / 64, rng)}, {h[7], last}});
  now[7] = wrapped(last, unit_cube);
  now[9] = wrapped(moves[1].second, unit_cube);
  t.move_points(moves.begin(), moves.end());
  EXPECT_EQ(t.motion_statistics().moved, 2u);
  ASSERT_TRUE(valid(t));
  EXPECT_EQ(points_by_info(t, pts.size()), now);
  EXPECT_TRUE(same_as_oracle(canonical_form(t, Point_ids<>(now)), oracle_of(now, unit_cube)));
}

} // namespace

} // namespace p3dt_test::triangulation_move_tests
