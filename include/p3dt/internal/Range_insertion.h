// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// Range insertion (insert(first, last)) as an object: the validated points in insertion order,
// their infos, the scaffold of dummy points a large range starts on, and the progress reports.
// Its steps: read() validates and copies the range before the first change; sort() orders it
// along a space-filling curve; run() inserts, taking the scaffold out when the range's points
// can stand without it. A nested class of the triangulation (its private insertion steps are
// the scaffold's), defined here.
#ifndef P3DT_INTERNAL_RANGE_INSERTION_H
#define P3DT_INTERNAL_RANGE_INSERTION_H

#include <p3dt/internal/Draining_sequence.h>
#include <p3dt/internal/Parallel_insertion.h>
#include <p3dt/internal/Scaffold_lattice.h>

#include <CGAL/Spatial_sort_traits_adapter_3.h>
#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>

#include <algorithm>
#include <iterator>
#include <numeric>
#include <type_traits>
#include <utility>
#include <vector>

namespace p3dt {
namespace internal {
template <class T, class Point>
struct Is_point_info_pair : std::false_type {};
template <class Point, class Info>
struct Is_point_info_pair<std::pair<Point, Info>, Point> : std::true_type {};
// The info of a (point, info) range goes to the vertex's info(); a Vertex_slot goes to a table
// of vertex handles instead (so the bulk update's rebuild learns which point made which vertex).
template <class Vertex_handle>
struct Vertex_slot {
  std::vector<Vertex_handle>* table;
  std::size_t index;
};
template <class Vertex_handle, class Info>
void assign_info(Vertex_handle v, const Info& x) {
  v->info() = x;
}
template <class Vertex_handle>
void assign_info(Vertex_handle v, const Vertex_slot<Vertex_handle>& x) {
  (*x.table)[x.index] = v;
}
template <class Info>
struct Is_vertex_slot : std::false_type {};
template <class Vertex_handle>
struct Is_vertex_slot<Vertex_slot<Vertex_handle>> : std::true_type {};
} // namespace internal

/// `Info` is the info type of a range of (point, info) pairs; void for a range of points.
template <class Gt, class Tds_>
template <class Info, class Progress>
class Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Range_insertion {
  static constexpr bool with_info = !std::is_void<Info>::value;
  using Info_value = std::conditional_t<with_info, Info, char>;

public:
  Range_insertion(Periodic_3_Delaunay_triangulation_3& t, Progress& progress) : t_(t), progress_(progress) {}

  /// Copies and validates the whole range (std::invalid_argument names a bad point).
  template <class InputIterator>
  void read(InputIterator first, InputIterator last);
  /// Orders the points along CGAL's spatial sort (a biased randomised insertion order).
  void sort();
  /// Inserts them; returns whether every point went in (false: the progress callback stopped).
  bool run();

private:
  void start_scaffold();
  bool build_scaffold(std::vector<Vertex_handle>& dummies);
  bool remove_scaffold(std::vector<Vertex_handle>& dummies, bool last);
  bool report(std::size_t n);
  void insert_one(std::size_t n);
  bool end_of_scaffold(std::size_t n);
  void drop_scaffold();
  bool may_go_parallel(std::size_t n) const;
  bool run_in_parallel(std::size_t first);
  bool run_sequentially(const std::vector<std::size_t>& pending, std::size_t done,
                        std::vector<std::pair<Vertex_handle, std::size_t>>& hits);
  void resolve_duplicates(std::size_t first, std::vector<std::pair<Vertex_handle, std::size_t>>& hits);

