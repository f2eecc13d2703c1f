// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// Members of Periodic_3_Delaunay_triangulation_3 that remove and move points: remove(),
// move_point() and the bulk update move_points(). Included by the public header. The hole
// retriangulation itself is internal::Vertex_removal; see doc/dynamic.md for the reasoning.
#ifndef P3DT_INTERNAL_PERIODIC_3_DELAUNAY_TRIANGULATION_3_DYNAMIC_H
#define P3DT_INTERNAL_PERIODIC_3_DELAUNAY_TRIANGULATION_3_DYNAMIC_H

#include <p3dt/internal/Bulk_motion.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <initializer_list>
#include <iterator>
#include <map>
#include <set>
#include <vector>

namespace p3dt {

// ---- Removal ------------------------------------------------------------------------------

// Removes v's point and, for a motion (q not null), inserts q with v's vertex object, as one
// atomic step (strong guarantee: valid and unchanged if it throws, doc/dynamic.md):
//  1. in 1 sheet: leave the guarantee (put back on failure); under the builder's journal, remove v's vertex,
//     insert q (verified), then the simplicial-complex test around the removal's link; commit. If the result is
//     not a simplicial complex (or the verified insertion says so), undo, lift the
//     triangulation to the covering (strong) and go on with 2;
//  2. in the covering: under the builder's journal, remove v's copies one after the other, insert q's copies;
//     commit. The intermediate sets are those of insertions into S' = S \ {v}: triangulations
//     by Lemma 3. A failure after the lift of step 1 undoes, then returns to 1 sheet (should that
//     run out of memory too, the same triangulation stays, stored in the covering);
//  3. after a commit in the covering, the optional switch to 1 sheet (a failure is absorbed).
// Nothing is deleted before the commit: the replaced cells and the removed copies are kept
// detached, so that the undo re-glues them without allocating. The caller has made sure that
// v is not the last point and that q is not a vertex. Without `may_lift`, a step 1 whose result
// is not a simplicial complex is undone and false returned, the triangulation unchanged.
template <class Gt, class Tds_>
bool Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::replace_original(Vertex_handle v, const Point* q,
                                                                    bool may_lift) {
  const Point old_point = v->point();
  Cell_handle old_cell = v->cell(); // the cell the undo gives v back
  auto undo_all = [&]() noexcept {
    builder_.undo(core());
    v->set_point(old_point); // a motion reused v's object
    v->set_cell(old_cell);
  };
  auto finish = [&]() noexcept {
    grid_.forget(old_point, v);
    if (q != nullptr) grid_.note(*q, v);
    builder_.commit(core());
  };
  forget_hints(); // no hint may lead a walk into a detached cell
  const typename Core::Covering::Policy_state before = covering_.policy_state();
  bool lifted = false;
  if (is_1_cover()) {
    try {
      covering_.leave_guarantee(core(), false);
      if (replace_in_1_sheet(v, q)) {
        finish();
        return true;
      }
    } catch (...) {
      undo_all();
      covering_.restore(before);
      throw;
    }
    undo_all();
    if (!may_lift) {
      covering_.restore(before);
      return false;
    }
    try {
      covering_.convert_to_covering(core());
    } catch (...) {
      covering_.restore(before);
      throw;
    }
    lifted = true;
    old_cell = v->cell(); // the old one went with the lift
  }
  try {
    replace_in_covering(v, q);
  } catch (...) {
    undo_all();
    if (lifted) {
      try {
        if (covering_.try_convert_to_1_sheet(core())) covering_.restore(before);
      } catch (const std::bad_alloc&) {
      }
    }
    throw;
  }
  finish();
  if (lifted)
    covering_.postpone_projection_test(number_of_vertices());
  else
    covering_.after_insertion_in_covering(core()); // to 1 sheet once no long edge is left; absorbs bad_alloc
  return true;
}

// Step 1 of replace_original(), under the builder's journal. Returns whether the result is a simplicial
// complex; the caller undoes if not.
template <class Gt, class Tds_>
bool Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::replace_in_1_sheet(Vertex_handle v, const Point* q) {
  remover_.remove_stored_vertex(core(), v, q != nullptr, builder_.journal());
  if (q != nullptr) {
    const Cell_handle start = start_of_motion(v, *q);
    Offset kq = lift_near(*q, 0, start, 0);
    Locate_type lt;
    int li, lj;
    const Cell_handle c = walk(*q, kq, start, lt, li, lj);
    if (lt == VERTEX) throw std::logic_error("p3dt: internal error: a moved point was found twice");
    if (!builder_.find_conflicts(core(), c, *q, kq, covering_.verifies_insertions())) return false;
    builder_.fill_hole(core(), *q, 0, Vertex_handle(), true, v);
  }
  return remover_.link_is_simplicial(core());
}

// Where the walk to a moved point starts once v's old cells are detached: the cell of the
// vertex the grid knows near q (a vertex other than v never points to a detached cell: the
// removal gave each link vertex a new cell), or a new cell of the hole.
template <class Gt, class Tds_>
typename Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Cell_handle
Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::start_of_motion(Vertex_handle v, const Point& q) const {
  const Vertex_handle near = grid_.near(q);
  return near != Vertex_handle() && near != v ? near->cell() : remover_.new_cells().front();
}

// Step 2 of replace_original(), under the builder's journal.
template <class Gt, class Tds_>
void Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::replace_in_covering(Vertex_handle v, const Point* q) {
  std::vector<Vertex_handle> all;
  stored_copies(v, all);
  for (const Vertex_handle& w : all) remover_.remove_stored_vertex(core(), w, q != nullptr && w == v, builder_.journal());
  if (q == nullptr) return;
  const Cell_handle start = start_of_motion(v, *q);
  Offset kq = lift_near(*q, 0, start, 0);
  Locate_type lt;
  int li, lj;
  const Cell_handle c = walk(*q, kq, start, lt, li, lj);
  if (lt == VERTEX) throw std::logic_error("p3dt: internal error: a moved point was found twice");
  insert_copies(*q, c, kq, v);
}

// The 27 stored copies of an original vertex of the covering (v first): each is found by a walk
// from v's cell to the lift of v shifted by the copy's shift.
template <class Gt, class Tds_>
void Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::stored_copies(Vertex_handle v,
                                                                 std::vector<Vertex_handle>& out) const {
  out.assign(1, v);
  const Cell_handle start = v->cell();
  const Offset kv = get_offset(start, start->index(v));
  for (int t = 1; t < covering_.copies(); ++t) {
    Offset kq = kv + covering_.copy_shift_of(t);
    Locate_type lt;
    int li, lj;
    const Cell_handle c = walk(v->point(), kq, start, lt, li, lj);
    if (lt != VERTEX || original(c->vertex(li)) != v || c->vertex(li)->copy_index() != t)
      throw std::logic_error("p3dt: internal error: a copy of a vertex was not found");
    out.push_back(c->vertex(li));
  }
}

template <class Gt, class Tds_>
void Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::remove(Vertex_handle v) {
  v = original(v);
  if (number_of_vertices() <= 1) {
    clear();
    return;
  }
  replace_original(v, nullptr);
}

// Each removal is atomic; a failure leaves the removals before it done (in the order of the
// vertices' addresses) and propagates.
template <class Gt, class Tds_>
template <class InputIterator>
typename Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::size_type
Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::remove(InputIterator first, InputIterator last) {
  std::vector<Vertex_handle> doomed;
  for (; first != last; ++first) doomed.push_back(original(Vertex_handle(*first)));
  std::sort(doomed.begin(), doomed.end(), [](const Vertex_handle& a, const Vertex_handle& b) {
    return std::less<const Vertex*>()(&*a, &*b);
  });
  doomed.erase(std::unique(doomed.begin(), doomed.end()), doomed.end());
  for (const Vertex_handle& v : doomed) {
    if (number_of_vertices() <= 1) {
      clear();
      break;
    }
    replace_original(v, nullptr);
  }
  if (number_of_vertices() != 0 && !is_1_cover()) {
    try {
      covering_.try_convert_to_1_sheet(core());
    } catch (const std::bad_alloc&) { // an optimisation only: the covering stays valid
    }
  }
  return size_type(doomed.size());
}

// ---- Motion -------------------------------------------------------------------------------

// The removal of v and the insertion of q as one journalled step (replace_original), v's
// object taking q's place: its handle and info survive, whether the motion succeeds or throws.
template <class Gt, class Tds_>
typename Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::Vertex_handle
Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::move_point(Vertex_handle v, const Point& p) {
  v = original(v);
  const Point q = canonicalize_point(p);
  if (q == v->point()) return v;
  if (number_of_vertices() == 1) {
    // The triangulation of one point is its lattice, the same for every point (insert_first):
    // only the copies' coordinates change.
    grid_.forget(v->point(), v);
    for (auto w = tds_.vertices_begin(); w != tds_.vertices_end(); ++w) w->set_point(q);
    grid_.note(q, v);
    return v;
  }
  Offset lo;
  Locate_type lt;
  int li, lj;
  const Cell_handle c = locate(q, lo, lt, li, lj);
  if (lt == VERTEX) { // q is already a vertex: CGAL's move removes v
    const Vertex_handle w = original(c->vertex(li));
    remove(v);
    return w;
  }
  replace_original(v, &q);
  return v;
}

// The fallback of the bulk update when many vertices fail their certificates: the Delaunay
// triangulation of the new points is built from scratch (range insertion) in a scratch
// triangulation, whose cells are then moved into this one (an O(1) swap of the cell
// containers) and rewired to the old vertex objects, so that handles and info survive.
// Vertices sent to the same point merge as in move_one_by_one(): a vertex that stays keeps its
// point, else the mover listed first (`moved` and `rank` per vertex: whether its point changes,
// the position of its last listing); the others are deleted. Gives up
// (returns false, nothing changed) if the rebuilt triangulation is not 1-sheeted.
template <class Gt, class Tds_>
bool Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::rebuild_keeping_vertices(
    const std::vector<Vertex_handle>& verts, const std::vector<Point>& new_point,
    const std::vector<char>& moved, const std::vector<std::size_t>& rank) {
  Self fresh(gt_);
  std::vector<Vertex_handle> made(new_point.size()); // the fresh vertex of each new point
  {
    std::vector<std::pair<Point, internal::Vertex_slot<Vertex_handle>>> slots;
    slots.reserve(new_point.size());
    for (std::size_t i = 0; i < new_point.size(); ++i)
      slots.emplace_back(new_point[i], internal::Vertex_slot<Vertex_handle>{&made, i});
    fresh.insert(slots.begin(), slots.end());
  }
  if (!fresh.is_1_cover() || fresh.number_of_vertices() == 0) return false;
  // Each fresh vertex stands for one old vertex sent to its point (scratch: its number): one
  // that stays there, else the first listed; the others sent there merge.
  std::vector<Vertex_handle> fv, merged;
  for (auto v = fresh.tds_.vertices_begin(); v != fresh.tds_.vertices_end(); ++v) fv.push_back(v);
  auto stays = [&](std::size_t i) { return moved[i] == 0; };
  for (std::size_t i = 0; i < verts.size(); ++i) {
    const Vertex_handle w = made[i];
    if (w == Vertex_handle()) throw std::logic_error("p3dt: internal error: a rebuilt vertex was not found");
    const std::size_t j = std::size_t(w->scratch());
    if (w->scratch() < 0 || stays(i) || (!stays(j) && rank[i] < rank[j])) w->scratch() = std::int32_t(i);
  }
  for (std::size_t i = 0; i < verts.size(); ++i) {
    if (made[i]->scratch() != std::int32_t(i)) merged.push_back(verts[i]);
    else verts[i]->set_point(new_point[i]);
  }
  tds_.cells().swap(fresh.tds_.cells());
  for (auto c = tds_.cells_begin(); c != tds_.cells_end(); ++c)
    for (int j = 0; j < 4; ++j) c->set_vertex(j, verts[std::size_t(c->vertex(j)->scratch())]);
  for (const Vertex_handle& w : fv) {
    verts[std::size_t(w->scratch())]->set_cell(w->cell());
    w->scratch() = -1;
  }
  for (const Vertex_handle& v : verts) v->scratch() = -1;
  for (const Vertex_handle& v : merged) tds_.delete_vertex(v);
  covering_ = std::move(fresh.covering_);
  grid_.renote(tds_.vertices_begin(), tds_.vertices_end()); // from the swap on, nothing throws
  forget_hints();
  return true;
}

// Moves each vertex of `moves` (targets already wrapped) with move_point(), as if all moved
// at once: a vertex goes onto a point that another mover still occupies only after that one
// has left, and a cycle of such vertices (a lattice shifted by one spacing) is broken by sending
// one of them to a free point on its way first. A vertex listed twice goes to its last target;
// targets that coincide with each other or with a vertex that stays merge, as in move_point():
// the movers go in the order of `moves`, so the first listed arrives first and stays, and a
// vertex that stays is never displaced. (The fallback of the bulk update: a std::map is fine.)
template <class Gt, class Tds_>
void Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::move_one_by_one(std::vector<std::pair<Vertex_handle, Point>>& moves) {
  std::set<const Vertex*> listed;
  std::vector<std::pair<Vertex_handle, Point>> todo;
  for (auto m = moves.rbegin(); m != moves.rend(); ++m) // the last listing of each vertex
    if (listed.insert(&*m->first).second && !(m->first->point() == m->second)) todo.push_back(*m);
  std::reverse(todo.begin(), todo.end()); // in the order of the list
  std::map<Point, std::size_t> leaving; // the point of each mover still to go -> its index
  for (std::size_t i = 0; i < todo.size(); ++i) leaving[todo[i].first->point()] = i;
  std::vector<char> done(todo.size(), 0);
  std::size_t pending = todo.size();
  auto go = [&](std::size_t i, const Point& q) {
    leaving.erase(todo[i].first->point());
    move_point(todo[i].first, q);
  };
  while (pending != 0) {
    bool progress = false;
    for (std::size_t i = 0; i < todo.size(); ++i) {
      if (done[i]) continue;
      const auto it = leaving.find(todo[i].second);
      if (it != leaving.end() && it->second != i) continue; // wait until that one has left
      go(i, todo[i].second);
      done[i] = 1;
      --pending;
      progress = true;
    }
    if (progress || pending == 0) continue;
    // Only cycles are left: the first pending vertex steps to a free point on its way.
    const std::size_t i = std::size_t(std::find(done.begin(), done.end(), char(0)) - done.begin());
    const Point p = todo[i].first->point(), q = todo[i].second;
    bool stepped = false;
    for (double t = 0.5; !stepped && t > 0x1p-60; t /= 2) {
      const Point m = canonicalize_point(
          Point(p.x() + t * (q.x() - p.x()), p.y() + t * (q.y() - p.y()), p.z() + t * (q.z() - p.z())));
      Locate_type lt;
      int li, lj;
      if (m == p || m == q || leaving.count(m) != 0) continue;
      locate(m, lt, li, lj);
      if (lt == VERTEX) continue;
      go(i, m);
      leaving[m] = i;
      stepped = true;
    }
    if (!stepped) { // no free point found (cannot happen with doubles this far apart): merge
      go(i, q);
      done[i] = 1;
      --pending;
    }
  }
}

// The bulk update: in 1 sheet, internal::Bulk_motion moves the points in place and flips; what
// it leaves (the vertices still held back, or every mover after an undo) goes through
// move_one_by_one(). When the flips get stuck, the triangulation of the new points is rebuilt
// instead (rebuild_keeping_vertices()), unless fewer than one vertex in 16 moved: a rebuild
// costs a few microseconds per point, a move_point() about ten insertions, so with few movers
// the one-by-one moves are cheaper. In the covering (rare: few points) every vertex goes
// through move_point().
template <class Gt, class Tds_>
template <class InputIterator>
typename Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::size_type
Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::move_points(InputIterator first, InputIterator last) {
  motion_statistics_ = Motion_statistics();
  std::vector<std::pair<Vertex_handle, Point>> moves; // for move_one_by_one()
  auto one_by_one = [&]() {
    motion_statistics_.one_by_one = motion_statistics_.moved;
    move_one_by_one(moves);
    if (number_of_vertices() != 0 && !is_1_cover()) covering_.try_convert_to_1_sheet(core());
    return motion_statistics_.moved;
  };
  if (!is_1_cover()) {
    for (; first != last; ++first)
      moves.emplace_back(original(Vertex_handle(first->first)), canonicalize_point(first->second));
    std::vector<const Vertex*> distinct;
    for (const auto& m : moves)
      if (!(m.first->point() == m.second)) distinct.push_back(&*m.first);
    std::sort(distinct.begin(), distinct.end());
    motion_statistics_.moved = size_type(std::unique(distinct.begin(), distinct.end()) - distinct.begin());
    return motion_statistics_.moved == 0 ? 0 : one_by_one();
  }
  using Motion = internal::Bulk_motion<Core, Motion_statistics>;
  Motion motion(core(), flips_, motion_statistics_);
  motion.read_targets(first, last);
  const typename Motion::Outcome outcome = motion.run();
  motion.unnumber();
  if (outcome == Motion::Outcome::nothing_moved) return 0;
  if (outcome == Motion::Outcome::stuck) {
    const std::size_t nv = motion.vertices().size();
    try {
      if (motion_statistics_.moved * 16 > nv &&
          rebuild_keeping_vertices(motion.vertices(), motion.new_points(), motion.moved(), motion.rank())) {
        flips_.forget(); // the cells were discarded
        motion_statistics_.rebuilt = true;
        return motion_statistics_.moved;
      }
    } catch (...) {
      motion.restore();
      throw;
    }
    motion.restore();
  }
  if (outcome != Motion::Outcome::done) {
    motion_statistics_.undone = outcome != Motion::Outcome::unpackable;
    motion.listed_in_order(motion.moved(), moves);
    return one_by_one();
  }
  grid_.renote(tds_.vertices_begin(), tds_.vertices_end());
  forget_hints();
  std::vector<std::pair<Vertex_handle, Point>> rest; // the vertices still held back
  motion.listed_in_order(motion.held(), rest);
  motion_statistics_.one_by_one = size_type(rest.size());
  move_one_by_one(rest);
  return motion_statistics_.one_by_one;
}

} // namespace p3dt

#endif // P3DT_INTERNAL_PERIODIC_3_DELAUNAY_TRIANGULATION_3_DYNAMIC_H
