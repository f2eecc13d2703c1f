// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// Output for ParaView and other VTK readers: VTK XML unstructured grids (.vtu, ASCII) of the
// Delaunay tetrahedra and of the Voronoi cells (as VTK polyhedra), with per-point and
// per-cell data.
//
// The torus has no embedding in R^3, so every tetrahedron is written with its *unwrapped*
// vertex copies (the lifted points p + k·c it uses): the mesh covers the domain once and sticks
// out of it by less than one cell. Same for the Voronoi cells, placed around their vertex.
#ifndef P3DT_VTK_WRITER_H
#define P3DT_VTK_WRITER_H

#include <p3dt/Periodic_3_voronoi_3.h>
#include <p3dt/internal/Analysis_support.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace p3dt {

/// A VTK unstructured grid in memory, written as a VTK XML `.vtu` file (ASCII, 17 significant
/// digits). Cells are VTK tetrahedra (type 10) or polyhedra (type 42).
class Vtk_unstructured_grid {
public:
  static constexpr std::uint8_t tetrahedron_type = 10;
  static constexpr std::uint8_t polyhedron_type = 42;

  /// Adds a point; returns its id.
  std::int64_t add_point(const std::array<double, 3>& p) {
    points_.insert(points_.end(), p.begin(), p.end());
    return std::int64_t(points_.size() / 3 - 1);
  }
  /// Adds a tetrahedron of four point ids (positively oriented, as VTK wants).
  void add_tetrahedron(const std::array<std::int64_t, 4>& ids) {
    check_ids(ids.begin(), ids.end());
    connectivity_.insert(connectivity_.end(), ids.begin(), ids.end());
    end_cell(tetrahedron_type);
    face_offsets_.push_back(-1);
  }
  /// Adds a closed polyhedron given by its faces (point ids in order, each face oriented
  /// outwards). Throws std::invalid_argument for a face with fewer than three points.
  void add_polyhedron(const std::vector<std::vector<std::int64_t>>& faces) {
    std::vector<std::int64_t> ids;
    faces_.push_back(std::int64_t(faces.size()));
    for (const auto& f : faces) {
      if (f.size() < 3) throw std::invalid_argument("p3dt: a polyhedron face needs 3 points");
      check_ids(f.begin(), f.end());
      faces_.push_back(std::int64_t(f.size()));
      for (std::int64_t id : f) {
        faces_.push_back(id);
        bool seen = false;
        for (std::int64_t j : ids) seen |= j == id;
        if (!seen) ids.push_back(id);
      }
    }
    connectivity_.insert(connectivity_.end(), ids.begin(), ids.end());
    end_cell(polyhedron_type);
    face_offsets_.push_back(std::int64_t(faces_.size()));
    has_polyhedra_ = true;
  }

  /// Attaches a data array: Float64 with `components` values per point or cell, or Int64
  /// (the add_integer_* versions). Throws
  /// std::invalid_argument if the size does not match or the name is not [A-Za-z0-9_]+.
  void add_point_data(const std::string& name, const std::vector<double>& v, int components = 1) {
    add_array(point_data_, name, v, components, number_of_points());
  }
  void add_integer_point_data(const std::string& name, const std::vector<std::int64_t>& v) {
    add_array(point_data_, name, std::vector<double>(), 1, number_of_points(), &v);
  }
  void add_cell_data(const std::string& name, const std::vector<double>& v, int components = 1) {
    add_array(cell_data_, name, v, components, number_of_cells());
  }
  void add_integer_cell_data(const std::string& name, const std::vector<std::int64_t>& v) {
    add_array(cell_data_, name, std::vector<double>(), 1, number_of_cells(), &v);
  }

  std::size_t number_of_points() const { return points_.size() / 3; }
  std::size_t number_of_cells() const { return types_.size(); }

  /// Writes the .vtu document.
  void write(std::ostream& os) const;
  /// Writes the .vtu file; throws std::runtime_error if it cannot be written.
  void write(const std::string& path) const {
    std::ofstream f(path);
    if (!f) throw std::runtime_error("p3dt: cannot open '" + path + "' for writing");
    write(f);
    f.close();
    if (!f) throw std::runtime_error("p3dt: cannot write '" + path + "'");
  }

private:
  struct Array {
    std::string name;
    int components;
    std::vector<double> real;
    std::vector<std::int64_t> integer;
    bool is_integer;
  };

