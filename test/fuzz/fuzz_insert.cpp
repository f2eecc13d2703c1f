// libFuzzer target: insertion into p3dt's periodic Delaunay triangulation.
//
// The bytes decode into
//   * a domain [a, a+c)^3, origin and edge from small tables (negative origins, 1e12, 1e-9,
//     edges 100 and 3 that are not powers of two, 2^-30, 2^40, subnormal and near-overflow
//     edges). The library must refuse exactly the domains whose max - min is not exact;
//   * up to 40 points whose coordinates mix dyadic grid points, lattice points, the bounds a
//     and a+c (the upper bound is accepted and means a), the double just below a+c,
//     subnormals near a, -0.0, copies of another point's coordinate, duplicates of earlier
//     points, the same point written with a+c instead of a, and occasionally a NaN, an
//     infinity or a value outside the domain;
//   * an insertion mode: one range, one by one, a permutation, two batches, with or without
//     hints.
// Checked after every step and at the end:
//   * an invalid point throws std::invalid_argument (a range names the first bad one) and
//     leaves the triangulation unchanged (byte-identical serialization); locate() throws too;
//   * insert(p) returns the original vertex of p (the same handle for a duplicate);
//   * is_valid(); the original vertices are exactly the distinct points inserted; each torus
//     cell is stored 27 times in the covering; the unique cells are the stored ones;
//   * the result does not depend on the insertion order (equal to a range insertion of the
//     sorted points), on copying, on convert_to_1_sheeted_covering(), nor on a stream round
//     trip;
//   * a range insertion that ends in the covering has no simplicial-complex projection;
//   * locate() and nearest_vertex() agree with exact brute force;
//   * where every copy p +- 2c is exact in double: equal to oracle_delaunay (test/support).
#include "fuzz_common.h"

#include <CGAL/exceptions.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace {

using namespace p3dt_fuzz;
using p3dt_test::Canonical_triangulation;

const double origins[] = {0.0, -1.0, -50.0, 0.5, -0.75, 1e12, -1e12, 1e-9, -3.0, 7.0, 0.1, -1e-9, -0x1p40, 1e300};
const double edges[] = {1.0,    1e-9,   1e12, 100.0,   3.0,      0x1p-30, 0x1p40, 0.5,
                        2.0,    0.1,    6.0,  1e-300,  0x1p-1070, 1e300,  5.0,    0x1p-3};

struct Domain {
  double a = 0, c = 1, hi = 1;
};

bool valid_coordinate(double x, const Domain& d) { return std::isfinite(x) && x >= d.a && x <= d.hi; }
bool valid_point(const Point& p, const Domain& d) {
  return valid_coordinate(p.x(), d) && valid_coordinate(p.y(), d) && valid_coordinate(p.z(), d);
}
// The point of the torus that p stands for, as the library must store it: a+c becomes a.
Point wrap(const Point& p, const Domain& d) {
  auto w = [&](double x) { return x == d.hi ? d.a : x; };
  return Point(w(p.x()), w(p.y()), w(p.z()));
}

// One coordinate in the closed domain (or very near it: rounding may push a computed value
// just outside, and the test then expects the library to refuse the point).
double coordinate(Bytes& in, const Domain& d, const std::vector<Point>& earlier, int axis) {
  const std::uint8_t cls = in.byte();
  switch (cls % 11) {
    case 0: return d.a + d.c * (double(in.byte() % 9) / 8.0);           // coarse dyadic grid, 8/8 = a+c
    case 1: return d.a + d.c * (double(in.u16() % 1025) / 1024.0);      // fine dyadic grid
    case 2: return d.a + double(in.byte() % 5) * (d.c / 3.0);           // thirds: not exact
    case 3: return d.a;
    case 4: return d.hi;                                                // the upper bound: means a
    case 5: return std::nextafter(d.hi, -std::numeric_limits<double>::infinity());
    case 6: {                                                           // subnormals near a (a itself when a != 0)
      const int m = in.byte();
      if (m == 0 && d.a == 0.0) return -0.0;
      return d.a + std::numeric_limits<double>::denorm_min() * m;
    }
    case 7: return std::nextafter(d.a, std::numeric_limits<double>::infinity());
    case 8: return d.a + d.c * (double(in.u32()) / 4294967296.0);       // anywhere (not dyadic-exact in general)
    case 9:                                                             // another point's coordinate: coplanarity
      if (!earlier.empty()) return earlier[in.byte() % earlier.size()][axis];
      return d.a + d.c / 2;
    default: return d.a + d.c / 2 + double(int(in.byte() % 5) - 2) * (d.c / 16); // near the centre
  }
}

