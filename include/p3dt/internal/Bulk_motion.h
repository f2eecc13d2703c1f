// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// The bulk update of a 1-sheeted triangulation for a time step (move_points), as an object
// whose fields are the step's state and whose methods are its steps:
//  1. read_targets(): every new point validated and wrapped into the domain; for each vertex
//     the lift of its new position nearest to the old one (the motion in the universal cover);
//  2. move_in_place(): new coordinates, cell offsets shifted by the lift changes;
//  3. the vertices of cells no longer positively oriented are held back at their old points:
//     one of a cell's movers alone where its star allows, else the farthest, in cascade, until
//     every cell is positively oriented (with every vertex back the old triangulation is
//     restored, so this ends). Cells moved continuously in the universal cover still map onto
//     the torus with degree 1, and positively oriented cells of a degree-1 map tile it;
//  4. the facets that are not locally (perturbed) Delaunay are flipped (Flip_repair); with none
//     left, the triangulation is the perturbed Delaunay triangulation of the current points;
//  5. the vertices held back advance in rounds, each followed by its flips; commit() keeps the
//     result, unless a new edge closed a cycle (not a simplicial complex any more).
// run() tells the caller what is left: the held vertices to move one by one, or a rebuild.
// Until commit() or restore(), the flips record every cell before it changes, so restore()
// puts the triangulation back without allocating.
#ifndef P3DT_INTERNAL_BULK_MOTION_H
#define P3DT_INTERNAL_BULK_MOTION_H

#include <p3dt/internal/Cache_hints.h>
#include <p3dt/internal/Flat_cell_filter.h>
#include <p3dt/internal/Flip_repair.h>
#include <p3dt/internal/Offset_arithmetic.h>
#include <p3dt/internal/Tds_access.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <functional>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

namespace p3dt {
namespace internal {

/// `Core` is the engine's Triangulation_core (in 1 sheet), `Statistics` the public
/// Motion_statistics it fills.
template <class Core, class Statistics>
class Bulk_motion {
public:
  using Vertex_handle = typename Core::Vertex_handle;
  using Cell_handle = typename Core::Cell_handle;
  using Point = typename Core::Point;
  using FT = typename Core::FT;
  using size_type = decltype(Statistics::moved);

  /// What run() left to the caller.
  enum class Outcome {
    done,         ///< moved in place; the vertices still held back (held()) go one by one
    stuck,        ///< the flips got stuck: rebuild, or restore() and move every mover one by one
    undone,       ///< put back (a new edge closed a cycle): every mover one by one
    unpackable,   ///< an offset would leave the cell word, nothing changed: every mover one by one
    nothing_moved ///< no point changed
  };

  Bulk_motion(Core& core, Flip_repair<Core>& flips, Statistics& stats)
      : core_(core), flips_(flips), stats_(stats) {}
  ~Bulk_motion() { unnumber(); }

  /// Step 1, over a range of (vertex handle, point). Throws std::invalid_argument, nothing
  /// changed, for a point that is not finite or a handle that is not a vertex.
  template <class InputIterator>
  void read_targets(InputIterator first, InputIterator last);
  /// Steps 2–5. If it throws, the triangulation is as it was.
  Outcome run();
  /// Puts every cell and point back as they were (after run() said stuck).
  void restore() noexcept;

  const std::vector<Vertex_handle>& vertices() const { return verts_; }
  const std::vector<Point>& new_points() const { return new_point_; }
  const std::vector<char>& moved() const { return moved_; }
  const std::vector<std::size_t>& rank() const { return rank_; }
  /// The vertices of `which` (moved() or held()) with their new points, in the order listed.
  void listed_in_order(const std::vector<char>& which, std::vector<std::pair<Vertex_handle, Point>>& out) const;
  const std::vector<char>& held() const { return at_old_; }
  /// Gives the vertices' scratch fields back (before a rebuild, or moves one by one).
  void unnumber() noexcept {
    if (numbered_)
      for (const Vertex_handle& v : verts_) v->scratch() = -1;
    numbered_ = false;
  }

private:
  bool shifted(Cell_handle c, std::array<Offset, 4>& k) const {
    for (int j = 0; j < 4; ++j) k[std::size_t(j)] = c->offset(j) + shift_[std::size_t(c->vertex(j)->scratch())];
    return fits_normalized(k);
  }
  std::size_t index_of(Vertex_handle v) const { return std::size_t(v->scratch()); }
  bool can_hold(std::size_t i) const { return moved_[i] && !at_old_[i]; }
  void note_held(std::size_t i) {
    at_old_[i] = 1;
    ++n_held_;
  }
  void hold(std::size_t i) {
    note_held(i);
    back_.push_back(i);
  }

