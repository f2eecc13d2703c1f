// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// Lawson's flips, for the bulk update of a 1-sheeted triangulation whose points moved
// (move_points): the cells are all positively oriented (a triangulation of the torus), some
// facets are no longer locally Delaunay; flipping them makes it Delaunay again, at a cost
// proportional to the number of flips instead of the number of points.
//
// A facet abc between the cells abcd and abce whose e lies inside the (perturbed) circumsphere
// of abcd is flipped
//  * 2→3 when the segment de crosses the triangle abc: the cells abde, bcde, cade replace them;
//  * 3→2 when de passes beyond one edge, say ab, and ab has exactly three cells abcd, abce,
//    abde: the cells acde, bcde replace them.
// Every new cell is tested positively oriented with the exact lifted predicates before
// anything changes, so the cells always tile the torus. Each flip replaces the upper side of
// the lifted five points by the lower one, so flipping ends; in 3D it may end with a facet that
// is not locally Delaunay and cannot be flipped (its flip needs a 4→4 flip or an edge of degree
// above 3): run() then returns false and the caller rebuilds or undoes.
//
// All happens in the frame of the first cell: the lift of the other cell's opposite vertex is
// carried over by frame_shift(), the new cells get their offsets from those lifts. A flip whose
// offsets would not fit the cell word, or whose surrounding cells are not all distinct (possible
// only in a projection that is not a simplicial complex), counts as unflippable.
//
// Undo without allocating: each cell a flip rebuilds (new vertices, offsets and neighbours) is
// recorded whole (vertices, neighbours, offset word) in a journal before its first change. A
// cell around the flip that only gets a new neighbour is not recorded: its old neighbour was
// rebuilt, so that neighbour's record names it, and undo() mends the link from that side (see
// mend_links()). The cells a 3→2 flip drops are kept aside (marked dead by a null vertex 0)
// instead of deleted, and the cells created are listed. commit() deletes the dead cells.
#ifndef P3DT_INTERNAL_FLIP_REPAIR_H
#define P3DT_INTERNAL_FLIP_REPAIR_H

#include <p3dt/internal/Cache_hints.h>
#include <p3dt/internal/Flat_cell_filter.h>
#include <p3dt/internal/Offset_arithmetic.h>
#include <p3dt/internal/Simplicial_complex_test.h>
#include <p3dt/internal/Tds_access.h>
#include <p3dt/internal/Tds_journal.h>

#include <CGAL/enum.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

namespace p3dt {
namespace internal {

/// Over the engine's Triangulation_core `Core`.
template <class Core>
class Flip_repair {
public:
  using Tds = typename Core::Tds;
  using Vertex_handle = typename Tds::Vertex_handle;
  using Cell_handle = typename Tds::Cell_handle;
  using Point = typename Core::Point;

  struct Statistics {
    std::size_t flips_23 = 0, flips_32 = 0;
  };

  Flip_repair() = default;
  // Buffers only: a copy starts empty.
  Flip_repair(const Flip_repair&) {}
  Flip_repair& operator=(const Flip_repair&) { return *this; }

  void start() {
    queue_.clear();
    stuck_.clear();
    journal_.clear();
    created_.clear();
    dead_.clear();
    new_edges_.clear();
    stats_ = Statistics();
    made_long_edge_ = false;
  }
  const Statistics& statistics() const { return stats_; }

  /// Records c before its caller changes its offsets, so that undo() restores it too. (A
  /// change of points is the caller's to undo, and to check: made_a_long_edge() does not know
  /// of it.)
  void will_change(Cell_handle c) {
    reserve_room(journal_, 1);
    record(c);
  }

  void push(Cell_handle c, int i) {
    queue_.emplace_back(c, i);
  }
  bool is_dead(Cell_handle c) const { return c->vertex(0) == Vertex_handle(); }

