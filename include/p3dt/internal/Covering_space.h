// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// The covering-space policy: "h sheets or 1" (h = 3×3×3 for a cube, the traits'
// covering_sheets() for a cuboid, see Covering_sheets.h). It owns the number of sheets, the long-edge
// bookkeeping of Caroli & Teillaud's Algorithm 1, the simplicial-complex test of their
// Theorem 2 and the two conversions. Insertion talks to it through prepare_star_cell(),
// count_cell(), cell_deleted(), after_insertion() and verifies_insertions(); it never asks
// which phase it is in.
//
// Modes:
//  * covering            — the h-sheeted covering (3×3×3 copies of every point for a cube,
//                          more for a cuboid); always a triangulation (the paper's Lemma 3 for
//                          a cube, the largest-empty-ball criterion for a cuboid);
//  * one_sheet_verified   — 1 sheet, reached by the simplicial-complex test while long edges
//                          remain: each insertion is verified first and, if it would break the
//                          simplicial complex, the triangulation goes back to the covering;
//  * one_sheet_guaranteed — 1 sheet with no edge of length ≥ c_min/√6 (Lemma 4, and for a
//                          cuboid Jung's theorem, doc/cuboid.md): every later insertion is safe.
#ifndef P3DT_INTERNAL_COVERING_SPACE_H
#define P3DT_INTERNAL_COVERING_SPACE_H

#include <p3dt/internal/Offset_arithmetic.h>
#include <p3dt/internal/Simplicial_complex_test.h>
#include <p3dt/internal/Tds_gluing.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <new>
#include <tuple>
#include <vector>

namespace p3dt {
namespace internal {

enum class Covering_mode : unsigned char { covering, one_sheet_verified, one_sheet_guaranteed };

/// Over the data structure `Tds_`; the members that read or change cells take the engine's
/// Triangulation_core (its data structure, predicates and originals) as `Core`.
template <class Tds_>
class Covering_space {
public:
  using Tds = Tds_;
  using Vertex_handle = typename Tds::Vertex_handle;
  using Cell_handle = typename Tds::Cell_handle;
  using Point = typename Tds::Vertex::Point;

  Covering_space() { reset(); }

  /// Back to the state of an empty triangulation: the first point starts the covering with
  /// `covering` sheets (the traits' covering_sheets()).
  void reset(const Sheets& covering = {3, 3, 3}) {
    set_sheets(covering); // may allocate, before anything changes
    mode_ = Covering_mode::covering;
    long_edges_ = 0;
    stay_verified_ = false;
    next_projection_test_ = 2;
  }

  Covering_mode mode() const { return mode_; }
  const Sheets& sheets() const { return sheets_; }
  int copies() const { return copies_; }
  bool is_1_cover() const { return mode_ != Covering_mode::covering; }
  bool verifies_insertions() const { return mode_ == Covering_mode::one_sheet_verified; }
  /// Sum over the stored cells of their number of long edges (zero iff no long edge is left).
  std::size_t long_edge_incidences() const { return long_edges_; }

  /// The lift of the vertex `v` as used by cell `c` at index `i`.
  Offset lift(Cell_handle c, int i) const {
    const Offset o = c->offset(i);
    if (copies_ == 1) return o;
    return internal::lift(zeta_[c->vertex(i)->copy_index()], o, sheets_);
  }
  const Offset& copy_shift_of(int copy) const { return zeta_[copy]; }

