// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// The one home of offset arithmetic.
//
// Three integer vectors appear in p3dt, all of type Periodic_3_offset_3:
//  * a *lift* k, in units of the domain edge c: the point p + k·c of R^3;
//  * a *copy shift* zeta in {0..h-1}^3 of a vertex of the h-sheeted covering (h = sheets per
//    axis): the vertex stands for the copy p + zeta·c; zeta = 0 in the 1-sheeted torus;
//  * a *cell offset* o, in units of the period h·c of the stored torus: the cell uses the
//    representative (p + zeta·c) + o·(h·c) of its vertex.
// So a cell's vertex sits at lift k = zeta + h∘o (component-wise product), and every predicate
// sees points only as (p, k): the translated coordinate is never rounded (see Lifted_predicates.h).
#ifndef P3DT_INTERNAL_OFFSET_ARITHMETIC_H
#define P3DT_INTERNAL_OFFSET_ARITHMETIC_H

#include <p3dt/Periodic_3_offset_3.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <utility>

namespace p3dt {
namespace internal {

using Offset = Periodic_3_offset_3;
/// Number of sheets of the stored covering along each axis (3,3,3 or 1,1,1 for a cube; see
/// covering_sheets() in Covering_space.h for a cuboid).
using Sheets = std::array<int, 3>;

inline int number_of_copies(const Sheets& h) { return h[0] * h[1] * h[2]; }
inline bool is_one_sheet(const Sheets& h) { return h[0] == 1 && h[1] == 1 && h[2] == 1; }

/// Floor division and the matching non-negative remainder (C++ '/' truncates toward zero).
constexpr int floor_div(int a, int b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0))); }
constexpr int floor_mod(int a, int b) { return a - b * floor_div(a, b); }

/// Lift of a vertex with copy shift zeta used by a cell with offset o: k = zeta + h∘o.
inline Offset lift(const Offset& zeta, const Offset& o, const Sheets& h) {
  return Offset(zeta[0] + h[0] * o[0], zeta[1] + h[1] * o[1], zeta[2] + h[2] * o[2]);
}
/// h∘o: a cell offset expressed as a lift.
inline Offset scale(const Offset& o, const Sheets& h) {
  return Offset(h[0] * o[0], h[1] * o[1], h[2] * o[2]);
}
/// Inverse of lift(): the copy shift zeta in {0..h-1}^3 and the cell offset o of a lift k.
inline void split(const Offset& k, const Sheets& h, Offset& zeta, Offset& o) {
  for (int a = 0; a < 3; ++a) {
    zeta[a] = floor_mod(k[a], h[a]);
    o[a] = floor_div(k[a], h[a]);
  }
}
/// The copy shift of copy number `index` (0 is the original) and back.
inline Offset copy_shift(int index, const Sheets& h) {
  return Offset(index % h[0], (index / h[0]) % h[1], index / (h[0] * h[1]));
}
inline int copy_index(const Offset& zeta, const Sheets& h) {
  return zeta[0] + h[0] * (zeta[1] + h[1] * zeta[2]);
}

/// Component-wise minimum.
inline Offset min_offset(const Offset& a, const Offset& b) {
  return Offset(a[0] < b[0] ? a[0] : b[0], a[1] < b[1] ? a[1] : b[1], a[2] < b[2] ? a[2] : b[2]);
}

/// A simplex of the stored h-sheeted torus is one of h_x·h_y·h_z translates of the same simplex
/// of the original torus. Its canonical translate is the one whose vertices' lifts have a
/// component-wise minimum ≡ 0 (mod h): exactly one translate per class qualifies.
template <class OffsetIt>
bool is_canonical_lift_set(OffsetIt first, OffsetIt last, const Sheets& h) {
  Offset m = *first;
  for (++first; first != last; ++first) m = min_offset(m, *first);
  return floor_mod(m[0], h[0]) == 0 && floor_mod(m[1], h[1]) == 0 && floor_mod(m[2], h[2]) == 0;
}

// ---------------------------------------------------------------------------------------------
// The cell word: four cell offsets and the cell's long edges packed in 32 bits.
//
// A stored cell has its offsets normalised so that their component-wise minimum is 0. The
// circumscribed ball of a Delaunay cell contains no point of the orbit p + c·Z^3 of any vertex,
// so its diameter is at most |c| = sqrt(cx² + cy² + cz²). In the covering (h sheets) that is
// below half the stored period min(h∘c) (doc/cuboid.md), so offsets are 0 or 1; in a guaranteed
// 1-sheeted torus it is below c_min/2, so they are 0 or 1 too; in a verified 1-sheeted cube they
// never exceed 2. Only a verified 1-sheeted elongated cuboid can produce a larger one: such an
// insertion or switch is refused (fits_normalized) and the triangulation stays in, or goes back
// to, the covering. So two bits per axis suffice.
// ---------------------------------------------------------------------------------------------
constexpr int cell_offset_bits_per_axis = 2;
constexpr int cell_offset_bits_per_vertex = 3 * cell_offset_bits_per_axis;
constexpr int cell_offset_max = (1 << cell_offset_bits_per_axis) - 1;
constexpr int long_edge_mask_shift = 4 * cell_offset_bits_per_vertex; // after the 4 offsets
constexpr int long_edge_mask_bits = 6;                                // one bit per edge