  /// Flips until every queued facet is locally Delaunay (true), or until none of the facets
  /// left can be flipped or `max_flips` flips were made (false: the triangulation is valid but
  /// not Delaunay). Exceptions (memory) leave a valid triangulation that undo() restores.
  bool run(Core& tr, std::size_t max_flips) {
    std::size_t flips = 0;
    for (;;) {
      bool progress = false;
      while (!queue_.empty()) {
        // The facets a few pops ahead, in stages, each some pops after the one before has been
        // asked for: their cell; its neighbours (a flip relinks them); the neighbours of the
        // cell across the facet; that cell's vertices (points the tests read). Most of the
        // pass's facets were found long before, and their cells have left the cache. (Inline
        // here: GCC drops a call to a member function that only prefetches, as one without
        // effects, when it does not inline it.)
        const std::size_t size = queue_.size();
        auto across = [&](std::size_t ahead) {
          const std::pair<Cell_handle, int>& g = queue_[size - 1 - ahead];
          return g.first->neighbor(g.second);
        };
        if (size > prefetch_cell) prefetch_object(queue_[size - 1 - prefetch_cell].first);
        if (size > prefetch_links) prefetch_neighbours(queue_[size - 1 - prefetch_links].first);
        if (size > prefetch_across) prefetch_neighbours(across(prefetch_across));
        if (size > prefetch_points) {
          const Cell_handle m = across(prefetch_points);
          for (int j = 0; j < 4; ++j)
            if (m->vertex(j) != Vertex_handle()) prefetch_object(m->vertex(j)); // none if dead
        }
        const std::pair<Cell_handle, int> f = queue_.back();
        queue_.pop_back();
        if (is_dead(f.first) || tr.is_locally_delaunay(f.first, f.second)) continue;
        if (!flip(tr, f.first, f.second)) {
          stuck_.push_back(f);
          continue;
        }
        progress = true;
        if (++flips > max_flips) return false;
      }
      if (stuck_.empty()) return true;
      if (!progress) return false;
      queue_.swap(stuck_); // the flips around them may have made them flippable
      stuck_.clear();
    }
  }

  /// Whether the last run() ended with facets that are not locally Delaunay and could not be
  /// flipped (rather than on its flip budget); stuck_facets() lists them (some may have died
  /// or become locally Delaunay since). The next run() tries them again after its queue.
  bool is_stuck() const { return queue_.empty() && !stuck_.empty(); }
  const std::vector<std::pair<Cell_handle, int>>& stuck_facets() const { return stuck_; }

  /// Whether an edge created by a flip closes a 1- or 2-cycle (the projection is no longer a
  /// simplicial complex): the star of one end of each new edge is tested. The moved points'
  /// old edges formed a simplicial complex, so only the new edges can.
  bool created_a_cycle(const Core& tr) {
    for (const New_edge& e : new_edges_)
      if (!star_test_.star_is_simplicial(tr, e.u)) return true;
    return false;
  }

  /// Whether an edge created since start() is long (the paper's threshold, at the points its
  /// vertices had when it was created). A 3→2 flip creates no edge and every edge of a 2→3
  /// flip's cells but the new one was an edge before, so with no long edge among the edges
  /// there were at start() and no vertex moved since, this false means none now.
  bool made_a_long_edge() const { return made_long_edge_; }

  /// Puts every recorded cell back and deletes the cells the flips created. No allocation.
  void undo(Core& tr) noexcept {
    for (const Record& r : journal_) {
      for (int j = 0; j < 4; ++j) {
        r.cell->set_vertex(j, r.vertex[std::size_t(j)]);
        r.cell->set_neighbor(j, r.neighbor[std::size_t(j)]);
      }
      r.cell->set_offset_word(r.word);
    }
    mend_links();
    for (const Cell_handle& c : created_) tr.tds().delete_cell(c);
    // The vertices' incident cells (a rare path: one pass over all cells).
    for (auto c = tr.tds().cells_begin(); c != tr.tds().cells_end(); ++c)
      for (int j = 0; j < 4; ++j) c->vertex(j)->set_cell(c);
    start();
  }

