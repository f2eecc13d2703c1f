// The examples' --threads option. With TBB (the p3dt::p3dt_parallel target, which
// examples/CMakeLists.txt links when CMake finds TBB) the triangulation's data structure is
// tagged CGAL::Parallel_tag: range insertion and the analysis loops (Voronoi volumes, DTFE
// densities and grid) run on up to N threads, N set for the whole program through
// tbb::global_control. Without TBB everything runs on one thread, and --threads above 1 is an
// error. The triangulation does not depend on N; the volumes and densities only by rounding
// (the sums follow the cells' order in memory, which depends on how the triangulation was
// built, not on the threads that compute them).
#ifndef P3DT_EXAMPLES_THREADS_H
#define P3DT_EXAMPLES_THREADS_H

#include <CGAL/tags.h>

#include <algorithm>
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#endif

namespace p3dt_examples {

#ifdef CGAL_LINKED_WITH_TBB
using Concurrency_tag = CGAL::Parallel_tag;
#else
using Concurrency_tag = CGAL::Sequential_tag;
#endif

/// Holds the thread limit of --threads N while it lives (0: every hardware thread).
class Thread_limit {
public:
  explicit Thread_limit(long long n) {
#ifdef CGAL_LINKED_WITH_TBB
    if (n > 0) control_ = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, std::size_t(n));
#else
    if (n > 1) throw std::runtime_error("--threads " + std::to_string(n) + ": this build has no TBB, it runs on 1 thread");
#endif
  }
  /// The threads the library may use now.
  int threads() const {
#ifdef CGAL_LINKED_WITH_TBB
    const auto limit = tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
    return int(std::min<std::size_t>(limit, std::size_t(tbb::this_task_arena::max_concurrency())));
#else
    return 1;
#endif
  }

private:
#ifdef CGAL_LINKED_WITH_TBB
  std::unique_ptr<tbb::global_control> control_;
#endif
};

} // namespace p3dt_examples

#endif // P3DT_EXAMPLES_THREADS_H
