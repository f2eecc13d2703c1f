// The exact validity test (internal/Validity_test.h) on Triangulation_cores of its own: valid
// triangulations (a verified and a guaranteed 1-sheet one, a covering) pass, silently unless
// verbose; each corruption of a valid one fails, with the reason it calls for on std::cerr:
// a vertex outside the half-open domain, a copy index beyond the sheets, a copy linked to the
// wrong original, unequal copy counts, a broken neighbour link or a cell with two vertices
// swapped (the data structure), offsets not normalised, every cell turned over, one offset
// changed where the cell stays positively oriented (neighbours disagree), a vertex moved so that
// a facet stops being locally Delaunay (CGAL's exact in-sphere test finds it), a stale long-edge
// mask and a stale long-edge total, a point inserted without the check that would have refused
// it (a 2-cycle: no simplicial complex); and the degenerate states (cells without vertices, vertices
// without a 3-dimensional data structure).
#include "support/p3dt_helpers.h"

#include <p3dt/internal/Star_builder.h>
#include <p3dt/internal/Triangulation_core.h>
#include <p3dt/internal/Triangulation_io.h>
#include <p3dt/internal/Validity_test.h>

#include <gtest/gtest.h>

#include <functional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::validity_tests {

using p3dt::internal::Offset;
using Core = p3dt::internal::Triangulation_core<Gt, T::Tds>;
using Cell_handle = Core::Cell_handle;

// What is_valid_triangulation(core, true) says: "valid", or the reason it writes.
std::string verdict(const Core& core) {
  ::testing::internal::CaptureStderr();
  const bool ok = p3dt::internal::is_valid_triangulation(core, true);
  const std::string err = ::testing::internal::GetCapturedStderr();
  const std::string tag = "p3dt::is_valid: ";
  const std::size_t at = err.rfind(tag);
  if (ok) return at == std::string::npos ? "valid" : "valid, yet a reason: " + err;
  if (at == std::string::npos) return "invalid without a reason: " + err;
  return err.substr(at + tag.size(), err.find('\n', at) - at - tag.size());
}

struct States {
  std::string verified, guaranteed, covering; // streams of valid triangulations
  States() {
    auto stream = [](const T& t) {
      std::stringstream s;
      s << t;
      return s.str();
    };
    T v, g, c;
    for (const Point_3& p : random_dyadic_points(60, unit_cube, 2024)) v.insert(p);
    const std::vector<Point_3> spread = random_dyadic_points(300, unit_cube, 5), few = random_dyadic_points(12, unit_cube, 6);
    g.insert(spread.begin(), spread.end());
    c.insert(few.begin(), few.end());
    EXPECT_TRUE(v.is_1_cover() && !v.is_1_cover_guaranteed() && g.is_1_cover_guaranteed() && !c.is_1_cover());
    verified = stream(v), guaranteed = stream(g), covering = stream(c);
  }
};
const States& states() {
  static const States s;
  return s;
}

// The reason given for the triangulation `stream` after `corrupt`.
std::string after(const std::string& stream, const std::function<void(Core&)>& corrupt) {
  Core core{Gt()};
  std::stringstream s(stream);
  p3dt::internal::Triangulation_io<Core>::read(s, core);
  corrupt(core);
  return verdict(core);
}

Point_3 lifted(const Core& core, Cell_handle c, int i) {
  const Point_3& p = c->vertex(i)->point();
  const Offset k = core.get_offset(c, i);
  return Point_3(p.x() + k[0], p.y() + k[1], p.z() + k[2]); // exact: dyadic points, unit cube
}
bool positive(const Core& core, Cell_handle c) {
  return CGAL::orientation(lifted(core, c, 0), lifted(core, c, 1), lifted(core, c, 2), lifted(core, c, 3)) == CGAL::POSITIVE;
}

TEST(ValidityTest, ValidTriangulationsPassSilently) {
  for (const std::string* s : {&states().verified, &states().guaranteed, &states().covering}) {
    EXPECT_EQ(after(*s, [](Core&) {}), "valid");
    Core core{Gt()};
    std::stringstream in(*s);
    p3dt::internal::Triangulation_io<Core>::read(in, core);
    core.tds().cells_begin()->set_neighbor(0, core.tds().cells_begin()->neighbor(1));
    ::testing::internal::CaptureStderr();
    EXPECT_FALSE(p3dt::internal::is_valid_triangulation(core, false));
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << "not verbose: nothing on std::cerr";
  }
  EXPECT_EQ(verdict(Core{Gt()}), "valid") << "empty";
}