  /// Deletes the cells the 3→2 flips dropped (and not reused): the flips are final.
  void commit(Core& tr) noexcept {
    for (const Record& r : journal_)
      if (!is_dead(r.cell)) unmark(r.cell);
    commit_created_and_dead(tr);
  }

  /// Forgets everything without touching the cells (they were discarded wholesale).
  void forget() noexcept { start(); }

private:
  struct Record {
    Cell_handle cell;
    std::array<Vertex_handle, 4> vertex;
    std::array<Cell_handle, 4> neighbor;
    std::uint32_t word;
  };
  struct New_edge {
    Vertex_handle u, w;
  };

  // A cell is recorded once, before its first change: bit 31 of its word (a flag: outside the
  // offsets and the long-edge mask, kept by set_offsets) says it was, so that every record holds
  // the cell as it was at start(). Created cells carry the bit from the start (no record).
  static constexpr std::uint32_t recorded_bit = std::uint32_t(1) << 31;
  static_assert((cell_flags_field() & recorded_bit) != 0, "the recorded bit is not a flag");
  static void mark(Cell_handle c) { c->set_offset_word(c->offset_word() | recorded_bit); }
  static void unmark(Cell_handle c) { c->set_offset_word(c->offset_word() & ~recorded_bit); }

  void commit_created_and_dead(Core& tr) noexcept {
    for (const Cell_handle& c : created_)
      if (!is_dead(c)) unmark(c);
    for (const Cell_handle& c : dead_) tr.tds().delete_cell(c);
    start();
  }

  void record(Cell_handle c) {
    if (c->offset_word() & recorded_bit) return;
    Record r;
    r.cell = c;
    for (int j = 0; j < 4; ++j) {
      r.vertex[std::size_t(j)] = c->vertex(j);
      r.neighbor[std::size_t(j)] = c->neighbor(j);
    }
    r.word = c->offset_word();
    journal_.push_back(r);
    mark(c);
  }
  // The links of the cells as they were at start(), once every record is put back. An old link
  // (y, k) <-> (z, m) that changed was first changed by a flip that rebuilt y or z, recorded
  // just before with the other as its neighbour: so the record of one side holds the link. The
  // record of the other side may hold a stray neighbour, a cell that a flip linked there before
  // the cell was recorded: either a created cell (it still carries the recorded bit, which the
  // old words lack) or an old cell, which holds the facet's three vertices only if it is the
  // old neighbour itself (the old triangulation is a simplicial complex: a triple of vertices
  // spans at most one facet). So each recorded cell y sets the link back to y on each
  // neighbour that is old and holds the facet; a stray neighbour is skipped, and the record
  // of y's true neighbour sets y's link.
  void mend_links() noexcept {
    for (const Record& r : journal_) {
      const Cell_handle y = r.cell;
      for (int k = 0; k < 4; ++k) {
        const Cell_handle z = y->neighbor(k);
        if (z->offset_word() & recorded_bit) continue; // created: deleted next
        int m = -1, shared = 0;
        for (int j = 0; j < 4; ++j) {
          const Vertex_handle w = z->vertex(j);
          if (w != y->vertex(k) && y->has_vertex(w))
            ++shared;
          else
            m = j;
        }
        if (shared == 3) z->set_neighbor(m, y);
      }
    }
  }
  // Room for one more flip in every buffer, so that recording it cannot throw.
  void make_room() {
    reserve_room(journal_, 3); // at most three cells are rebuilt
    reserve_room(queue_, 6);
    reserve_room(created_, 1);
    reserve_room(new_edges_, 1);
    reserve_room(dead_, 1);
  }

  static bool all_distinct(const std::array<Cell_handle, 9>& c, std::size_t n) {
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n; ++b)
        if (c[a] == c[b]) return false;
    return true;
  }

