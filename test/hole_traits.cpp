// Hole_traits (internal/Hole_traits.h): CGAL's Delaunay_triangulation_3 on lifted points
// (p, k) = p + k∘c, as vertex removal uses it. Every predicate is compared with CGAL's exact
// rational kernel on the lifted coordinates computed here, in a cube and in a cuboid with a
// non-dyadic edge, on lattice points (many coplanar and cospherical sets):
//  * Compare_xyz_3 is the lexicographic order of the exact coordinates and p3dt's
//    perturbation order less_lifted(); Equal_3 is exact equality; to_exact() is p + k∘c;
//  * orientation, in-sphere and the coplanar predicates are the exact ones;
//  * the small triangulation is the one of the exact points (CGAL's own perturbation on their
//    coordinates), also when it starts in, or stays in, a plane, and each of its cells is empty
//    under p3dt's perturbed in-sphere test: it is resolved as insertion resolves it.
#include <p3dt/internal/Hole_traits.h>

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <map>
#include <random>
#include <set>
#include <vector>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::hole_traits_tests {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Traits = p3dt::internal::Hole_traits<K>;
using Pred = Traits::Predicates;
using Hp = p3dt::internal::Hole_point<K>;
using Offset = p3dt::internal::Offset;
using Ek = CGAL::Simple_cartesian<CGAL::Exact_rational>;
using Exact = CGAL::Exact_rational;

struct Domain {
  std::array<double, 3> c;
  const char* name;
};
const std::vector<Domain> domains = {{{1, 1, 1}, "unit cube"}, {{1, 0.1, 3}, "cuboid with a non-dyadic edge"}};

Ek::Point_3 exact(const Hp& p, const Domain& d) { // p + k∘c, written out here
  return Ek::Point_3(Exact(p.point.x()) + p.lift[0] * Exact(d.c[0]), Exact(p.point.y()) + p.lift[1] * Exact(d.c[1]),
                     Exact(p.point.z()) + p.lift[2] * Exact(d.c[2]));
}

// Points of the domain on the grid c/2 (all 8), or c/4 when `fine`, each with every lift in
// {-1,0,1}^3: a lattice, so many ties; numbered in this order.
std::vector<Hp> lattice(const Domain& d, bool fine) {
  const int n = fine ? 4 : 2;
  std::vector<Hp> pts;
  for (int i = 0; i < n * n * n; ++i)
    for (int l = 0; l < 27; ++l) {
      const K::Point_3 p(d.c[0] * (i % n) / n, d.c[1] * (i / n % n) / n, d.c[2] * (i / (n * n)) / n);
      pts.push_back({p, Offset(l % 3 - 1, l / 3 % 3 - 1, l / 9 - 1), int(pts.size())});
    }
  return pts;
}

TEST(HoleTraits, OrderAndEqualityAreExact) {
  for (const Domain& d : domains) {
    const Traits traits{Pred(d.c)};
    const std::vector<Hp> pts = lattice(d, false);
    for (const Hp& p : pts) EXPECT_EQ(Traits::to_exact(traits.predicates(), p), exact(p, d));
    for (const Hp& a : pts)
      for (const Hp& b : pts) {
        const CGAL::Comparison_result r = traits.compare_xyz_3_object()(a, b);
        ASSERT_EQ(r, CGAL::compare_xyz(exact(a, d), exact(b, d))) << d.name;
        ASSERT_EQ(r == CGAL::SMALLER, Pred::less_lifted(a.point, a.lift, b.point, b.lift)) << d.name;
        ASSERT_EQ(traits.equal_3_object()(a, b), exact(a, d) == exact(b, d)) << d.name;
      }
  }
}

TEST(HoleTraits, PredicatesAreExact) {
  std::mt19937 rng(31);
  for (const Domain& d : domains) {
    const Traits traits{Pred(d.c)};
    const std::vector<Hp> pts = lattice(d, true);
    auto pick = [&] { return pts[rng() % pts.size()]; };
    auto x = [&](const Hp& p) { return exact(p, d); };
    int coplanar = 0, cospherical = 0, collinear = 0, cocircular = 0;
    for (int trial = 0; trial < 20000; ++trial) {
      Hp p = pick(), q = pick(), r = pick(), s = pick();
      const Hp t = pick();
      const CGAL::Orientation o = traits.orientation_3_object()(p, q, r, s);
      ASSERT_EQ(o, CGAL::orientation(x(p), x(q), x(r), x(s))) << d.name;
      if (o == CGAL::NEGATIVE) std::swap(r, s);
      if (o != CGAL::COPLANAR) {
        const CGAL::Oriented_side side = traits.side_of_oriented_sphere_3_object()(p, q, r, s, t);
        ASSERT_EQ(side, CGAL::side_of_oriented_sphere(x(p), x(q), x(r), x(s), x(t))) << d.name;
        cospherical += side == CGAL::ON_ORIENTED_BOUNDARY;
        continue;
      }
      ++coplanar; // p, q, r, s in a plane: the coplanar predicates
      const CGAL::Orientation o3 = traits.coplanar_orientation_3_object()(p, q, r);
      ASSERT_EQ(o3, CGAL::coplanar_orientation(x(p), x(q), x(r))) << d.name;
      if (o3 == CGAL::COLLINEAR) {
        ++collinear;
        continue;
      }
      ASSERT_EQ(traits.coplanar_orientation_3_object()(p, q, r, s), CGAL::coplanar_orientation(x(p), x(q), x(r), x(s)));
      const CGAL::Bounded_side b = traits.coplanar_side_of_bounded_circle_3_object()(p, q, r, s);
      ASSERT_EQ(b, CGAL::coplanar_side_of_bounded_circle(x(p), x(q), x(r), x(s))) << d.name;
      cocircular += b == CGAL::ON_BOUNDARY;
    }
    EXPECT_GT(cospherical, 0) << "the lattice gives ties";
    EXPECT_GT(coplanar, 100);
    EXPECT_GT(collinear, 0);
    EXPECT_GT(cocircular, 0);
  }
}