  bool collect_shifted_cells();
  void move_in_place();
  void measure_travel();
  void blame(Cell_handle c);
  void push_star_facets(Vertex_handle v, const std::vector<Cell_handle>& cells, std::size_t from);
  void move_back(std::size_t i);
  void settle();
  void relift_star(Vertex_handle v, const Offset& d);
  bool try_position(std::size_t i, const Point& p, const Offset& ds);
  bool sets_right(Cell_handle c, std::size_t i) const;
  std::size_t hold_alone(const std::array<Vertex_handle, 5>& among, std::size_t count, Cell_handle turned_cell);
  std::size_t unstick(Cell_handle c, int f);
  bool repair();
  void pass();
  bool advance(std::size_t i);
  bool advance_in_rounds();
  bool no_long_edge_around_held();
  bool commit();

  Core& core_;
  Flip_repair<Core>& flips_;
  Statistics& stats_;
  std::vector<Vertex_handle> verts_; // numbered by their scratch field
  std::size_t nv_ = 0;
  std::vector<Point> old_point_, new_point_;
  std::vector<Offset> shift_, target_shift_; // the lift change now, and the one wanted
  std::vector<char> moved_, at_old_;
  std::vector<std::size_t> rank_; // the position of each vertex's last listing
  std::vector<double> travel_;    // squared length of each vertex's motion
  std::vector<std::size_t> back_, batch_;
  std::vector<Cell_handle> around_, shifted_cells_, star_, turned_;
  std::vector<Cell_handle> unblamed_; // turned cells with every mover back or queued (settle())
  std::array<Offset, 4> o_;
  std::size_t n_held_ = 0, bad_ = 0, flip_budget_ = 0;
  bool numbered_ = false, in_place_ = false, hopeless_ = false, maybe_long_ = false, long_at_arrival_ = false;
};

// The new points, in one pass over the input (a vertex listed twice goes to its last target),
// and the lift changes: a period back where a coordinate jumped by more than half a period (a
// heuristic only; the orientations decide).
template <class Core, class Statistics>
template <class InputIterator>
void Bulk_motion<Core, Statistics>::read_targets(InputIterator first, InputIterator last) {
  verts_.reserve(core_.number_of_vertices());
  for (auto it = core_.tds().vertices_begin(); it != core_.tds().vertices_end(); ++it) verts_.push_back(it);
  nv_ = verts_.size();
  old_point_.resize(nv_);
  new_point_.resize(nv_);
  shift_.assign(nv_, Offset());
  target_shift_.assign(nv_, Offset());
  moved_.assign(nv_, 0);
  at_old_.assign(nv_, 0);
  rank_.assign(nv_, 0);
  for (std::size_t i = 0; i < nv_; ++i) {
    verts_[i]->scratch() = std::int32_t(i);
    old_point_[i] = new_point_[i] = verts_[i]->point();
  }
  numbered_ = true;
  for (std::size_t position = 0; first != last; ++first, ++position) {
    const std::int32_t i = core_.original(Vertex_handle(first->first))->scratch();
    if (i < 0) throw std::invalid_argument("p3dt: move_points: a handle that is not a vertex of this triangulation");
    new_point_[std::size_t(i)] = core_.canonicalize_point(first->second);
    rank_[std::size_t(i)] = position;
  }
  const std::array<FT, 3>& period = core_.predicates().edge_lengths();
  for (std::size_t i = 0; i < nv_; ++i) {
    moved_[i] = !(new_point_[i] == old_point_[i]);
    stats_.moved += size_type(moved_[i]);
    if (!moved_[i]) continue;
    for (int a = 0; a < 3; ++a) {
      const double d = CGAL::to_double(old_point_[i][a] - new_point_[i][a]);
      const double half = 0.5 * CGAL::to_double(period[std::size_t(a)]);
      shift_[i][a] = target_shift_[i][a] = d >= half ? 1 : (d <= -half ? -1 : 0);
    }
  }
}

template <class Core, class Statistics>
typename Bulk_motion<Core, Statistics>::Outcome Bulk_motion<Core, Statistics>::run() {
  if (stats_.moved == 0) return Outcome::nothing_moved;
  try {
    if (!collect_shifted_cells()) return Outcome::unpackable;
    move_in_place();
    measure_travel();
    flip_budget_ = 8 * nv_ + 64;
    maybe_long_ = core_.covering().long_edge_incidences() != 0;
    pass();
    for (const Cell_handle& c : turned_) { // each turned cell gets a vertex back
      if (hopeless_ || core_.is_positively_oriented(c)) continue; // set right by an earlier one
      hopeless_ = n_held_ * 16 > nv_;
      const std::array<Vertex_handle, 5> v = {c->vertex(0), c->vertex(1), c->vertex(2), c->vertex(3), Vertex_handle()};
      if (hold_alone(v, 4, c) != nv_) blame(c);
    }
    settle();
    stats_.bad_facets = size_type(bad_);
    bool flipped = !hopeless_ && bad_ <= 4 * nv_ && n_held_ * 16 <= nv_ && repair();
    stats_.held_back = size_type(std::count(at_old_.begin(), at_old_.end(), char(1)));
    flipped = flipped && advance_in_rounds();
    stats_.flips_23 = size_type(flips_.statistics().flips_23);
    stats_.flips_32 = size_type(flips_.statistics().flips_32);
    if (!flipped) return Outcome::stuck;
    if (!commit()) {
      restore();
      return Outcome::undone;
    }
  } catch (...) {
    if (in_place_) restore();
    throw;
  }
  return Outcome::done;
}

// Only the cells around vertices that cross a face change offsets; false if one of them would
// leave the packable range.
template <class Core, class Statistics>
bool Bulk_motion<Core, Statistics>::collect_shifted_cells() {
  for (std::size_t i = 0; i < nv_; ++i)
    if (shift_[i] != Offset()) append_star(verts_[i], shifted_cells_);
  auto by_address = [](const Cell_handle& x, const Cell_handle& y) { return std::less<const void*>()(&*x, &*y); };
  std::sort(shifted_cells_.begin(), shifted_cells_.end(), by_address);
  shifted_cells_.erase(std::unique(shifted_cells_.begin(), shifted_cells_.end()), shifted_cells_.end());
  for (const Cell_handle& c : shifted_cells_)
    if (!shifted(c, o_)) return false;
  return true;
}

template <class Core, class Statistics>
void Bulk_motion<Core, Statistics>::move_in_place() {
  flips_.start();
  in_place_ = true;
  for (std::size_t i = 0; i < nv_; ++i)
    if (moved_[i]) verts_[i]->set_point(new_point_[i]);
  for (const Cell_handle& c : shifted_cells_) {
    shifted(c, o_);
    flips_.will_change(c);
    c->set_offsets(o_);
  }
}

template <class Core, class Statistics>
void Bulk_motion<Core, Statistics>::measure_travel() {
  const std::array<FT, 3>& period = core_.predicates().edge_lengths();
  travel_.assign(nv_, 0.0);
  for (std::size_t i = 0; i < nv_; ++i)
    if (moved_[i])
      for (int a = 0; a < 3; ++a) {
        const double d = CGAL::to_double(new_point_[i][a] - old_point_[i][a]) +
                         double(target_shift_[i][a]) * CGAL::to_double(period[std::size_t(a)]);
        travel_[i] += d * d;
      }
}

template <class Core, class Statistics>
void Bulk_motion<Core, Statistics>::restore() noexcept {
  flips_.undo(core_);
  for (std::size_t i = 0; i < nv_; ++i) verts_[i]->set_point(old_point_[i]);
  in_place_ = false;
}

template <class Core, class Statistics>
void Bulk_motion<Core, Statistics>::listed_in_order(const std::vector<char>& which,
                                                    std::vector<std::pair<Vertex_handle, Point>>& out) const {
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < nv_; ++i)
    if (which[i]) idx.push_back(i);
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return rank_[a] < rank_[b]; });
  for (const std::size_t i : idx) out.emplace_back(verts_[i], new_point_[i]);
}

