// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// The Bowyer–Watson step on a Triangulation_core: the conflict region of a point at a lift
// (find_conflicts), then its replacement by the star of the new vertex (fill_hole), with the
// journal that lets a sequence of such steps be undone. A Star_builder owns its scratch
// buffers and its journal, so that each worker has its own; between two calls it holds no
// marks on cells or vertices.
#ifndef P3DT_INTERNAL_STAR_BUILDER_H
#define P3DT_INTERNAL_STAR_BUILDER_H

#include <p3dt/internal/Cache_hints.h>
#include <p3dt/internal/Offset_arithmetic.h>
#include <p3dt/internal/Simplicial_complex_test.h>
#include <p3dt/internal/Tds_access.h>
#include <p3dt/internal/Tds_journal.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace p3dt {
namespace internal {

template <class Core>
class Star_builder {
public:
  using Vertex_handle = typename Core::Vertex_handle;
  using Cell_handle = typename Core::Cell_handle;
  using Point = typename Core::Point;
  using Journal = Tds_journal<Vertex_handle, Cell_handle>;

  Star_builder() = default;
  // Buffers only: a copy starts empty.
  Star_builder(const Star_builder&) {}
  Star_builder& operator=(const Star_builder&) { return *this; }

  /// Marks the conflict region of q at lift kq0 in c0's frame, grown from c0. With `check`
  /// (a 1-sheet triangulation without the guarantee), also verifies that the region lifts to
  /// the universal cover without overlapping its own translates, and that the star to be is
  /// simplicial (Simplicial_complex_test); returns false, marks cleared, when it is not. If a
  /// predicate or an allocation throws, the marks are cleared. The region and the cells
  /// around it must be cells that `admit` accepts (c0 is, by the caller's walk); false, marks
  /// cleared, when one is not.
  template <class Admit = Admit_all>
  bool find_conflicts(const Core& core, Cell_handle c0, const Point& q, const Offset& kq0, bool check,
                      const Admit& admit = Admit());

  /// Replaces the marked conflict region by the star of a new vertex at q (copy `copy`, linked
  /// to `original`), and returns it. With a journal, the replaced cells are kept detached and
  /// every changed link recorded (undo() puts them back); with `reuse` (a motion, under a
  /// journal) the new vertex is that object. Strong guarantee: if it throws, nothing changed.
  Vertex_handle fill_hole(Core& core, const Point& q, int copy, Vertex_handle original, bool journalled,
                          Vertex_handle reuse = Vertex_handle());

  Journal& journal() { return journal_; }
  /// Puts back what the journalled steps changed, newest first.
  void undo(Core& core) noexcept;
  /// Deletes what the journalled steps took out.
  void commit(Core& core) noexcept;
  /// The copies of the point being inserted in the covering (the caller's buffer).
  std::vector<Vertex_handle>& new_copies() { return new_copies_; }

private:
  struct Boundary_facet {
    Cell_handle cell;  // in conflict
    int index;         // its neighbour there is not
    Offset query_lift; // the new point's lift in the frame of `cell`
  };
  struct Edge_slot {
    std::uint32_t stamp = 0;
    int index = 0;
    Cell_handle cell;
  };

  void start_region(Cell_handle c0, const Offset& kq0);
  template <class Admit>
  bool grow_region(const Core& core, const Point& q, bool check, const Admit& admit);
  bool star_is_simplicial();
  void clear_conflict_marks() noexcept;
  void prepare_star(Core& core, const Point& q, int copy, Vertex_handle original, bool journalled,
                    Vertex_handle reuse, Vertex_handle& v);
  void number_hole_vertices();
  void wire_star(Core& core, Vertex_handle v, bool journalled) noexcept;
  void link_new_cells() noexcept;

