// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// Text stream format (all numbers in decimal, points with 17 significant digits, so doubles
// round-trip exactly):
//   p3dt-periodic-3-delaunay 1
//   xmin ymin zmin xmax ymax zmax
//   hx hy hz mode                      (sheets; mode 0 covering, 1 verified, 2 guaranteed;
//                                       a guaranteed one with long edges reads as verified)
//   V, then V lines:  x y z copy original   (original: -1, or the index of copy 0)
//   C, then C lines:  v0 v1 v2 v3  o0 o1 o2 o3 (each offset: 3 integers, period units)
// Neighbours are not written: reading rebuilds them from the vertices, then checks the whole
// triangulation with the exact validity test; malformed or inconsistent input throws std::runtime_error and
// leaves the target unchanged. User data in vertices and cells is not written.
#ifndef P3DT_INTERNAL_TRIANGULATION_IO_H
#define P3DT_INTERNAL_TRIANGULATION_IO_H

#include <p3dt/internal/Validity_test.h>

#include <CGAL/assertions.h>

#include <algorithm>
#include <array>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace p3dt {
namespace internal {

/// The stream format of the engine's state, on its Triangulation_core.
template <class Core>
struct Triangulation_io {
  using Vertex_handle = typename Core::Vertex_handle;
  using Cell_handle = typename Core::Cell_handle;
  using Point = typename Core::Point;
  using FT = typename Core::FT;
  static constexpr const char* magic = "p3dt-periodic-3-delaunay";

  static void write(std::ostream& os, const Core& t) {
    const auto old_precision = os.precision(17);
    const auto& d = t.domain();
    os << magic << " 1\n"
       << d.xmin() << ' ' << d.ymin() << ' ' << d.zmin() << ' ' << d.xmax() << ' ' << d.ymax()
       << ' ' << d.zmax() << '\n';
    const Sheets& h = t.covering().sheets();
    os << h[0] << ' ' << h[1] << ' ' << h[2] << ' ' << int(t.covering().mode()) << '\n';
    os << t.tds().number_of_vertices() << '\n';
    // The originals first, then the copies: a copy names its original by an earlier index
    // (the data structure's order may list a copy first, once a removal freed slots).
    std::int32_t n = 0;
    for (int pass = 0; pass < 2; ++pass)
      for (auto v = t.tds().vertices_begin(); v != t.tds().vertices_end(); ++v)
        if ((v->copy_index() == 0) == (pass == 0)) v->scratch() = n++;
    for (int pass = 0; pass < 2; ++pass)
      for (auto v = t.tds().vertices_begin(); v != t.tds().vertices_end(); ++v) {
        if ((v->copy_index() == 0) != (pass == 0)) continue;
        const Vertex_handle o = v->original_link();
        os << v->point().x() << ' ' << v->point().y() << ' ' << v->point().z() << ' ' << v->copy_index() << ' '
           << (o == Vertex_handle() ? -1 : o->scratch()) << '\n';
      }
    os << t.tds().number_of_cells() << '\n';
    for (auto c = t.tds().cells_begin(); c != t.tds().cells_end(); ++c) {
      for (int i = 0; i < 4; ++i) os << c->vertex(i)->scratch() << ' ';
      for (int i = 0; i < 4; ++i) os << ' ' << c->offset(i);
      os << '\n';
    }
    for (auto v = t.tds().vertices_begin(); v != t.tds().vertices_end(); ++v) v->scratch() = -1;
    os.precision(old_precision);
  }

  /// Reads into a fresh state, checks it whole, then swaps it into `target`.
  static void read(std::istream& is, Core& target) {
    Core t(target.geom_traits());
    int mode = -1;
    read_header(is, t, mode);
    std::vector<Vertex_handle> vertex;
    std::vector<Cell_handle> cells;
    read_vertices(is, t, vertex);
    read_cells(is, t, vertex, cells);
    install_covering_state(t, mode);
    check_one_cover_of_the_domain(t, vertex, cells);
    bool valid = false;
    try {
      valid = is_valid_triangulation(t, false);
    } catch (const CGAL::Failure_exception&) { // CGAL's own checks assert in debug builds
    }
    if (!valid) bad("the cells are not a valid periodic Delaunay triangulation");
    t.refill_grid();
    target.swap(t);
  }

private:
  [[noreturn]] static void bad(const std::string& why) {
    throw std::runtime_error("p3dt: cannot read a triangulation: " + why);
  }

  static void read_header(std::istream& is, Core& t, int& mode) {
    std::string word;
    int version = 0;
    if (!(is >> word >> version) || word != magic || version != 1) bad("missing header");
    double b[6];
    for (double& x : b)
      if (!(is >> x)) bad("malformed domain");
    for (int a = 0; a < 3; ++a)
      if (!(b[a] < b[a + 3])) bad("the domain's lower corner is not below its upper corner");
    try {
      t.geom_traits().set_domain(typename Core::Geom_traits::Iso_cuboid_3(b[0], b[1], b[2], b[3], b[4], b[5]));
    } catch (const std::invalid_argument& e) {
      bad(e.what());
    }
    t.tds().set_dimension(-2);
    Sheets h;
    if (!(is >> h[0] >> h[1] >> h[2] >> mode)) bad("malformed covering state");
    const bool covering = h == t.geom_traits().covering_sheets() && mode == 0;
    const bool one = h == Sheets{1, 1, 1} && (mode == 1 || mode == 2);
    if (!covering && !one) bad("unknown covering state");
    t.covering().set_state(Covering_mode::one_sheet_verified, h);
  }

