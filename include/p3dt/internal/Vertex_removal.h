// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// Removal of one stored vertex x (an original in 1 sheet, one copy in the covering):
//  1. gather the star of x and its link, each link vertex u with its lift r_u relative to x
//     (x at lift 0). In a simplicial complex — the covering always (Lemma 3), 1 sheet by
//     Theorem 2 — the star is a ball and each link vertex appears once, with one lift;
//  2. triangulate the lifted link points p_u + r_u∘c with CGAL's Delaunay_triangulation_3 over
//     Hole_traits: exact lifted predicates, ties broken by p3dt's perturbation order;
//  3. keep its cells whose perturbed circumsphere contains x: they tile exactly the hole (they
//     are the conflict region of x in DT(link), which is the star of x) and are the cells of
//     the Delaunay triangulation of the remaining points there;
//  4. create them in the data structure (offsets from the lifts), with their long edges, glued
//     to each other as in the small triangulation and, from their side only, to the outside
//     across the hole's boundary facets;
//  5. wire them in: the outside cells' links and the link vertices' cells, under the journal;
//     the star (and x) are kept, detached, until the caller commits or undoes.
// Steps 1-4 do everything that can throw (allocations, exact predicates) and change nothing
// the triangulation holds, only marks that are cleared on failure; step 5 cannot throw. The
// covering's long-edge total follows through count_cell() / cell_deleted(). In 1 sheet the new
// edges may break the simplicial-complex property: link_is_simplicial() tells, and the caller
// then undoes and goes back to the covering.
#ifndef P3DT_INTERNAL_VERTEX_REMOVAL_H
#define P3DT_INTERNAL_VERTEX_REMOVAL_H

#include <p3dt/internal/Hole_traits.h>
#include <p3dt/internal/Offset_arithmetic.h>
#include <p3dt/internal/Simplicial_complex_test.h>
#include <p3dt/internal/Tds_journal.h>

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_data_structure_3.h>
#include <CGAL/Triangulation_vertex_base_3.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

namespace p3dt {
namespace internal {

/// Over the engine's Triangulation_core `Core`.
template <class Core>
class Vertex_removal {
public:
  using Tds = typename Core::Tds;
  using Vertex_handle = typename Tds::Vertex_handle;
  using Cell_handle = typename Tds::Cell_handle;
  using K = typename Core::Geom_traits::Kernel;
  using Traits = Hole_traits<K>;
  using Hole_tds = CGAL::Triangulation_data_structure_3<CGAL::Triangulation_vertex_base_3<Traits>,
                                                        CGAL::Triangulation_cell_base_with_info_3<int, Traits>>;
  using Hole_dt = CGAL::Delaunay_triangulation_3<Traits, Hole_tds>;
  using Journal = Tds_journal<Vertex_handle, Cell_handle>;

  Vertex_removal() = default;
  // Buffers only: a copy starts empty.
  Vertex_removal(const Vertex_removal&) {}
  Vertex_removal& operator=(const Vertex_removal&) { return *this; }

  /// Removes the stored vertex x from tr under `journal`; see the file comment. Strong
  /// guarantee: if it throws, tr and the journal are as they were. x is recorded as a removed
  /// vertex (deleted by the commit) unless `keep_object`: then the caller owns it (a motion).
  /// The link vertices stay available to link_is_simplicial() until the next call.
  void remove_stored_vertex(Core& tr, Vertex_handle x, bool keep_object, Journal& journal);

  /// Theorem 2 around the link of the last removal (1 sheet): no two edges join the same two
  /// vertices with different relative lifts. All new edges join link vertices, so this is the
  /// only place a 2-cycle can appear. Reads the live cells only (it may run before the commit,
  /// and after an insertion that followed the removal); changes nothing, even if it throws.
  bool link_is_simplicial(const Core& tr);

  /// The cells the last removal created.
  const std::vector<Cell_handle>& new_cells() const { return created_; }

private:
  struct Boundary_facet {
    std::array<int, 3> key; // sorted link numbers of its vertices
    Cell_handle outside;    // the cell beyond it
    int index;              // the facet's index in `outside`
    Cell_handle inside;     // the new cell that takes the facet (step 4)
    bool operator<(const Boundary_facet& b) const { return key < b.key; }
  };

  void plan(Core& tr, Vertex_handle x);
  void gather_star_and_link(const Core& tr, Vertex_handle x, Offset& frame);
  void triangulate_link(const Core& tr, Vertex_handle x);
  void create_hole_cells(Core& tr, const Offset& frame);
  void glue_hole_cells();

  Hole_dt& hole(const Core& tr) {
    const auto& pred = tr.geom_traits().lifted_predicates();
    if (!hole_ || hole_->geom_traits().predicates().edge_lengths() != pred.edge_lengths())
      hole_ = std::make_unique<Hole_dt>(Traits(pred));
    else
      hole_->clear();
    return *hole_;
  }

