// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// The Voronoi diagram of the torus, as the dual of a Periodic_3_Delaunay_triangulation_3:
// circumcentres, Voronoi cells with their faces, Voronoi volumes, neighbours with face areas,
// and contiguous Voronoi volumes (the volume of the star of a vertex).
//
// All functions work in both states of the triangulation (1 sheet and the 27-sheeted
// covering: they visit each simplex of the torus once) and never form a translated coordinate
// p + k·c: every construction is made relative to a vertex of the cell (see
// internal/Dual_geometry.h). The number type NT of the volume functions chooses the
// arithmetic: double (fast, rounded), or CGAL::Exact_rational (exact: then the sums below hold
// with equality).
//
// Per-vertex results are arrays indexed by the *input index* of each vertex, read by an index
// map (default: `v->info()`, see Info_index), so a simulation code can use them in its own
// particle order. Entries of indices that no vertex carries (duplicate input points, which map
// to one vertex) hold internal::missing_value<NT>() — NaN in floating point.
//
// Threads: with a data structure tagged CGAL::Parallel_tag, the volume functions and
// voronoi_neighbors() run on the threads of the current TBB arena (internal/Cell_terms.h),
// with the same result, bit for bit, on any number of threads. The index map must then be safe to call from several
// threads at once (Info_index is). Another triangulation of the same points (built on another
// number of threads, say) has the same cells in another order in memory: its volumes agree up
// to rounding, exactly with CGAL::Exact_rational.
#ifndef P3DT_PERIODIC_3_VORONOI_3_H
#define P3DT_PERIODIC_3_VORONOI_3_H

#include <p3dt/internal/Analysis_support.h>
#include <p3dt/internal/Cell_terms.h>
#include <p3dt/internal/Dual_geometry.h>
#include <p3dt/internal/Tds_access.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <vector>