  static void read_vertices(std::istream& is, Core& t, std::vector<Vertex_handle>& vertex) {
    const int copies = number_of_copies(t.covering().sheets());
    long long nv = -1;
    if (!(is >> nv) || nv < 0 || nv % copies != 0 || nv > std::numeric_limits<std::int32_t>::max())
      bad("bad vertex count");
    vertex.reserve(std::size_t(std::min<long long>(nv, 1 << 20)));
    for (long long n = 0; n < nv; ++n) {
      double x, y, z;
      int copy = -1;
      long long orig = -2;
      if (!(is >> x >> y >> z >> copy >> orig)) bad("malformed vertex");
      Point p;
      try {
        p = t.validated_point(Point(x, y, z), std::size_t(n));
      } catch (const std::invalid_argument& e) {
        bad(e.what());
      }
      if (!(p == Point(x, y, z))) bad("a vertex lies on an upper face of the domain");
      if (copy < 0 || copy >= copies || (copy == 0) != (orig == -1) || orig >= n ||
          (orig >= 0 && (vertex[std::size_t(orig)]->copy_index() != 0 || !(vertex[std::size_t(orig)]->point() == p))))
        bad("inconsistent copy information");
      const Vertex_handle v = t.tds().create_vertex();
      v->set_point(p);
      v->set_copy_index(copy);
      if (orig >= 0) v->set_original_link(vertex[std::size_t(orig)]);
      vertex.push_back(v);
    }
  }

  static void read_cells(std::istream& is, Core& t, const std::vector<Vertex_handle>& vertex,
                         std::vector<Cell_handle>& cells) {
    const long long nv = (long long)vertex.size();
    long long nc = -1;
    if (!(is >> nc) || nc < 0 || nc > 64 * (nv + 1)) bad("bad cell count");
    if ((nv == 0) != (nc == 0)) bad("vertices without cells or cells without vertices");
    for (long long n = 0; n < nc; ++n) {
      long long vi[4];
      std::array<Offset, 4> o;
      for (long long& i : vi)
        if (!(is >> i) || i < 0 || i >= nv) bad("bad vertex index in a cell");
      for (Offset& off : o)
        if (!(is >> off) || !fits_cell_offset(off)) bad("bad offset in a cell");
      const Cell_handle c = t.tds().create_cell(vertex[std::size_t(vi[0])], vertex[std::size_t(vi[1])],
                                                vertex[std::size_t(vi[2])], vertex[std::size_t(vi[3])]);
      c->set_offsets(o);
      cells.push_back(c);
    }
    if (nv != 0) t.tds().set_dimension(3);
    try {
      glue_cells_along_facets(cells);
    } catch (const std::runtime_error& e) {
      bad(e.what());
    }
    set_vertex_cells(cells);
    for (const Vertex_handle& v : vertex)
      if (v->cell() == Cell_handle()) bad("a vertex belongs to no cell");
  }

  // A guaranteed 1-sheet triangulation may have long edges again (Lemma 4 still holds), but the
  // guarantee cannot be told from the cells: without long edges it holds anyway, with them
  // the verified mode is the safe reading (each insertion verified).
  static void install_covering_state(Core& t, int mode) {
    const Sheets h = t.covering().sheets();
    t.covering().set_state(mode == 0 ? Covering_mode::covering : Covering_mode::one_sheet_verified, h);
    t.covering().recount_long_edges(t);
    if (mode == 2 && t.covering().long_edge_incidences() == 0)
      t.covering().set_state(Covering_mode::one_sheet_guaranteed, h);
  }

  // Local checks cannot tell the torus from a multiple cover of it: each point must be one
  // vertex, and the cells must fill the stored torus exactly once (exact volume).
  static void check_one_cover_of_the_domain(const Core& t, const std::vector<Vertex_handle>& vertex,
                                            const std::vector<Cell_handle>& cells) {
    std::vector<std::array<FT, 3>> originals;
    for (const Vertex_handle& v : vertex)
      if (v->copy_index() == 0) originals.push_back({v->point().x(), v->point().y(), v->point().z()});
    std::sort(originals.begin(), originals.end());
    if (std::adjacent_find(originals.begin(), originals.end()) != originals.end()) bad("a point has two vertices");
    const auto& pred = t.predicates();
    typename Core::Geom_traits::Lifted_predicates::Exact six_volume(0);
    for (const Cell_handle& c : cells) {
      const std::array<Offset, 4> k = t.lifts(c);
      six_volume += pred.six_times_volume(c->vertex(0)->point(), k[0], c->vertex(1)->point(), k[1],
                                          c->vertex(2)->point(), k[2], c->vertex(3)->point(), k[3]);
    }
    const auto& ce = pred.exact_edge_lengths();
    if (!vertex.empty() && six_volume != 6 * ce[0] * ce[1] * ce[2] * int(t.copies()))
      bad("the cells do not fill the domain exactly once");
  }
};

} // namespace internal

template <class Gt, class Tds>
std::ostream& operator<<(std::ostream& os, const Periodic_3_Delaunay_triangulation_3<Gt, Tds>& t) {
  internal::Triangulation_io<typename Periodic_3_Delaunay_triangulation_3<Gt, Tds>::Core>::write(os, t.core());
  return os;
}

template <class Gt, class Tds>
std::istream& operator>>(std::istream& is, Periodic_3_Delaunay_triangulation_3<Gt, Tds>& t) {
  internal::Triangulation_io<typename Periodic_3_Delaunay_triangulation_3<Gt, Tds>::Core>::read(is, t.core());
  return is;
}

} // namespace p3dt

#endif // P3DT_INTERNAL_TRIANGULATION_IO_H
