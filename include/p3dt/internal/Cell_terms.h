// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// The per-cell loop of the analysis functions (Voronoi volumes and neighbours, DTFE densities,
// the DTFE grid): each cell gives terms, pairs (i, x) that the function folds into its result
// at index i (a sum, or a list). With a Parallel_tag data structure the cells' terms
// are computed on several threads, a block of cells at a time, and folded on the calling
// thread in the order of the cells, the order of the sequential loop: the result is the same,
// bit for bit, on any number of threads.
#ifndef P3DT_INTERNAL_CELL_TERMS_H
#define P3DT_INTERNAL_CELL_TERMS_H

#include <p3dt/internal/Analysis_support.h>
#include <p3dt/internal/Concurrency.h>

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>
#endif

namespace p3dt {
namespace internal {

/// Cells per block of the parallel loop (a task), and blocks per thread in one wave.
constexpr std::size_t cell_terms_block = 2048;
constexpr std::size_t cell_terms_blocks_per_thread = 8;

#ifdef CGAL_LINKED_WITH_TBB
/// The parallel loop of for_each_cell_term(): waves of cells gathered on the calling thread;
/// while the threads compute the terms of one wave, the calling thread folds the terms of the
/// one before (and then helps).
template <class Term, class Tr, class Cells, class Terms, class Fold>
bool parallel_cell_terms(const Cells& range, const Terms& terms, Fold& fold, Progress_reporter& report, int threads) {
  using Cell_handle = typename Tr::Cell_handle;
  struct Wave {
    std::vector<Cell_handle> cells;
    std::vector<std::vector<std::pair<std::size_t, Term>>> terms; // one list per block
  };
  Wave waves[2];
  const std::size_t wave_cells = cell_terms_block * cell_terms_blocks_per_thread * std::size_t(threads);
  auto next = range.begin();
  std::size_t gathered = 0;
  auto gather = [&](Wave& w) {
    w.cells.clear();
    for (; next != range.end() && w.cells.size() < wave_cells; ++next) w.cells.push_back(*next);
    gathered += w.cells.size();
    w.terms.resize((w.cells.size() + cell_terms_block - 1) / cell_terms_block);
  };
  auto compute = [&terms](Wave& w) {
    tbb::parallel_for(std::size_t(0), w.terms.size(), [&](std::size_t b) {
      Terms local(terms); // its own scratch buffers
      std::vector<std::pair<std::size_t, Term>>& out = w.terms[b];
      out.clear();
      const std::size_t end = std::min(w.cells.size(), (b + 1) * cell_terms_block);
      for (std::size_t k = b * cell_terms_block; k < end; ++k)
        local(w.cells[k], [&out](std::size_t i, const Term& x) { out.emplace_back(i, x); });
    });
  };
  auto fold_wave = [&fold](const Wave& w) {
    for (const auto& block : w.terms)
      for (const auto& term : block) fold(term.first, term.second);
  };

  tbb::task_group group;
  // Waits for the wave in flight before any return or exception leaves this frame.
  struct Join {
    tbb::task_group& g;
    bool armed = true;
    ~Join() {
      if (!armed) return;
      try {
        g.wait();
      } catch (...) { // the exception already leaving this frame is the one reported
      }
    }
  } join{group};

  gather(waves[0]);
  compute(waves[0]);
  for (int cur = 0; !waves[cur].cells.empty(); cur ^= 1) {
    Wave& ahead = waves[cur ^ 1];
    gather(ahead);
    if (!ahead.cells.empty()) group.run([&compute, &ahead] { compute(ahead); });
    fold_wave(waves[cur]);
    join.armed = false;
    group.wait(); // rethrows an exception of the wave ahead
    join.armed = true;
    if (!report(gathered)) return false;
  }
  return true;
}
#endif

/// Calls terms(c, emit) for every cell c of `cells` (a range of t's cell handles, such as
/// t.unique_cell_handles()), where terms calls emit(i, x) for each of c's terms, and fold(i, x)
/// for each term in the order of the cells and of the calls. With a Parallel_tag data
/// structure, terms runs on several threads, each on its own copy of `terms` (a copy per block
/// of cells: its scratch buffers are its own), and must only read t; fold runs on the calling
/// thread. False if `report` (counting cells) asked to stop.
template <class Term, class Tr, class Cells, class Terms, class Fold>
bool for_each_cell_term(const Tr& t, const Cells& cells, const Terms& terms, Fold fold, Progress_reporter& report) {
#ifdef CGAL_LINKED_WITH_TBB
  using Tds = typename Tr::Triangulation_data_structure;
  if constexpr (is_parallel_tds<Tds>()) {
    const int threads = tds_threads<Tds>();
    if (threads > 1 && t.tds().number_of_cells() > 2 * cell_terms_block) {
      if (!parallel_cell_terms<Term, Tr>(cells, terms, fold, report, threads)) return false;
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