// A turned cell blames one vertex, the one that moved farthest (the cell is tested again after
// that one is back, and blames the next if need be).
template <class Core, class Statistics>
void Bulk_motion<Core, Statistics>::blame(Cell_handle c) {
  std::size_t worst = nv_;
  for (int j = 0; j < 4; ++j) {
    const std::size_t i = index_of(c->vertex(j));
    if (can_hold(i) && (worst == nv_ || travel_[i] > travel_[worst])) worst = i;
  }
  if (worst == nv_) unblamed_.push_back(c);
  else hold(worst);
}

// The facets whose test involves v: those of its star, each once.
template <class Core, class Statistics>
void Bulk_motion<Core, Statistics>::push_star_facets(Vertex_handle v, const std::vector<Cell_handle>& cells,
                                                     std::size_t from) {
  for (std::size_t a = from; a < cells.size(); ++a) {
    const Cell_handle c = cells[a];
    const int iv = c->index(v);
    for (int j = 0; j < 4; ++j)
      if (j == iv || std::less<const void*>()(&*c, &*c->neighbor(j))) flips_.push(c, j);
  }
}

// Vertex i back at its old point and lift, its star's facets queued for the flips.
template <class Core, class Statistics>
void Bulk_motion<Core, Statistics>::move_back(std::size_t i) {
  const Vertex_handle v = verts_[i];
  const std::size_t first_cell = around_.size();
  append_star(v, around_);
  if (shift_[i] != Offset())
    for (std::size_t a = first_cell; a < around_.size(); ++a) {
      const Cell_handle c = around_[a];
      for (int j = 0; j < 4; ++j) o_[std::size_t(j)] = c->offset(j);
      o_[std::size_t(c->index(v))] -= shift_[i];
      flips_.will_change(c);
      c->set_offsets(o_);
    }
  v->set_point(old_point_[i]);
  shift_[i] = Offset();
  push_star_facets(v, around_, first_cell);
}