using Simplex = std::vector<int>; // sorted point numbers

// The finite simplices of the top dimension, by the number of each point; `id` numbers a vertex.
template <class Dt, class Id>
std::set<Simplex> simplices(const Dt& dt, Id id) {
  std::set<Simplex> out;
  if (dt.dimension() == 3)
    for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
      Simplex s = {id(c->vertex(0)), id(c->vertex(1)), id(c->vertex(2)), id(c->vertex(3))};
      std::sort(s.begin(), s.end());
      out.insert(s);
    }
  else if (dt.dimension() == 2)
    for (auto f = dt.finite_facets_begin(); f != dt.finite_facets_end(); ++f) {
      Simplex s;
      for (int i = 0; i < 4; ++i)
        if (i != f->second) s.push_back(id(f->first->vertex(i)));
      std::sort(s.begin(), s.end());
      out.insert(s);
    }
  return out;
}

// The small triangulation of `pts` (inserted in this order, as the removal does with hints)
// is the exact one, and in 3D each cell is empty under p3dt's perturbed in-sphere test.
void expect_resolved_as_insertion(const std::vector<Hp>& pts, const Domain& d, int dimension) {
  const Pred pred(d.c);
  CGAL::Delaunay_triangulation_3<Traits> dt{Traits(pred)};
  CGAL::Delaunay_triangulation_3<Ek> ref;
  std::map<Ek::Point_3, int> number;
  CGAL::Delaunay_triangulation_3<Traits>::Vertex_handle last;
  for (const Hp& p : pts) {
    last = dt.insert(p, last == decltype(last)() ? decltype(dt)::Cell_handle() : last->cell());
    ref.insert(exact(p, d));
    number[exact(p, d)] = p.index;
  }
  // dt.is_valid() needs an operator<< for Hole_point, which the header does not have: the data
  // structure's validity here, the geometry by the comparisons below.
  ASSERT_TRUE(dt.tds().is_valid());
  ASSERT_TRUE(ref.is_valid());
  ASSERT_EQ(dt.dimension(), dimension);
  ASSERT_EQ(dt.number_of_vertices(), pts.size());
  const std::set<Simplex> mine = simplices(dt, [](const auto& v) { return v->point().index; });
  EXPECT_EQ(mine, simplices(ref, [&](const auto& v) { return number.at(v->point()); })) << d.name;
  EXPECT_FALSE(mine.empty());
  if (dimension < 3) return;
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
    const Hp* v[4];
    for (int i = 0; i < 4; ++i) v[i] = &c->vertex(i)->point();
    for (const Hp& q : pts) {
      if (q.index == v[0]->index || q.index == v[1]->index || q.index == v[2]->index || q.index == v[3]->index) continue;
      ASSERT_EQ(pred.side_of_oriented_sphere_perturbed(v[0]->point, v[0]->lift, v[1]->point, v[1]->lift, v[2]->point,
                                                       v[2]->lift, v[3]->point, v[3]->lift, q.point, q.lift),
                CGAL::ON_NEGATIVE_SIDE)
          << d.name << ": point " << q.index << " in the perturbed ball of a cell";
    }
  }
}

TEST(HoleTraits, LatticeTriangulatedAsInsertionDoes) {
  for (const Domain& d : domains) expect_resolved_as_insertion(lattice(d, false), d, 3);
}

TEST(HoleTraits, ShuffledLatticeTriangulatedAsInsertionDoes) {
  for (const Domain& d : domains) {
    std::vector<Hp> pts = lattice(d, false);
    std::shuffle(pts.begin(), pts.end(), std::mt19937(32));
    expect_resolved_as_insertion(pts, d, 3);
  }
}

// The points of one lifted plane z = 0 first (collinear, then coplanar and cocircular: the
// coplanar predicates decide), then the rest; and the plane alone (dimension 2 throughout).
TEST(HoleTraits, StartInAPlane) {
  for (const Domain& d : domains) {
    std::vector<Hp> pts = lattice(d, false);
    std::stable_partition(pts.begin(), pts.end(), [](const Hp& p) { return p.point.z() == 0 && p.lift[2] == 0; });
    expect_resolved_as_insertion(pts, d, 3);
    pts.erase(std::find_if(pts.begin(), pts.end(), [](const Hp& p) { return !(p.point.z() == 0 && p.lift[2] == 0); }),
              pts.end());
    ASSERT_EQ(pts.size(), 4u * 9u);
    expect_resolved_as_insertion(pts, d, 2);
  }
}

} // namespace

} // namespace p3dt_test::hole_traits_tests
