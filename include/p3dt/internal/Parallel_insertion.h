// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// Range insertion on several threads, in the guaranteed 1-sheeted torus, where every insertion
// is a plain Bowyer–Watson step (nothing verified, no long edge counted). The partition scheme
// is HXT's (Marot, Pellerin & Remacle 2019): the domain is cut across its longest axis into one
// slab per worker; a worker owns the cells whose four vertices lie in its slab, and inserts
// the points of its slab in their space-filling-curve order as long as its walk, the conflict
// region and the cells around the region are its own. A point that needs another worker's
// cell waits for the next round, in which the slabs are shifted by a fraction of their width;
// what is left after the last round goes in sequentially.
//
// No locks: a cell is changed (erased, or a neighbour pointer rewritten) only by the worker
// that owns its four vertices, and a worker reads only cells it owns and their neighbours,
// testing ownership from the vertex pointers and points (written once, before a cell or vertex
// is linked in) before anything else. A neighbour of an owned cell cannot be erased or
// relinked by another worker meanwhile: that would rewrite the owned cell's neighbour pointer.
// The perturbed Delaunay triangulation of the points is unique, so the cells are the same
// for every number of workers, whatever the rounds and the timing.
//
// The data structure must take concurrent creations and erasures: CGAL's
// Triangulation_data_structure_3 with Parallel_tag (TBB's Concurrent_compact_container).
#ifndef P3DT_INTERNAL_PARALLEL_INSERTION_H
#define P3DT_INTERNAL_PARALLEL_INSERTION_H

#include <p3dt/internal/Concurrency.h>
#include <p3dt/internal/Star_builder.h>

#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace p3dt {
namespace internal {

/// A point within this many mean spacings of its slab's boundary waits for a later round
/// without being tried (its conflict region would most likely reach the next slab).
constexpr double parallel_margin_spacings = 2;
/// Rounds of slabs; the k-th is shifted by parallel_slab_shift[k] slab widths.
constexpr std::array<double, 4> parallel_slab_shift = {0.0, 0.5, 0.25, 0.75};
/// At least this many points per worker for a round to be worth its threads.
constexpr std::size_t parallel_min_points_per_worker = 1024;

/// The mean spacing of the vertices of a 1-sheeted triangulation: ∛(volume / vertices).
template <class Core>
double mean_spacing(const Core& core) {
  std::array<double, 3> lo, c;
  core.domain_in_double(lo, c);
  return std::cbrt(c[0] * c[1] * c[2] / double(std::max<std::size_t>(1, core.number_of_vertices())));
}

/// The most workers whose slabs (across the longest axis) are each at least four margins wide
/// on the triangulation as it is; below 2, no parallel round.
template <class Core>
std::size_t parallel_workers_for(const Core& core) {
  std::array<double, 3> lo, c;
  core.domain_in_double(lo, c);
  return std::size_t(*std::max_element(c.begin(), c.end()) / (4 * parallel_margin_spacings * mean_spacing(core)));
}

template <class Core>
class Parallel_insertion {
public:
  using Vertex_handle = typename Core::Vertex_handle;
  using Cell_handle = typename Core::Cell_handle;
  using Point = typename Core::Point;
  using Locate_type = typename Core::Locate_type;

  Parallel_insertion(Core& core, int workers) : core_(core), workers_(std::size_t(std::max(1, workers))) {}

  /// Inserts points[i] for the indices i in `pending`, in rounds of slabs; on return `pending`
  /// holds those still out (ascending): deferred after the last round, or left when `progress`
  /// (called on this thread with the fraction done of `total`, every `every` points, counting
  /// from `done_before`) asked to stop or a worker threw. `on_vertex(worker, i, v, created)`
  /// is called on the worker's thread for each point in (v: its new vertex, or the vertex
  /// already at the point). Returns false if stopped by progress. If a worker throws, the
  /// others stop, the exception is rethrown here, and the triangulation holds the points in by
  /// then (each insertion is atomic).
  template <class Points, class On_vertex, class Progress>
  bool run(const Points& points, std::vector<std::size_t>& pending, On_vertex& on_vertex, Progress& progress,
           std::size_t done_before, std::size_t total, std::size_t every);