  // CGAL's insertion into a small hole (at most 128 boundary facets) records the new cells'
  // edges in a thread-local table and empties it only at its end: an allocation that throws in
  // the middle (a new block of cells) would leave stale entries for every later insertion of
  // the thread, and corrupt or abort them. So the free list gets room for that many cells
  // before each insertion, and any allocation happens here. (Bigger holes take CGAL's other
  // path, which keeps no such state; a failure there only spoils this small triangulation,
  // which is then dropped.)
  static void make_room_for_a_small_hole(Hole_dt& dt) {
    constexpr std::size_t room = std::size_t(Hole_tds::maximal_nb_of_facets_of_small_hole);
    auto& cells = dt.tds().cells();
    if (cells.capacity() - cells.size() >= room) return;
    // Each spare cell takes a free slot until a new block comes: at most `room` of them.
    std::array<typename Hole_dt::Cell_handle, room> spare;
    std::size_t n = 0;
    try {
      while (cells.capacity() - cells.size() + n < room) spare[n++] = dt.tds().create_cell();
    } catch (...) {
      for (std::size_t k = 0; k < n; ++k) dt.tds().delete_cell(spare[k]);
      throw;
    }
    for (std::size_t k = 0; k < n; ++k) dt.tds().delete_cell(spare[k]);
  }