  template <class It>
  void check_ids(It first, It last) const {
    for (; first != last; ++first)
      if (*first < 0 || std::size_t(*first) >= number_of_points())
        throw std::invalid_argument("p3dt: VTK cell refers to point " + std::to_string(*first) +
                                    " of " + std::to_string(number_of_points()));
  }
  void end_cell(std::uint8_t type) {
    offsets_.push_back(std::int64_t(connectivity_.size()));
    types_.push_back(type);
  }
  static void add_array(std::vector<Array>& to, const std::string& name, const std::vector<double>& v,
                        int components, std::size_t count, const std::vector<std::int64_t>* integer = nullptr) {
    bool ok = !name.empty();
    for (char ch : name)
      ok &= (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_';
    if (!ok) throw std::invalid_argument("p3dt: VTK array name '" + name + "' is not [A-Za-z0-9_]+");
    const std::size_t size = integer ? integer->size() : v.size();
    if (components < 1 || size != count * std::size_t(components))
      throw std::invalid_argument("p3dt: VTK array '" + name + "' has " + std::to_string(size) +
                                  " values, expected " + std::to_string(count) + " x " +
                                  std::to_string(components));
    to.push_back({name, components, v, integer ? *integer : std::vector<std::int64_t>(), integer != nullptr});
  }
  static void write_values(std::ostream& os, const std::vector<double>& v) {
    for (std::size_t i = 0; i < v.size(); ++i) os << (i % 9 == 0 ? "\n" : " ") << v[i];
    os << '\n';
  }
  template <class Int>
  static void write_integers(std::ostream& os, const std::vector<Int>& v) {
    for (std::size_t i = 0; i < v.size(); ++i) os << (i % 20 == 0 ? "\n" : " ") << std::int64_t(v[i]);
    os << '\n';
  }
  static void write_arrays(std::ostream& os, const char* tag, const std::vector<Array>& arrays) {
    os << "      <" << tag << ">\n";
    for (const Array& a : arrays) {
      os << "        <DataArray type=\"" << (a.is_integer ? "Int64" : "Float64") << "\" Name=\"" << a.name
         << "\" NumberOfComponents=\"" << a.components << "\" format=\"ascii\">";
      if (a.is_integer) write_integers(os, a.integer);
      else write_values(os, a.real);
      os << "        </DataArray>\n";
    }
    os << "      </" << tag << ">\n";
  }

  std::vector<double> points_;
  std::vector<std::int64_t> connectivity_, offsets_, faces_, face_offsets_;
  std::vector<std::uint8_t> types_;
  std::vector<Array> point_data_, cell_data_;
  bool has_polyhedra_ = false;
};

inline void Vtk_unstructured_grid::write(std::ostream& os) const {
  const auto precision = os.precision(std::numeric_limits<double>::max_digits10);
  os << "<?xml version=\"1.0\"?>\n"
     << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
     << "  <UnstructuredGrid>\n"
     << "    <Piece NumberOfPoints=\"" << number_of_points() << "\" NumberOfCells=\"" << number_of_cells() << "\">\n";
  write_arrays(os, "PointData", point_data_);
  write_arrays(os, "CellData", cell_data_);
  os << "      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">";
  write_values(os, points_);
  os << "        </DataArray>\n      </Points>\n      <Cells>\n";
  const auto int_array = [&](const char* name, const auto& v, const char* type) {
    os << "        <DataArray type=\"" << type << "\" Name=\"" << name << "\" format=\"ascii\">";
    write_integers(os, v);
    os << "        </DataArray>\n";
  };
  int_array("connectivity", connectivity_, "Int64");
  int_array("offsets", offsets_, "Int64");
  int_array("types", types_, "UInt8");
  if (has_polyhedra_) {
    int_array("faces", faces_, "Int64");
    int_array("faceoffsets", face_offsets_, "Int64");
  }
  os << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  os.precision(precision);
}

/// A grid built from a triangulation, with the input index of each VTK point and cell (the
/// vertex it stands for; for Delaunay cells, `cell_index` is empty: their order is that of
/// `t.unique_cell_handles()`), so per-vertex arrays can be attached in input order.
struct Periodic_vtk_grid {
  Vtk_unstructured_grid grid;
  std::vector<std::size_t> point_index;
  std::vector<std::size_t> cell_index;