  // A facet on the outside of a flip's new cells, tested at once, while both cells are in the
  // cache (the mirror index is known): only a facet that is not locally Delaunay is queued
  // (and tested again when it is taken, as flips in between may have changed it). A locally
  // Delaunay facet stays so until one of its two cells changes, and every flip tests the
  // outer facets of the cells it makes; the caller queues the facets around a point it moves.
  // (The test may throw, as an exact predicate allocates: the flip is complete by then.)
  void push_if_bad(const Core& tr, Cell_handle c, int i, Cell_handle n, int mi) {
    if (!tr.is_locally_delaunay(c, i, n, mi)) push(c, i);
  }

  // The flip of the facet i of c, if one applies (false: nothing changed).
  bool flip(Core& tr, Cell_handle c, int i) {
    const auto& pred = tr.geom_traits().lifted_predicates();
    const Cell_handle n = c->neighbor(i);
    const int mi = mirror_index(n, c);
    const Vertex_handle e = n->vertex(mi);
    if (e == c->vertex(i)) return false; // d and e the same vertex: the new edge would be a loop
    std::array<Offset, 4> k;
    std::array<const Point*, 4> p;
    for (int j = 0; j < 4; ++j) {
      k[std::size_t(j)] = tr.get_offset(c, j);
      p[std::size_t(j)] = &c->vertex(j)->point();
    }
    const Offset ke = tr.get_offset(n, mi) - tr.frame_shift(c, i, n);
    // o[j]: the orientation of c with its vertex j replaced by e (j on the facet). For doubles
    // and cells that do not wrap (all lifts zero), one filter gives the three at once; the
    // exact predicate decides what it cannot.
    std::array<int, 4> filtered = {0, 0, 0, 0};
    if constexpr (std::is_same<typename Core::FT, double>::value)
      if (((c->offset_word() | n->offset_word()) & cell_offsets_field()) == 0)
        filtered = filtered_orientations_with_apex(p, e->point(), i);
    auto exact = [&](int j) {
      std::array<const Point*, 4> q = p;
      std::array<Offset, 4> kq = k;
      q[std::size_t(j)] = &e->point();
      kq[std::size_t(j)] = ke;
      return pred.orientation(*q[0], kq[0], *q[1], kq[1], *q[2], kq[2], *q[3], kq[3]);
    };
    int negative = -1, negatives = 0;
    for (int j = 0; j < 4; ++j) {
      if (j == i) continue;
      const CGAL::Orientation o = filtered[std::size_t(j)] != 0 ? CGAL::Orientation(filtered[std::size_t(j)]) : exact(j);
      if (o == CGAL::COPLANAR) return false; // a 4→4 or degenerate flip
      if (o == CGAL::NEGATIVE) {
        negative = j;
        ++negatives;
      }
    }
    if (negatives == 0) return flip_23(tr, c, i, n, k, ke);
    if (negatives == 1) return flip_32(tr, c, i, n, negative, k, ke);
    return false;
  }

