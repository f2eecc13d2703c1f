// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// Members of Periodic_3_Delaunay_triangulation_3 that remove and move points: remove(),
// move_point() and the bulk update move_points(). Included by the public header. The hole
// retriangulation itself is internal::Vertex_removal; see doc/dynamic.md for the reasoning.
#ifndef P3DT_INTERNAL_PERIODIC_3_DELAUNAY_TRIANGULATION_3_DYNAMIC_H
#define P3DT_INTERNAL_PERIODIC_3_DELAUNAY_TRIANGULATION_3_DYNAMIC_H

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
//  1. in 1 sheet: leave the guarantee (put back on failure); under journal_, remove v's vertex,
//     insert q (checked), then Theorem 2 around the removal's link; commit. If the result is
//     not a simplicial complex (or the checked insertion says so), undo, lift the
//     triangulation to the covering (strong) and go on with 2;
//  2. in the covering: under journal_, remove v's copies one after the other, insert q's copies;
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
  const Cell_handle old_cell = v->cell();
  auto undo_all = [&]() noexcept {
    undo(journal_);
    v->set_point(old_point); // a motion reused v's object
    v->set_cell(old_cell);
  };
  auto finish = [&]() noexcept {
    grid_.forget(old_point, v);
    if (q != nullptr) grid_.note(*q, v);
    commit(journal_);
  };
  forget_hints(); // no hint may lead a walk into a detached cell
  const typename internal::Covering_space<Self>::Policy_state before = covering_.policy_state();
  bool lifted = false;
  if (is_1_cover()) {
    try {
      covering_.leave_guarantee(*this, false);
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
      covering_.convert_to_covering(*this);
    } catch (...) {
      covering_.restore(before);
      throw;
    }
    lifted = true;
  }
  try {
    replace_in_covering(v, q);
  } catch (...) {
    undo_all();
    if (lifted) {
      try {
        if (covering_.try_convert_to_1_sheet(*this)) covering_.restore(before);
      } catch (const std::bad_alloc&) {
      }
    }
    throw;
  }
  finish();
  if (lifted)
    next_projection_test_ = 2 * number_of_vertices();
  else
    leave_covering_if_possible(); // to 1 sheet once no long edge is left; absorbs bad_alloc
  return true;
}