// Moves back the vertices held (and, in cascade, those of cells they turn) until every cell is
// positively oriented again; only movers ever move back. With every vertex back the old
// triangulation would be restored, so this ends.
template <class Core, class Statistics>
void Bulk_motion<Core, Statistics>::settle() {
  while (!back_.empty() && !hopeless_) {
    hopeless_ = n_held_ * 16 > nv_; // then rebuild
    batch_.swap(back_);
    back_.clear();
    around_.clear();
    for (std::size_t i : batch_) move_back(i);
    for (const Cell_handle& c : around_)
      if (!core_.is_positively_oriented(c)) blame(c);
  }
  // Before any flip, a cell with every vertex back is an old cell, positively oriented; after
  // flips it may not be, and then the update cannot go on in place.
  for (const Cell_handle& c : unblamed_)
    if (!hopeless_ && !core_.is_positively_oriented(c)) hopeless_ = true;
  unblamed_.clear();
}

template <class Core, class Statistics>
void Bulk_motion<Core, Statistics>::relift_star(Vertex_handle v, const Offset& d) {
  for (const Cell_handle& c : star_) {
    for (int j = 0; j < 4; ++j) o_[std::size_t(j)] = c->offset(j);
    o_[std::size_t(c->index(v))] += d;
    flips_.will_change(c);
    c->set_offsets(o_);
  }
}