TEST(ValidityTest, DegenerateStatesAreNamed) {
  Core core{Gt()};
  core.tds().set_dimension(3); // CGAL counts no cells below dimension 3
  core.tds().create_cell();
  EXPECT_EQ(verdict(core), "cells without vertices");
  Core lone{Gt()};
  lone.tds().create_vertex();
  EXPECT_EQ(verdict(lone), "vertices but no 3-dimensional data structure");
}

TEST(ValidityTest, CorruptVerticesAreNamed) {
  const States& s = states();
  EXPECT_EQ(after(s.verified, [](Core& c) { c.tds().vertices_begin()->set_point(Point_3(1, 0.5, 0.5)); }),
            "a vertex lies outside the half-open domain");
  EXPECT_EQ(after(s.verified, [](Core& c) { c.tds().vertices_begin()->set_copy_index(1); }), "a copy index exceeds the sheets");
  auto copy_of_another = [](Core& c, bool relink) {
    T::Vertex_handle copy, other;
    for (auto v = c.tds().vertices_begin(); v != c.tds().vertices_end(); ++v)
      if (v->copy_index() == 5) (copy == T::Vertex_handle() ? copy : other) = v;
    if (relink) copy->set_original_link(c.original(other));
    else copy->set_copy_index(6); // a sixth copy of one point, four of another
  };
  EXPECT_EQ(after(s.covering, [&](Core& c) { copy_of_another(c, true); }), "a copy is not linked to its original");
  EXPECT_EQ(after(s.covering, [&](Core& c) { copy_of_another(c, false); }), "the points do not all have the same number of copies");
}

TEST(ValidityTest, CorruptCellsAreNamed) {
  for (const std::string* s : {&states().verified, &states().covering}) {
    EXPECT_EQ(after(*s, [](Core& c) { c.tds().cells_begin()->set_neighbor(2, c.tds().cells_begin()->neighbor(3)); }),
              "the data structure is invalid") << "a broken neighbour link";
    EXPECT_EQ(after(*s,
                    [](Core& c) {
                      const Cell_handle x = c.tds().cells_begin();
                      const T::Vertex_handle v0 = x->vertex(0);
                      x->set_vertex(0, x->vertex(1));
                      x->set_vertex(1, v0);
                    }),
              "the data structure is invalid") << "two vertices of one cell swapped";
    EXPECT_EQ(after(*s,
                    [](Core& c) {
                      const Cell_handle x = c.tds().cells_begin();
                      std::uint32_t w = x->offset_word();
                      for (int i = 0; i < 4; ++i) w = p3dt::internal::pack_offset(w, i, x->offset(i) + Offset(0, 1, 0));
                      x->set_offset_word(w);
                    }),
              "cell offsets are not normalised");
    EXPECT_EQ(after(*s,
                    [](Core& c) { // every cell turned over: a consistent data structure
                      for (auto x = c.tds().cells_begin(); x != c.tds().cells_end(); ++x) {
                        const T::Vertex_handle v0 = x->vertex(0);
                        const Cell_handle n0 = x->neighbor(0);
                        const std::array<Offset, 4> o = {x->offset(1), x->offset(0), x->offset(2), x->offset(3)};
                        x->set_vertex(0, x->vertex(1)), x->set_vertex(1, v0);
                        x->set_neighbor(0, x->neighbor(1)), x->set_neighbor(1, n0);
                        x->set_offsets(o);
                      }
                    }),
              "a cell is not positively oriented");
  }
}

// One vertex of a cell of the 1-sheet triangulation that does not wrap lifted by a period, where
// the cell stays positively oriented: its neighbours no longer agree with it.
TEST(ValidityTest, DisagreeingOffsetsAreNamed) {
  const std::string why = after(states().verified, [](Core& c) {
    for (auto x = c.tds().cells_begin(); x != c.tds().cells_end(); ++x) {
      if ((x->offset_word() & p3dt::internal::cell_offsets_field()) != 0) continue;
      for (int i = 0; i < 4; ++i)
        for (int a = 0; a < 3; ++a) {
          std::array<Offset, 4> o;
          o[std::size_t(i)][a] = 1;
          x->set_offsets(o);
          if (positive(c, x)) return;
          x->set_offsets(std::array<Offset, 4>());
        }
    }
    ADD_FAILURE() << "no such cell";
  });
  EXPECT_EQ(why, "the offsets of two neighbours disagree on their common facet");
}