  // c = (.., d at i, ..), n across facet i with e: three cells c[f := e], f on the facet.
  bool flip_23(Core& tr, Cell_handle c, int i, Cell_handle n, const std::array<Offset, 4>& k,
               const Offset& ke) {
    std::array<int, 3> f;
    for (int j = 0, t = 0; j < 4; ++j)
      if (j != i) f[std::size_t(t++)] = j;
    std::array<Vertex_handle, 4> v;
    for (int j = 0; j < 4; ++j) v[std::size_t(j)] = c->vertex(j);
    const Vertex_handle e = n->vertex(mirror_index(n, c));
    std::array<Cell_handle, 3> out_c, out_n; // across c's facet opposite f[t], n's facet opposite f[t]
    std::array<int, 3> mirror_c, mirror_n;
    std::array<Cell_handle, 9> all;
    all[0] = c;
    all[1] = n;
    for (std::size_t t = 0; t < 3; ++t) {
      out_c[t] = c->neighbor(f[t]);
      out_n[t] = n->neighbor(vertex_index(n, v[std::size_t(f[t])]));
      all[2 + 2 * t] = out_c[t];
      all[3 + 2 * t] = out_n[t];
    }
    if (!all_distinct(all, 8)) return false;
    std::array<std::array<Offset, 4>, 3> kt;
    for (std::size_t t = 0; t < 3; ++t) {
      kt[t] = k;
      kt[t][std::size_t(f[t])] = ke;
      if (!fits_normalized(kt[t])) return false;
    }
    for (std::size_t t = 0; t < 3; ++t) {
      mirror_c[t] = mirror_index(out_c[t], c);
      mirror_n[t] = mirror_index(out_n[t], n);
    }
    // Everything that may throw, then the changes.
    made_long_edge_ = made_long_edge_ || tr.geom_traits().lifted_predicates().is_long_edge(
                                             v[std::size_t(i)]->point(), k[std::size_t(i)], e->point(), ke);
    make_room();
    Cell_handle third;
    if (!dead_.empty()) {
      third = dead_.back();
      dead_.pop_back();
    } else {
      third = tr.tds().create_cell();
      mark(third);
      created_.push_back(third);
    }
    record(third);
    for (const Cell_handle& x : {c, n}) record(x);
    const std::array<Cell_handle, 3> T = {c, n, third};
    for (std::size_t t = 0; t < 3; ++t) {
      const Cell_handle x = T[t];
      for (int j = 0; j < 4; ++j) x->set_vertex(j, v[std::size_t(j)]);
      x->set_vertex(f[t], e);
      x->set_offsets(kt[t]);
      x->set_neighbor(i, out_n[t]);
      x->set_neighbor(f[t], out_c[t]);
      for (std::size_t u = 0; u < 3; ++u)
        if (u != t) x->set_neighbor(f[u], T[u]);
      out_c[t]->set_neighbor(mirror_c[t], x);
      out_n[t]->set_neighbor(mirror_n[t], x);
    }
    v[std::size_t(i)]->set_cell(c);
    e->set_cell(c);
    for (std::size_t t = 0; t < 3; ++t) v[std::size_t(f[t])]->set_cell(T[(t + 1) % 3]);
    new_edges_.push_back({v[std::size_t(i)], e});
    for (std::size_t t = 0; t < 3; ++t) {
      push_if_bad(tr, T[t], i, out_n[t], mirror_n[t]);
      push_if_bad(tr, T[t], f[t], out_c[t], mirror_c[t]);
    }
    ++stats_.flips_23;
    return true;
  }

