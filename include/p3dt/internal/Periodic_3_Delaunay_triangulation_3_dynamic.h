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
#include <iterator>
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
// v is not the last point and that q is not a vertex.
template <class Gt, class Tds_>
void Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::replace_original(Vertex_handle v, const Point* q) {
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
        return;
      }
    } catch (...) {
      undo_all();
      covering_.restore(before);
      throw;
    }
    undo_all();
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
}

// Step 1 of replace_original(), under journal_. Returns whether the result is a simplicial
// complex; the caller undoes if not.
template <class Gt, class Tds_>
bool Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::replace_in_1_sheet(Vertex_handle v, const Point* q) {
  remover_.remove_stored_vertex(*this, v, q != nullptr, journal_);
  if (q != nullptr) {
    const Cell_handle start = start_of_motion(v, *q);
    Offset kq = get_offset(start, 0);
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
  Offset kq = get_offset(start, 0) - covering_.copy_shift_of(start->vertex(0)->copy_index());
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

// Exact certificate of one cell: positive orientation and, across each facet, the opposite
// vertex outside the perturbed circumsphere. Without `all_facets`, only the facets towards a
// neighbour of higher address are tested (a full pass then tests each facet once; a facet
// skipped because its other cell fails is covered by that cell's blame, see move_points).
template <class Gt, class Tds_>
bool Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::certify_cell(Cell_handle c, bool all_facets) const {
  const auto& pred = gt_.lifted_predicates();
  const typename Gt::Kernel kernel;
  std::array<Offset, 4> k;
  for (int i = 0; i < 4; ++i) k[std::size_t(i)] = get_offset(c, i);
  const Point &p0 = c->vertex(0)->point(), &p1 = c->vertex(1)->point(), &p2 = c->vertex(2)->point(),
              &p3 = c->vertex(3)->point();
  // All lifts zero (1 sheet, a cell inside the domain): the kernel's filtered predicates.
  const bool flat = copies() == 1 && (c->offset_word() & internal::cell_offsets_field()) == 0;
  const CGAL::Orientation o = flat ? kernel.orientation_3_object()(p0, p1, p2, p3)
                                   : pred.orientation(p0, k[0], p1, k[1], p2, k[2], p3, k[3]);
  if (o != CGAL::POSITIVE) return false;
  for (int i = 0; i < 4; ++i) {
    const Cell_handle n = c->neighbor(i);
    if (!all_facets && !std::less<const Cell*>()(&*c, &*n)) continue;
    const int mi = n->index(c);
    if (flat && (n->offset_word() & internal::cell_offsets_field()) == 0) {
      const CGAL::Oriented_side s =
          kernel.side_of_oriented_sphere_3_object()(p0, p1, p2, p3, n->vertex(mi)->point());
      if (s == CGAL::ON_NEGATIVE_SIDE) continue;
      if (s == CGAL::ON_POSITIVE_SIDE) return false;
    }
    const Offset km = get_offset(n, mi) - frame_shift(c, i, n);
    if (pred.side_of_oriented_sphere_perturbed(p0, k[0], p1, k[1], p2, k[2], p3, k[3],
                                               n->vertex(mi)->point(), km) != CGAL::ON_NEGATIVE_SIDE)
      return false;
  }
  return true;
}

// The fallback of the bulk update when many vertices fail their certificates: the Delaunay
// triangulation of the new points is built from scratch (range insertion) in a scratch
// triangulation, whose cells are then moved into this one (an O(1) swap of the cell
// containers) and rewired to the old vertex objects, so that handles and info survive. Two
// vertices moved to the same point merge (the later one is deleted, as in move_point). Gives up
// (returns false, nothing changed) if the rebuilt triangulation is not 1-sheeted.
template <class Gt, class Tds_>
bool Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::rebuild_keeping_vertices(
    const std::vector<Vertex_handle>& verts, const std::vector<Point>& new_point) {
  Self fresh(gt_);
  fresh.insert(new_point.begin(), new_point.end());
  if (!fresh.is_1_cover() || fresh.number_of_vertices() == 0) return false;
  // Match fresh vertices to old ones by their point.
  std::vector<std::size_t> order(verts.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return new_point[a] < new_point[b]; });
  std::vector<Vertex_handle> fv;
  for (auto v = fresh.tds_.vertices_begin(); v != fresh.tds_.vertices_end(); ++v) fv.push_back(v);
  std::sort(fv.begin(), fv.end(), [](const Vertex_handle& a, const Vertex_handle& b) { return a->point() < b->point(); });
  std::vector<Vertex_handle> merged;
  std::size_t k = 0;
  for (std::size_t r = 0; r < order.size(); ++r) {
    const std::size_t i = order[r];
    const Vertex_handle v = verts[i];
    if (r > 0 && new_point[i] == new_point[order[r - 1]]) {
      merged.push_back(v);
      continue;
    }
    while (k < fv.size() && fv[k]->point() < new_point[i]) ++k; // cannot happen; kept for safety
    if (k == fv.size() || !(fv[k]->point() == new_point[i]))
      throw std::logic_error("p3dt: internal error: a rebuilt vertex was not found");
    fv[k]->scratch() = std::int32_t(i);
    v->set_point(new_point[i]);
    ++k;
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
  covering_ = fresh.covering_;
  next_projection_test_ = fresh.next_projection_test_;
  refill_grid();
  forget_hints();
  return true;
}

// The bulk update. In 1 sheet:
//  1. check every new point (wrapped into the domain); choose for each vertex the lift of its
//     new position nearest to the old one (the motion in the universal cover);
//  2. move every point in place: new coordinates, cell offsets shifted by the lift change;
//  3. certify every cell (certify_cell). The combinatorics did not change, so the projection is
//     still a simplicial complex; the stored cells, moved continuously, still map onto the torus
//     with degree 1, so positively oriented cells tile it and locally Delaunay facets make it
//     the Delaunay triangulation;
//  4. move the vertices of failing cells back to their old positions, recertify around them,
//     repeat (the old triangulation is valid, so this ends);
//  5. move the vertices moved back with move_point(), one by one.
// When more than 1/50 of a sample of the cells, or more than 1/8 of the vertices, fail at step
// 3, the repair would cost more than a rebuild: rebuild_keeping_vertices() takes over.
// In the covering (rare: few points), or when an offset would leave the packable range, every
// vertex goes through move_point().
template <class Gt, class Tds_>
template <class InputIterator>
typename Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::size_type
Periodic_3_Delaunay_triangulation_3<Gt, Tds_>::move_points(InputIterator first, InputIterator last) {
  std::vector<std::pair<Vertex_handle, Point>> moves;
  for (; first != last; ++first)
    moves.emplace_back(original(Vertex_handle(first->first)), canonicalize_point(first->second));
  if (moves.empty()) return 0;
  auto one_by_one = [&]() {
    for (const auto& m : moves) move_point(m.first, m.second);
    if (number_of_vertices() != 0 && !is_1_cover()) covering_.try_convert_to_1_sheet(*this);
    return size_type(moves.size());
  };
  if (!is_1_cover()) return one_by_one();

  // Number the vertices (scratch); per vertex the old point, the new one and the lift change.
  std::vector<Vertex_handle> verts;
  for (auto it = tds_.vertices_begin(); it != tds_.vertices_end(); ++it) {
    it->scratch() = std::int32_t(verts.size());
    verts.push_back(it);
  }
  const std::size_t nv = verts.size();
  std::vector<Point> old_point(nv), new_point(nv);
  std::vector<Offset> shift(nv);
  std::vector<char> moved(nv, 0);
  for (std::size_t i = 0; i < nv; ++i) old_point[i] = new_point[i] = verts[i]->point();
  for (const auto& m : moves) {
    const std::size_t i = std::size_t(m.first->scratch());
    new_point[i] = m.second;
    moved[i] = !(m.second == old_point[i]);
    Offset s;
    for (int a = 0; a < 3; ++a) {
      const double c = CGAL::to_double(domain().max_coord(a) - domain().min_coord(a));
      s[a] = int(std::lround(CGAL::to_double(old_point[i][a] - m.second[a]) / c)); // a heuristic only
    }
    shift[i] = moved[i] ? s : Offset();
  }
  if (std::find(moved.begin(), moved.end(), char(1)) == moved.end()) {
    for (const Vertex_handle& v : verts) v->scratch() = -1;
    return 0; // nothing moves
  }
  auto shifted = [&](Cell_handle c, std::array<Offset, 4>& o) {
    for (int j = 0; j < 4; ++j) o[std::size_t(j)] = c->offset(j) + shift[std::size_t(c->vertex(j)->scratch())];
    const Offset lo = internal::min_offset(internal::min_offset(o[0], o[1]), internal::min_offset(o[2], o[3]));
    for (Offset& x : o)
      if (!internal::fits_cell_offset(x - lo)) return false;
    return true;
  };
  std::array<Offset, 4> o;
  for (auto c = tds_.cells_begin(); c != tds_.cells_end(); ++c)
    if (!shifted(c, o)) {
      for (const Vertex_handle& v : verts) v->scratch() = -1;
      return one_by_one();
    }

  // 2. Everything in place.
  for (std::size_t i = 0; i < nv; ++i)
    if (moved[i]) verts[i]->set_point(new_point[i]);
  for (auto c = tds_.cells_begin(); c != tds_.cells_end(); ++c) {
    shifted(c, o);
    c->set_offsets(o);
  }

  const size_type n_moved = size_type(std::count(moved.begin(), moved.end(), char(1)));
  // A sample of one cell in eight first: when many fail, the full pass and the repair would
  // cost more than a rebuild.
  std::size_t sampled = 0, failed = 0, index = 0;
  for (auto c = tds_.cells_begin(); c != tds_.cells_end(); ++c, ++index)
    if ((index & 7u) == 0) {
      ++sampled;
      if (!certify_cell(c, true)) ++failed;
    }
  if (failed * 50 > sampled && rebuild_keeping_vertices(verts, new_point)) return n_moved;

  // 3-4. Certify; move back the vertices of failing cells until everything holds.
  std::vector<std::size_t> back;
  std::vector<char> at_old(nv, 0);
  auto blame = [&](Cell_handle c) {
    for (int j = 0; j < 4; ++j) {
      const std::size_t i = std::size_t(c->vertex(j)->scratch());
      if (moved[i] && !at_old[i]) {
        at_old[i] = 1;
        back.push_back(i);
      }
      // The opposite vertices of c's facets take part in its certificate too.
      const Cell_handle n = c->neighbor(j);
      const std::size_t m = std::size_t(n->vertex(n->index(c))->scratch());
      if (moved[m] && !at_old[m]) {
        at_old[m] = 1;
        back.push_back(m);
      }
    }
  };
  for (auto c = tds_.cells_begin(); c != tds_.cells_end(); ++c)
    if (!certify_cell(c, false)) blame(c);
  if (back.size() * 8 > nv && rebuild_keeping_vertices(verts, new_point)) return n_moved;
  std::vector<Cell_handle> around;
  std::vector<std::size_t> batch;
  while (!back.empty()) {
    batch.swap(back);
    back.clear();
    around.clear();
    for (std::size_t i : batch) {
      const Vertex_handle v = verts[i];
      const Offset s = shift[i];
      std::vector<Cell_handle> star;
      tds_.incident_cells(v, std::back_inserter(star));
      for (const Cell_handle& c : star) {
        for (int j = 0; j < 4; ++j) o[std::size_t(j)] = c->offset(j);
        o[std::size_t(c->index(v))] -= s;
        c->set_offsets(o);
        around.push_back(c);
      }
      v->set_point(old_point[i]);
      shift[i] = Offset();
    }
    // Recertify the cells around the moved-back vertices and their neighbours (whose facet
    // tests involve them).
    const std::size_t n_around = around.size();
    for (std::size_t a = 0; a < n_around; ++a)
      for (int j = 0; j < 4; ++j) around.push_back(around[a]->neighbor(j));
    for (const Cell_handle& c : around)
      if (!certify_cell(c, true)) blame(c);
  }
  for (const Vertex_handle& v : verts) v->scratch() = -1;

  // The geometry changed: count long edges again, insertions are checked from now on.
  covering_.leave_guarantee(*this, true);
  refill_grid();
  forget_hints();

  // 5. The rest one by one.
  size_type repaired = 0;
  for (std::size_t i = 0; i < nv; ++i) {
    if (!at_old[i]) continue;
    ++repaired;
    move_point(verts[i], new_point[i]);
  }
  return repaired;
}

} // namespace p3dt

#endif // P3DT_INTERNAL_PERIODIC_3_DELAUNAY_TRIANGULATION_3_DYNAMIC_H