double invalid_value(std::uint8_t k, const Domain& d) {
  switch (k % 8) {
    case 0: return std::numeric_limits<double>::quiet_NaN();
    case 1: return std::numeric_limits<double>::infinity();
    case 2: return -std::numeric_limits<double>::infinity();
    case 3: return std::nextafter(d.a, -std::numeric_limits<double>::infinity());
    case 4: return std::nextafter(d.hi, std::numeric_limits<double>::infinity());
    case 5: return d.a - d.c;
    case 6: return d.hi + d.c;
    default: return -std::numeric_limits<double>::quiet_NaN();
  }
}

std::vector<Point> decode_points(Bytes& in, const Domain& d, std::size_t n) {
  std::vector<Point> pts;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t kind = in.byte();
    if (kind % 16 == 0 && !pts.empty()) {  // an earlier point again
      pts.push_back(pts[in.byte() % pts.size()]);
      continue;
    }
    if (kind % 16 == 2 && !pts.empty()) {  // an earlier point with a written as a+c
      const Point& p = pts[in.byte() % pts.size()];
      auto up = [&](double x) { return x == d.a ? d.hi : x; };
      pts.emplace_back(up(p.x()), up(p.y()), up(p.z()));
      continue;
    }
    std::array<double, 3> x;
    for (int axis = 0; axis < 3; ++axis) x[axis] = coordinate(in, d, pts, axis);
    if (kind % 16 == 1) x[in.byte() % 3] = invalid_value(in.byte(), d);  // a bad point
    pts.emplace_back(x[0], x[1], x[2]);
  }
  return pts;
}

// Expects insert(p) of an invalid point, and locate(p), to throw std::invalid_argument and to
// change nothing.
void expect_refused(T& t, const Point& p) {
  const std::string before = serialize(t);
  bool threw = false;
  try {
    t.insert(p);
  } catch (const std::invalid_argument&) {
    threw = true;
  }
  require(threw, "insert() accepted the invalid point " + describe(p));
  require(serialize(t) == before, "a refused insert() changed the triangulation");
  if (t.number_of_vertices() != 0) {
    bool located = true;
    try {
      t.locate(p);
    } catch (const std::invalid_argument&) {
      located = false;
    }
    require(!located, "locate() accepted the invalid point " + describe(p));
    bool found = true;
    try {
      t.nearest_vertex(p);
    } catch (const std::invalid_argument&) {
      found = false;
    }
    require(!found, "nearest_vertex() accepted the invalid point " + describe(p));
  }
}

// The exact squared torus distance from q to p (both in the domain): min over the 27 nearest
// translates p + k*c.
Exact torus_distance2(const Point& q, const Point& p, double c) {
  Exact best(-1);
  const Exact ec(c);
  for (int kx = -1; kx <= 1; ++kx)
    for (int ky = -1; ky <= 1; ++ky)
      for (int kz = -1; kz <= 1; ++kz) {
        const int k[3] = {kx, ky, kz};
        Exact s(0);
        for (int a = 0; a < 3; ++a) {
          const Exact dlt = Exact(p[a]) + ec * k[a] - Exact(q[a]);
          s += dlt * dlt;
        }
        if (best < 0 || s < best) best = s;
      }
  return best;
}

// locate(query) returns a cell whose lifted tetrahedron contains q + lo*c, with the right
// type; q is the query with a+c written as a (the point the library locates).
void check_locate(const T& t, const Point& query, const Point& q) {
  T::Offset lo;
  T::Locate_type lt;
  int li = -1, lj = -1;
  const T::Cell_handle c = t.locate(query, lo, lt, li, lj);
  const auto& pred = t.geom_traits().lifted_predicates();
  int zeros = 0;
  for (int i = 0; i < 4; ++i) {
    std::array<Point, 4> p;
    std::array<T::Offset, 4> k;
    for (int j = 0; j < 4; ++j) {
      p[j] = c->vertex(j)->point();
      k[j] = t.get_offset(c, j);
    }
    p[i] = q;
    k[i] = lo;
    const CGAL::Orientation o = pred.orientation(p[0], k[0], p[1], k[1], p[2], k[2], p[3], k[3]);
    require(o != CGAL::NEGATIVE, "locate() returned a cell that does not contain " + describe(q));
    if (o == CGAL::COPLANAR) ++zeros;
  }
  const T::Locate_type expected = zeros == 0 ? T::CELL : zeros == 1 ? T::FACET : zeros == 2 ? T::EDGE : T::VERTEX;
  require(lt == expected, "locate() returned the wrong location type for " + describe(q));
  if (lt == T::VERTEX)
    require(c->vertex(li)->point() == q && t.get_offset(c, li) == lo,
            "locate() returned VERTEX, but the vertex is not the query " + describe(q));
}