  template <class Core>
  void cell_created(const Core& tr, Cell_handle c) {
    if (mode_ == Covering_mode::one_sheet_guaranteed) return;
    const unsigned m = long_edge_mask(tr, c);
    c->set_long_edge_mask(m);
    long_edges_ += std::size_t(popcount6(m));
  }
  /// A new cell of a removal's hole: stores its long edges without counting them
  /// (count_cell() does), for the same reason as prepare_star_cell().
  template <class Core>
  void prepare_cell(const Core& tr, Cell_handle c) const {
    if (mode_ == Covering_mode::one_sheet_guaranteed) return;
    c->set_long_edge_mask(long_edge_mask(tr, c));
  }
  /// A cell of an insertion's star: `c` is `parent` with vertex i replaced by the new vertex,
  /// so only the three edges at i are new; the others keep the parent's verdict. Stores the
  /// cell's long edges without counting them (count_cell() does): this part may evaluate exact
  /// predicates, and so allocate, before the star is wired in.
  template <class Core>
  void prepare_star_cell(const Core& tr, Cell_handle c, unsigned parent_mask, int i) const {
    if (mode_ == Covering_mode::one_sheet_guaranteed) return;
    unsigned at_i = 0;
    for (int j = 0; j < 4; ++j)
      if (j != i) at_i |= 1u << edge_index(i, j);
    c->set_long_edge_mask((parent_mask & ~at_i) | long_edge_mask(tr, c, at_i));
  }
  /// Adds a prepared cell's long edges to the total (also for a cell put back by an undo).
  void count_cell(Cell_handle c) noexcept {
    if (mode_ == Covering_mode::one_sheet_guaranteed) return;
    long_edges_ += std::size_t(c->long_edge_count());
  }
  void cell_deleted(Cell_handle c) noexcept {
    if (mode_ == Covering_mode::one_sheet_guaranteed) return;
    long_edges_ -= std::size_t(c->long_edge_count());
  }

  /// The paper's switch, after each complete insertion of a point: once no long edge is left,
  /// the covering converts to the 1-sheeted torus (Lemma 4 guarantees every later insertion),
  /// and a verified 1-sheet triangulation becomes guaranteed. Returns true if the cells changed.
  template <class Core>
  bool after_insertion(Core& tr) {
    if (long_edges_ != 0) return false;
    if (mode_ == Covering_mode::one_sheet_verified) {
      if (!stay_verified_) mode_ = Covering_mode::one_sheet_guaranteed;
      return false;
    }
    if (mode_ == Covering_mode::covering) {
      convert_to_1_sheet(tr);
      return true;
    }
    return false;
  }

  /// After a complete insertion in the covering: the paper's switch (after_insertion()), or
  /// else the projection test of Theorem 2 each time the point count has grown by an eighth.
  /// The test reads the stored cells once and sorts the edges of the canonical ones, while a
  /// point costs 27 insertions in the covering: testing that often is O(1) amortised per point,
  /// and a set that does not meet the edge criterion soon leaves the covering at most 12.5%
  /// later than it could. An optimisation: if memory runs out, the covering (valid, unchanged)
  /// stays and a later insertion tries again.
  template <class Core>
  void after_insertion_in_covering(Core& tr) {
    try {
      if (after_insertion(tr) || mode_ != Covering_mode::covering) return;
      const std::size_t n = tr.number_of_vertices();
      if (n < next_projection_test_) return;
      next_projection_test_ = n + std::max<std::size_t>(1, n / 8);
      try_convert_to_1_sheet(tr);
    } catch (const std::bad_alloc&) {
    }
  }
  /// After a removal or a motion had to lift the triangulation into the covering (its
  /// projection was not a simplicial complex): the projection is tested again once the point
  /// count has doubled.
  void postpone_projection_test(std::size_t n) { next_projection_test_ = 2 * n; }

  /// Theorem 2 on the projection of the stored triangulation to the 1-sheeted torus: no cell
  /// uses a vertex twice (no 1-cycle) and no two edges join the same two vertices with different
  /// relative offsets (no 2-cycle), tested on the star of every original vertex
  /// (Simplicial_complex_test). In the covering every class of edges and cells at a point has a
  /// translate at its copy 0, so those stars see every cycle.
  ///
  /// The first check is exactly the theorem's hypothesis that π embeds every simplex: if a cell
  /// σ of DT(S^c) held two points x and x + t (t a nonzero lattice vector), then σ and its
  /// translate σ + t, both Delaunay cells, would meet in a common face τ (DT(S^c) is a
  /// simplicial complex, Lemma 1); τ and τ − t would both be faces of σ, so σ would have two
  /// vertices v and v − t — the same original twice. Conversely, distinct originals make π
  /// injective on σ, hence a homeomorphism onto its image.
  template <class Core>
  bool projection_is_simplicial_complex(const Core& tr) const {
    Simplicial_complex_test<Vertex_handle, Cell_handle> test;
    return test.projection_is_simplicial(tr);
  }