// Moves vertex i to p with its lift changed by ds if its star (the cells in star_) stays
// positively oriented; else nothing changes.
template <class Core, class Statistics>
bool Bulk_motion<Core, Statistics>::try_position(std::size_t i, const Point& p, const Offset& ds) {
  const Vertex_handle v = verts_[i];
  const bool relift = ds != Offset();
  if (relift)
    for (const Cell_handle& c : star_) {
      for (int j = 0; j < 4; ++j) o_[std::size_t(j)] = c->offset(j);
      o_[std::size_t(c->index(v))] += ds;
      if (!fits_normalized(o_)) return false;
    }
  const Point before = v->point();
  if (relift) relift_star(v, ds);
  v->set_point(p);
  if (std::all_of(star_.begin(), star_.end(), [&](const Cell_handle& c) { return core_.is_positively_oriented(c); }))
    return true;
  if (relift) relift_star(v, -ds);
  v->set_point(before);
  return false;
}

// Whether the cell c is positively oriented with its vertex i back at its old point (and the
// others where they are): a first test of a vertex of a turned cell, cheaper than its star's.
template <class Core, class Statistics>
bool Bulk_motion<Core, Statistics>::sets_right(Cell_handle c, std::size_t i) const {
  std::array<const Point*, 4> p;
  std::array<Offset, 4> k;
  for (int j = 0; j < 4; ++j) {
    p[std::size_t(j)] = &c->vertex(j)->point();
    k[std::size_t(j)] = core_.get_offset(c, j);
  }
  const std::size_t m = std::size_t(c->index(verts_[i]));
  p[m] = &old_point_[i];
  k[m] -= shift_[i];
  return core_.predicates().orientation(*p[0], k[0], *p[1], k[1], *p[2], k[2], *p[3], k[3]) == CGAL::POSITIVE;
}

// Holds back alone, at its old point, the first of the vertices given (those of a turned cell,
// or of a stuck facet and its neighbour's opposite vertex) that can be held back with its star
// staying positively oriented, farthest movers first: no cascade then. For the vertices of a
// turned cell, only those that set it right can be. Returns nv_ if one was held; else the
// farthest mover among them, to hold back with a cascade (nv_ + 1: no mover).
template <class Core, class Statistics>
std::size_t Bulk_motion<Core, Statistics>::hold_alone(const std::array<Vertex_handle, 5>& among, std::size_t count,
                                                      Cell_handle turned_cell) {
  std::array<std::size_t, 5> cand{};
  std::size_t k = 0;
  for (std::size_t a = 0; a < count; ++a) {
    const std::size_t i = index_of(among[a]);
    if (can_hold(i) && std::find(cand.begin(), cand.begin() + k, i) == cand.begin() + k) cand[k++] = i;
  }
  for (std::size_t a = 1; a < k; ++a) // farthest first (insertion sort of at most five)
    for (std::size_t b = a; b > 0 && travel_[cand[b]] > travel_[cand[b - 1]]; --b) std::swap(cand[b], cand[b - 1]);
  for (std::size_t a = 0; a < k; ++a) {
    const std::size_t i = cand[a];
    if (turned_cell != Cell_handle() && !sets_right(turned_cell, i)) continue;
    star_.clear();
    append_star(verts_[i], star_);
    if (!try_position(i, old_point_[i], -shift_[i])) continue;
    note_held(i);
    shift_[i] = Offset();
    push_star_facets(verts_[i], star_, 0);
    return nv_;
  }
  return k == 0 ? nv_ + 1 : cand[0];
}

template <class Core, class Statistics>
std::size_t Bulk_motion<Core, Statistics>::unstick(Cell_handle c, int f) {
  const Cell_handle n = c->neighbor(f);
  return hold_alone({n->vertex(n->index(c)), c->vertex(0), c->vertex(1), c->vertex(2), c->vertex(3)}, 5, Cell_handle());
}

// The flips, and when they get stuck (3D Lawson flips can), one vertex of each stuck facet is
// held back: that changes the stuck configuration, and the flips go on. Only when no stuck facet
// has a vertex that can go back alone does a single farthest mover go back with its cascade,
// which may turn a cell that no vertex can set right after the flips. A few tries, then the
// caller falls back. The vertices held back here advance in the rounds like the others.
template <class Core, class Statistics>
bool Bulk_motion<Core, Statistics>::repair() {
  bool done = flips_.run(core_, flip_budget_);
  for (int attempt = 0; !done && !hopeless_ && flips_.is_stuck() && attempt < 8; ++attempt) {
    const std::size_t held_before = n_held_;
    std::size_t cascade = nv_;
    for (const auto& f : flips_.stuck_facets())
      if (!flips_.is_dead(f.first)) {
        const std::size_t i = unstick(f.first, f.second);
        if (i < nv_ && cascade == nv_) cascade = i;
      }
    if (n_held_ == held_before && cascade < nv_) hold(cascade); // the last resort
    if (n_held_ == held_before) break; // every vertex of the stuck facets stays where it is
    stats_.unstuck += size_type(n_held_ - held_before);
    settle();
    if (hopeless_) break;
    done = flips_.run(core_, flip_budget_);
  }
  return done;
}