// In the guaranteed triangulation (no long-edge bits to go stale), vertices moved by 2^-12 until
// CGAL's exact in-sphere test finds a facet that is not locally Delaunay while every cell stays
// positively oriented.
TEST(ValidityTest, AFacetThatIsNotLocallyDelaunayIsNamed) {
  const std::string why = after(states().guaranteed, [](Core& c) {
    for (auto v = c.tds().vertices_begin(); v != c.tds().vertices_end(); ++v)
      for (const Offset& d : {Offset(1, 0, 0), Offset(-1, 0, 0), Offset(0, 1, 0), Offset(0, -1, 0), Offset(0, 0, 1), Offset(0, 0, -1)}) {
        const Point_3 p = v->point(), q(p.x() + d[0] / 4096.0, p.y() + d[1] / 4096.0, p.z() + d[2] / 4096.0);
        if (!(q.x() >= 0 && q.x() < 1 && q.y() >= 0 && q.y() < 1 && q.z() >= 0 && q.z() < 1)) continue;
        v->set_point(q);
        std::vector<Cell_handle> star;
        c.tds().incident_cells(v, std::back_inserter(star));
        bool turned = false, bad = false;
        for (const Cell_handle& x : star) {
          turned = turned || !positive(c, x);
          for (int i = 0; i < 4; ++i) {
            const Cell_handle n = x->neighbor(i);
            const int iu = (i + 1) & 3, mi = n->index(x);
            const Offset s = c.get_offset(x, iu) - c.get_offset(n, n->index(x->vertex(iu)));
            const Point_3 e = lifted(c, n, mi), opposite(e.x() + s[0], e.y() + s[1], e.z() + s[2]);
            bad = bad || CGAL::side_of_oriented_sphere(lifted(c, x, 0), lifted(c, x, 1), lifted(c, x, 2), lifted(c, x, 3), opposite) !=
                             CGAL::ON_NEGATIVE_SIDE;
          }
        }
        if (bad && !turned) return;
        if (turned) v->set_point(p);
      }
    ADD_FAILURE() << "no such motion";
  });
  EXPECT_EQ(why, "a facet is not locally Delaunay");
}

TEST(ValidityTest, StaleLongEdgesAreNamed) {
  auto with_long_edges = [](Core& c) {
    for (auto x = c.tds().cells_begin(); x != c.tds().cells_end(); ++x)
      if (x->long_edge_mask() != 0) return Cell_handle(x);
    ADD_FAILURE() << "no long edge";
    return Cell_handle(c.tds().cells_begin());
  };
  for (const std::string* s : {&states().verified, &states().covering}) {
    EXPECT_EQ(after(*s, [&](Core& c) { const Cell_handle x = with_long_edges(c); x->set_long_edge_mask(x->long_edge_mask() ^ 1u); }),
              "a cell's long edges are stale");
    EXPECT_EQ(after(*s, [&](Core& c) { c.covering().count_cell(with_long_edges(c)); }), "the long-edge total is stale");
  }
  EXPECT_EQ(after(states().guaranteed, [](Core& c) { c.tds().cells_begin()->set_long_edge_mask(1u); }), "valid")
      << "the guaranteed mode keeps no long edges: it does not read the bits";
}

// The verified triangulation, with the first of some points that the star builder's check
// refuses inserted without the check.
TEST(ValidityTest, AProjectionThatIsNoComplexIsNamed) {
  const std::string why = after(states().verified, [](Core& c) {
    p3dt::internal::Star_builder<Core> b;
    for (const Point_3& q : random_dyadic_points(40, unit_cube, 77)) {
      const Cell_handle start = c.tds().cells_begin();
      Offset kq = c.lift_near(q, 0, start, 0);
      Core::Locate_type lt;
      int li, lj;
      const Cell_handle x = c.walk(q, kq, start, lt, li, lj);
      if (b.find_conflicts(c, x, q, kq, true)) {
        b.fill_hole(c, q, 0, T::Vertex_handle(), true);
        b.undo(c);
        continue;
      }
      b.find_conflicts(c, x, q, kq, false);
      b.fill_hole(c, q, 0, T::Vertex_handle(), false);
      return;
    }
    ADD_FAILURE() << "no point refused";
  });
  EXPECT_EQ(why, "the 1-sheeted triangulation is not a simplicial complex");
}

} // namespace p3dt_test::validity_tests