// Step 1 of replace_original(), under journal_. Returns whether the result is a simplicial
// complex; the caller undoes if not.
template <class Gt, class Tds_>
bool Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::replace_in_1_sheet(Vertex_handle v, const Point* q) {
  remover_.remove_stored_vertex(*this, v, q != nullptr, journal_);
  if (q != nullptr) {
    const Cell_handle start = start_of_motion(v, *q);
    Offset kq = lift_near(*q, 0, start, 0);
    Locate_type lt;
    int li, lj;
    const Cell_handle c = walk(*q, kq, start, lt, li, lj);
    if (lt == VERTEX) throw std::logic_error("p3dt: internal error: a moved point was found twice");
    if (!find_conflicts(c, *q, kq, covering_.checks_insertions())) return false;
    fill_hole(*q, 0, Vertex_handle(), &journal_, v);
  }
  return remover_.link_is_simplicial(*this);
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

// Step 2 of replace_original(), under journal_.
template <class Gt, class Tds_>
void Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::replace_in_covering(Vertex_handle v, const Point* q) {
  std::vector<Vertex_handle> all;
  stored_copies(v, all);
  for (const Vertex_handle& w : all) remover_.remove_stored_vertex(*this, w, q != nullptr && w == v, journal_);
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
      covering_.try_convert_to_1_sheet(*this);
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

// Whether the moved cell c is still positively oriented (exact).
template <class Gt, class Tds_>
bool Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::is_positively_oriented(Cell_handle c) const {
  return gt_.lifted_predicates().orientation(c->vertex(0)->point(), get_offset(c, 0), c->vertex(1)->point(),
                                             get_offset(c, 1), c->vertex(2)->point(), get_offset(c, 2),
                                             c->vertex(3)->point(), get_offset(c, 3)) == CGAL::POSITIVE;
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
  next_projection_test_ = fresh.next_projection_test_;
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

// The bulk update. In 1 sheet:
//  1. check every new point (wrapped into the domain); choose for each vertex the lift of its
//     new position nearest to the old one (the motion in the universal cover);
//  2. move every point in place: new coordinates, cell offsets shifted by the lift changes;
//  3. move back the vertices of the cells that are no longer positively oriented: for each
//     such cell, the first of its movers whose star stays positively oriented at its old point
//     goes back alone; where none can, the farthest goes back and, in cascade, a vertex of each
//     cell that this turns, until all are positively oriented (with every vertex back the old
//     triangulation is restored, so this ends). The stored
//     cells, moved continuously in the universal cover, still map onto the torus with degree 1,
//     and positively oriented cells of a degree-1 map tile it: a triangulation of the torus
//     with the old combinatorics;
//  4. flip the facets that are not locally (perturbed) Delaunay (Flip_repair). Once none is
//     left, the triangulation is the perturbed Delaunay triangulation of the current points. A
//     new edge may double an old one (a 2-cycle): then everything is undone and every vertex
//     moves one by one;
//  5. the vertices moved back at 3 advance towards their new points in rounds, each followed by
//     its flips; those that do not arrive go through move_point(), one by one.
// When the flips get stuck, or there are more bad facets than vertices (a rebuild is cheaper
// then), rebuild_keeping_vertices() takes over, unless fewer than one vertex in 16 moved: then
// everything is put back and those move one by one. An exception in 2-4 (memory, an exact
// predicate) puts every cell and point back before it propagates; each move of 5 is a
// move_point(). In the covering (rare: few points), or when an offset would leave the packable
// range, every vertex goes through move_point().
template <class Gt, class Tds_>
template <class InputIterator>
typename Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::size_type
Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::move_points(InputIterator first, InputIterator last) {
  motion_statistics_ = Motion_statistics();
  std::vector<std::pair<Vertex_handle, Point>> moves; // for move_one_by_one()
  auto one_by_one = [&]() {
    motion_statistics_.one_by_one = motion_statistics_.moved;
    move_one_by_one(moves);
    if (number_of_vertices() != 0 && !is_1_cover()) covering_.try_convert_to_1_sheet(*this);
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

  // Number the vertices (scratch); per vertex the old point, the new one and the lift change.
  std::vector<Vertex_handle> verts;
  verts.reserve(number_of_vertices());
  for (auto it = tds_.vertices_begin(); it != tds_.vertices_end(); ++it) verts.push_back(it);
  const std::size_t nv = verts.size();
  std::vector<Point> old_point(nv), new_point(nv);
  std::vector<Offset> shift(nv), target_shift(nv); // the lift change now, and the one wanted
  std::vector<char> moved(nv, 0), at_old(nv, 0);
  std::vector<std::size_t> rank(nv, 0); // the position of each vertex's last listing
  std::vector<std::size_t> back, batch;
  std::vector<Cell_handle> around, shifted_cells;
  for (std::size_t i = 0; i < nv; ++i) {
    verts[i]->scratch() = std::int32_t(i);
    old_point[i] = new_point[i] = verts[i]->point();
  }
  auto unnumber = [&]() noexcept {
    for (const Vertex_handle& v : verts) v->scratch() = -1;
  };
  std::array<Offset, 4> o;
  auto shifted = [&](Cell_handle c, std::array<Offset, 4>& k) {
    for (int j = 0; j < 4; ++j) k[std::size_t(j)] = c->offset(j) + shift[std::size_t(c->vertex(j)->scratch())];
    return internal::fits_normalized(k);
  };
  // Puts every cell and point back as they were, without allocating: every changed cell was
  // recorded by flips_ before its change.
  auto restore = [&]() noexcept {
    flips_.undo(*this);
    for (std::size_t i = 0; i < nv; ++i) verts[i]->set_point(old_point[i]);
  };
  // The new points, in one pass over the input (a vertex listed twice goes to its last target).
  try {
    for (std::size_t position = 0; first != last; ++first, ++position) {
      const std::int32_t i = original(Vertex_handle(first->first))->scratch();
      if (i < 0) throw std::invalid_argument("p3dt: move_points: a handle that is not a vertex of this triangulation");
      new_point[std::size_t(i)] = canonicalize_point(first->second);
      rank[std::size_t(i)] = position;
    }
  } catch (...) { // a point that is not finite, a foreign handle: nothing changed
    unnumber();
    throw;
  }
  const std::array<FT, 3>& period = gt_.lifted_predicates().edge_lengths(); // the periods
  for (std::size_t i = 0; i < nv; ++i) {
    moved[i] = !(new_point[i] == old_point[i]);
    motion_statistics_.moved += moved[i];
    if (!moved[i]) continue;
    // The lift change: a period back where the coordinate jumped by more than half a period
    // (a heuristic only; the orientations decide).
    for (int a = 0; a < 3; ++a) {
      const double d = CGAL::to_double(old_point[i][a] - new_point[i][a]);
      const double half = 0.5 * CGAL::to_double(period[std::size_t(a)]);
      shift[i][a] = target_shift[i][a] = d >= half ? 1 : (d <= -half ? -1 : 0);
    }
  }
  if (motion_statistics_.moved == 0) {
    unnumber();
    return 0;
  }
  bool in_place = false, undone = false, packable = true;
  try {
    // Only the cells around vertices that cross a face change offsets.
    for (std::size_t i = 0; i < nv; ++i)
      if (shift[i] != Offset()) internal::append_star(verts[i], shifted_cells);
    auto by_address = [](const Cell_handle& x, const Cell_handle& y) { return std::less<const Cell*>()(&*x, &*y); };
    std::sort(shifted_cells.begin(), shifted_cells.end(), by_address);
    shifted_cells.erase(std::unique(shifted_cells.begin(), shifted_cells.end()), shifted_cells.end());
    for (const Cell_handle& c : shifted_cells) packable = packable && shifted(c, o);

    if (packable) {
      // 2. Everything in place. Every change of a cell from here on is recorded first, so
      // that restore() can put the triangulation back without allocating.
      flips_.start();
      in_place = true;
      for (std::size_t i = 0; i < nv; ++i)
        if (moved[i]) verts[i]->set_point(new_point[i]);
      for (const Cell_handle& c : shifted_cells) {
        shifted(c, o);
        flips_.will_change(c);
        c->set_offsets(o);
      }

      // Moves back the vertices in `back` (and, in cascade, those of cells they turn) until
      // every cell is positively oriented again; only `mobile` vertices ever move back. With
      // every vertex back the old triangulation would be restored, so this ends.
      // A turned cell blames one vertex, the one that moved farthest (the cell is checked
      // again after that one is back, and blames the next if need be).
      std::vector<char> mobile = moved;
      std::size_t n_held = 0;
      bool hopeless = false;
      std::vector<double> travel(nv, 0.0);
      for (std::size_t i = 0; i < nv; ++i)
        if (moved[i])
          for (int a = 0; a < 3; ++a) {
            const double d = CGAL::to_double(new_point[i][a] - old_point[i][a]) +
                             double(target_shift[i][a]) * CGAL::to_double(period[std::size_t(a)]);
            travel[i] += d * d;
          }
      // The cells that blamed no vertex because all their movers were back or queued: after
      // the flips they may stay turned with every vertex back (checked after settle()).
      std::vector<Cell_handle> unblamed;
      auto can_hold = [&](std::size_t i) { return mobile[i] && !at_old[i]; };
      auto farthest = [&](std::size_t worst, Vertex_handle v) {
        const std::size_t i = std::size_t(v->scratch());
        return can_hold(i) && (worst == nv || travel[i] > travel[worst]) ? i : worst;
      };
      auto note_held = [&](std::size_t i) {
        at_old[i] = 1;
        ++n_held;
      };
      auto hold = [&](std::size_t i) {
        note_held(i);
        back.push_back(i);
      };
      auto blame = [&](Cell_handle c) {
        std::size_t worst = nv;
        for (int j = 0; j < 4; ++j) worst = farthest(worst, c->vertex(j));
        if (worst == nv) {
          unblamed.push_back(c);
          return;
        }
        hold(worst);
      };
      // The facets whose test involves v: those of its star, each once.
      auto push_star_facets = [&](Vertex_handle v, const std::vector<Cell_handle>& cells, std::size_t from) {
        for (std::size_t a = from; a < cells.size(); ++a) {
          const Cell_handle c = cells[a];
          const int iv = c->index(v);
          for (int j = 0; j < 4; ++j)
            if (j == iv || std::less<const Cell*>()(&*c, &*c->neighbor(j))) flips_.push(c, j);
        }
      };
      auto settle = [&]() {
        while (!back.empty() && !hopeless) {
          hopeless = n_held * 16 > nv; // then rebuild (below)
          batch.swap(back);
          back.clear();
          around.clear();
          for (std::size_t i : batch) {
            const Vertex_handle v = verts[i];
            const std::size_t first_cell = around.size();
            internal::append_star(v, around);
            if (shift[i] != Offset())
              for (std::size_t a = first_cell; a < around.size(); ++a) {
                const Cell_handle c = around[a];
                for (int j = 0; j < 4; ++j) o[std::size_t(j)] = c->offset(j);
                o[std::size_t(c->index(v))] -= shift[i];
                flips_.will_change(c);
                c->set_offsets(o);
              }
            v->set_point(old_point[i]);
            shift[i] = Offset();
            push_star_facets(v, around, first_cell); // tested again by the flips
          }
          for (const Cell_handle& c : around)
            if (!is_positively_oriented(c)) blame(c);
        }
        // Before any flip, a cell with every vertex back is an old cell, positively oriented;
        // after flips it may not be, and then the update cannot go on in place.
        for (const Cell_handle& c : unblamed)
          if (!hopeless && !is_positively_oriented(c)) hopeless = true;
        unblamed.clear();
      };
      // Moves vertex i to p with its lift changed by ds if its star (the cells in `star`) stays
      // positively oriented; else nothing changes.
      std::vector<Cell_handle> star;
      auto try_position = [&](std::size_t i, const Point& p, const Offset& ds) {
        const Vertex_handle v = verts[i];
        const bool relift = ds != Offset();
        if (relift)
          for (const Cell_handle& c : star) {
            for (int j = 0; j < 4; ++j) o[std::size_t(j)] = c->offset(j);
            o[std::size_t(c->index(v))] += ds;
            if (!internal::fits_normalized(o)) return false;
          }
        auto apply = [&](const Offset& d) {
          if (!relift) return;
          for (const Cell_handle& c : star) {
            for (int j = 0; j < 4; ++j) o[std::size_t(j)] = c->offset(j);
            o[std::size_t(c->index(v))] += d;
            flips_.will_change(c);
            c->set_offsets(o);
          }
        };
        const Point before = v->point();
        apply(ds);
        v->set_point(p);
        if (std::all_of(star.begin(), star.end(), [&](const Cell_handle& c) { return is_positively_oriented(c); }))
          return true;
        apply(-ds);
        v->set_point(before);
        return false;
      };
      // The flips, and when they get stuck (3D Lawson flips can), one vertex of each stuck
      // facet is held back: that changes the stuck configuration, and the flips go on. The
      // farthest mover among its five vertices whose star stays positively oriented at its old
      // point goes back alone; only when no stuck facet has one does a single farthest mover go
      // back with its cascade (as above), which may turn a cell that no vertex can set right
      // after the flips. A few tries, then the caller falls back. The vertices held back here
      // advance in the rounds below like the others.
      const std::size_t flip_budget = 8 * nv + 64;
      // Whether no cell around the vertices ever held back has a long edge. The pass saw every
      // cell with its points where they end; after it, only the vertices held back move, and
      // the flips make edges (each tested: made_a_long_edge()). So the edges to test are those
      // at a held-back vertex where it ends: at its arrival (the rounds below test its star
      // then; long_at_arrival if one was long), or, for those not arrived, here.
      bool long_at_arrival = false;
      auto no_long_edge_around_held = [&]() {
        if (long_at_arrival) return false;
        for (std::size_t i = 0; i < nv; ++i) {
          if (!at_old[i]) continue;
          star.clear();
          internal::append_star(verts[i], star);
          for (const Cell_handle& c : star)
            if (covering_.long_edge_mask(*this, c) != 0) return false;
        }
        return true;
      };
      // Whether the cell c is positively oriented with its vertex i back at its old point (and
      // the others where they are): a first test of a vertex of a turned cell, cheaper than
      // its star's.
      auto sets_right = [&](Cell_handle c, std::size_t i) {
        std::array<const Point*, 4> p;
        for (int j = 0; j < 4; ++j) {
          p[std::size_t(j)] = &c->vertex(j)->point();
          o[std::size_t(j)] = get_offset(c, j);
        }
        const std::size_t k = std::size_t(c->index(verts[i]));
        p[k] = &old_point[i];
        o[k] -= shift[i];
        return gt_.lifted_predicates().orientation(*p[0], o[0], *p[1], o[1], *p[2], o[2], *p[3], o[3]) == CGAL::POSITIVE;
      };
      // Holds back alone, at its old point, the first of the vertices given (those of a turned
      // cell, or of a stuck facet and its neighbour's opposite vertex) that can be held back
      // with its star staying positively oriented, farthest movers first: no cascade then. For
      // the vertices of a turned cell (`turned_cell`), only those that set it right can be.
      // Returns nv if one was held; else the farthest mover among them, to hold back with a
      // cascade (nv + 1: no mover).
      auto hold_alone = [&](std::initializer_list<Vertex_handle> among,
                            Cell_handle turned_cell = Cell_handle()) -> std::size_t {
        std::array<std::size_t, 5> cand{};
        std::size_t k = 0;
        for (const Vertex_handle& v : among) {
          const std::size_t i = std::size_t(v->scratch());
          if (can_hold(i) && std::find(cand.begin(), cand.begin() + k, i) == cand.begin() + k) cand[k++] = i;
        }
        for (std::size_t a = 1; a < k; ++a) // farthest first (insertion sort of at most five)
          for (std::size_t b = a; b > 0 && travel[cand[b]] > travel[cand[b - 1]]; --b) std::swap(cand[b], cand[b - 1]);
        for (std::size_t a = 0; a < k; ++a) {
          const std::size_t i = cand[a];
          if (turned_cell != Cell_handle() && !sets_right(turned_cell, i)) continue;
          star.clear();
          internal::append_star(verts[i], star);
          if (!try_position(i, old_point[i], -shift[i])) continue;
          note_held(i);
          shift[i] = Offset();
          push_star_facets(verts[i], star, 0);
          return nv;
        }
        return k == 0 ? nv + 1 : cand[0];
      };
      // The same for the stuck facet f of c.
      auto unstick = [&](Cell_handle c, int f) -> std::size_t {
        const Cell_handle n = c->neighbor(f);
        return hold_alone({n->vertex(n->index(c)), c->vertex(0), c->vertex(1), c->vertex(2), c->vertex(3)});
      };
      auto repair = [&]() {
        bool done = flips_.run(*this, flip_budget);
        for (int attempt = 0; !done && !hopeless && flips_.is_stuck() && attempt < 8; ++attempt) {
          const std::size_t held_before = n_held;
          std::size_t cascade = nv;
          for (const auto& f : flips_.stuck_facets())
            if (!flips_.is_dead(f.first)) {
              const std::size_t i = unstick(f.first, f.second);
              if (i < nv && cascade == nv) cascade = i;
            }
          if (n_held == held_before && cascade < nv) hold(cascade); // the last resort
          if (n_held == held_before) break; // every vertex of the stuck facets stays where it is
          motion_statistics_.unstuck += size_type(n_held - held_before);
          settle();
          if (hopeless) break;
          done = flips_.run(*this, flip_budget);
        }
        return done;
      };

      // 3-4. One pass over the cells: the orientation of each, and each facet once (towards the
      // neighbour of higher address). The neighbours of a cell a few steps ahead are fetched
      // into the cache meanwhile.
      // When the cells seen so far (at least 1/32 of them) promise more than four bad facets
      // per vertex or more than one turned cell per 32 vertices, the pass stops: the rebuild is
      // cheaper (doc/dynamic.md has the measurements behind these thresholds; the cascade of
      // held-back vertices roughly doubles the turned cells, and settle() stops at 1/16).
      // The pass also looks for long edges: with none before the motion (every cell's mask
      // zero) and none in the cells it sees, a long edge at the end is one that a flip created
      // (Flip_repair tests each new edge) or one at a vertex that moved after the pass (the
      // stars of the vertices ever held back are tested at the end); if neither has one, no
      // recount of all cells is needed.
      bool maybe_long = covering_.long_edge_incidences() != 0;
      constexpr bool use_filter = std::is_same<FT, double>::value;
      const auto& pred = gt_.lifted_predicates();
      internal::Flat_cell_filter filter(pred.edge_lengths());
      std::size_t bad = 0, seen = 0;
      std::vector<Cell_handle> turned; // cells no longer positively oriented
      const std::size_t n_cells = tds_.number_of_cells();
      const auto end = tds_.cells_end();
      auto ahead = tds_.cells_begin();
      for (int k = 0; k < 8 && ahead != end; ++k, ++ahead) internal::prefetch_neighbours(ahead);
      for (auto c = tds_.cells_begin(); c != end; ++c, ++seen) {
        if ((seen & 1023u) == 1023u && seen * 32 >= n_cells &&
            (bad * n_cells > 4 * nv * seen || turned.size() * 32 * n_cells > nv * seen)) {
          hopeless = true;
          break;
        }
        if (ahead != end) internal::prefetch_neighbours(ahead++);
        // Each cell goes through the filter, which shares its work between the orientation and
        // the facet tests; the exact predicates decide what it cannot. Most cells lie inside
        // the domain (all offsets zero: flat), the others are taken at their lifts.
        const bool flat = (c->offset_word() & internal::cell_offsets_field()) == 0;
        if (use_filter) {
          const std::array<const Point*, 4> p = {&c->vertex(0)->point(), &c->vertex(1)->point(),
                                                 &c->vertex(2)->point(), &c->vertex(3)->point()};
          if (flat)
            filter.set(*p[0], *p[1], *p[2], *p[3]);
          else
            filter.set(p, std::array<Offset, 4>{get_offset(c, 0), get_offset(c, 1), get_offset(c, 2), get_offset(c, 3)});
          const int s = filter.orientation();
          if (s < 0 || (s == 0 && !is_positively_oriented(c))) turned.push_back(c);
          if (!maybe_long && !pred.surely_no_long_edge_within(filter.squared_reach()))
            maybe_long = covering_.long_edge_mask(*this, c) != 0;
        } else {
          if (!is_positively_oriented(c)) turned.push_back(c);
          if (!maybe_long) maybe_long = covering_.long_edge_mask(*this, c) != 0;
        }
        // The facets towards higher addresses, as bits: a branch on each comparison would go
        // either way at random (a misprediction per cell or two, a third of the pass).
        unsigned higher = 0;
        for (int i = 0; i < 4; ++i) higher |= unsigned(std::less<const Cell*>()(&*c, &*c->neighbor(i))) << i;
        for (; higher != 0; higher &= higher - 1) {
          const int i = internal::lowest_bit(higher);
          const Cell_handle n = c->neighbor(i);
          int side = 0; // of the sphere of c, where n's opposite vertex lies (0: ask the predicate)
          if (use_filter) {
            const int mi = internal::mirror_index(n, c);
            const Point& q = n->vertex(mi)->point();
            if (flat && (n->offset_word() & internal::cell_offsets_field()) == 0)
              side = filter.side_of_oriented_sphere(q);
            else // the lift of n's vertex in c's frame
              side = filter.side_of_oriented_sphere(q, get_offset(n, mi) - frame_shift(c, i, n));
          }
          if (side > 0 || (side == 0 && !internal::Flip_repair<Self>::is_locally_delaunay(*this, c, i))) {
            flips_.push(c, i);
            ++bad;
          }
        }
      }
      // Each cell turned over gets a vertex back: alone if one can be, else it blames one (the
      // same farthest mover) and the cascade follows.
      for (const Cell_handle& c : turned) {
        if (hopeless || is_positively_oriented(c)) continue; // set right by an earlier one
        hopeless = n_held * 16 > nv;
        if (hold_alone({c->vertex(0), c->vertex(1), c->vertex(2), c->vertex(3)}, c) != nv) blame(c);
      }
      settle();
      motion_statistics_.bad_facets = size_type(bad);
      bool flipped = !hopeless && bad <= 4 * nv && n_held * 16 <= nv && repair();
      std::size_t held = std::size_t(std::count(at_old.begin(), at_old.end(), char(1)));
      motion_statistics_.held_back = size_type(held);
      // The vertices held back then advance one at a time, in rounds: each moves as far
      // towards its new point as its star allows (the whole way, or 1/2, 1/4, ... of what is
      // left while it does not cross a face), then the flips make the triangulation Delaunay
      // again (at once, while its star is in the cache). A vertex whose star stays positively
      // oriented cannot land on another vertex (the cells would overlap). Those not arrived
      // after the rounds are moved one by one.
      for (int round = 0; flipped && held != 0 && round < 16; ++round) {
        bool progress = false;
        for (std::size_t i = 0; i < nv; ++i) {
          if (!at_old[i]) continue;
          star.clear();
          internal::append_star(verts[i], star);
          bool advanced = try_position(i, new_point[i], target_shift[i]);
          if (advanced) {
            if (!maybe_long && !long_at_arrival) // its edges where they end (see above)
              for (const Cell_handle& c : star)
                if (covering_.long_edge_mask(*this, c) != 0) long_at_arrival = true;
            shift[i] = target_shift[i];
            at_old[i] = 0;
            --held;
          } else if (target_shift[i] == Offset()) { // part of the way (inside the domain)
            const Point& p = verts[i]->point();
            const Point& q = new_point[i];
            for (double t = 0.5; !advanced && t > 1.0 / 64; t /= 2) {
              const Point m(p.x() + t * (q.x() - p.x()), p.y() + t * (q.y() - p.y()), p.z() + t * (q.z() - p.z()));
              if (m == p || m == q || canonicalize_point(m) != m) continue;
              advanced = try_position(i, m, Offset());
            }
          }
          if (!advanced) continue;
          progress = true;
          push_star_facets(verts[i], star, 0);
          if (!(flipped = repair())) break; // its flips while its star is in the cache
        }
        if (!progress) break;
        held = std::size_t(std::count(at_old.begin(), at_old.end(), char(1)));
      }
      motion_statistics_.flips_23 = size_type(flips_.statistics().flips_23);
      motion_statistics_.flips_32 = size_type(flips_.statistics().flips_32);
      if (!flipped) {
        // A rebuild costs a few microseconds per point, a move_point() about ten times an
        // insertion: with few movers (a particle or two jumping far in a small set) the
        // one-by-one moves are cheaper.
        if (motion_statistics_.moved * 16 > nv && rebuild_keeping_vertices(verts, new_point, moved, rank)) { // resets the scratch numbers
          flips_.forget();                                 // the cells were discarded
          motion_statistics_.rebuilt = true;
          return motion_statistics_.moved;
        }
        restore();
        undone = motion_statistics_.undone = true;
      } else if (!maybe_long && !flips_.made_a_long_edge() && no_long_edge_around_held()) {
        // No long edge anywhere, so no 2-cycle (below); every mask stays zero.
        flips_.commit(*this);
        covering_.adopt_no_long_edges();
      } else {
        // The geometry changed: long edges counted again (checked mode from now on), computed
        // before the flips are committed so that a failure can still undo them. Without a long
        // edge there is no 2-cycle (two edges joining the same vertices differ by a nonzero
        // lattice vector, so one is at least c_min/2 long).
        std::vector<unsigned char> masks;
        masks.reserve(tds_.number_of_cells());
        bool any_long = false;
        for (auto c = tds_.cells_begin(); c != tds_.cells_end(); ++c)
          if (!flips_.is_dead(c)) {
            masks.push_back((unsigned char)(covering_.long_edge_mask(*this, c)));
            any_long = any_long || masks.back() != 0;
          }
        if (any_long && flips_.created_a_two_cycle(*this)) {
          restore();
          undone = motion_statistics_.undone = true;
        } else {
          flips_.commit(*this);
          covering_.adopt_long_edges(*this, masks);
        }
      }
    }
  } catch (...) {
    if (in_place) restore();
    unnumber();
    throw;
  }
  unnumber();
  // The movers left for move_one_by_one(), in the order they were listed.
  auto listed_in_order = [&](const std::vector<char>& which, std::vector<std::pair<Vertex_handle, Point>>& out) {
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < nv; ++i)
      if (which[i]) idx.push_back(i);
    std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return rank[a] < rank[b]; });
    for (const std::size_t i : idx) out.emplace_back(verts[i], new_point[i]);
  };
  if (!packable || undone) {
    listed_in_order(moved, moves);
    return one_by_one();
  }
  grid_.renote(tds_.vertices_begin(), tds_.vertices_end());
  forget_hints();

  // 5. The vertices moved back, one by one.
  std::vector<std::pair<Vertex_handle, Point>> rest;
  listed_in_order(at_old, rest);
  motion_statistics_.one_by_one = size_type(rest.size());
  move_one_by_one(rest);
  return motion_statistics_.one_by_one;
}

} // namespace p3dt

#endif // P3DT_INTERNAL_PERIODIC_3_DELAUNAY_TRIANGULATION_3_DYNAMIC_H
