// Which data structures run in parallel, and on how many threads (internal/Concurrency.h): a
// Sequential_tag data structure on 1; a Parallel_tag one on the threads of the current TBB task
// arena (oversubscribed if the arena says so), within a tbb::global_control limit below the
// machine's default.
#include "support/p3dt_helpers.h"

#include <p3dt/internal/Concurrency.h>

#include <gtest/gtest.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#endif

namespace p3dt_test::concurrency_tests {

namespace {
using Vb = CGAL::Triangulation_vertex_base_3<Gt, p3dt::Periodic_3_triangulation_ds_vertex_base_3<>>;
using Cb = CGAL::Triangulation_cell_base_3<Gt, p3dt::Periodic_3_triangulation_ds_cell_base_3<>>;
using Sequential_tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
} // namespace

TEST(Concurrency, SequentialDataStructureRunsOnOneThread) {
  static_assert(!p3dt::internal::is_parallel_tds<Sequential_tds>());
  EXPECT_EQ(p3dt::internal::tds_threads<Sequential_tds>(), 1);
}

#ifdef CGAL_LINKED_WITH_TBB
using Parallel_tds = CGAL::Triangulation_data_structure_3<Vb, Cb, CGAL::Parallel_tag>;

TEST(Concurrency, ParallelDataStructureFollowsTheArenaAndTheLimit) {
  static_assert(p3dt::internal::is_parallel_tds<Parallel_tds>());
  for (const int k : {1, 3, 8}) {
    tbb::task_arena arena(k);
    EXPECT_EQ(arena.execute([] { return p3dt::internal::tds_threads<Parallel_tds>(); }), k);
  }
  {
    // A limit below the machine's default holds every arena to it.
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    tbb::task_arena arena(8);
    EXPECT_EQ(arena.execute([] { return p3dt::internal::tds_threads<Parallel_tds>(); }), 1);
    EXPECT_EQ(p3dt::internal::tds_threads<Parallel_tds>(), 1);
  }
  // The sequential data structure ignores the arena.
  tbb::task_arena arena(4);
  EXPECT_EQ(arena.execute([] { return p3dt::internal::tds_threads<Sequential_tds>(); }), 1);
}
#endif

} // namespace p3dt_test::concurrency_tests