constexpr std::uint32_t low_bits(int n) { return (std::uint32_t(1) << n) - 1u; }
constexpr int axis_shift(int vertex, int axis) {
  return vertex * cell_offset_bits_per_vertex + axis * cell_offset_bits_per_axis;
}
constexpr std::uint32_t vertex_offset_mask(int vertex) {
  return low_bits(cell_offset_bits_per_vertex) << (vertex * cell_offset_bits_per_vertex);
}
constexpr std::uint32_t cell_offsets_field() { return low_bits(4 * cell_offset_bits_per_vertex); }
constexpr std::uint32_t long_edge_mask_field() {
  return low_bits(long_edge_mask_bits) << long_edge_mask_shift;
}
static_assert(long_edge_mask_shift + long_edge_mask_bits <= 32, "cell word overflow");
/// The bits above the mask: flags of an algorithm at work (Flip_repair's "recorded"), kept by
/// a change of offsets.
constexpr std::uint32_t cell_flags_field() { return ~(cell_offsets_field() | long_edge_mask_field()); }

/// Index (0..5) of the edge (i, j) of a cell, i != j.
constexpr int edge_index(int i, int j) {
  return i > j ? edge_index(j, i) : (i == 0 ? j - 1 : i + j); // 01 02 03 12 13 23 -> 0..5
}

/// The two vertex indices of a cell other than i and j (i != j), from a table.
inline std::pair<int, int> other_two(int i, int j) {
  // Entry 4i+j: a | b << 2 with a < b; the diagonal is unused.
  static constexpr unsigned char table[16] = {0,  14, 13, 9, //
                                              14, 0,  12, 8, //
                                              13, 12, 0,  4, //
                                              9,  8,  4,  0};
  const unsigned t = table[4 * i + j];
  return {int(t & 3u), int(t >> 2)};
}

inline Offset unpack_offset(std::uint32_t word, int vertex) {
  const std::uint32_t m = low_bits(cell_offset_bits_per_axis);
  return Offset(int((word >> axis_shift(vertex, 0)) & m), int((word >> axis_shift(vertex, 1)) & m),
                int((word >> axis_shift(vertex, 2)) & m));
}

inline bool fits_cell_offset(const Offset& o) {
  for (int a = 0; a < 3; ++a)
    if (o[a] < 0 || o[a] > cell_offset_max) return false;
  return true;
}

inline std::uint32_t pack_offset(std::uint32_t word, int vertex, const Offset& o) {
  if (!fits_cell_offset(o))
    throw std::logic_error("p3dt: internal error: cell offset out of the packable range");
  word &= ~vertex_offset_mask(vertex);
  for (int a = 0; a < 3; ++a) word |= std::uint32_t(o[a]) << axis_shift(vertex, a);
  return word;
}

/// Whether four cell offsets, translated so that their minimum is 0, can be packed.
inline bool fits_normalized(const std::array<Offset, 4>& o) {
  for (int a = 0; a < 3; ++a) {
    const int lo = std::min({o[0][a], o[1][a], o[2][a], o[3][a]});
    const int hi = std::max({o[0][a], o[1][a], o[2][a], o[3][a]});
    if (hi - lo > cell_offset_max) return false;
  }
  return true;
}

/// Packs four cell offsets after translating them so that their minimum is 0.
inline std::uint32_t pack_normalized(std::array<Offset, 4> o) {
  const Offset m = min_offset(min_offset(o[0], o[1]), min_offset(o[2], o[3]));
  std::uint32_t word = 0;
  for (int i = 0; i < 4; ++i) word = pack_offset(word, i, o[i] - m);
  return word;
}

constexpr int popcount6(unsigned m) {
  return int((m & 1u) + ((m >> 1) & 1u) + ((m >> 2) & 1u) + ((m >> 3) & 1u) + ((m >> 4) & 1u) +
             ((m >> 5) & 1u));
}
inline unsigned unpack_long_edge_mask(std::uint32_t word) {
  return unsigned((word & long_edge_mask_field()) >> long_edge_mask_shift);
}
inline std::uint32_t pack_long_edge_mask(std::uint32_t word, unsigned mask) {
  return (word & ~long_edge_mask_field()) | (std::uint32_t(mask) << long_edge_mask_shift);
}

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_OFFSET_ARITHMETIC_H