  // e beyond the edge (f_k, f_l) of the facet, opposite f_0 = `j0`: if that edge has exactly the
  // three cells c, n and c3 = (d, f_k, f_l, e), they become c[f_k := e] and c[f_l := e].
  bool flip_32(Core& tr, Cell_handle c, int i, Cell_handle n, int j0, const std::array<Offset, 4>& k,
               const Offset& ke) {
    const Cell_handle c3 = c->neighbor(j0);
    if (c3 == n || c3 == c) return false;
    const int m3 = mirror_index(c3, c);
    const Vertex_handle e = n->vertex(mirror_index(n, c));
    if (c3->vertex(m3) != e || tr.get_offset(c3, m3) - tr.frame_shift(c, j0, c3) != ke) return false;
    std::array<Vertex_handle, 4> v;
    for (int j = 0; j < 4; ++j) v[std::size_t(j)] = c->vertex(j);
    if (n->neighbor(vertex_index(n, v[std::size_t(j0)])) != c3) return false; // the edge has more cells
    std::array<int, 2> g; // f_k, f_l
    for (int j = 0, t = 0; j < 4; ++j)
      if (j != i && j != j0) g[std::size_t(t++)] = j;
    // New cell U_t = c[g[t] := e]. Across its slot g[t]: c's facet opposite g[t]; across slot i:
    // n's facet opposite g[t]; across slot j0: c3's facet opposite g[t]; across the other g: U.
    std::array<Cell_handle, 2> out_c, out_n, out_3;
    std::array<int, 2> mirror_c, mirror_n, mirror_3;
    std::array<Cell_handle, 9> all;
    all[0] = c;
    all[1] = n;
    all[2] = c3;
    for (std::size_t t = 0; t < 2; ++t) {
      const Vertex_handle w = v[std::size_t(g[t])];
      out_c[t] = c->neighbor(g[t]);
      out_n[t] = n->neighbor(vertex_index(n, w));
      out_3[t] = c3->neighbor(vertex_index(c3, w));
      all[3 + 3 * t] = out_c[t];
      all[4 + 3 * t] = out_n[t];
      all[5 + 3 * t] = out_3[t];
    }
    if (!all_distinct(all, 9)) return false;
    std::array<std::array<Offset, 4>, 2> kt;
    for (std::size_t t = 0; t < 2; ++t) {
      kt[t] = k;
      kt[t][std::size_t(g[t])] = ke;
      if (!fits_normalized(kt[t])) return false;
    }
    for (std::size_t t = 0; t < 2; ++t) {
      mirror_c[t] = mirror_index(out_c[t], c);
      mirror_n[t] = mirror_index(out_n[t], n);
      mirror_3[t] = mirror_index(out_3[t], c3);
    }
    make_room();
    for (const Cell_handle& x : {c, n, c3}) record(x);
    const std::array<Cell_handle, 2> U = {c, n};
    for (std::size_t t = 0; t < 2; ++t) {
      const Cell_handle x = U[t];
      for (int j = 0; j < 4; ++j) x->set_vertex(j, v[std::size_t(j)]);
      x->set_vertex(g[t], e);
      x->set_offsets(kt[t]);
      x->set_neighbor(g[t], out_c[t]);
      x->set_neighbor(i, out_n[t]);
      x->set_neighbor(j0, out_3[t]);
      x->set_neighbor(g[1 - t], U[1 - t]);
      out_c[t]->set_neighbor(mirror_c[t], x);
      out_n[t]->set_neighbor(mirror_n[t], x);
      out_3[t]->set_neighbor(mirror_3[t], x);
    }
    for (int j = 0; j < 4; ++j) c3->set_vertex(j, Vertex_handle()); // dead (vertex 0 tells)
    dead_.push_back(c3);
    v[std::size_t(i)]->set_cell(c);
    v[std::size_t(j0)]->set_cell(c);
    e->set_cell(c);
    v[std::size_t(g[0])]->set_cell(n); // U_0 = c lost g[0]
    v[std::size_t(g[1])]->set_cell(c);
    for (std::size_t t = 0; t < 2; ++t) {
      push_if_bad(tr, U[t], g[t], out_c[t], mirror_c[t]);
      push_if_bad(tr, U[t], i, out_n[t], mirror_n[t]);
      push_if_bad(tr, U[t], j0, out_3[t], mirror_3[t]);
    }
    ++stats_.flips_32;
    return true;
  }

  std::vector<std::pair<Cell_handle, int>> queue_, stuck_;
  // How many pops ahead run() asks for a queued facet's cell, its neighbours, the neighbours
  // of the cell across the facet, and that cell's vertices: chosen by measuring the time step's
  // flips (benchmark/results/history/timestep_series.md).
  static constexpr std::size_t prefetch_cell = 16, prefetch_links = 8, prefetch_across = 4, prefetch_points = 2;
  std::vector<Record> journal_;
  std::vector<Cell_handle> created_, dead_;
  std::vector<New_edge> new_edges_;
  Simplicial_complex_test<Vertex_handle, Cell_handle> star_test_;
  Statistics stats_;
  bool made_long_edge_ = false;
};

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_FLIP_REPAIR_H