  /// Converts a covering whose projection is a simplicial complex to the 1-sheeted torus.
  /// Returns false (and changes nothing) if it is not. Invalidates all cell handles and the
  /// handles of the copies; the originals' vertex handles stay valid. Strong guarantee: if
  /// memory runs out, the covering is left as it was.
  template <class Core>
  bool try_convert_to_1_sheet(Core& tr) {
    if (mode_ != Covering_mode::covering || !projection_is_simplicial_complex(tr) ||
        !projection_fits_cell_words(tr))
      return false;
    convert_to_1_sheet(tr);
    return true;
  }

  /// Keeps one canonical translate of each cell and the original of each vertex, then reglues.
  /// Everything that allocates is done before the first change (strong guarantee).
  template <class Core>
  void convert_to_1_sheet(Core& tr) {
    Tds& tds = tr.tds();
    std::vector<Cell_handle> keep, drop;
    std::vector<std::uint32_t> words; // the kept cells' offsets: with one sheet, their lifts
    std::size_t kept_long_edges = 0;
    const std::size_t n_keep = tds.number_of_cells() / std::size_t(copies_);
    keep.reserve(n_keep);
    words.reserve(n_keep);
    drop.reserve(tds.number_of_cells() - n_keep);
    for (auto c = tds.cells_begin(); c != tds.cells_end(); ++c) {
      std::array<Offset, 4> k;
      for (int i = 0; i < 4; ++i) k[i] = lift(c, i);
      if (is_canonical_lift_set(k.begin(), k.end(), sheets_)) {
        keep.push_back(c);
        // The translates of a cell have the same edge vectors, hence the same long edges.
        words.push_back(pack_long_edge_mask(pack_normalized(k), c->long_edge_mask()));
        kept_long_edges += std::size_t(c->long_edge_count());
      } else {
        drop.push_back(c);
      }
    }
    std::vector<Vertex_handle> copies;
    copies.reserve(tds.number_of_vertices());
    for (auto v = tds.vertices_begin(); v != tds.vertices_end(); ++v)
      if (v->copy_index() != 0) copies.push_back(v);
    const std::vector<Facet_pair> plan =
        plan_facet_gluing(keep, [&tr](const Cell_handle& c, int i) { return tr.original(c->vertex(i)); });

    // From here on nothing allocates or throws.
    for (std::size_t n = 0; n < keep.size(); ++n) {
      const Cell_handle c = keep[n];
      c->set_vertices(tr.original(c->vertex(0)), tr.original(c->vertex(1)),
                      tr.original(c->vertex(2)), tr.original(c->vertex(3)));
      c->set_neighbors();
      c->set_offset_word(words[n]);
    }
    for (const Cell_handle& c : drop) tds.delete_cell(c);
    for (const Vertex_handle& v : copies) tds.delete_vertex(v);
    set_sheets({1, 1, 1}); // shrinks: no allocation
    long_edges_ = kept_long_edges;
    mode_ = long_edges_ != 0 ? Covering_mode::one_sheet_verified : Covering_mode::one_sheet_guaranteed;
    apply_facet_gluing(keep, plan);
    set_vertex_cells(keep);
    tr.forget_hints();
  }