  std::unique_ptr<Hole_dt> hole_;
  std::vector<Cell_handle> star_;
  std::vector<Vertex_handle> link_;
  std::vector<Offset> link_lift_;
  std::vector<Boundary_facet> boundary_;
  std::vector<Cell_handle> created_;
  std::vector<typename Hole_dt::Cell_handle> kept_;
  Simplicial_complex_test<Vertex_handle, Cell_handle> star_test_;
};

template <class Core>
void Vertex_removal<Core>::remove_stored_vertex(Core& tr, Vertex_handle x, bool keep_object, Journal& journal) {
  star_.clear();
  link_.clear();
  link_lift_.clear();
  boundary_.clear();
  created_.clear();
  try {
    plan(tr, x);
    journal.reserve_more(created_.size(), boundary_.size(), link_.size(), star_.size());
  } catch (...) {
    for (const Cell_handle& c : star_) c->tds_data().clear();
    for (const Vertex_handle& u : link_) u->scratch() = -1;
    for (const Cell_handle& nc : created_) tr.tds().delete_cell(nc);
    created_.clear();
    hole_.reset(); // a CGAL insertion that threw may have left it half-built
    throw;
  }

  // 5. From here on nothing allocates or throws.
  for (const Boundary_facet& b : boundary_) {
    journal.relinked.push_back({b.outside, b.index, b.outside->neighbor(b.index)});
    b.outside->set_neighbor(b.index, b.inside);
  }
  for (const Vertex_handle& u : link_) {
    journal.vertex_cells.push_back({u, u->cell()});
    u->scratch() = -1;
  }
  for (const Cell_handle& nc : created_)
    for (int i = 0; i < 4; ++i) nc->vertex(i)->set_cell(nc);
  for (const Cell_handle& c : star_) {
    tr.covering().cell_deleted(c);
    journal.replaced.push_back(c);
  }
  for (const Cell_handle& nc : created_) {
    tr.covering().count_cell(nc);
    journal.created.push_back(nc);
  }
  if (!keep_object) journal.removed_vertices.push_back(x);
}

// Steps 1-4: everything that can throw. Changes only marks (the star's, cleared before the
// return; the link vertices' scratch numbers, cleared in step 5) and new cells, which are
// linked to the outside from their side only.
template <class Core>
void Vertex_removal<Core>::plan(Core& tr, Vertex_handle x) {
  Offset frame; // x's lift in the first star cell: the new cells' frame
  gather_star_and_link(tr, x, frame);
  triangulate_link(tr, x);
  create_hole_cells(tr, frame);
  glue_hole_cells();
}

// 1. The star (breadth-first over the facets through x) and the link. Each cell and vertex is
// recorded before it is marked, so that the caller can always clear the marks.
template <class Core>
void Vertex_removal<Core>::gather_star_and_link(const Core& tr, Vertex_handle x, Offset& frame) {
  star_.push_back(x->cell());
  x->cell()->tds_data().mark_in_conflict();
  for (std::size_t n = 0; n < star_.size(); ++n) {
    const Cell_handle c = star_[n];
    const int ix = c->index(x);
    const Offset kx = tr.get_offset(c, ix);
    if (n == 0) frame = kx;
    std::array<int, 3> key;
    int nk = 0;
    for (int j = 0; j < 4; ++j) {
      if (j == ix) continue;
      const Vertex_handle u = c->vertex(j);
      const Offset r = tr.get_offset(c, j) - kx;
      if (u->scratch() < 0) {
        link_.push_back(u);
        link_lift_.push_back(r);
        u->scratch() = std::int32_t(link_.size() - 1);
      } else if (link_lift_[std::size_t(u->scratch())] != r) {
        throw std::logic_error("p3dt: internal error: the star of a removed vertex is not a ball");
      }
      key[std::size_t(nk++)] = u->scratch();
      const Cell_handle nb = c->neighbor(j); // the facet opposite j contains x
      if (!nb->tds_data().is_in_conflict()) {
        star_.push_back(nb);
        nb->tds_data().mark_in_conflict();
      }
    }
    std::sort(key.begin(), key.end());
    const Cell_handle out = c->neighbor(ix);
    boundary_.push_back({key, out, out->index(c), Cell_handle()});
  }
  for (const Cell_handle& c : star_) c->tds_data().clear();
  std::sort(boundary_.begin(), boundary_.end());
}

// 2. The Delaunay triangulation of the lifted link; 3. its cells in conflict with x (at lift 0,
// perturbed): the new cells of the hole, numbered in their info (-1 for the others).
template <class Core>
void Vertex_removal<Core>::triangulate_link(const Core& tr, Vertex_handle x) {
  const auto& pred = tr.geom_traits().lifted_predicates();
  Hole_dt& dt = hole(tr);
  typename Hole_dt::Vertex_handle last;
  for (std::size_t i = 0; i < link_.size(); ++i) {
    const Hole_point<K> p{link_[i]->point(), link_lift_[i], int(i)};
    make_room_for_a_small_hole(dt);
    last = dt.insert(p, last == typename Hole_dt::Vertex_handle() ? typename Hole_dt::Cell_handle()
                                                                   : last->cell());
  }
  kept_.clear();
  const Offset zero;
  for (auto d = dt.finite_cells_begin(); d != dt.finite_cells_end(); ++d) {
    const auto& p0 = d->vertex(0)->point();
    const auto& p1 = d->vertex(1)->point();
    const auto& p2 = d->vertex(2)->point();
    const auto& p3 = d->vertex(3)->point();
    if (pred.side_of_oriented_sphere_perturbed(p0.point, p0.lift, p1.point, p1.lift, p2.point, p2.lift,
                                               p3.point, p3.lift, x->point(), zero) ==
        CGAL::ON_POSITIVE_SIDE) {
      d->info() = int(kept_.size());
      kept_.push_back(d);
    } else {
      d->info() = -1;
    }
  }
  for (auto d = dt.all_cells_begin(); d != dt.all_cells_end(); ++d)
    if (dt.is_infinite(d)) d->info() = -1;
}

// 4. The new cells: offsets from the lifts frame + r_u, split into copy and offset; their long
// edges.
template <class Core>
void Vertex_removal<Core>::create_hole_cells(Core& tr, const Offset& frame) {
  const Sheets& h = tr.covering().sheets();
  created_.reserve(kept_.size());
  for (const auto& d : kept_) {
    std::array<Vertex_handle, 4> w;
    std::array<Offset, 4> o;
    for (int i = 0; i < 4; ++i) {
      const int u = d->vertex(i)->point().index;
      w[std::size_t(i)] = link_[std::size_t(u)];
      Offset zeta;
      split(frame + link_lift_[std::size_t(u)], h, zeta, o[std::size_t(i)]);
    }
    const Cell_handle nc = tr.tds().create_cell(w[0], w[1], w[2], w[3]);
    created_.push_back(nc);
    nc->set_offsets(o);
    tr.covering().prepare_cell(tr, nc);
  }
}

// 4. (cont.) Their links to each other and to the outside, through the sorted boundary keys.
template <class Core>
void Vertex_removal<Core>::glue_hole_cells() {
  std::size_t matched = 0;
  for (std::size_t n = 0; n < kept_.size(); ++n) {
    const auto& d = kept_[n];
    const Cell_handle nc = created_[n];
    for (int i = 0; i < 4; ++i) {
      const auto nd = d->neighbor(i);
      if (nd->info() >= 0) {
        nc->set_neighbor(i, created_[std::size_t(nd->info())]);
        continue;
      }
      Boundary_facet b;
      int nk = 0;
      for (int j = 0; j < 4; ++j)
        if (j != i) b.key[std::size_t(nk++)] = d->vertex(j)->point().index;
      std::sort(b.key.begin(), b.key.end());
      const auto it = std::lower_bound(boundary_.begin(), boundary_.end(), b);
      if (it == boundary_.end() || it->key != b.key || it->inside != Cell_handle())
        throw std::logic_error("p3dt: internal error: a removal's new cells do not fit the hole");
      nc->set_neighbor(i, it->outside);
      it->inside = nc;
      ++matched;
    }
  }
  if (matched != boundary_.size())
    throw std::logic_error("p3dt: internal error: a removal's new cells do not fill the hole");
}

template <class Core>
bool Vertex_removal<Core>::link_is_simplicial(const Core& tr) {
  // Two edges between the same vertices differ by a nonzero lattice vector, so one of them is
  // at least c/2 long, and a loop at least c: with no edge of length >= c/√6 left (exact
  // counts, kept outside the guaranteed mode) there is no cycle of length 1 or 2.
  if (tr.covering().mode() == Covering_mode::one_sheet_verified && tr.covering().long_edge_incidences() == 0)
    return true;
  for (const Vertex_handle& u : link_)
    if (!star_test_.star_is_simplicial(tr, u)) return false;
  return true;
}

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_VERTEX_REMOVAL_H
