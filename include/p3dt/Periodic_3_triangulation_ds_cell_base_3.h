// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
#ifndef P3DT_PERIODIC_3_TRIANGULATION_DS_CELL_BASE_3_H
#define P3DT_PERIODIC_3_TRIANGULATION_DS_CELL_BASE_3_H

#include <p3dt/internal/Offset_arithmetic.h>

#include <CGAL/Triangulation_ds_cell_base_3.h>

#include <array>
#include <cstdint>

namespace p3dt {

/// Cell base of the triangulation data structure of a periodic triangulation. Adds to `Cb` one
/// 32-bit word holding the offsets of the four vertices (which periodic representative of each
/// vertex the cell uses, in units of the stored torus's period) and which of its six edges are
/// long. Use it as CGAL's `Periodic_3_triangulation_ds_cell_base_3`.
template <class Cb = CGAL::Triangulation_ds_cell_base_3<>>
class Periodic_3_triangulation_ds_cell_base_3 : public Cb {
public:
  using Vertex_handle = typename Cb::Vertex_handle;
  using Cell_handle = typename Cb::Cell_handle;
  using Offset = Periodic_3_offset_3;

  template <class TDS2>
  struct Rebind_TDS {
    using Cb2 = typename Cb::template Rebind_TDS<TDS2>::Other;
    using Other = Periodic_3_triangulation_ds_cell_base_3<Cb2>;
  };

  Periodic_3_triangulation_ds_cell_base_3() = default;
  Periodic_3_triangulation_ds_cell_base_3(Vertex_handle v0, Vertex_handle v1, Vertex_handle v2,
                                          Vertex_handle v3)
      : Cb(v0, v1, v2, v3) {}
  Periodic_3_triangulation_ds_cell_base_3(Vertex_handle v0, Vertex_handle v1, Vertex_handle v2,
                                          Vertex_handle v3, Cell_handle n0, Cell_handle n1,
                                          Cell_handle n2, Cell_handle n3)
      : Cb(v0, v1, v2, v3, n0, n1, n2, n3) {}

  /// Offset of vertex `i` (0..3) in units of the stored torus's period.
  Offset offset(int i) const { return internal::unpack_offset(word_, i); }
  /// Sets the four offsets, translated so that their component-wise minimum is zero (the
  /// long-edge mask and the flags stay).
  void set_offsets(const std::array<Offset, 4>& o) {
    word_ = internal::pack_normalized(o) | (word_ & ~internal::cell_offsets_field());
  }
  std::uint32_t offset_word() const { return word_; }
  void set_offset_word(std::uint32_t w) { word_ = w; }

  /// Which of this cell's edges are long (bit internal::edge_index(i, j) for edge (i, j); see
  /// the covering policy), and how many.
  unsigned long_edge_mask() const { return internal::unpack_long_edge_mask(word_); }
  void set_long_edge_mask(unsigned m) { word_ = internal::pack_long_edge_mask(word_, m); }
  int long_edge_count() const { return internal::popcount6(long_edge_mask()); }

private:
  std::uint32_t word_ = 0; // fits the tail padding of CGAL's cell base: no size increase
};

} // namespace p3dt

#endif // P3DT_PERIODIC_3_TRIANGULATION_DS_CELL_BASE_3_H