  /// Lifts the 1-sheeted torus back to the covering: every vertex gets its h−1 copies and every
  /// cell its h translates (h = 27 for a cube). Invalidates all cell handles; vertex handles of
  /// the originals stay valid. Strong guarantee: if memory runs out, the 1-sheeted
  /// triangulation is left as it was.
  template <class Core>
  void convert_to_covering(Core& tr) {
    Tds& tds = tr.tds();
    const Sheets h = tr.geom_traits().covering_sheets();
    const std::size_t n_copies = std::size_t(number_of_copies(h));
    Lift_plan plan;
    try {
      zeta_.reserve(n_copies);
      plan.originals.reserve(tds.number_of_vertices());
      for (auto v = tds.vertices_begin(); v != tds.vertices_end(); ++v) plan.originals.push_back(v);
      plan.old_cells.reserve(tds.number_of_cells());
      for (auto c = tds.cells_begin(); c != tds.cells_end(); ++c) plan.old_cells.push_back(c);
      create_copies(tds, h, plan);
      create_translates(tr, h, plan);
      // The old cells by address, to find a neighbour's place in old_cells.
      plan.place.reserve(plan.old_cells.size());
      for (std::size_t k = 0; k < plan.old_cells.size(); ++k) plan.place.push_back({&*plan.old_cells[k], k});
      std::sort(plan.place.begin(), plan.place.end());
    } catch (...) {
      for (const Cell_handle& c : plan.new_cells) tds.delete_cell(c);
      for (const Vertex_handle& v : plan.vertex)
        if (v->copy_index() != 0) tds.delete_vertex(v);
      for (const Vertex_handle& v : plan.originals) v->scratch() = -1;
      throw;
    }
    // From here on nothing allocates or throws.
    link_translates(h, plan);
    for (const Cell_handle& c : plan.old_cells) tds.delete_cell(c);
    for (const Vertex_handle& v : plan.originals) v->scratch() = -1;
    set_sheets(h); // zeta_ has the room
    mode_ = Covering_mode::covering;
    long_edges_ = plan.new_long_edges;
    set_vertex_cells(plan.new_cells);
    tr.forget_hints();
  }


  /// Before a removal or a motion in 1 sheet: Lemma 4's guarantee covers supersets of the point
  /// set only, so a removal (or moved points) may bring long edges and cycles back. The
  /// triangulation becomes verified (insertions tested, long edges counted again, O(n) once)
  /// and stays so, so that alternating removals and insertions do not recount every time.
  /// With `recount`, the long edges are counted again in any case (the points moved).
  template <class Core>
  void leave_guarantee(const Core& tr, bool recount) {
    if (mode_ == Covering_mode::covering) return;
    stay_verified_ = true;
    if (mode_ == Covering_mode::one_sheet_verified && !recount) return;
    mode_ = Covering_mode::one_sheet_verified;
    recount_long_edges(tr);
  }

  /// After a motion in 1 sheet: installs every cell's long edges, computed beforehand with
  /// long_edge_mask() in the order of the cells (that part may throw), without allocating. The
  /// triangulation becomes verified, as in leave_guarantee().
  template <class Core>
  void adopt_long_edges(Core& tr, const std::vector<unsigned char>& masks) noexcept {
    adopt_no_long_edges();
    std::size_t i = 0;
    for (auto c = tr.tds().cells_begin(); c != tr.tds().cells_end(); ++c, ++i) {
      c->set_long_edge_mask(masks[i]);
      long_edges_ += std::size_t(popcount6(masks[i]));
    }
  }

  /// After a motion in 1 sheet that left no long edge (every cell's mask is zero, as before the
  /// motion): the triangulation becomes verified, as in leave_guarantee(), with no recount.
  void adopt_no_long_edges() noexcept {
    stay_verified_ = true;
    mode_ = Covering_mode::one_sheet_verified;
    long_edges_ = 0;
  }

  /// A 1-sheet triangulation built wholesale (the scaffold of a range insertion,
  /// Scaffold_lattice.h): one sheet, its long edges counted, and the mode they give. May
  /// evaluate exact predicates; the caller clears the triangulation if it throws.
  template <class Core>
  void adopt_1_sheet(const Core& tr) {
    set_sheets({1, 1, 1}); // shrinks: no allocation
    stay_verified_ = false;
    mode_ = Covering_mode::one_sheet_verified;
    recount_long_edges(tr);
    if (long_edges_ == 0) mode_ = Covering_mode::one_sheet_guaranteed;
  }
  /// After the scaffold's removal. The removals left the triangulation verified for good
  /// (leave_guarantee()), but the points left are the range's own: as after insertions, Lemma 4
  /// guarantees every later insertion once no long edge is left.
  void scaffold_removed() noexcept {
    stay_verified_ = false;
    if (mode_ == Covering_mode::one_sheet_verified && long_edges_ == 0)
      mode_ = Covering_mode::one_sheet_guaranteed;
  }