// Steps 3-4 found in one pass over the cells: the orientation of each, and each facet once
// (towards the neighbour of higher address). When the cells seen so far (at least 1/32 of them)
// promise more than four bad facets per vertex or more than one turned cell per 32 vertices,
// the pass stops: a rebuild is cheaper (doc/dynamic.md). The pass also looks for long edges:
// with none before the motion and none in the cells it sees, a long edge at the end is one
// that a flip created (Flip_repair tests each new edge) or one at a vertex that moved after the
// pass (tested on arrival or at the end).
template <class Core, class Statistics>
void Bulk_motion<Core, Statistics>::pass() {
  constexpr bool use_filter = std::is_same<FT, double>::value;
  const auto& pred = core_.predicates();
  Flat_cell_filter filter(pred.edge_lengths());
  std::size_t seen = 0;
  const std::size_t n_cells = core_.tds().number_of_cells();
  const auto end = core_.tds().cells_end();
  auto ahead = core_.tds().cells_begin();
  for (int k = 0; k < 8 && ahead != end; ++k, ++ahead) prefetch_neighbours(ahead);
  for (auto c = core_.tds().cells_begin(); c != end; ++c, ++seen) {
    if ((seen & 1023u) == 1023u && seen * 32 >= n_cells &&
        (bad_ * n_cells > 4 * nv_ * seen || turned_.size() * 32 * n_cells > nv_ * seen)) {
      hopeless_ = true;
      return;
    }
    if (ahead != end) prefetch_neighbours(ahead++);
    // Each cell goes through the filter, which shares its work between the orientation and the
    // facet tests; the exact predicates decide what it cannot.
    const bool flat = (c->offset_word() & cell_offsets_field()) == 0;
    if (use_filter) {
      const std::array<const Point*, 4> p = {&c->vertex(0)->point(), &c->vertex(1)->point(),
                                             &c->vertex(2)->point(), &c->vertex(3)->point()};
      if (flat) filter.set(*p[0], *p[1], *p[2], *p[3]);
      else filter.set(p, core_.lifts(c));
      const int s = filter.orientation();
      if (s < 0 || (s == 0 && !core_.is_positively_oriented(c))) turned_.push_back(c);
      if (!maybe_long_ && !pred.surely_no_long_edge_within(filter.squared_reach()))
        maybe_long_ = core_.covering().long_edge_mask(core_, c) != 0;
    } else {
      if (!core_.is_positively_oriented(c)) turned_.push_back(c);
      if (!maybe_long_) maybe_long_ = core_.covering().long_edge_mask(core_, c) != 0;
    }
    // The facets towards higher addresses, as bits: a branch on each comparison would go either
    // way at random.
    unsigned higher = 0;
    for (int i = 0; i < 4; ++i) higher |= unsigned(std::less<const void*>()(&*c, &*c->neighbor(i))) << i;
    for (; higher != 0; higher &= higher - 1) {
      const int i = lowest_bit(higher);
      const Cell_handle n = c->neighbor(i);
      int side = 0; // of the sphere of c, where n's opposite vertex lies (0: ask the predicate)
      if (use_filter) {
        const int mi = mirror_index(n, c);
        const Point& q = n->vertex(mi)->point();
        if (flat && (n->offset_word() & cell_offsets_field()) == 0) side = filter.side_of_oriented_sphere(q);
        else side = filter.side_of_oriented_sphere(q, core_.get_offset(n, mi) - core_.frame_shift(c, i, n));
      }
      if (side > 0 || (side == 0 && !core_.is_locally_delaunay(c, i))) {
        flips_.push(c, i);
        ++bad_;
      }
    }
  }
}

