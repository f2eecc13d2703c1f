// The facet gluing of internal/Tds_gluing.h. A reference complex is built by CGAL's own data
// structure (the boundary of a 4-simplex, then fixed-seed stellar subdivisions of cells,
// facets and edges: always a closed, consistently oriented simplicial complex); its cells are
// rebuilt from their vertices alone in a fresh data structure and glued. Then:
//  * CGAL's is_valid() holds and every neighbour is the reference's one and the one an
//    independent brute-force facet matching finds;
//  * a plan made before the cells have their vertices (through the vertex functor) changes
//    nothing and glues them the same way once applied;
//  * cells that do not form a closed simplicial complex are refused, and nothing is glued.
#include <p3dt/internal/Tds_gluing.h>

#include <CGAL/Triangulation_data_structure_3.h>

#include <gtest/gtest.h>

#include <array>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::tds_gluing_tests {

namespace {

using Tds = CGAL::Triangulation_data_structure_3<>;
using Cell_handle = Tds::Cell_handle;
using Vertex_handle = Tds::Vertex_handle;
using Quad = std::array<int, 4>; // the vertex numbers of a cell, in order

// A closed complex with `moves` stellar subdivisions after the 4-simplex's boundary.
void build_reference(Tds& tds, int moves, unsigned seed) {
  const Vertex_handle star = tds.insert_increase_dimension();
  for (int i = 1; i < 5; ++i) tds.insert_increase_dimension(star);
  std::mt19937 rng(seed);
  for (int m = 0; m < moves; ++m) {
    std::vector<Cell_handle> cells;
    for (auto c = tds.cells_begin(); c != tds.cells_end(); ++c) cells.push_back(c);
    const Cell_handle c = cells[rng() % cells.size()];
    const int i = int(rng() % 4), j = (i + 1 + int(rng() % 3)) % 4;
    if (m % 3 == 0) tds.insert_in_cell(c);
    else if (m % 3 == 1) tds.insert_in_facet(c, i);
    else tds.insert_in_edge(c, i, j);
  }
  ASSERT_TRUE(tds.is_valid());
}

// The reference's cells as vertex numbers, and its neighbour relation as cell numbers.
struct Numbered {
  std::vector<Quad> cells;
  std::vector<std::array<int, 4>> neighbours;
  int vertices = 0;
};

Numbered number(const Tds& tds) {
  Numbered n;
  std::map<Vertex_handle, int> vid;
  std::map<Cell_handle, int> cid;
  for (auto v = tds.vertices_begin(); v != tds.vertices_end(); ++v) vid[v] = n.vertices++;
  for (auto c = tds.cells_begin(); c != tds.cells_end(); ++c) cid[c] = int(cid.size());
  for (auto c = tds.cells_begin(); c != tds.cells_end(); ++c) {
    n.cells.push_back({vid[c->vertex(0)], vid[c->vertex(1)], vid[c->vertex(2)], vid[c->vertex(3)]});
    n.neighbours.push_back({cid[c->neighbor(0)], cid[c->neighbor(1)], cid[c->neighbor(2)], cid[c->neighbor(3)]});
  }
  return n;
}

// A fresh data structure with the cells of `quads` on new vertices, not glued.
std::vector<Cell_handle> rebuild(Tds& tds, int vertices, const std::vector<Quad>& quads) {
  tds.set_dimension(3);
  std::vector<Vertex_handle> v;
  for (int i = 0; i < vertices; ++i) v.push_back(tds.create_vertex());
  std::vector<Cell_handle> cells;
  for (const Quad& q : quads) cells.push_back(tds.create_cell(v[q[0]], v[q[1]], v[q[2]], v[q[3]]));
  return cells;
}

bool none_glued(const std::vector<Cell_handle>& cells) {
  for (const Cell_handle& c : cells)
    for (int i = 0; i < 4; ++i)
      if (c->neighbor(i) != Cell_handle()) return false;
  return true;
}

// Brute force: the one other cell with the facet's three vertices.
Cell_handle matching_cell(const std::vector<Cell_handle>& cells, Cell_handle c, int i) {
  Cell_handle found;
  int matches = 0;
  for (const Cell_handle& d : cells) {
    if (d == c) continue;
    int shared = 0;
    for (int j = 0; j < 4; ++j)
      if (j != i && d->has_vertex(c->vertex(j))) ++shared;
    if (shared == 3) {
      found = d;
      ++matches;
    }
  }
  return matches == 1 ? found : Cell_handle();
}

void expect_glued_as_reference(const std::vector<Cell_handle>& cells, const Numbered& ref, const Tds& tds) {
  EXPECT_TRUE(tds.is_valid() || tds.is_valid(true)); // verbose only when it fails
  for (std::size_t c = 0; c < cells.size(); ++c)
    for (int i = 0; i < 4; ++i) {
      ASSERT_EQ(cells[c]->neighbor(i), cells[std::size_t(ref.neighbours[c][std::size_t(i)])]) << c << " " << i;
      ASSERT_EQ(cells[c]->neighbor(i), matching_cell(cells, cells[c], i)) << c << " " << i;
    }
}

TEST(TdsGluing, BoundaryOfA4Simplex) {
  Tds reference;
  build_reference(reference, 0, 1);
  const Numbered ref = number(reference);
  ASSERT_EQ(ref.cells.size(), 5u);
  Tds tds;
  const std::vector<Cell_handle> cells = rebuild(tds, ref.vertices, ref.cells);
  p3dt::internal::glue_cells_along_facets(cells);
  p3dt::internal::set_vertex_cells(cells);
  expect_glued_as_reference(cells, ref, tds);
}

TEST(TdsGluing, StellarSubdivisionsGlueAsCgal) {
  for (unsigned seed : {2u, 3u, 4u}) {
    Tds reference;
    build_reference(reference, 120, seed);
    const Numbered ref = number(reference);
    Tds tds;
    const std::vector<Cell_handle> cells = rebuild(tds, ref.vertices, ref.cells);
    p3dt::internal::glue_cells_along_facets(cells);
    p3dt::internal::set_vertex_cells(cells);
    for (auto v = tds.vertices_begin(); v != tds.vertices_end(); ++v) EXPECT_TRUE(v->cell()->has_vertex(v));
    expect_glued_as_reference(cells, ref, tds);
  }
}

// The switches plan the gluing before the cells change: the vertices come from the functor.
TEST(TdsGluing, PlanFromFutureVerticesChangesNothing) {
  Tds reference;
  build_reference(reference, 60, 5);
  const Numbered ref = number(reference);
  Tds tds;
  tds.set_dimension(3);
  std::vector<Vertex_handle> v;
  for (int i = 0; i < ref.vertices; ++i) v.push_back(tds.create_vertex());
  std::vector<Cell_handle> cells;
  std::map<Cell_handle, Quad> future;
  for (const Quad& q : ref.cells) {
    cells.push_back(tds.create_cell(v[0], v[0], v[0], v[0])); // its vertices come later
    future[cells.back()] = q;
  }
  const auto plan = p3dt::internal::plan_facet_gluing(
      cells, [&](const Cell_handle& c, int i) { return v[std::size_t(future.at(c)[std::size_t(i)])]; });
  EXPECT_EQ(plan.size(), 2 * cells.size()) << "every facet in one pair";
  EXPECT_TRUE(none_glued(cells));
  for (const Cell_handle& c : cells)
    for (int i = 0; i < 4; ++i) EXPECT_EQ(c->vertex(i), v[0]);
  for (const Cell_handle& c : cells) c->set_vertices(v[future[c][0]], v[future[c][1]], v[future[c][2]], v[future[c][3]]);
  p3dt::internal::apply_facet_gluing(cells, plan);
  p3dt::internal::set_vertex_cells(cells);
  expect_glued_as_reference(cells, ref, tds);
}

// Glues ref's cells, changed by `edit`, and expects a refusal that says `why`, nothing glued.
template <class Edit>
void expect_refused(const std::string& why, Edit edit) {
  Tds reference;
  build_reference(reference, 30, 6);
  Numbered ref = number(reference);
  edit(ref);
  Tds tds;
  const std::vector<Cell_handle> cells = rebuild(tds, ref.vertices, ref.cells);
  try {
    p3dt::internal::glue_cells_along_facets(cells);
    ADD_FAILURE() << "glued: " << why;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
  }
  EXPECT_TRUE(none_glued(cells));
}

TEST(TdsGluing, RefusesAnOpenComplex) {
  expect_refused("closed simplicial complex", [](Numbered& r) { r.cells.pop_back(); });
}
TEST(TdsGluing, RefusesAFacetOfThreeCells) {
  expect_refused("closed simplicial complex", [](Numbered& r) { r.cells.push_back(r.cells.front()); });
}
TEST(TdsGluing, RefusesAFacetOfFourCells) { // two copies of a closed complex: every count even
  expect_refused("closed simplicial complex", [](Numbered& r) {
    const std::vector<Quad> once = r.cells;
    r.cells.insert(r.cells.end(), once.begin(), once.end());
  });
}
TEST(TdsGluing, RefusesACellWithARepeatedVertex) {
  expect_refused("same vertex twice", [](Numbered& r) { r.cells.front()[3] = r.cells.front()[0]; });
}

TEST(TdsGluing, NoCellsNoPairs) {
  const std::vector<Cell_handle> none;
  EXPECT_TRUE(p3dt::internal::plan_facet_gluing(none, [](const Cell_handle& c, int i) { return c->vertex(i); }).empty());
}

} // namespace

} // namespace p3dt_test::tds_gluing_tests