  /// Attaches a per-vertex array (indexed by input index, `components` values each) to the
  /// points (Delaunay mesh) or to the cells (Voronoi mesh).
  void add_vertex_data_to_points(const std::string& name, const std::vector<double>& by_input, int components = 1) {
    grid.add_point_data(name, gather(point_index, by_input, components), components);
  }
  void add_vertex_data_to_cells(const std::string& name, const std::vector<double>& by_input, int components = 1) {
    grid.add_cell_data(name, gather(cell_index, by_input, components), components);
  }

private:
  static std::vector<double> gather(const std::vector<std::size_t>& index, const std::vector<double>& by_input,
                                    int components) {
    std::vector<double> out;
    out.reserve(index.size() * std::size_t(components));
    for (std::size_t i : index) {
      if ((i + 1) * std::size_t(components) > by_input.size())
        throw std::invalid_argument("p3dt: per-vertex array too short for input index " + std::to_string(i));
      for (int a = 0; a < components; ++a) out.push_back(by_input[i * std::size_t(components) + std::size_t(a)]);
    }
    return out;
  }
};

/// The tetrahedra of the torus, each once (in the order of `t.unique_cell_handles()`), as VTK
/// tetrahedra. Points: first the vertices, in increasing input index, then one point per
/// unwrapped copy used by a cell (a vertex with a non-zero lift). Data: point array
/// `input_index` (Int64) and cell array `volume`.
template <class Tr, class Index = Info_index>
Periodic_vtk_grid delaunay_vtk_grid(const Tr& t, const Index& index = Index()) {
  Periodic_vtk_grid out;
  const std::size_t n = internal::input_size(t, index, 0);
  std::vector<std::int64_t> id_of_input(n, -1);
  std::vector<typename Tr::Vertex_handle> by_input(n);
  for (auto v : t.unique_vertex_handles()) by_input[index(v)] = v;
  for (std::size_t i = 0; i < n; ++i) {
    if (by_input[i] == typename Tr::Vertex_handle()) continue;
    const auto& p = by_input[i]->point();
    id_of_input[i] = out.grid.add_point({CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())});
    out.point_index.push_back(i);
  }
  std::vector<double> volume;
  const internal::Vec3<double> edges = internal::domain_edges<double>(t);
  for (auto c : t.unique_cell_handles()) {
    std::array<std::int64_t, 4> ids;
    for (int i = 0; i < 4; ++i) {
      const std::size_t k = index(t.original(c->vertex(i)));
      if (t.get_offset(c, i).is_null()) {
        ids[std::size_t(i)] = id_of_input[k];
      } else {
        const auto p = t.point(c, i);
        ids[std::size_t(i)] = out.grid.add_point({CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())});
        out.point_index.push_back(k);
      }
    }
    out.grid.add_tetrahedron(ids);
    const auto r = internal::cell_frame<double>(t, c, 0, edges);
    volume.push_back(internal::triple(r[1], r[2], r[3]) / 6);
  }
  std::vector<std::int64_t> input(out.point_index.begin(), out.point_index.end());
  out.grid.add_integer_point_data("input_index", input);
  out.grid.add_cell_data("volume", volume);
  return out;
}

/// The Voronoi cells, one VTK polyhedron per vertex, each placed around its vertex's position
/// (voronoi_cell()). Faces with fewer than three distinct corners (zero area, cospherical
/// input) are left out; corners are shared within a cell. The polyhedra are ordered by their
/// number of corners, then by input index: meshio 5 groups polyhedra into blocks by that number
/// and assigns cell data assuming this order. `cell_index` and the cell array `input_index`
/// (Int64) give each polyhedron's vertex; cell array `voronoi_volume`. `progress` as in
/// voronoi_volumes(); an empty grid on cancel.
template <class Tr, class Index = Info_index>
Periodic_vtk_grid voronoi_vtk_grid(const Tr& t, const Index& index = Index(),
                                   const Progress_callback& progress = Progress_callback()) {
  using Point = typename Tr::Point;
  struct Polyhedron {
    std::size_t input;
    double volume;
    std::vector<Point> corners; // each once
    std::vector<std::vector<std::int64_t>> faces; // local corner numbers
  };
  const std::size_t n = internal::input_size(t, index, 0);
  std::vector<typename Tr::Vertex_handle> by_input(n);
  for (auto v : t.unique_vertex_handles()) by_input[index(v)] = v;
  std::vector<Polyhedron> cells;
  internal::Progress_reporter report(progress, n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!report(i)) return Periodic_vtk_grid();
    if (by_input[i] == typename Tr::Vertex_handle()) continue;
    const Voronoi_cell<Tr> cell = voronoi_cell(t, by_input[i]);
    Polyhedron p{i, cell.volume, {}, {}};
    for (const auto& f : cell.faces) {
      if (f.polygon.size() < 3) continue;
      std::vector<std::int64_t> face;
      for (const Point& x : f.polygon) {
        std::size_t j = 0;
        while (j < p.corners.size() && !(p.corners[j] == x)) ++j;
        if (j == p.corners.size()) p.corners.push_back(x);
        face.push_back(std::int64_t(j));
      }
      p.faces.push_back(std::move(face));
    }
    cells.push_back(std::move(p));
  }
  if (!report.finish()) return Periodic_vtk_grid();
  std::stable_sort(cells.begin(), cells.end(),
                   [](const Polyhedron& a, const Polyhedron& b) { return a.corners.size() < b.corners.size(); });
  Periodic_vtk_grid out;
  std::vector<double> volume;
  for (Polyhedron& p : cells) {
    const std::int64_t first = std::int64_t(out.grid.number_of_points());
    for (const Point& x : p.corners) {
      out.grid.add_point({CGAL::to_double(x.x()), CGAL::to_double(x.y()), CGAL::to_double(x.z())});
      out.point_index.push_back(p.input);
    }
    for (auto& f : p.faces)
      for (std::int64_t& id : f) id += first;
    out.grid.add_polyhedron(p.faces);
    out.cell_index.push_back(p.input);
    volume.push_back(p.volume);
  }
  std::vector<std::int64_t> input(out.cell_index.begin(), out.cell_index.end());
  out.grid.add_integer_cell_data("input_index", input);
  out.grid.add_cell_data("voronoi_volume", volume);
  return out;
}

} // namespace p3dt

#endif // P3DT_VTK_WRITER_H