void check_nearest(const T& t, const Point& q, const std::vector<Point>& distinct, double c) {
  const T::Vertex_handle v = t.nearest_vertex(q);
  require(v != T::Vertex_handle() && t.original(v) == v, "nearest_vertex() returned no original vertex");
  Exact best(-1);
  for (const Point& p : distinct) {
    const Exact d2 = torus_distance2(q, p, c);
    if (best < 0 || d2 < best) best = d2;
  }
  require(torus_distance2(q, v->point(), c) == best,
          "nearest_vertex(" + describe(q) + ") returned " + describe(v->point()) + ", which is not nearest");
}

// Theorem 2 on a canonical triangulation: no cell with a point twice, no two edges between
// the same two points.
bool simplicial_complex(const Canonical_triangulation& cells) {
  std::map<std::pair<int, int>, p3dt_test::Int3> edge;
  for (const auto& cell : cells)
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const bool ij = cell[i].id < cell[j].id;
        const p3dt_test::Periodic_vertex& u = ij ? cell[i] : cell[j];
        const p3dt_test::Periodic_vertex& w = ij ? cell[j] : cell[i];
        if (u.id == w.id) return false;
        const p3dt_test::Int3 dk = p3dt_test::operator-(w.k, u.k);
        const auto r = edge.emplace(std::make_pair(u.id, w.id), dk);
        if (!r.second && r.first->second != dk) return false;
      }
  return true;
}

// Inserts pts[first..last) as one range (expecting a refusal if any point is invalid) or one
// by one; keeps the map torus point -> vertex handle. Returns true if it ended with a range
// insertion of at least one (valid) point.
bool insert_batch(T& t, const std::vector<Point>& pts, std::size_t first, std::size_t last, bool as_range,
                  bool with_hints, const Domain& d, std::map<Point, T::Vertex_handle>& handle_of, Bytes& in) {
  if (first >= last) return false;
  bool nonempty_range = false;
  if (as_range) {
    std::size_t bad = last;
    for (std::size_t i = first; i < last && bad == last; ++i)
      if (!valid_point(pts[i], d)) bad = i;
    if (bad != last) {
      const std::string before = serialize(t);
      bool threw = false;
      try {
        t.insert(pts.begin() + std::ptrdiff_t(first), pts.begin() + std::ptrdiff_t(last));
      } catch (const std::invalid_argument& e) {
        threw = true;
        const std::string where = "point #" + std::to_string(bad - first) + " ";
        require(std::string(e.what()).find(where) != std::string::npos,
                std::string("a refused range does not name its first bad point (") + where + "): " + e.what());
      }
      require(threw, "a range with the invalid point " + describe(pts[bad]) + " was accepted");
      require(serialize(t) == before, "a refused range insertion changed the triangulation");
      // Then insert the valid ones, as a range.
      std::vector<Point> good;
      for (std::size_t i = first; i < last; ++i)
        if (valid_point(pts[i], d)) good.push_back(pts[i]);
      std::set<Point> fresh;
      for (const Point& p : good)
        if (!handle_of.count(wrap(p, d))) fresh.insert(wrap(p, d));
      const std::ptrdiff_t added = t.insert(good.begin(), good.end());
      nonempty_range = !good.empty();
      require(added == std::ptrdiff_t(fresh.size()), "range insert() returned the wrong number of new vertices");
    } else {
      std::set<Point> fresh;
      for (std::size_t i = first; i < last; ++i)
        if (!handle_of.count(wrap(pts[i], d))) fresh.insert(wrap(pts[i], d));
      const std::ptrdiff_t added = t.insert(pts.begin() + std::ptrdiff_t(first), pts.begin() + std::ptrdiff_t(last));
      nonempty_range = true;
      require(added == std::ptrdiff_t(fresh.size()), "range insert() returned the wrong number of new vertices");
    }
    // Record the handles of the new vertices (the originals' handles survive every switch).
    for (auto v = t.unique_vertices_begin(); v != t.unique_vertices_end(); ++v)
      handle_of.emplace(v->point(), T::Vertex_handle(v.base()));
    return nonempty_range;
  }
  for (std::size_t i = first; i < last; ++i) {
    const Point& p = pts[i];
    if (!valid_point(p, d)) {
      expect_refused(t, p);
      continue;
    }
    T::Cell_handle hint;
    if (with_hints && t.number_of_vertices() != 0) {
      // Any cell is a legal hint; walk a few steps into the cell list.
      auto c = t.cells_begin();
      for (int steps = in.byte() % 8; steps > 0 && std::next(c) != t.cells_end(); --steps) ++c;
      hint = c;
    }
    const T::Vertex_handle v = t.insert(p, hint);
    const Point w = wrap(p, d);
    require(t.original(v) == v, "insert() returned a copy");
    require(v->point() == w, "insert(" + describe(p) + ") returned a vertex at " + describe(v->point()));
    const auto known = handle_of.find(w);
    if (known != handle_of.end())
      require(known->second == v, "inserting a duplicate did not return the existing vertex");
    else
      handle_of.emplace(w, v);
  }
  return false;
}