  Periodic_3_Delaunay_triangulation_3& t_;
  Progress& progress_;
  std::vector<Point> points_;
  std::vector<Info_value> infos_;
  internal::Draining_sequence<Point> sorted_; // in insertion order, freed block by block once in
  internal::Draining_sequence<Info_value> sorted_infos_;
  std::size_t count_ = 0, every_ = 1, reported_ = 0;
  std::vector<Vertex_handle> dummies_;
  bool on_scaffold_ = false, may_lift_ = false;
  std::size_t scaffold_until_ = 0;
  Cell_handle hint_;
  int threads_ = internal::tds_threads<typename Core::Tds>();
};

template <class Gt, class Tds_>
template <class Info, class Progress>
template <class InputIterator>
void Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Range_insertion<Info, Progress>::read(InputIterator first,
                                                                                        InputIterator last) {
  if constexpr (std::is_base_of<std::forward_iterator_tag,
                                typename std::iterator_traits<InputIterator>::iterator_category>::value) {
    const std::size_t n = std::size_t(std::distance(first, last));
    points_.reserve(n);
    if constexpr (with_info) infos_.reserve(n);
  }
  for (std::size_t i = 0; first != last; ++first, ++i) {
    if constexpr (with_info) {
      points_.push_back(t_.validated_point(first->first, i));
      infos_.push_back(first->second);
    } else {
      points_.push_back(t_.validated_point(*first, i));
    }
  }
}

template <class Gt, class Tds_>
template <class Info, class Progress>
void Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Range_insertion<Info, Progress>::sort() {
  using K = typename Gt::Kernel;
  count_ = points_.size();
  if constexpr (with_info) {
    std::vector<std::size_t> order(count_);
    std::iota(order.begin(), order.end(), std::size_t(0));
    using Pmap = typename CGAL::Pointer_property_map<Point>::const_type;
    CGAL::spatial_sort(order.begin(), order.end(),
                       CGAL::Spatial_sort_traits_adapter_3<K, Pmap>(
                           CGAL::make_property_map(static_cast<const std::vector<Point>&>(points_))));
    sorted_.assign(points_, count_, [&order](std::size_t i) { return order[i]; });
    sorted_infos_.assign(infos_, count_, [&order](std::size_t i) { return order[i]; });
  } else {
    CGAL::spatial_sort(points_.begin(), points_.end(), static_cast<const K&>(t_.gt_));
    sorted_.assign(points_, count_, [](std::size_t i) { return i; });
  }
  every_ = std::max<std::size_t>(1, (count_ + 1023) / 1024); // about a thousand reports
}

// Into the empty triangulation, a large range starts on the scaffold, in 1 sheet, instead of in
// the covering (internal/Scaffold_lattice.h). Until the dummies are out, a failure clears the
// triangulation: it is then as it was, empty. When the points in by then do not make a
// simplicial complex without the dummies, they all stay and are tried again later (each time
// the points in have grown by an eighth); if they cannot go even after the last point, the
// triangulation of a large range lifts into the covering and they are removed there, or, for a
// range of fewer than 64 points per dummy or when the lift would be large, the range starts
// over the paper's way, in the covering.
template <class Gt, class Tds_>
template <class Info, class Progress>
bool Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Range_insertion<Info, Progress>::run() {
  bool cancelled = false;
  try {
    start_scaffold();
    for (std::size_t n = 0; n < count_; ++n) {
      if (may_go_parallel(n)) {
        cancelled = !run_in_parallel(n);
        break;
      }
      if (!report(n)) {
        cancelled = true;
        break;
      }
      insert_one(n);
      if (on_scaffold_ && n + 1 == scaffold_until_ && end_of_scaffold(n))
        n = std::size_t(-1); // start over (the loop's ++n makes it 0)
    }
    if (on_scaffold_) drop_scaffold(); // cancelled on the scaffold
  } catch (...) {
    if (on_scaffold_) t_.clear(); // allocates nothing (the covering's tables keep their capacity)
    throw;
  }
  return !cancelled;
}

template <class Gt, class Tds_>
template <class Info, class Progress>
void Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Range_insertion<Info, Progress>::start_scaffold() {
  scaffold_until_ = count_;
  on_scaffold_ = t_.number_of_vertices() == 0 && count_ >= internal::scaffold_min_points; // also while built
  if (on_scaffold_) on_scaffold_ = build_scaffold(dummies_);
  if (on_scaffold_) scaffold_until_ = std::min(count_, internal::scaffold_points_per_dummy * dummies_.size());
  may_lift_ = scaffold_until_ < count_; // a range of at least 64 points per dummy
}

// Reports progress at every `every_` points (not again while starting over); false to stop.
template <class Gt, class Tds_>
template <class Info, class Progress>
bool Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Range_insertion<Info, Progress>::report(std::size_t n) {
  if (n % every_ != 0 || n < reported_) return true;
  reported_ = n + 1;
  return bool(progress_(double(n) / double(count_)));
}

template <class Gt, class Tds_>
template <class Info, class Progress>
void Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Range_insertion<Info, Progress>::insert_one(std::size_t n) {
  if (!on_scaffold_) { // no start over from here on
    sorted_.release_before(n);
    sorted_infos_.release_before(n);
  }
  const size_type before = t_.number_of_vertices();
  const Vertex_handle v = t_.insert_validated(sorted_[n], hint_);
  if (on_scaffold_ && t_.number_of_vertices() == before) { // the point of a dummy: keep it
    const auto d = std::find(dummies_.begin(), dummies_.end(), v);
    if (d != dummies_.end()) dummies_.erase(d);
  }
  if constexpr (with_info) internal::assign_info(v, sorted_infos_[n]);
  hint_ = v->cell();
}

// After point n, the scaffold's planned end: the dummies go, or stay an eighth longer, or (after
// the last point) are removed in the covering or the range starts over. True to start over.
template <class Gt, class Tds_>
template <class Info, class Progress>
bool Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Range_insertion<Info, Progress>::end_of_scaffold(std::size_t n) {
  hint_ = Cell_handle();
  if (remove_scaffold(dummies_, n + 1 == count_)) {
    on_scaffold_ = false;
  } else if (n + 1 < count_) { // the dummies stay a while longer
    scaffold_until_ = std::min(count_, n + 1 + (n + 1) / 8);
  } else if (may_lift_ && std::size_t(internal::number_of_copies(t_.gt_.covering_sheets())) *
                                  t_.tds_.number_of_cells() <= internal::scaffold_lift_max_cells) {
    drop_scaffold(); // lifts into the covering
  } else {
    t_.clear();
    on_scaffold_ = false;
    return true;
  }
  return false;
}

// The rest of the range goes in on several threads (internal/Parallel_insertion.h) once the
// triangulation is 1-sheeted with its guarantee, off the scaffold, and large enough.
template <class Gt, class Tds_>
template <class Info, class Progress>
bool Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Range_insertion<Info, Progress>::may_go_parallel(std::size_t n) const {
  if constexpr (!internal::is_parallel_tds<typename Core::Tds>()) {
    (void)n;
    return false;
  } else {
    return threads_ > 1 && !on_scaffold_ && t_.covering_.mode() == internal::Covering_mode::one_sheet_guaranteed &&
           count_ - n >= 2 * internal::parallel_min_points_per_worker && internal::parallel_workers_for(t_.core()) >= 2;
  }
}

// Points [first, count_) in batches, each in parallel rounds: the rounds of CGAL's spatial sort
// (a random eighth of the points, then the rest, recursively; each round sorted along a Hilbert
// curve over the whole domain, so every slab has its share of each). A batch's points left
// over join the next batch, and those left after the last go in one by one. A point equal to
// a vertex already in gives it its info as in the sequential order (the last such point in the
// insertion order wins), whichever thread met it: resolved at the end.
template <class Gt, class Tds_>
template <class Info, class Progress>
bool Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Range_insertion<Info, Progress>::run_in_parallel(std::size_t first) {
  std::vector<std::size_t> pending;
  internal::Parallel_insertion<Core> parallel(t_.core(), threads_);
  std::vector<std::vector<std::pair<Vertex_handle, std::size_t>>> hits(parallel.workers());
  auto on_vertex = [&](std::size_t w, std::size_t i, Vertex_handle v, bool created) {
    if constexpr (with_info) {
      if (created || internal::Is_vertex_slot<Info>::value) internal::assign_info(v, sorted_infos_[i]);
      else hits[w].emplace_back(v, i);
    }
  };
  hint_ = Cell_handle(); // the workers may erase it
  t_.forget_hints();
  bool complete = true;
  std::vector<std::size_t> round_ends; // CGAL's Multiscale_sort in 3D: ratio 1/8, threshold 64
  for (std::size_t e = count_; e > first; e = std::size_t(double(e) * 0.125)) {
    round_ends.push_back(e);
    if (e < 64) break;
  }
  for (std::size_t n = first; n < count_ && complete;) {
    const std::size_t end = round_ends.back();
    round_ends.pop_back();
    for (; n < end; ++n) pending.push_back(n);
    t_.grid_.reserve_for(t_.number_of_vertices() + pending.size(), Grid::most_per_bucket_hinted,
                         t_.tds_.vertices_begin(), t_.tds_.vertices_end());
    t_.grid_.renote(t_.tds_.vertices_begin(), t_.tds_.vertices_end());
    complete = parallel.run(sorted_, pending, on_vertex, progress_, n - pending.size(), count_, every_);
  }
  t_.grid_.renote(t_.tds_.vertices_begin(), t_.tds_.vertices_end());
  for (std::size_t w = 1; w < hits.size(); ++w) hits[0].insert(hits[0].end(), hits[w].begin(), hits[w].end());
  if (complete) complete = run_sequentially(pending, count_ - pending.size(), hits[0]);
  if constexpr (with_info && !internal::Is_vertex_slot<Info>::value) resolve_duplicates(first, hits[0]);
  return complete;
}

// The points the rounds left, in order, as insert_one() would; false when progress stops them.
template <class Gt, class Tds_>
template <class Info, class Progress>
bool Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Range_insertion<Info, Progress>::run_sequentially(
    const std::vector<std::size_t>& pending, std::size_t done, std::vector<std::pair<Vertex_handle, std::size_t>>& hits) {
  for (std::size_t k = 0; k < pending.size(); ++k) {
    if ((done + k) % every_ == 0 && !progress_(double(done + k) / double(count_))) return false;
    const std::size_t n = pending[k];
    const size_type before = t_.number_of_vertices();
    const Vertex_handle v = t_.insert_validated(sorted_[n], hint_);
    hint_ = v->cell();
    if constexpr (with_info) {
      if (t_.number_of_vertices() != before || internal::Is_vertex_slot<Info>::value)
        internal::assign_info(v, sorted_infos_[n]);
      else hits.emplace_back(v, n);
    }
  }
  return true;
}

// Each vertex met again by a point of [first, count_) takes the info of the last point of the
// insertion order at its place (the one the sequential insertion would leave).
template <class Gt, class Tds_>
template <class Info, class Progress>
void Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Range_insertion<Info, Progress>::resolve_duplicates(
    std::size_t first, std::vector<std::pair<Vertex_handle, std::size_t>>& hits) {
  if (hits.empty()) return;
  auto by_point = [](const std::pair<Vertex_handle, std::size_t>& a, const std::pair<Vertex_handle, std::size_t>& b) {
    return a.first->point() < b.first->point();
  };
  std::sort(hits.begin(), hits.end(), by_point);
  hits.erase(std::unique(hits.begin(), hits.end(), [](const auto& a, const auto& b) { return a.first == b.first; }),
             hits.end());
  for (auto& h : hits) h.second = 0;
  for (std::size_t n = first; n < count_; ++n) {
    const Point& p = sorted_[n];
    const auto at = std::lower_bound(hits.begin(), hits.end(), p,
                                     [](const std::pair<Vertex_handle, std::size_t>& h, const Point& q) {
                                       return h.first->point() < q;
                                     });
    if (at != hits.end() && at->first->point() == p) at->second = n;
  }
  for (const auto& h : hits) internal::assign_info(h.first, sorted_infos_[h.second]);
}

// The dummies go at once, in 1 sheet or in the covering.
template <class Gt, class Tds_>
template <class Info, class Progress>
void Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Range_insertion<Info, Progress>::drop_scaffold() {
  t_.remove(dummies_.begin(), dummies_.end());
  t_.covering_.scaffold_removed();
  on_scaffold_ = false;
}

// The scaffold of a range insertion into the empty triangulation (internal/Scaffold_lattice.h):
// the 1-sheet Delaunay triangulation of the dummy lattice. Returns false, changing nothing, when
// the lattice would not be exact. If it throws, the caller clears the triangulation.
template <class Gt, class Tds_>
template <class Info, class Progress>
bool Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Range_insertion<Info, Progress>::build_scaffold(std::vector<Vertex_handle>& dummies) {
  std::array<FT, 3> lo, c;
  for (int a = 0; a < 3; ++a) {
    lo[std::size_t(a)] = t_.domain().min_coord(a);
    c[std::size_t(a)] = t_.domain().max_coord(a) - t_.domain().min_coord(a);
  }
  std::array<std::vector<FT>, 3> x;
  if (!internal::scaffold_coordinates(lo, c, x)) return false;
  const internal::Sheets m = {int(x[0].size()), int(x[1].size()), int(x[2].size())};
  dummies.assign(std::size_t(internal::number_of_copies(m)), Vertex_handle());
  for (int k = 0; k < m[2]; ++k)
    for (int j = 0; j < m[1]; ++j)
      for (int i = 0; i < m[0]; ++i) {
        const Vertex_handle v = t_.tds_.create_vertex();
        v->set_point(Point(x[0][std::size_t(i)], x[1][std::size_t(j)], x[2][std::size_t(k)]));
        dummies[std::size_t(internal::copy_index(Offset(i, j, k), m))] = v;
      }
  t_.build_lattice_cells(dummies, m);
  t_.covering_.adopt_1_sheet(t_.core());
  t_.grid_.reserve_for(dummies.size(), Grid::most_per_bucket_hinted, t_.tds_.vertices_begin(),
                      t_.tds_.vertices_end());
  t_.forget_hints();
  return true;
}

// Takes the scaffold's dummies out, one atomic removal after the other, all or none. When a
// removal would leave 1 sheet (the points with the dummies left do not project to a simplicial
// complex), the dummies already out go back in, the last out first: each insertion restores
// the triangulation the matching removal started from (the perturbed Delaunay triangulation
// of a point set is unique), a simplicial complex, so it stays in 1 sheet, and the whole
// scaffold's guarantee holds again for the insertions that follow. (Leaving some dummies out
// would leave a verified triangulation with long edges, which a later insertion may have to
// lift into the covering, dummies and all.) The dummy that could not go is tried first next
// time. After the range's `last` point the dummies that went stay out: the caller removes the
// others in the covering or starts over. Returns whether the dummies are out.
template <class Gt, class Tds_>
template <class Info, class Progress>
bool Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Range_insertion<Info, Progress>::remove_scaffold(std::vector<Vertex_handle>& dummies, bool last) {
  const typename Core::Covering::Policy_state before = t_.covering_.policy_state();
  std::vector<Point> out;
  out.reserve(dummies.size());
  while (!dummies.empty()) {
    const Point p = dummies.back()->point();
    if (!t_.replace_original(dummies.back(), nullptr, false)) break; // the range's points stay
    out.push_back(p);
    dummies.pop_back();
  }
  if (dummies.empty()) {
    t_.covering_.scaffold_removed();
    return true;
  }
  if (last) return false; // the caller lifts the rest into the covering, or starts over
  const Vertex_handle stuck = dummies.back();
  dummies.pop_back();
  for (; !out.empty(); out.pop_back()) dummies.push_back(t_.insert_validated(out.back(), Cell_handle()));
  dummies.push_back(stuck);
  t_.covering_.restore(before); // the cells are those it was counted on
  return false;
}

template <class Gt, class Tds_>
template <class InputIterator, class Progress>
std::ptrdiff_t Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::insert_range(InputIterator first, InputIterator last,
                                                                         Progress& progress) {
  using Value = typename std::iterator_traits<InputIterator>::value_type;
  using Info = typename std::conditional_t<internal::Is_point_info_pair<Value, Point>::value, Value,
                                           std::pair<Point, void*>>::second_type;
  using Insertion =
      Range_insertion<std::conditional_t<internal::Is_point_info_pair<Value, Point>::value, Info, void>, Progress>;
  const size_type n0 = number_of_vertices();
  Insertion insertion(*this, progress);
  insertion.read(first, last); // everything validated before the first change
  insertion.sort();
  const bool complete = insertion.run();
  if (!is_1_cover() && number_of_vertices() != 0) {
    try {
      covering_.try_convert_to_1_sheet(core());
    } catch (const std::bad_alloc&) { // an optimisation only: the covering stays valid
    }
  }
  if (complete) progress(1.0);
  return std::ptrdiff_t(number_of_vertices()) - std::ptrdiff_t(n0);
}

} // namespace p3dt

#endif // P3DT_INTERNAL_RANGE_INSERTION_H
