// Tests of include/p3dt/Vtk_writer.h: the .vtu document's structure, argument checks, and the
// Delaunay and Voronoi grids of triangulations in both states. The test
// VtkWriter.ReferenceFilesForAnIndependentReader also writes files that the ctest
// `vtu_meshio_readback` reads back with meshio (scripts/check_vtu_meshio.py), an independent
// reader: into $P3DT_VTK_OUTPUT_DIR when set, else into a scratch directory.
#include "support/analysis_helpers.h"

#include <p3dt/Periodic_3_dtfe_3.h>
#include <p3dt/Vtk_writer.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::vtk_writer_tests {

namespace {

std::string to_text(const p3dt::Vtk_unstructured_grid& g) {
  std::ostringstream s;
  g.write(s);
  return s.str();
}

// The whitespace-separated values of the DataArray named `name`.
std::vector<double> array_values(const std::string& doc, const std::string& name) {
  const std::string key = "Name=\"" + name + "\"";
  const std::size_t at = doc.find(key);
  if (at == std::string::npos) return {};
  const std::size_t begin = doc.find('>', at) + 1, end = doc.find("</DataArray>", begin);
  std::istringstream s(doc.substr(begin, end - begin));
  std::vector<double> v;
  for (double x; s >> x;) v.push_back(x);
  return v;
}

TEST(VtkWriter, DocumentOfOneTetrahedron) {
  p3dt::Vtk_unstructured_grid g;
  for (const auto& p : {std::array<double, 3>{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}) g.add_point(p);
  g.add_tetrahedron({0, 1, 2, 3});
  g.add_point_data("density", std::vector<double>{1, 2, 3, 0.1});
  g.add_integer_point_data("input_index", {3, 2, 1, 0});
  g.add_cell_data("velocity", std::vector<double>{1, -2, 3}, 3);
  const std::string doc = to_text(g);
  EXPECT_NE(doc.find("<VTKFile type=\"UnstructuredGrid\""), std::string::npos);
  EXPECT_NE(doc.find("NumberOfPoints=\"4\" NumberOfCells=\"1\""), std::string::npos);
  EXPECT_EQ(array_values(doc, "connectivity"), (std::vector<double>{0, 1, 2, 3}));
  EXPECT_EQ(array_values(doc, "offsets"), (std::vector<double>{4}));
  EXPECT_EQ(array_values(doc, "types"), (std::vector<double>{10}));
  EXPECT_EQ(array_values(doc, "density"), (std::vector<double>{1, 2, 3, 0.1})); // 17 digits: exact
  EXPECT_EQ(array_values(doc, "input_index"), (std::vector<double>{3, 2, 1, 0}));
  EXPECT_EQ(array_values(doc, "velocity"), (std::vector<double>{1, -2, 3}));
  EXPECT_EQ(doc.find("faces"), std::string::npos); // no polyhedra, no face arrays
  EXPECT_NE(doc.find("Name=\"velocity\" NumberOfComponents=\"3\""), std::string::npos);
}

TEST(VtkWriter, DocumentOfOnePolyhedron) {
  p3dt::Vtk_unstructured_grid g;
  for (const auto& p : {std::array<double, 3>{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}) g.add_point(p);
  g.add_polyhedron({{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}});
  const std::string doc = to_text(g);
  EXPECT_EQ(array_values(doc, "types"), (std::vector<double>{42}));
  EXPECT_EQ(array_values(doc, "connectivity"), (std::vector<double>{0, 2, 1, 3}));
  EXPECT_EQ(array_values(doc, "faces"), (std::vector<double>{4, 3, 0, 2, 1, 3, 0, 1, 3, 3, 0, 3, 2, 3, 1, 2, 3}));
  EXPECT_EQ(array_values(doc, "faceoffsets"), (std::vector<double>{17}));
}

TEST(VtkWriter, BadArgumentsThrow) {
  p3dt::Vtk_unstructured_grid g;
  g.add_point({0, 0, 0});
  EXPECT_THROW(g.add_tetrahedron({0, 0, 0, 1}), std::invalid_argument);
  EXPECT_THROW(g.add_polyhedron({{0, 0}}), std::invalid_argument);
  EXPECT_THROW(g.add_point_data("two values", std::vector<double>{1.0}), std::invalid_argument);
  EXPECT_THROW(g.add_point_data("a<b", std::vector<double>{1.0}), std::invalid_argument);
  EXPECT_THROW(g.add_point_data("short", std::vector<double>{1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(g.add_integer_cell_data("none", {1}), std::invalid_argument);
  EXPECT_THROW(g.write(std::string("/nonexistent-directory/x.vtu")), std::runtime_error);
  EXPECT_EQ(g.number_of_points(), 1u);
  EXPECT_EQ(g.number_of_cells(), 0u);
}

class Vtk_on_inputs : public ::testing::TestWithParam<Analysis_input> {};

TEST_P(Vtk_on_inputs, DelaunayGridCoversTheTorusOnce) {
  const Analysis_input& in = GetParam();
  T_index t(in.domain.iso());
  triangulate_indexed(t, in.points);
  p3dt::Periodic_vtk_grid g = p3dt::delaunay_vtk_grid(t);
  EXPECT_EQ(g.grid.number_of_cells(), t.number_of_cells());
  ASSERT_EQ(g.point_index.size(), g.grid.number_of_points());
  for (std::size_t i = 0; i < in.points.size(); ++i) EXPECT_EQ(g.point_index[i], i); // vertices first
  g.add_vertex_data_to_points("density", p3dt::dtfe_densities(t, 1.0));
  const std::string doc = to_text(g.grid);
  const auto volume = array_values(doc, "volume");
  const auto points = array_values(doc, "Points") ; // no Name on the points array
  double sum = 0;
  for (double v : volume) {
    EXPECT_GT(v, 0.0);
    sum += v;
  }
  EXPECT_NEAR(sum / in.domain.volume(), 1.0, 1e-12) << in.name;
  EXPECT_EQ(array_values(doc, "density").size(), g.grid.number_of_points());
  EXPECT_TRUE(points.empty());
}

TEST_P(Vtk_on_inputs, VoronoiGridHasOnePolyhedronPerVertex) {
  const Analysis_input& in = GetParam();
  T_index t(in.domain.iso());
  triangulate_indexed(t, in.points);
  p3dt::Periodic_vtk_grid g = p3dt::voronoi_vtk_grid(t);
  EXPECT_EQ(g.grid.number_of_cells(), in.points.size());
  g.add_vertex_data_to_cells("density", p3dt::dtfe_densities(t, 1.0));
  const std::string doc = to_text(g.grid);
  const auto volume = array_values(doc, "voronoi_volume");
  double sum = 0;
  for (double v : volume) sum += v;
  EXPECT_NEAR(sum / in.domain.volume(), 1.0, 1e-9) << in.name;
  EXPECT_EQ(array_values(doc, "types"), std::vector<double>(in.points.size(), 42));
}

INSTANTIATE_TEST_SUITE_P(Inputs, Vtk_on_inputs, ::testing::ValuesIn(analysis_inputs()),
                         [](const auto& info) { return info.param.name; });

// Files for scripts/check_vtu_meshio.py: for a 1-sheeted and a covering triangulation, the
// Delaunay and Voronoi grids and a key=value file of what the reader must find.
TEST(VtkWriter, ReferenceFilesForAnIndependentReader) {
  namespace fs = std::filesystem;
  const char* env = std::getenv("P3DT_VTK_OUTPUT_DIR");
  const fs::path dir = env ? fs::path(env) : fs::temp_directory_path() / "p3dt_vtk_reference";
  fs::create_directories(dir);
  const std::vector<Analysis_input> cases = {
      {"one_sheet", big_cube, random_dyadic_points(400, big_cube, 31), true},
      {"covering", unit_cube, random_dyadic_points(7, unit_cube, 32), false}};
  for (const Analysis_input& in : cases) {
    T_index t(in.domain.iso());
    triangulate_indexed(t, in.points);
    ASSERT_EQ(t.is_1_cover(), in.one_sheet);
    const auto rho = p3dt::dtfe_densities(t, 1.0);
    const auto vol = p3dt::voronoi_volumes(t);
    p3dt::Periodic_vtk_grid d = p3dt::delaunay_vtk_grid(t);
    d.add_vertex_data_to_points("density", rho);
    d.add_vertex_data_to_points("voronoi_volume", vol);
    d.grid.write((dir / (in.name + "_delaunay.vtu")).string());
    p3dt::Periodic_vtk_grid v = p3dt::voronoi_vtk_grid(t);
    v.add_vertex_data_to_cells("density", rho);
    v.grid.write((dir / (in.name + "_voronoi.vtu")).string());
    std::ofstream info(dir / (in.name + "_expected.txt"));
    info.precision(17);
    info << "vertices " << t.number_of_vertices() << "\ncells " << t.number_of_cells() << "\npoints "
         << d.grid.number_of_points() << "\nedge " << in.domain.c << "\nlower " << in.domain.a << '\n';
    ASSERT_TRUE(info.good());
  }
}

} // namespace

} // namespace p3dt_test::vtk_writer_tests
