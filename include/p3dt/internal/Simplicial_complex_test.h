// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// Theorem 2 of Caroli & Teillaud, as a test on vertex stars: the projection of a stored
// triangulation to the 1-sheeted torus is a simplicial complex iff no cell uses a vertex twice
// (a 1-cycle) and no two edges join the same two vertices with different relative lifts (a
// 2-cycle). Both are visible in the star of either end, so the test is local: it collects the
// edges at one vertex as (other end, lift relative to the vertex) and looks for a cycle.
//
// The one implementation for every caller: an insertion checks the star its point would get,
// a removal the stars of its link, the flips the stars at their new edges, and the covering
// policy every original vertex's star before it projects. It marks no vertex (the callers use
// the vertices' scratch field for their own numbering), and it marks cells only through
// append_star(), which clears them even when it throws.
#ifndef P3DT_INTERNAL_SIMPLICIAL_COMPLEX_TEST_H
#define P3DT_INTERNAL_SIMPLICIAL_COMPLEX_TEST_H

#include <p3dt/internal/Offset_arithmetic.h>
#include <p3dt/internal/Tds_access.h>

#include <algorithm>
#include <cstdint>
#include <tuple>
#include <vector>

namespace p3dt {
namespace internal {

template <class Vertex_handle, class Cell_handle>
class Simplicial_complex_test {
public:
  Simplicial_complex_test() = default;
  // Buffers only: a copy starts empty.
  Simplicial_complex_test(const Simplicial_complex_test&) {}
  Simplicial_complex_test& operator=(const Simplicial_complex_test&) { return *this; }

  /// Starts the edges at a new vertex.
  void start() { edges_.clear(); }
  /// An edge to w (an original vertex) whose lift, relative to the centre's, is d.
  void add(Vertex_handle w, const Offset& d) { edges_.push_back({reinterpret_cast<std::uintptr_t>(&*w), d}); }
  /// Whether the edges added since start() make a cycle: one to `centre` itself (when it is a
  /// vertex), or two to the same vertex with different lifts.
  bool has_cycle(Vertex_handle centre) {
    std::sort(edges_.begin(), edges_.end());
    const std::uintptr_t self = centre == Vertex_handle() ? 0 : reinterpret_cast<std::uintptr_t>(&*centre);
    for (std::size_t e = 0; e < edges_.size(); ++e) {
      if (edges_[e].w == self) return true;
      if (e != 0 && edges_[e].w == edges_[e - 1].w && edges_[e].d != edges_[e - 1].d) return true;
    }
    return false;
  }

  /// Whether the star of the stored vertex u projects without a cycle. `Core` gives lifts and
  /// originals (Triangulation_core).
  template <class Core>
  bool star_is_simplicial(const Core& core, Vertex_handle u) {
    star_.clear();
    append_star(u, star_);
    start();
    const Vertex_handle ou = core.original(u);
    for (const Cell_handle& c : star_) {
      const int iu = c->index(u);
      const Offset ku = core.get_offset(c, iu);
      for (int j = 0; j < 4; ++j)
        if (j != iu) add(core.original(c->vertex(j)), core.get_offset(c, j) - ku);
    }
    return !has_cycle(ou);
  }

  /// Theorem 2 on the whole stored triangulation: every original vertex's star.
  template <class Core>
  bool projection_is_simplicial(const Core& core) {
    for (auto v = core.tds().vertices_begin(); v != core.tds().vertices_end(); ++v)
      if (v->copy_index() == 0 && !star_is_simplicial(core, v)) return false;
    return true;
  }

private:
  struct Edge {
    std::uintptr_t w;
    Offset d;
    bool operator<(const Edge& e) const { return std::tie(w, d) < std::tie(e.w, e.d); }
  };
  std::vector<Edge> edges_;
  std::vector<Cell_handle> star_;
};

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_SIMPLICIAL_COMPLEX_TEST_H