  /// The policy's state in 1 sheet, to put back when a removal or a motion fails after
  /// leave_guarantee() (the cells are then as they were). The cells' long-edge bits need no
  /// restoring: the guaranteed mode does not read them, the verified mode kept them exact.
  struct Policy_state {
    Covering_mode mode;
    bool stay_verified;
    std::size_t long_edges;
  };
  Policy_state policy_state() const { return {mode_, stay_verified_, long_edges_}; }
  void restore(const Policy_state& s) noexcept {
    mode_ = s.mode;
    stay_verified_ = s.stay_verified;
    long_edges_ = s.long_edges;
  }

  /// Restores the mode after the cells were rebuilt wholesale (stream input).
  void set_state(Covering_mode m, const Sheets& h) {
    set_sheets(h);
    mode_ = m;
  }

  /// Recomputes every cell's long edges and the total. May evaluate exact predicates.
  template <class Core>
  void recount_long_edges(const Core& tr) {
    long_edges_ = 0;
    for (auto c = tr.tds().cells_begin(); c != tr.tds().cells_end(); ++c) {
      c->set_long_edge_mask(0);
      cell_created(tr, c);
    }
  }

  /// The long edges of c among those in `which` (a mask of edge indices).
  template <class Core>
  unsigned long_edge_mask(const Core& tr, Cell_handle c, unsigned which = 0x3Fu) const {
    const auto& pred = tr.geom_traits().lifted_predicates();
    const std::array<const Point*, 4> p = {&c->vertex(0)->point(), &c->vertex(1)->point(),
                                           &c->vertex(2)->point(), &c->vertex(3)->point()};
    // The usual cases, decided without looking at the edges one by one: a cell inside the
    // domain of the 1-sheeted torus (all lifts zero: most cells), then any other.
    const bool flat = copies_ == 1 && (c->offset_word() & cell_offsets_field()) == 0;
    if (flat && pred.surely_no_long_edge(*p[0], *p[1], *p[2], *p[3])) return 0;
    std::array<Offset, 4> k;
    for (int i = 0; i < 4; ++i) k[std::size_t(i)] = lift(c, i);
    if (!flat && (k[0] == k[1] && k[0] == k[2] && k[0] == k[3] ? pred.surely_no_long_edge(*p[0], *p[1], *p[2], *p[3])
                                                               : pred.surely_no_long_edge(p, k)))
      return 0;
    unsigned m = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        if ((which >> edge_index(i, j)) & 1u)
          if (pred.is_long_edge(*p[std::size_t(i)], k[std::size_t(i)], *p[std::size_t(j)], k[std::size_t(j)]))
            m |= 1u << edge_index(i, j);
    return m;
  }

private:
  // What convert_to_covering() builds before it changes anything.
  struct Lift_plan {
    std::vector<Vertex_handle> originals, vertex; // vertex: the copies of each original in turn
    std::vector<Cell_handle> old_cells, new_cells;  // new_cells: the translates of each old cell
    std::vector<std::pair<const void*, std::size_t>> place; // old cells by address
    std::size_t new_long_edges = 0;
  };

  static void create_copies(Tds& tds, const Sheets& h, Lift_plan& plan) {
    const int n_copies = number_of_copies(h);
    plan.vertex.reserve(plan.originals.size() * std::size_t(n_copies));
    for (std::size_t n = 0; n < plan.originals.size(); ++n) {
      const Vertex_handle v = plan.originals[n];
      v->scratch() = std::int32_t(n);
      plan.vertex.push_back(v);
      for (int copy = 1; copy < n_copies; ++copy) {
        const Vertex_handle w = tds.create_vertex();
        plan.vertex.push_back(w);
        w->set_point(v->point());
        w->set_copy_index(copy);
        w->set_original_link(v);
      }
    }
  }