// Vertex i moves as far towards its new point as its star allows: the whole way, or 1/2, 1/4,
// ... of what is left while it does not cross a face. A vertex whose star stays positively
// oriented cannot land on another vertex (the cells would overlap).
template <class Core, class Statistics>
bool Bulk_motion<Core, Statistics>::advance(std::size_t i) {
  star_.clear();
  append_star(verts_[i], star_);
  if (try_position(i, new_point_[i], target_shift_[i])) {
    if (!maybe_long_ && !long_at_arrival_) // its edges where they end
      for (const Cell_handle& c : star_)
        if (core_.covering().long_edge_mask(core_, c) != 0) long_at_arrival_ = true;
    shift_[i] = target_shift_[i];
    at_old_[i] = 0;
    return true;
  }
  if (target_shift_[i] != Offset()) return false; // part of the way, inside the domain only
  const Point& p = verts_[i]->point();
  const Point& q = new_point_[i];
  for (double t = 0.5; t > 1.0 / 64; t /= 2) {
    const Point m(p.x() + t * (q.x() - p.x()), p.y() + t * (q.y() - p.y()), p.z() + t * (q.z() - p.z()));
    if (m == p || m == q || core_.canonicalize_point(m) != m) continue;
    if (try_position(i, m, Offset())) return true;
  }
  return false;
}

// Step 5: the vertices held back advance one at a time, in rounds, each followed by its flips
// (at once, while its star is in the cache). Returns false if the flips got stuck.
template <class Core, class Statistics>
bool Bulk_motion<Core, Statistics>::advance_in_rounds() {
  std::size_t held = std::size_t(std::count(at_old_.begin(), at_old_.end(), char(1)));
  for (int round = 0; held != 0 && round < 16; ++round) {
    bool progress = false;
    for (std::size_t i = 0; i < nv_; ++i) {
      if (!at_old_[i] || !advance(i)) continue;
      progress = true;
      push_star_facets(verts_[i], star_, 0);
      if (!repair()) return false;
    }
    if (!progress) break;
    held = std::size_t(std::count(at_old_.begin(), at_old_.end(), char(1)));
  }
  return true;
}

// Whether no cell around the vertices still held back has a long edge (their edges where they
// end; those that arrived were tested on arrival).
template <class Core, class Statistics>
bool Bulk_motion<Core, Statistics>::no_long_edge_around_held() {
  if (long_at_arrival_) return false;
  for (std::size_t i = 0; i < nv_; ++i) {
    if (!at_old_[i]) continue;
    star_.clear();
    append_star(verts_[i], star_);
    for (const Cell_handle& c : star_)
      if (core_.covering().long_edge_mask(core_, c) != 0) return false;
  }
  return true;
}

// Keeps the flips and tells the covering policy the long edges; false (nothing committed) if a
// new edge closed a cycle. Without a long edge there is no cycle (two edges joining the same
// vertices differ by a nonzero lattice vector, so one is at least c_min/2 long).
template <class Core, class Statistics>
bool Bulk_motion<Core, Statistics>::commit() {
  if (!maybe_long_ && !flips_.made_a_long_edge() && no_long_edge_around_held()) {
    flips_.commit(core_);
    core_.covering().adopt_no_long_edges(); // every mask stays zero
    return true;
  }
  // The long edges counted again (verified mode from now on), before the flips are committed,
  // so that a failure can still undo them.
  std::vector<unsigned char> masks;
  masks.reserve(core_.tds().number_of_cells());
  bool any_long = false;
  for (auto c = core_.tds().cells_begin(); c != core_.tds().cells_end(); ++c)
    if (!flips_.is_dead(c)) {
      masks.push_back((unsigned char)(core_.covering().long_edge_mask(core_, c)));
      any_long = any_long || masks.back() != 0;
    }
  if (any_long && flips_.created_a_cycle(core_)) return false;
  flips_.commit(core_);
  core_.covering().adopt_long_edges(core_, masks);
  return true;
}

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_BULK_MOTION_H
