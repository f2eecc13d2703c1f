// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// Which triangulations run their range insertion and analysis loops on several threads: those
// whose data structure is tagged CGAL::Parallel_tag (with TBB), on as many threads as the
// current TBB task arena allows. A Sequential_tag data structure needs no TBB.
#ifndef P3DT_INTERNAL_CONCURRENCY_H
#define P3DT_INTERNAL_CONCURRENCY_H

#include <CGAL/tags.h>

#include <algorithm>
#include <type_traits>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>
#endif

namespace p3dt {
namespace internal {

/// Whether the data structure takes concurrent insertions (a Parallel_tag TDS, with TBB).
template <class Tds>
constexpr bool is_parallel_tds() {
#ifdef CGAL_LINKED_WITH_TBB
  return std::is_convertible<typename Tds::Concurrency_tag, CGAL::Parallel_tag>::value;
#else
  return false;
#endif
}

/// The threads a parallel algorithm on this data structure may use: those of the current TBB
/// task arena (a tbb::task_arena's size, which may exceed the cores), or fewer when a
/// tbb::global_control holds max_allowed_parallelism below the machine's default; 1 for a
/// sequential data structure.
template <class Tds>
int tds_threads() {
#ifdef CGAL_LINKED_WITH_TBB
  if constexpr (is_parallel_tds<Tds>()) {
    const int arena = std::max(1, tbb::this_task_arena::max_concurrency());
    const auto limit = int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
    return limit < tbb::info::default_concurrency() ? std::min(arena, limit) : arena; // a limit is at least 1
  }
#endif
  return 1;
}

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_CONCURRENCY_H