  std::size_t workers() const { return workers_.size(); }
  /// Whether a round is worth its threads on the current triangulation, for `points` points.
  bool worthwhile(std::size_t points) const {
    const std::size_t w = std::min(workers_.size(), parallel_workers_for(core_));
    return w >= 2 && points >= parallel_min_points_per_worker * w;
  }

private:
  // The cells of a worker: those whose four vertices have their coordinate `axis` in [lo, hi),
  // or, for the slab that wraps around the domain, in [lo, ∞) ∪ (−∞, hi).
  struct Slab {
    int axis;
    double lo, hi;
    double margin; // points this close to a boundary are not tried
    bool well_inside(const Point& p, double period) const {
      const double x = CGAL::to_double(p[axis]);
      auto gap = [period](double a, double b) { // from a up to b, around the torus
        const double d = b - a;
        return d < 0 ? d + period : d;
      };
      return contains(p) && gap(lo, x) >= margin && gap(x, hi) >= margin;
    }
    bool contains(const Point& p) const {
      const double x = CGAL::to_double(p[axis]);
      return lo < hi ? (x >= lo && x < hi) : (x >= lo || x < hi);
    }
    bool operator()(const Cell_handle& c) const {
      return contains(c->vertex(0)->point()) && contains(c->vertex(1)->point()) &&
             contains(c->vertex(2)->point()) && contains(c->vertex(3)->point());
    }
  };
  struct Worker {
    Slab slab;
    Star_builder<Core> builder;
    std::vector<std::size_t> todo, deferred;
    Cell_handle hint;
    std::exception_ptr error;
  };

  void make_slabs(double shift);
  template <class Points>
  void deal(const Points& points, const std::vector<std::size_t>& pending);
  template <class Points, class On_vertex>
  void insert_all(std::size_t w, const Points& points, On_vertex& on_vertex);
  template <class On_vertex>
  bool insert_one(std::size_t w, const Point& q, std::size_t i, On_vertex& on_vertex);
  Cell_handle owned_start(Worker& worker, const Point& q, int& from) const;