  std::vector<Cell_handle> conflicts_;
  std::vector<Offset> conflict_lift_; // the query's lift in each conflict cell's frame
  std::vector<Cell_handle> boundary_cells_;
  std::vector<Offset> boundary_lift_;
  std::vector<Boundary_facet> boundary_;
  std::vector<Cell_handle> new_cells_;
  Simplicial_complex_test<Vertex_handle, Cell_handle> star_test_;
  std::vector<Vertex_handle> hole_vertices_; // the boundary vertices of the current hole
  std::vector<Edge_slot> edge_slots_;        // their edges, stamped by insertion
  std::uint32_t edge_stamp_ = 0;
  std::vector<Vertex_handle> new_copies_;
  Journal journal_;
};

template <class Core>
template <class Admit>
bool Star_builder<Core>::find_conflicts(const Core& core, Cell_handle c0, const Point& q, const Offset& kq0,
                                        bool check, const Admit& admit) {
  bool ok = true;
  // Every cell is recorded before it is marked, so that the marks can always be cleared.
  try {
    start_region(c0, kq0);
    ok = grow_region(core, q, check, admit) && (!check || star_is_simplicial());
  } catch (...) {
    clear_conflict_marks();
    throw;
  }
  if (!ok) clear_conflict_marks();
  return ok;
}

template <class Core>
void Star_builder<Core>::start_region(Cell_handle c0, const Offset& kq0) {
  conflicts_.clear();
  conflict_lift_.clear();
  boundary_cells_.clear();
  boundary_lift_.clear();
  boundary_.clear();
  conflicts_.push_back(c0);
  conflict_lift_.push_back(kq0);
  c0->tds_data().mark_in_conflict();
  prefetch_neighbours(c0);
}

// Breadth-first over the cells in conflict; false when `check` finds a cell reached at two
// different lifts (the region overlaps a translate of itself), or when a neighbour of the region
// (in it, or outside it, to be relinked) is not admitted: tested before its marks are read.
template <class Core>
template <class Admit>
bool Star_builder<Core>::grow_region(const Core& core, const Point& q, bool check, const Admit& admit) {
  // The recorded lift of a cell already reached; only the check asks, and a conflict region has
  // a few dozen cells, so a linear search beats a per-cell index field.
  auto recorded = [](const std::vector<Cell_handle>& cells, const std::vector<Offset>& lifts, Cell_handle c) {
    return lifts[std::size_t(std::find(cells.begin(), cells.end(), c) - cells.begin())];
  };
  std::size_t asked = 0; // the queued cells whose neighbours' vertices were asked for
  for (std::size_t n = 0; n < conflicts_.size(); ++n) {
    const Cell_handle c = conflicts_[n];
    const Offset kq = conflict_lift_[n];
    // The vertices of the neighbours of c and of the next queued cell: those cells were asked
    // for when queued, their vertices come in while c's tests run.
    for (; asked < conflicts_.size() && asked <= n + 1; ++asked) prefetch_neighbours_vertices(conflicts_[asked]);
    for (int i = 0; i < 4; ++i) {
      const Cell_handle nb = c->neighbor(i);
      if (!admit(nb)) return false;
      if (nb->tds_data().is_in_conflict()) {
        if (check && recorded(conflicts_, conflict_lift_, nb) != kq + core.frame_shift(c, i, nb)) return false;
        continue;
      }
      if (nb->tds_data().is_on_boundary()) {
        if (check && recorded(boundary_cells_, boundary_lift_, nb) != kq + core.frame_shift(c, i, nb)) return false;
        boundary_.push_back({c, i, kq});
        continue;
      }
      const Offset kn = kq + core.frame_shift(c, i, nb);
      if (core.in_conflict(nb, q, kn)) {
        conflicts_.push_back(nb);
        conflict_lift_.push_back(kn);
        nb->tds_data().mark_in_conflict();
        prefetch_neighbours(nb); // tested when nb's turn comes
      } else {
        boundary_cells_.push_back(nb);
        boundary_lift_.push_back(kn);
        nb->tds_data().mark_on_boundary();
        boundary_.push_back({c, i, kq});
      }
    }
  }
  return true;
}

// The star to be: each new cell's offsets must fit a cell word (always so for a cube;
// Offset_arithmetic.h), and the new vertex must be joined to each vertex by one edge only.
template <class Core>
bool Star_builder<Core>::star_is_simplicial() {
  star_test_.start();
  for (const Boundary_facet& b : boundary_) {
    std::array<Offset, 4> o;
    for (int j = 0; j < 4; ++j) o[std::size_t(j)] = j == b.index ? b.query_lift : b.cell->offset(j);
    if (!fits_normalized(o)) return false;
    // In 1 sheet a cell's stored offsets are its lifts.
    for (int j = 0; j < 4; ++j)
      if (j != b.index) star_test_.add(b.cell->vertex(j), b.cell->offset(j) - b.query_lift);
  }
  return !star_test_.has_cycle(Vertex_handle());
}

template <class Core>
void Star_builder<Core>::clear_conflict_marks() noexcept {
  for (const Cell_handle& c : conflicts_) c->tds_data().clear();
  for (const Cell_handle& c : boundary_cells_) c->tds_data().clear();
}

// Each boundary facet (c, i) gets a new cell: c with its vertex i replaced by the new one, with
// c's offsets and the new vertex's offset taken from the query's lift in c's frame. Two steps,
// for exception safety: what can throw (allocations, and the exact predicates of the long-edge
// test) builds the new vertex and cells off to the side, deleted on failure; then a step that
// cannot throw wires them in.
template <class Core>
typename Star_builder<Core>::Vertex_handle
Star_builder<Core>::fill_hole(Core& core, const Point& q, int copy, Vertex_handle original, bool journalled,
                              Vertex_handle reuse) {
  Vertex_handle v;
  new_cells_.clear();
  hole_vertices_.clear();
  try {
    prepare_star(core, q, copy, original, journalled, reuse, v);
  } catch (...) {
    for (const Cell_handle& nc : new_cells_) core.tds().delete_cell(nc);
    new_cells_.clear();
    if (v != Vertex_handle() && v != reuse) core.tds().delete_vertex(v);
    for (const Vertex_handle& u : hole_vertices_) u->scratch() = -1;
    clear_conflict_marks();
    throw;
  }
  wire_star(core, v, journalled);
  if (journalled) {
    if (v != reuse) journal_.created_vertices.push_back(v);
    journal_.created.insert(journal_.created.end(), new_cells_.begin(), new_cells_.end());
  }
  return v;
}

// Numbers the boundary vertices of the hole locally (in their scratch field), so that an edge
// of the boundary is a key into a small table. The boundary is a sphere: V = F/2 + 2.
template <class Core>
void Star_builder<Core>::number_hole_vertices() {
  hole_vertices_.reserve(boundary_.size() / 2 + 2);
  for (const Boundary_facet& b : boundary_)
    for (int j = 0; j < 4; ++j) {
      const Vertex_handle u = b.cell->vertex(j);
      if (j == b.index || u->scratch() >= 0) continue;
      hole_vertices_.push_back(u);
      u->scratch() = std::int32_t(hole_vertices_.size() - 1);
    }
  const std::size_t nh = hole_vertices_.size();
  if (edge_slots_.size() < nh * nh) {
    edge_slots_.assign(nh * nh * 2, Edge_slot());
    edge_stamp_ = 0;
  }
}

template <class Core>
void Star_builder<Core>::prepare_star(Core& core, const Point& q, int copy, Vertex_handle original,
                                      bool journalled, Vertex_handle reuse, Vertex_handle& v) {
  const Sheets& h = core.covering().sheets();
  const Offset zeta = core.covering().copy_shift_of(copy);
  const std::size_t nf = boundary_.size();
  new_cells_.reserve(nf);
  number_hole_vertices();
  if (journalled) journal_.reserve_more(nf, nf, hole_vertices_.size(), conflicts_.size());
  v = reuse != Vertex_handle() ? reuse : core.tds().create_vertex();
  v->set_point(q);
  v->set_copy_index(copy);
  v->set_original_link(original);
  const bool one_sheet = core.copies() == 1;
  for (const Boundary_facet& b : boundary_) {
    const Cell_handle c = b.cell;
    const Offset& kq = b.query_lift;
    std::uint32_t word;
    if (one_sheet && kq.is_null()) {
      // The new vertex at lift 0, the least one: c's word stays normalised (the usual case).
      word = c->offset_word() & cell_offsets_field() & ~vertex_offset_mask(b.index);
    } else {
      std::array<Offset, 4> o;
      for (int j = 0; j < 4; ++j) o[std::size_t(j)] = c->offset(j);
      Offset& oq = o[std::size_t(b.index)];
      if (one_sheet) oq = kq;
      else
        for (int a = 0; a < 3; ++a) oq[a] = (kq[a] - zeta[a]) / h[std::size_t(a)];
      word = pack_normalized(o);
    }
    // Each vertex selected, not overwritten in an array: that store, read back as a wider
    // load, stalls store forwarding.
    const int i = b.index;
    const Cell_handle nc = core.tds().create_cell(i == 0 ? v : c->vertex(0), i == 1 ? v : c->vertex(1),
                                                  i == 2 ? v : c->vertex(2), i == 3 ? v : c->vertex(3));
    new_cells_.push_back(nc);
    nc->set_offset_word(word);
    core.covering().prepare_star_cell(core, nc, c->long_edge_mask(), b.index);
  }
}

template <class Core>
void Star_builder<Core>::wire_star(Core& core, Vertex_handle v, bool journalled) noexcept {
  for (std::size_t n = 0; n < boundary_.size(); ++n) {
    const Cell_handle nc = new_cells_[n], c = boundary_[n].cell;
    const int i = boundary_[n].index;
    const Cell_handle out = c->neighbor(i);
    const int io = out->index(c);
    core.covering().count_cell(nc);
    nc->set_neighbor(i, out);
    if (journalled) journal_.relinked.push_back({out, io, c});
    out->set_neighbor(io, nc);
  }
  if (journalled)
    for (const Vertex_handle& u : hole_vertices_) journal_.vertex_cells.push_back({u, u->cell()});
  v->set_cell(new_cells_.front());
  link_new_cells();
  for (const Vertex_handle& u : hole_vertices_) u->scratch() = -1;
  for (const Cell_handle& c : conflicts_) {
    core.covering().cell_deleted(c);
    if (journalled) journal_.replaced.push_back(c);
    else core.tds().delete_cell(c);
  }
  for (const Cell_handle& c : boundary_cells_) c->tds_data().clear();
}

// Links the new cells to each other: around the new vertex, two new cells meet along each edge
// (a, b) of the hole's boundary; no walk through the old cells, no map.
template <class Core>
void Star_builder<Core>::link_new_cells() noexcept {
  const std::size_t nh = hole_vertices_.size();
  if (++edge_stamp_ == 0) { // the stamp wrapped: clear once every 2^32 insertions
    for (Edge_slot& e : edge_slots_) e.stamp = 0;
    edge_stamp_ = 1;
  }
  for (std::size_t n = 0; n < boundary_.size(); ++n) {
    const Cell_handle nc = new_cells_[n];
    const int i = boundary_[n].index;
    for (int j = 0; j < 4; ++j) {
      if (j == i) continue;
      nc->vertex(j)->set_cell(nc);
      // The facet opposite j holds v and the edge (a, b) of the two remaining vertices.
      const int ia = other_two(i, j).first, ib = other_two(i, j).second;
      std::size_t ka = std::size_t(nc->vertex(ia)->scratch()), kb = std::size_t(nc->vertex(ib)->scratch());
      if (ka > kb) std::swap(ka, kb);
      Edge_slot& e = edge_slots_[ka * nh + kb];
      if (e.stamp != edge_stamp_) {
        e.stamp = edge_stamp_;
        e.cell = nc;
        e.index = j;
      } else {
        nc->set_neighbor(j, e.cell);
        e.cell->set_neighbor(e.index, nc);
      }
    }
  }
}

// The removed vertices were never detached from the replaced cells: they come back with them.
template <class Core>
void Star_builder<Core>::undo(Core& core) noexcept {
  Journal& j = journal_;
  for (auto r = j.relinked.rbegin(); r != j.relinked.rend(); ++r) r->cell->set_neighbor(r->index, r->old);
  for (auto r = j.vertex_cells.rbegin(); r != j.vertex_cells.rend(); ++r) r->first->set_cell(r->second);
  // A cell of one copy's star may have been replaced by a later copy: it is in both lists, so
  // the replaced cells are put back before the created ones are deleted.
  for (const Cell_handle& c : j.replaced) {
    c->tds_data().clear();
    core.covering().count_cell(c);
  }
  for (const Cell_handle& c : j.created) {
    core.covering().cell_deleted(c);
    core.tds().delete_cell(c);
  }
  for (const Vertex_handle& v : j.created_vertices) core.tds().delete_vertex(v);
  j.clear();
}

template <class Core>
void Star_builder<Core>::commit(Core& core) noexcept {
  for (const Cell_handle& c : journal_.replaced) core.tds().delete_cell(c);
  for (const Vertex_handle& v : journal_.removed_vertices) core.tds().delete_vertex(v);
  journal_.clear();
}

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_STAR_BUILDER_H