namespace p3dt {

// ---- Circumcentres ---------------------------------------------------------------------------

/// The circumcentre of the lifted tetrahedron `t.tetrahedron(t.periodic_tetrahedron(c))`, in
/// the same frame (it may lie outside the domain). Computed relative to vertex 0 of the cell,
/// then translated: with a double kernel it is rounded once at the end, whatever the lifts.
template <class Tr>
typename Tr::Point circumcenter(const Tr& t, typename Tr::Cell_handle c) {
  using V = internal::Vec3<double>;
  const auto r = internal::cell_frame<double>(t, c, 0, internal::domain_edges<double>(t));
  const V cc = internal::circumcentre_in_frame(t, c, 0, r);
  const typename Tr::Point p0 = t.point(c, 0);
  return typename Tr::Point(CGAL::to_double(p0.x()) + cc.x, CGAL::to_double(p0.y()) + cc.y,
                            CGAL::to_double(p0.z()) + cc.z);
}

/// The Voronoi vertex dual to cell c: its circumcentre as a point of the domain
/// (circumcenter() moved into [a, a+c)^3 by `canonicalize_point`).
template <class Tr>
typename Tr::Point dual(const Tr& t, typename Tr::Cell_handle c) {
  return t.canonicalize_point(circumcenter(t, c));
}

// ---- Volumes ---------------------------------------------------------------------------------

/// The volume of the Voronoi cell of every vertex, indexed by input index (see the file
/// comment). Sum over all vertices: the volume c_x·c_y·c_z of the torus (exactly with
/// CGAL::Exact_rational, which throws std::invalid_argument if a coordinate or an edge of the
/// domain is not a double).
///
/// Method: each cell contributes, for each of its vertices i and edges (i, j), the signed
/// volumes of the tetrahedra (p_i, midpoint of ij, circumcentre of a facet through ij,
/// circumcentre of the cell) — a decomposition of the Voronoi cell that holds for obtuse
/// cells too (signed pieces cancel). O(number of cells); no allocation but the result (and,
/// on several threads, the terms of the cells in flight).
///
/// `n`: the number of inputs (0: one more than the largest index). `progress`: see
/// Progress_callback; if it returns false, the result is an empty vector.
template <class NT = double, class Tr, class Index = Info_index>
std::vector<NT> voronoi_volumes(const Tr& t, const Index& index = Index(), std::size_t n = 0,
                                const Progress_callback& progress = Progress_callback());

/// The contiguous Voronoi volume of every vertex: the total volume of the tetrahedra incident
/// to it (the "contiguous Voronoi cell" W_i of the DTFE). Sum: 4·c_x·c_y·c_z (every tetrahedron is
/// counted by its four vertices; exactly with CGAL::Exact_rational). Arguments as
/// voronoi_volumes().
template <class NT = double, class Tr, class Index = Info_index>
std::vector<NT> contiguous_voronoi_volumes(const Tr& t, const Index& index = Index(), std::size_t n = 0,
                                           const Progress_callback& progress = Progress_callback());

// ---- Cells and neighbours --------------------------------------------------------------------

/// One face of a Voronoi cell: the part of the bisector plane of the cell's vertex v and the
/// copy `neighbor->point() + offset·c` of a Delaunay neighbour.
template <class Tr>
struct Voronoi_face {
  typename Tr::Vertex_handle neighbor; ///< the neighbour's original vertex
  typename Tr::Offset offset;          ///< its copy, relative to v's position v->point()
  /// The face's corners (circumcentres of the cells around the Delaunay edge), in order,
  /// counter-clockwise seen from outside the cell, around v's own position v->point().
  /// Corners that coincide exactly (cospherical points) are listed once.
  std::vector<typename Tr::Point> polygon;
  double area = 0; ///< may be 0 for a Delaunay edge of cospherical points
};

/// The Voronoi cell of a vertex, placed around the vertex's position in the domain (so it
/// may stick out of the domain: the periodic copies are resolved).
template <class Tr>
struct Voronoi_cell {
  typename Tr::Vertex_handle vertex; ///< original vertex
  std::vector<Voronoi_face<Tr>> faces;
  double volume = 0; ///< sum over the faces of area × (distance to the bisector) / 3
};

/// The Voronoi cell of v (a copy is replaced by its original). O(size of the star of v).
template <class Tr>
Voronoi_cell<Tr> voronoi_cell(const Tr& t, typename Tr::Vertex_handle v);

/// A Voronoi neighbour of a vertex: its input index, the offset of the copy (relative to the
/// vertex, in units of c) and the area of the common face.
struct Voronoi_neighbor {
  std::size_t index;
  std::array<int, 3> offset;
  double area;
};

/// The Voronoi neighbours (= Delaunay neighbours) of every vertex with the face areas,
/// indexed by input index; one entry per Delaunay edge, so a neighbour appears twice when it
/// is adjacent through two different copies (possible in the covering only). Areas can be 0
/// for degenerate input (a Delaunay edge chosen by the symbolic perturbation among
/// cospherical points). Arguments as voronoi_volumes(); empty result on cancel.
template <class Tr, class Index = Info_index>
std::vector<std::vector<Voronoi_neighbor>> voronoi_neighbors(const Tr& t, const Index& index = Index(),
                                                             std::size_t n = 0,
                                                             const Progress_callback& progress = Progress_callback());

// ---- Definitions -----------------------------------------------------------------------------

namespace internal {

/// The dual face of the edge (c, i, j): the Voronoi vertices of the cells around it, relative
/// to the lifted vertex i, and the lifted edge vector d = p_j - p_i. Returns S = Σ c_k × c_{k+1}
/// over the polygon: its area is |d·S| / (2|d|), and the pyramid from p_i over it has volume
/// |d·S| / 12.
template <class Tr>
Vec3<double> dual_face(const Tr& t, typename Tr::Cell_handle c, int i, int j, Vec3<double>& d,
                       std::vector<Vec3<double>>* polygon) {
  const Vec3<double> edges = domain_edges<double>(t);
  const auto vi = c->vertex(i);
  const auto ri = cell_frame<double>(t, c, i, edges);
  d = ri[std::size_t(j)];
  std::vector<Vec3<double>> local;
  std::vector<Vec3<double>>& corners = polygon ? *polygon : local;
  corners.clear();
  auto circ = t.tds().incident_cells(typename Tr::Edge(c, i, j));
  const auto done = circ;
  do {
    const typename Tr::Cell_handle cc = circ;
    const int ii = cc->index(vi);
    const auto r = cell_frame<double>(t, cc, ii, edges);
    const Vec3<double> x = circumcentre_in_frame(t, cc, ii, r); // relative to vertex ii
    if (corners.empty() || !(corners.back() == x)) corners.push_back(x);
    ++circ;
  } while (circ != done);
  if (corners.size() > 1 && corners.front() == corners.back()) corners.pop_back();
  Vec3<double> s;
  for (std::size_t k = 0; k < corners.size(); ++k) s += cross(corners[k], corners[(k + 1) % corners.size()]);
  if (dot(d, s) < 0) { // orient counter-clockwise about d (seen from outside the cell)
    std::reverse(corners.begin(), corners.end());
    s = s * -1.0;
  }
  return s;
}

} // namespace internal

template <class NT, class Tr, class Index>
std::vector<NT> voronoi_volumes(const Tr& t, const Index& index, std::size_t n,
                                const Progress_callback& progress) {
  using V = internal::Vec3<NT>;
  n = internal::input_size(t, index, n);
  std::vector<NT> volume(n, internal::missing_value<NT>());
  for (auto v : t.unique_vertex_handles()) volume[index(v)] = NT(0);
  const internal::Vec3<NT> edges = internal::domain_edges<NT>(t);
  auto terms = [&t, &index, &edges](typename Tr::Cell_handle c, auto&& emit) {
    const auto r = internal::cell_frame<NT>(t, c, 0, edges); // r[0] is the origin
    const V cc = internal::circumcentre_in_frame(t, c, 0, r);
    std::array<V, 4> facet_cc; // circumcentre of the facet opposite l
    for (int l = 0; l < 4; ++l) {
      const int a = (l + 1) & 3, b = (l + 2) & 3, e = (l + 3) & 3;
      facet_cc[std::size_t(l)] =
          r[std::size_t(a)] + internal::triangle_circumcentre(r[std::size_t(b)] - r[std::size_t(a)],
                                                              r[std::size_t(e)] - r[std::size_t(a)]);
    }
    for (int i = 0; i < 4; ++i) {
      NT sum(0);
      for (int j = 0; j < 4; ++j) {
        if (j == i) continue;
        int k, l;
        internal::even_completion(i, j, k, l);
        const V& o = r[std::size_t(i)];
        const V d = r[std::size_t(j)] - o, x = cc - o;
        // Counter-clockwise about d inside this cell: facet (i,j,k) -> cell -> facet (i,j,l).
        sum += internal::dot(d, internal::cross(facet_cc[std::size_t(l)] - o, x) +
                                    internal::cross(x, facet_cc[std::size_t(k)] - o));
      }
      emit(index(t.original(c->vertex(i))), sum / NT(12));
    }
  };
  internal::Progress_reporter report(progress, t.number_of_cells());
  if (!internal::for_each_cell_term<NT>(t, terms, [&volume](std::size_t i, const NT& x) { volume[i] += x; }, report))
    return {};
  return volume;
}

template <class NT, class Tr, class Index>
std::vector<NT> contiguous_voronoi_volumes(const Tr& t, const Index& index, std::size_t n,
                                           const Progress_callback& progress) {
  n = internal::input_size(t, index, n);
  std::vector<NT> volume(n, internal::missing_value<NT>());
  for (auto v : t.unique_vertex_handles()) volume[index(v)] = NT(0);
  const internal::Vec3<NT> edges = internal::domain_edges<NT>(t);
  auto terms = [&t, &index, &edges](typename Tr::Cell_handle c, auto&& emit) {
    const auto r = internal::cell_frame<NT>(t, c, 0, edges);
    const NT v = internal::triple(r[1], r[2], r[3]) / NT(6); // positive: cells are oriented
    for (int i = 0; i < 4; ++i) emit(index(t.original(c->vertex(i))), v);
  };
  internal::Progress_reporter report(progress, t.number_of_cells());
  if (!internal::for_each_cell_term<NT>(t, terms, [&volume](std::size_t i, const NT& x) { volume[i] += x; }, report))
    return {};
  return volume;
}

template <class Tr>
Voronoi_cell<Tr> voronoi_cell(const Tr& t, typename Tr::Vertex_handle v) {
  using Cell_handle = typename Tr::Cell_handle;
  using Vertex_handle = typename Tr::Vertex_handle;
  v = t.original(v);
  Voronoi_cell<Tr> cell;
  cell.vertex = v;
  std::vector<Cell_handle> star;
  internal::star_cells(v, star);
  std::vector<Vertex_handle> seen; // the stored neighbour vertices (a simplicial complex: one edge each)
  std::vector<internal::Vec3<double>> corners;
  const double x0 = CGAL::to_double(v->point().x()), y0 = CGAL::to_double(v->point().y()),
               z0 = CGAL::to_double(v->point().z());
  for (Cell_handle c : star) {
    const int iv = c->index(v);
    for (int j = 0; j < 4; ++j) {
      if (j == iv || std::find(seen.begin(), seen.end(), c->vertex(j)) != seen.end()) continue;
      seen.push_back(c->vertex(j));
      internal::Vec3<double> d;
      const internal::Vec3<double> s = internal::dual_face(t, c, iv, j, d, &corners);
      Voronoi_face<Tr> face;
      face.neighbor = t.original(c->vertex(j));
      face.offset = t.get_offset(c, j) - t.get_offset(c, iv);
      const double ds = internal::dot(d, s);
      face.area = ds / (2 * std::sqrt(internal::dot(d, d)));
      for (const auto& q : corners) face.polygon.emplace_back(x0 + q.x, y0 + q.y, z0 + q.z);
      cell.volume += ds / 12;
      cell.faces.push_back(std::move(face));
    }
  }
  return cell;
}

template <class Tr, class Index>
std::vector<std::vector<Voronoi_neighbor>> voronoi_neighbors(const Tr& t, const Index& index, std::size_t n,
                                                             const Progress_callback& progress) {
  using Cell_handle = typename Tr::Cell_handle;
  n = internal::input_size(t, index, n);
  std::vector<std::vector<Voronoi_neighbor>> out(n);
  // The edges of t.unique_edges(), in its order: CGAL's edge iterator reports an edge with the
  // cell of least address around it, in the cells' order, edges (0,1), (0,2), ... (2,3).
  auto terms = [&t, &index, corners = std::vector<internal::Vec3<double>>()](Cell_handle c, auto&& emit) mutable {
    for (int i = 0; i < 3; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const typename Tr::Edge e(c, i, j);
        auto around = t.tds().incident_cells(e);
        do ++around;
        while (c < Cell_handle(around));
        if (Cell_handle(around) != c || !t.is_canonical(e)) continue;
        internal::Vec3<double> d;
        const internal::Vec3<double> s = internal::dual_face(t, c, i, j, d, &corners);
        const double area = internal::dot(d, s) / (2 * std::sqrt(internal::dot(d, d)));
        const std::size_t a = index(t.original(c->vertex(i))), b = index(t.original(c->vertex(j)));
        const auto k = t.get_offset(c, j) - t.get_offset(c, i);
        emit(a, Voronoi_neighbor{b, {k[0], k[1], k[2]}, area});
        emit(b, Voronoi_neighbor{a, {-k[0], -k[1], -k[2]}, area});
      }
  };
  internal::Progress_reporter report(progress, t.tds().number_of_cells());
  if (!internal::for_each_cell_term<Voronoi_neighbor>(
          t, t.cell_handles(), terms, [&out](std::size_t i, const Voronoi_neighbor& x) { out[i].push_back(x); }, report))
    return {};
  return out;
}

} // namespace p3dt

#endif // P3DT_PERIODIC_3_VORONOI_3_H
