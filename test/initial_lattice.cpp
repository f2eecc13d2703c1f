// The cut of a lattice cube (internal/Initial_lattice.h), for the reference cube the
// triangulation uses (p = 0, c = 1), other first points and cuboid boxes:
//  * it is CGAL's Delaunay triangulation of the eight exact corners p + d∘c: CGAL breaks the
//    cospherical ties by the same symbolic perturbation on the lexicographic order of the
//    coordinates, which for corners of one point is p3dt's less_lifted() order;
//  * every cell is positively oriented (CGAL's exact kernel) and the volumes add up to the
//    box's exactly; every inner facet bounds two cells, every boundary triangle one, and
//    opposite faces are cut alike (so the cut boxes fit face to face in the lattice);
//  * it is the same cut for every point and box, as the triangulation assumes (it computes
//    the cut once, lattice_cube_cut());
//  * predicates under which the corners have no consistent cut are refused.
// The first point's whole lattice against the oracle: adversarial.cpp, cuboid.cpp.
#include <p3dt/internal/Lifted_predicates.h> // before Initial_lattice.h, which uses CGAL's enums

#include <p3dt/internal/Initial_lattice.h>

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Exact_rational.h>
#include <CGAL/Simple_cartesian.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <map>
#include <set>
#include <stdexcept>
#include <vector>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::initial_lattice_tests {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Pred = p3dt::internal::Lifted_predicates<K>;
using Ek = CGAL::Simple_cartesian<CGAL::Exact_rational>;
using Exact = CGAL::Exact_rational;
using Quad = std::array<int, 4>;

struct Box {
  K::Point_3 p;             // the first point
  std::array<double, 3> c;  // the edge lengths
};
// The reference cube; a point inside the unit cube with non-dyadic coordinates; the big test
// cube's corner; a cuboid.
const std::vector<Box> boxes = {{K::Point_3(0, 0, 0), {1, 1, 1}},
                                {K::Point_3(0.3, 0.7, 0.1), {1, 1, 1}},
                                {K::Point_3(-50, -50, -50), {100, 100, 100}},
                                {K::Point_3(0.25, 1.0, 3.5), {1, 1.5, 4}}};

// Corner d = dx + 2·dy + 4·dz of the box, exactly (the numbering cube_corner() documents).
Ek::Point_3 exact_corner(const Box& b, int d) {
  return Ek::Point_3(Exact(b.p.x()) + d % 2 * Exact(b.c[0]), Exact(b.p.y()) + d / 2 % 2 * Exact(b.c[1]),
                     Exact(b.p.z()) + d / 4 * Exact(b.c[2]));
}

std::vector<Quad> cut(const Box& b) { return p3dt::internal::perturbed_cube_triangulation(Pred(b.c), b.p); }

std::set<Quad> as_sets(const std::vector<Quad>& cells) {
  std::set<Quad> s;
  for (Quad q : cells) {
    std::sort(q.begin(), q.end());
    s.insert(q);
  }
  return s;
}

TEST(InitialLattice, CutIsCgalsPerturbedDelaunay) {
  for (const Box& b : boxes) {
    CGAL::Delaunay_triangulation_3<Ek> dt;
    std::map<Ek::Point_3, int> corner;
    for (int d = 0; d < 8; ++d) {
      dt.insert(exact_corner(b, d));
      corner[exact_corner(b, d)] = d;
    }
    ASSERT_TRUE(dt.is_valid());
    std::vector<Quad> cgal;
    for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c)
      cgal.push_back({corner.at(c->vertex(0)->point()), corner.at(c->vertex(1)->point()),
                      corner.at(c->vertex(2)->point()), corner.at(c->vertex(3)->point())});
    const std::vector<Quad> mine = cut(b);
    EXPECT_EQ(mine.size(), as_sets(mine).size()) << "a cell twice";
    EXPECT_EQ(as_sets(mine), as_sets(cgal)) << "box with first point " << b.p;
  }
}