  template <class Core>
  void create_translates(Core& tr, const Sheets& h, Lift_plan& plan) const {
    const std::size_t n_copies = std::size_t(number_of_copies(h));
    plan.new_cells.reserve(plan.old_cells.size() * n_copies);
    for (const Cell_handle& c : plan.old_cells) {
      // The translates of a cell have its long edges. In the verified mode the masks are kept
      // up to date; the guaranteed mode does not maintain them.
      const unsigned mask = mode_ == Covering_mode::one_sheet_verified ? c->long_edge_mask() : long_edge_mask(tr, c);
      for (std::size_t t = 0; t < n_copies; ++t) {
        const Offset shift = internal::copy_shift(int(t), h);
        std::array<Vertex_handle, 4> v;
        std::array<Offset, 4> o;
        for (int i = 0; i < 4; ++i) {
          Offset zeta;
          split(c->offset(i) + shift, h, zeta, o[i]);
          v[i] = plan.vertex[std::size_t(c->vertex(i)->scratch()) * n_copies + std::size_t(copy_index(zeta, h))];
        }
        const std::uint32_t word = pack_long_edge_mask(pack_normalized(o), mask);
        const Cell_handle nc = tr.tds().create_cell(v[0], v[1], v[2], v[3]);
        plan.new_cells.push_back(nc);
        nc->set_offset_word(word);
        plan.new_long_edges += std::size_t(popcount6(mask));
      }
    }
  }

  // The translates' neighbours follow from the 1-sheet ones, without sorting h·4·C facet keys:
  // across facet i, the translate by s of c meets the translate by s' of its neighbour n where
  // a shared vertex gets the same lift, s' ≡ s + o_c − o_n (mod h).
  static void link_translates(const Sheets& h, const Lift_plan& plan) noexcept {
    const std::size_t n_copies = std::size_t(number_of_copies(h));
    const auto place_of = [&plan](const Cell_handle& c) {
      const std::pair<const void*, std::size_t> key(&*c, 0);
      return std::lower_bound(plan.place.begin(), plan.place.end(), key)->second;
    };
    for (std::size_t k = 0; k < plan.old_cells.size(); ++k) {
      const Cell_handle c = plan.old_cells[k];
      for (int i = 0; i < 4; ++i) {
        const Cell_handle n = c->neighbor(i);
        const std::size_t kn = place_of(n);
        const int iu = (i + 1) & 3;
        const Offset d = c->offset(iu) - n->offset(n->index(c->vertex(iu)));
        for (std::size_t t = 0; t < n_copies; ++t) {
          Offset s = internal::copy_shift(int(t), h) + d;
          for (int a = 0; a < 3; ++a) s[a] = (s[a] + h[a]) % h[a];
          const Cell_handle nc = plan.new_cells[k * n_copies + t];
          nc->set_neighbor(i, plan.new_cells[kn * n_copies + std::size_t(copy_index(s, h))]);
        }
      }
    }
  }

  /// Whether the 1-sheeted offsets of the canonical cells can be packed in a cell word. Always
  /// true for a cube; a sparse set in an elongated cuboid can have a cell that spans more than
  /// four periods of the short axis, and then stays in the covering (Offset_arithmetic.h).
  template <class Core>
  bool projection_fits_cell_words(const Core& tr) const {
    for (auto c = tr.tds().cells_begin(); c != tr.tds().cells_end(); ++c) {
      std::array<Offset, 4> k;
      for (int i = 0; i < 4; ++i) k[i] = lift(c, i);
      if (is_canonical_lift_set(k.begin(), k.end(), sheets_) && !fits_normalized(k)) return false;
    }
    return true;
  }

  void set_sheets(const Sheets& h) {
    zeta_.resize(std::size_t(number_of_copies(h))); // first: if it throws, nothing changed
    sheets_ = h;
    copies_ = number_of_copies(h);
    for (int i = 0; i < copies_; ++i) zeta_[std::size_t(i)] = internal::copy_shift(i, h);
  }

  Sheets sheets_;
  int copies_ = 27;
  std::vector<Offset> zeta_; // copy index -> copy shift
  Covering_mode mode_ = Covering_mode::covering;
  std::size_t long_edges_ = 0;
  bool stay_verified_ = false; // a removal happened: every insertion verified from now on (leave_guarantee)
  std::size_t next_projection_test_ = 2; // the point count of the next projection test
};

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_COVERING_SPACE_H