void run(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  Domain d;
  d.a = origins[in.byte() % (sizeof origins / sizeof origins[0])];
  const double edge = edges[in.byte() % (sizeof edges / sizeof edges[0])];
  d.hi = d.a + edge;
  const bool exact_edge = std::isfinite(d.hi) && d.hi - d.a > 0 && Exact(d.hi) - Exact(d.a) == Exact(d.hi - d.a);
  T t;
  bool accepted = true;
  try {
    t.set_domain(Gt::Iso_cuboid_3(d.a, d.a, d.a, d.hi, d.hi, d.hi));
  } catch (const std::invalid_argument&) {
    accepted = false;
  }
  std::ostringstream dom;
  dom.precision(17);
  dom << "[" << d.a << ", " << d.hi << ")";
  require(accepted == exact_edge, std::string("the domain ") + dom.str() + (accepted ? " was accepted" : " was refused"));
  if (!accepted) return;
  d.c = d.hi - d.a;  // exact, and the library's period

  const std::uint8_t mode = in.byte();
  const std::size_t n = in.byte() % 41;
  const std::size_t split = n == 0 ? 0 : in.byte() % (n + 1);
  const std::vector<Point> input = decode_points(in, d, n);

  // The order of insertion: as decoded, or a permutation drawn from the bytes.
  std::vector<Point> pts = input;
  const bool permute = (mode >> 3) & 1;
  if (permute)
    for (std::size_t i = pts.size(); i > 1; --i) std::swap(pts[i - 1], pts[in.byte() % i]);
  const bool with_hints = (mode >> 4) & 1;

  std::map<Point, T::Vertex_handle> handle_of;
  bool ended_with_range = false;
  switch (mode % 4) {
    case 0:  // one range
      ended_with_range = insert_batch(t, pts, 0, pts.size(), true, with_hints, d, handle_of, in);
      break;
    case 1:  // one by one
      insert_batch(t, pts, 0, pts.size(), false, with_hints, d, handle_of, in);
      break;
    case 2:  // a range, then one by one
      insert_batch(t, pts, 0, split, true, with_hints, d, handle_of, in);
      insert_batch(t, pts, split, pts.size(), false, with_hints, d, handle_of, in);
      break;
    default:  // one by one, then a range
      insert_batch(t, pts, 0, split, false, with_hints, d, handle_of, in);
      ended_with_range = insert_batch(t, pts, split, pts.size(), true, with_hints, d, handle_of, in);
      break;
  }

  // The distinct points of the torus that were inserted.
  std::set<Point> distinct_set;
  for (const Point& p : input)
    if (valid_point(p, d)) distinct_set.insert(wrap(p, d));
  const std::vector<Point> distinct(distinct_set.begin(), distinct_set.end());

  require(t.is_valid(), "is_valid() is false after the insertions");
  require(t.number_of_vertices() == distinct.size(), "number_of_vertices() is not the number of distinct points");
  require(vertex_points(t) == distinct, "the original vertices are not the distinct inserted points");
  require(handle_of.size() == distinct.size(), "the returned handles do not match the distinct points");
  for (const auto& e : handle_of)
    require(e.second->point() == e.first && t.original(e.second) == e.second,
            "an original vertex handle went stale or moved");
  if (distinct.empty()) {
    require(t.dimension() == -2 && t.number_of_cells() == 0, "an empty triangulation has cells");
    return;
  }
  require(t.dimension() == 3, "dimension() is not 3");

  const Ids ids(distinct);
  const Canonical_triangulation form = canonical_unique(t, ids);
  require(canonical_stored(t, ids) == form, "the unique cells are not the stored cells' classes");
  require(form.size() == t.number_of_cells(), "number_of_cells() is not the number of torus cells");
  require(p3dt_test::euler_characteristic(form) == 0, "V - E + F - C != 0");

  // Order independence: a range insertion of the sorted points.
  T ref(Gt::Iso_cuboid_3(d.a, d.a, d.a, d.hi, d.hi, d.hi));
  ref.insert(distinct.begin(), distinct.end());
  require(canonical_unique(ref, ids) == form, "the triangulation depends on the insertion order");
  // A range insertion that ends in the covering has no simplicial-complex projection.
  if (!ref.is_1_cover()) require(!ref.is_triangulation_in_1_sheet(), "a range insertion stayed in the covering needlessly");
  if (ended_with_range && !t.is_1_cover())
    require(!t.is_triangulation_in_1_sheet(), "a range insertion stayed in the covering needlessly");

  // Copy, conversion. (is_valid() is costly on degenerate sets, where every in-sphere test is
  // exact: it runs where the cells were rebuilt.)
  T u(t);
  require(canonical_unique(u, ids) == form, "a copy differs from the original");
  const bool sc = t.is_triangulation_in_1_sheet();
  require(u.convert_to_1_sheeted_covering() == sc, "convert_to_1_sheeted_covering() disagrees with Theorem 2's test");
  if (sc && !t.is_1_cover())
    require(u.is_valid() && canonical_unique(u, ids) == form, "convert_to_1_sheeted_covering() changed the cells");

  // Stream round trip.
  {
    const std::string s = serialize(t);
    T r;
    std::istringstream is(s);
    try {
      is >> r;
    } catch (const std::exception& e) {
      fail(std::string("reading back a written triangulation threw: ") + e.what());
    }
    require(r.dimension() == 3, "after a stream round trip, dimension() is " + std::to_string(r.dimension()));
    require(canonical_unique(r, ids) == form, "a stream round trip changed the cells");  // read() ran is_valid()
    require(serialize(r) == s, "writing a read triangulation gives a different text");
  }

  // Queries: every point is a vertex; a few more queries against brute force.
  for (const Point& p : distinct) {
    T::Locate_type lt;
    int li = -1, lj = -1;
    const T::Cell_handle c = t.locate(p, lt, li, lj);
    require(lt == T::VERTEX && c->vertex(li)->point() == p, "locate() does not find the vertex " + describe(p));
    require(t.nearest_vertex(p)->point() == p, "nearest_vertex() of a vertex " + describe(p) + " is another one");
  }
  for (int q = 0; q < 2; ++q) {
    std::array<double, 3> x;
    for (int axis = 0; axis < 3; ++axis) x[axis] = coordinate(in, d, distinct, axis);
    const Point query(x[0], x[1], x[2]);
    if (!valid_point(query, d)) continue;
    check_locate(t, wrap(query, d), wrap(query, d));
    check_locate(t, query, wrap(query, d));
    check_nearest(t, wrap(query, d), distinct, d.c);
  }

  // The oracle, where every copy p +- 2c is exact.
  const bool exact_copies = oracle_accepts(distinct, d.a, d.c);
  Canonical_triangulation oracle;
  bool have_oracle = false;
  try {
    oracle = p3dt_test::oracle_delaunay(distinct, {d.a, d.a, d.a}, d.c);
    have_oracle = true;
    require(exact_copies, "the oracle accepted points whose copies are not exact");
  } catch (const std::invalid_argument&) {
    require(!exact_copies, "the oracle refused points with exact copies");
  } catch (const std::runtime_error&) {
    // The oracle's double circumcentres could not certify (extreme magnitudes): no verdict.
  } catch (const CGAL::Failure_exception&) {
    // With CGAL's assertions on (P3DT_FUZZ_WITH_ASSERTIONS), the oracle's double circumcentre
    // asserts on cells so small that its determinant underflows (subnormal domains): no verdict.
  }
  if (have_oracle) {
    require(form == oracle, "p3dt differs from oracle_delaunay");
    require(ref.is_1_cover() == simplicial_complex(oracle),
            "a range insertion's sheet count disagrees with the oracle's simplicial-complex test");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  run(data, size);
  return 0;
}