TEST(InitialLattice, CutTilesTheBoxFaceToFace) {
  for (const Box& b : boxes) {
    const std::vector<Quad> cells = cut(b);
    Exact volume(0);
    std::map<std::array<int, 3>, std::vector<int>> facets; // sorted triple -> opposite corners
    for (const Quad& q : cells) {
      std::array<Ek::Point_3, 4> x;
      for (int i = 0; i < 4; ++i) x[i] = exact_corner(b, q[i]);
      EXPECT_EQ(CGAL::orientation(x[0], x[1], x[2], x[3]), CGAL::POSITIVE);
      volume += Ek::Tetrahedron_3(x[0], x[1], x[2], x[3]).volume();
      for (int i = 0; i < 4; ++i) {
        std::array<int, 3> t = {q[(i + 1) % 4], q[(i + 2) % 4], q[(i + 3) % 4]};
        std::sort(t.begin(), t.end());
        facets[t].push_back(q[i]);
      }
    }
    EXPECT_EQ(volume, Exact(b.c[0]) * Exact(b.c[1]) * Exact(b.c[2]));
    // On a face of the box: one axis bit common to the three corners.
    std::array<std::set<std::array<int, 3>>, 6> on_face; // 2·axis + side
    for (const auto& f : facets) {
      const std::array<int, 3>& t = f.first;
      const int common = ~(t[0] ^ t[1]) & ~(t[0] ^ t[2]) & 7;
      if (common == 0) {
        ASSERT_EQ(f.second.size(), 2u) << "an inner facet bounds two cells";
        const auto o = [&](int e) { return CGAL::orientation(exact_corner(b, t[0]), exact_corner(b, t[1]),
                                                             exact_corner(b, t[2]), exact_corner(b, e)); };
        EXPECT_EQ(o(f.second[0]), -o(f.second[1])) << "the two cells of a facet overlap";
        continue;
      }
      ASSERT_EQ(f.second.size(), 1u) << "a boundary triangle bounds one cell";
      for (int a = 0; a < 3; ++a)
        if ((common >> a) & 1) {
          const int side = (t[0] >> a) & 1;
          std::array<int, 3> down = t; // the triangle translated to the side-0 face
          for (int& d : down) d &= ~(1 << a);
          on_face[std::size_t(2 * a + side)].insert(down);
        }
    }
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(on_face[std::size_t(2 * a)].size(), 2u) << "a square face in two triangles";
      EXPECT_EQ(on_face[std::size_t(2 * a)], on_face[std::size_t(2 * a + 1)]) << "opposite faces cut alike, axis " << a;
    }
  }
}

TEST(InitialLattice, SameCutForEveryPointAndBox) {
  const std::vector<Quad> reference = cut(boxes.front());
  for (const Box& b : boxes) EXPECT_EQ(cut(b), reference) << "box with first point " << b.p;
}

// Lifted_predicates with one predicate replaced.
template <class Side>
struct Changed_in_sphere : Pred {
  Side side;
  template <class... A>
  CGAL::Oriented_side side_of_oriented_sphere_perturbed(const A&... a) const { return side(*this, a...); }
};
template <class Side>
void expect_refused(Side side) {
  const Changed_in_sphere<Side> pred{Pred(), side};
  EXPECT_THROW(p3dt::internal::perturbed_cube_triangulation(pred, K::Point_3(0, 0, 0)), std::logic_error);
}

TEST(InitialLattice, RefusesPredicatesWithoutACut) {
  // Without the perturbation the eight corners are cospherical: no sphere is empty, no cell.
  expect_refused([](const Pred& p, const auto&... a) { return p.side_of_oriented_sphere(a...); });
  // Every sphere empty: all 58 non-degenerate quadruples, which overlap.
  expect_refused([](const Pred&, const auto&...) { return CGAL::ON_NEGATIVE_SIDE; });
}

} // namespace

} // namespace p3dt_test::initial_lattice_tests
