// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// The per-cell loop of the analysis functions (Voronoi volumes and neighbours, DTFE densities,
// the DTFE grid): each cell gives terms, pairs (i, x) that the function folds into its result
// at index i (a sum, or a list). With a Parallel_tag data structure the cells' terms are
// computed on several threads (internal::tds_threads(): those of the current TBB arena, run as
// std::threads), a block of cells at a time, and folded on the calling thread in the order of
// the cells, the order of the sequential loop: the result is the same, bit for bit, on any
// number of threads.
#ifndef P3DT_INTERNAL_CELL_TERMS_H
#define P3DT_INTERNAL_CELL_TERMS_H

#include <p3dt/internal/Analysis_support.h>
#include <p3dt/internal/Concurrency.h>

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace p3dt {
namespace internal {

/// Cells per block of the parallel loop, and blocks in flight per thread (computed, not yet
/// folded).
constexpr std::size_t cell_terms_block = 2048;
constexpr std::size_t cell_terms_blocks_per_thread = 16;

/// The parallel loop of for_each_cell_term(), on `threads` threads (the calling one and
/// threads - 1 std::threads). A thread takes the next block of cells from the range (under the
/// lock: the range is walked in order) and computes its terms into one of a ring of slots; the
/// calling thread folds the slots in block order, and computes blocks while the next one to
/// fold is not ready. A thread waits when every slot is taken.
template <class Term, class Tr, class Cells, class Terms, class Fold>
class Parallel_cell_terms {
  using Cell_handle = typename Tr::Cell_handle;
  using Iterator = decltype(std::declval<const Cells&>().begin());
  struct Slot {
    std::vector<Cell_handle> cells;
    std::vector<std::pair<std::size_t, Term>> terms;
    bool ready = false;
  };

public:
  Parallel_cell_terms(const Cells& cells, const Terms& terms, Fold& fold, Progress_reporter& report, int threads)
      : next_(cells.begin()), end_(cells.end()), terms_(terms), fold_(fold), report_(report),
        slots_(cell_terms_blocks_per_thread * std::size_t(threads)), threads_(threads) {}

  /// False if the report asked to stop; rethrows the first exception of any thread.
  bool run() {
    std::vector<std::thread> helpers;
    try {
      for (int k = 1; k < threads_; ++k) helpers.emplace_back([this] { help(); });
    } catch (...) {
      stop_with(std::current_exception());
    }
    bool complete = false;
    try {
      complete = fold_all();
    } catch (...) {
      stop_with(std::current_exception());
    }
    for (std::thread& h : helpers) h.join();
    if (error_) std::rethrow_exception(error_);
    return complete;
  }

private:
  // Under the lock: claims the next block (its cells copied into its slot) if a slot is free;
  // -1 when no block can be claimed now, -2 when none is left (or the loop stops).
  long claim() {
    if (stop_ || next_ == end_) return -2;
    if (claimed_ >= folded_ + slots_.size()) return -1;
    Slot& s = slots_[claimed_ % slots_.size()];
    s.cells.clear();
    for (; next_ != end_ && s.cells.size() < cell_terms_block; ++next_) s.cells.push_back(*next_);
    return long(claimed_++);
  }

  // Outside the lock: the terms of block b, then the slot marked ready.
  void compute(std::size_t b, Terms& local) {
    Slot& s = slots_[b % slots_.size()];
    s.terms.clear();
    for (const Cell_handle& c : s.cells) local(c, [&s](std::size_t i, const Term& x) { s.terms.emplace_back(i, x); });
    std::lock_guard<std::mutex> lock(mutex_);
    s.ready = true;
    changed_.notify_all();
  }

  void help() {
    try {
      Terms local(terms_); // its own scratch buffers
      for (;;) {
        long b;
        {
          std::unique_lock<std::mutex> lock(mutex_);
          changed_.wait(lock, [&] { return (b = claim()) != -1; });
        }
        if (b == -2) return;
        compute(std::size_t(b), local);
      }
    } catch (...) {
      stop_with(std::current_exception());
    }
  }

  // The calling thread: folds the blocks in order, computing one whenever the next to fold is
  // not ready and a block can be claimed.
  bool fold_all() {
    Terms local(terms_);
    std::size_t cells_done = 0;
    for (;;) {
      long b = -1;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        for (;;) {
          if (stop_) return false;
          if (folded_ < claimed_ && slots_[folded_ % slots_.size()].ready) break;
          if (folded_ == claimed_ && next_ == end_) return true; // all folded
          if ((b = claim()) >= 0) break;
          changed_.wait(lock);
        }
      }
      if (b >= 0) {
        compute(std::size_t(b), local);
        continue;
      }
      Slot& s = slots_[folded_ % slots_.size()]; // ready: no other thread touches it now
      for (const auto& term : s.terms) fold_(term.first, term.second);
      cells_done += s.cells.size();
      {
        std::lock_guard<std::mutex> lock(mutex_);
        s.ready = false;
        ++folded_;
        changed_.notify_all();
      }
      if (!report_(cells_done)) {
        stop_with(nullptr);
        return false;
      }
    }
  }

  void stop_with(std::exception_ptr e) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (e && !error_) error_ = e;
    stop_ = true;
    changed_.notify_all();
  }

  Iterator next_, end_;
  const Terms& terms_;
  Fold& fold_;
  Progress_reporter& report_;
  std::vector<Slot> slots_;
  const int threads_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::size_t claimed_ = 0, folded_ = 0; // blocks
  bool stop_ = false;
  std::exception_ptr error_;
};

/// Calls terms(c, emit) for every cell c of `cells` (a range of t's cell handles, such as
/// t.unique_cell_handles()), where terms calls emit(i, x) for each of c's terms, and fold(i, x)
/// for each term in the order of the cells and of the calls. With a Parallel_tag data
/// structure, terms runs on several threads, each on its own copy of `terms` (its scratch
/// buffers are its own), and must only read t; fold and report run on the calling thread.
/// False if `report` (counting cells) asked to stop. An exception of any thread stops the
/// others and reaches the caller.
template <class Term, class Tr, class Cells, class Terms, class Fold>
bool for_each_cell_term(const Tr& t, const Cells& cells, const Terms& terms, Fold fold, Progress_reporter& report) {
#ifdef CGAL_LINKED_WITH_TBB
  using Tds = typename Tr::Triangulation_data_structure;
  if constexpr (is_parallel_tds<Tds>()) {
    const int threads = tds_threads<Tds>();
    if (threads > 1 && t.tds().number_of_cells() > 2 * cell_terms_block) {
      if (!Parallel_cell_terms<Term, Tr, Cells, Terms, Fold>(cells, terms, fold, report, threads).run()) return false;
      return report.finish();
    }
  }
#endif
  Terms local(terms);
  std::size_t done = 0;
  for (auto c : cells) {
    if (!report(done++)) return false;
    local(c, fold);
  }
  return report.finish();
}

/// The same over t.unique_cell_handles(), each cell of the torus once.
template <class Term, class Tr, class Terms, class Fold>
bool for_each_cell_term(const Tr& t, const Terms& terms, Fold fold, Progress_reporter& report) {
  return for_each_cell_term<Term>(t, t.unique_cell_handles(), terms, fold, report);
}

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_CELL_TERMS_H