  Core& core_;
  std::vector<Worker> workers_;
  std::size_t active_ = 0; // the workers of the current round: the first active_
  double period_ = 1;      // the domain's edge across the slabs
  std::atomic<std::size_t> done_{0};
  std::atomic<bool> stop_{false};
};

template <class Core>
template <class Points, class On_vertex, class Progress>
bool Parallel_insertion<Core>::run(const Points& points, std::vector<std::size_t>& pending, On_vertex& on_vertex,
                                   Progress& progress, std::size_t done_before, std::size_t total,
                                   std::size_t every) {
  bool cancelled = false;
  for (const double shift : parallel_slab_shift) {
    if (!worthwhile(pending.size()) || stop_) break;
    active_ = std::min(workers_.size(), parallel_workers_for(core_));
    make_slabs(shift);
    deal(points, pending);
    done_ = 0;
    std::vector<std::thread> threads;
    std::size_t started = 1;
    try {
      threads.reserve(active_ - 1);
      for (; started < active_; ++started)
        threads.emplace_back([&, w = started] { insert_all(w, points, on_vertex); });
    } catch (...) { // no more threads: those started finish; the others' points wait
      for (std::size_t w = started; w < active_; ++w) {
        Worker& idle = workers_[w];
        idle.deferred.insert(idle.deferred.end(), idle.todo.begin(), idle.todo.end()); // reserved: no allocation
        idle.todo.clear();
      }
    }
    // Worker 0 runs here, reporting progress between its points.
    Worker& w0 = workers_[0];
    std::size_t next_report = 0;
    for (const std::size_t i : w0.todo) {
      const std::size_t d = done_before + done_.load(std::memory_order_relaxed);
      if (d >= next_report && !stop_) {
        next_report = d + every;
        try {
          if (!progress(double(d) / double(total))) cancelled = stop_ = true;
        } catch (...) { // rethrown after the join, as a worker's exception
          w0.error = std::current_exception();
          stop_ = true;
        }
      }
      if (stop_ || !insert_one(0, points[i], i, on_vertex)) w0.deferred.push_back(i);
    }
    for (std::thread& t : threads) t.join();
    done_before += done_;
    pending.clear();
    for (std::size_t w = 0; w < active_; ++w)
      pending.insert(pending.end(), workers_[w].deferred.begin(), workers_[w].deferred.end());
    std::sort(pending.begin(), pending.end());
    for (std::size_t w = 0; w < active_; ++w)
      if (workers_[w].error) std::rethrow_exception(workers_[w].error);
  }
  return !cancelled;
}

// Slab boundaries: each boundary computed once, so neighbouring slabs share it exactly and
// every point lies in one slab.
template <class Core>
void Parallel_insertion<Core>::make_slabs(double shift) {
  std::array<double, 3> lo, c;
  core_.domain_in_double(lo, c);
  const int axis = int(std::max_element(c.begin(), c.end()) - c.begin());
  const std::size_t n = active_;
  std::vector<double> bound(n + 1);
  for (std::size_t k = 0; k <= n; ++k) {
    double u = (double(k % n) + shift) / double(n); // in [0, 1 + 1/n)
    if (u >= 1) u -= 1;
    bound[k] = lo[std::size_t(axis)] + u * c[std::size_t(axis)];
  }
  period_ = c[std::size_t(axis)];
  const double spacing = mean_spacing(core_);
  for (std::size_t w = 0; w < n; ++w) {
    workers_[w].slab = Slab{axis, bound[w], bound[w + 1], parallel_margin_spacings * spacing};
    workers_[w].hint = Cell_handle();
  }
}

template <class Core>
template <class Points>
void Parallel_insertion<Core>::deal(const Points& points, const std::vector<std::size_t>& pending) {
  for (Worker& w : workers_) {
    w.todo.clear();
    w.deferred.clear();
  }
  for (const std::size_t i : pending) {
    std::size_t w = 0;
    while (w + 1 < active_ && !workers_[w].slab.contains(points[i])) ++w;
    if (workers_[w].slab.well_inside(points[i], period_)) workers_[w].todo.push_back(i);
    else workers_[w].deferred.push_back(i);
  }
  // Room for every point to wait: the rounds then allocate nothing on the workers' threads.
  for (Worker& w : workers_) w.deferred.reserve(w.deferred.size() + w.todo.size());
}

template <class Core>
template <class Points, class On_vertex>
void Parallel_insertion<Core>::insert_all(std::size_t w, const Points& points, On_vertex& on_vertex) {
  Worker& worker = workers_[w];
  for (const std::size_t i : worker.todo)
    if (stop_.load(std::memory_order_relaxed) || !insert_one(w, points[i], i, on_vertex))
      worker.deferred.push_back(i);
}

// One point by worker w; false if it must wait (another worker's cell on its way, or an
// exception, which stops every worker).
template <class Core>
template <class On_vertex>
bool Parallel_insertion<Core>::insert_one(std::size_t w, const Point& q, std::size_t i, On_vertex& on_vertex) {
  Worker& worker = workers_[w];
  try {
    int from = 0;
    Cell_handle start = worker.hint;
    Cell_handle c;
    Offset kq;
    Locate_type lt;
    int li, lj;
    for (int attempt = 0; attempt < 2 && c == Cell_handle(); ++attempt) {
      if (attempt == 1) start = owned_start(worker, q, from);
      if (start == Cell_handle()) continue;
      kq = core_.lift_near(q, 0, start, from);
      c = core_.walk(q, kq, start, lt, li, lj, worker.slab);
    }
    if (c == Cell_handle()) return false;
    if (lt == Core::VERTEX) {
      on_vertex(w, i, c->vertex(li), false);
      done_.fetch_add(1, std::memory_order_relaxed);
      return true;
    }
    if (!worker.builder.find_conflicts(core_, c, q, kq, false, worker.slab)) return false;
    const Vertex_handle v = worker.builder.fill_hole(core_, q, 0, Vertex_handle(), false);
    worker.hint = v->cell();
    on_vertex(w, i, v, true);
    done_.fetch_add(1, std::memory_order_relaxed);
    return true;
  } catch (...) {
    if (!worker.error) worker.error = std::current_exception();
    stop_ = true;
    return false;
  }
}

// A start near q from the vertex grid (filled before the round, read only), if that vertex
// and its cell are the worker's; else a null handle.
template <class Core>
typename Parallel_insertion<Core>::Cell_handle
Parallel_insertion<Core>::owned_start(Worker& worker, const Point& q, int& from) const {
  const Vertex_handle near = core_.grid().near(q);
  if (near == Vertex_handle() || !worker.slab.contains(near->point())) return Cell_handle();
  const Cell_handle c = near->cell(); // written only by this worker (near is in its slab)
  if (!worker.slab(c)) return Cell_handle();
  from = c->index(near);
  return c;
}

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_PARALLEL_INSERTION_H
