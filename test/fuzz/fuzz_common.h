// Shared pieces of the p3dt fuzzers: the triangulation type, a byte reader, a hard failure
// that libFuzzer records as a crash, and the canonical form of a triangulation (the oracle's,
// see test/support/oracle.h) keyed by point ids.
//
// The fuzzers must not link GoogleTest, so they use support/oracle.h only (not
// support/p3dt_helpers.h, which registers a GoogleTest environment).
#ifndef P3DT_FUZZ_COMMON_H
#define P3DT_FUZZ_COMMON_H

#include "support/oracle.h"

#include <p3dt/Periodic_3_Delaunay_triangulation_3.h>

#include <CGAL/Exact_rational.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace p3dt_fuzz {

using Kernel = p3dt_test::Kernel;
using Point = Kernel::Point_3;
using Gt = p3dt::Periodic_3_Delaunay_triangulation_traits_3<Kernel>;
using T = p3dt::Periodic_3_Delaunay_triangulation_3<Gt>;
using Exact = CGAL::Exact_rational;

// A broken property: print why and abort (libFuzzer saves the input as a crash).
[[noreturn]] inline void fail(const std::string& why) {
  std::fprintf(stderr, "\n*** p3dt fuzz finding: %s\n", why.c_str());
  std::fflush(stderr);
  std::abort();
}

inline void require(bool ok, const std::string& why) {
  if (!ok) fail(why);
}

// Reads the fuzzer's bytes front to back; zeros once they run out (so every input decodes).
class Bytes {
public:
  Bytes(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}
  std::uint8_t byte() { return p_ < end_ ? *p_++ : 0; }
  std::uint16_t u16() { return std::uint16_t(byte() | (unsigned(byte()) << 8)); }
  std::uint32_t u32() { return u16() | (std::uint32_t(u16()) << 16); }
  bool empty() const { return p_ >= end_; }
  std::size_t left() const { return std::size_t(end_ - p_); }

private:
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

inline std::string serialize(const T& t) {
  std::ostringstream os;
  os << t;
  return os.str();
}

inline std::string describe(const Point& p) {
  std::ostringstream s;
  s.precision(17);
  s << '(' << p.x() << ", " << p.y() << ", " << p.z() << ')';
  return s.str();
}

// Point -> id for canonical forms; -1 for a point that is not in the list.
class Ids {
public:
  explicit Ids(const std::vector<Point>& pts) {
    for (std::size_t i = 0; i < pts.size(); ++i) ids_.emplace(pts[i], int(i));
  }
  int operator()(const Point& p) const {
    const auto it = ids_.find(p);
    if (it == ids_.end()) fail("the triangulation has a vertex at " + describe(p) + " that was never inserted");
    return it->second;
  }

private:
  std::map<Point, int> ids_;
};

// The canonical form from the unique cells (one stored translate per torus cell).
inline p3dt_test::Canonical_triangulation canonical_unique(const T& t, const Ids& ids) {
  std::vector<p3dt_test::Canonical_cell> cells;
  for (auto it = t.unique_cells_begin(); it != t.unique_cells_end(); ++it) {
    const auto tet = t.periodic_tetrahedron(it.base());
    p3dt_test::Canonical_cell cell;
    for (int j = 0; j < 4; ++j)
      cell[j] = p3dt_test::Periodic_vertex{ids(tet[j].first),
                                           {tet[j].second.x(), tet[j].second.y(), tet[j].second.z()}};
    cells.push_back(p3dt_test::canonicalize(cell));
  }
  try {
    return p3dt_test::sorted_unique(std::move(cells));
  } catch (const std::logic_error& e) {
    fail(std::string("the unique cells repeat a torus cell: ") + e.what());
  }
}

// The canonical form from all stored cells: in the covering, each torus cell must be stored
// exactly 27 times (the oracle's adaptor checks that).
inline p3dt_test::Canonical_triangulation canonical_stored(const T& t, const Ids& ids) {
  try {
    return p3dt_test::canonical_from_cgal_periodic(t, [&](const Point& p) { return ids(p); });
  } catch (const std::logic_error& e) {
    fail(std::string("stored cells are not 27 translates of the torus cells: ") + e.what());
  }
}

// The points of the original vertices, sorted; fails on two originals at the same point.
inline std::vector<Point> vertex_points(const T& t) {
  std::vector<Point> pts;
  for (auto v = t.unique_vertices_begin(); v != t.unique_vertices_end(); ++v) pts.push_back(v->point());
  std::sort(pts.begin(), pts.end());
  if (std::adjacent_find(pts.begin(), pts.end()) != pts.end())
    fail("two original vertices have the same point " +
         describe(*std::adjacent_find(pts.begin(), pts.end())));
  return pts;
}

// Whether oracle_delaunay accepts the points: they are in [a, a+c)^3 and every copy p + t*c
// (|t| <= 2) is exact in double. Mirrors the oracle's own check, so that its
// std::invalid_argument is expected exactly when this says false.
inline bool oracle_accepts(const std::vector<Point>& pts, double a, double c) {
  const Exact ec(c);
  for (const Point& p : pts)
    for (int axis = 0; axis < 3; ++axis) {
      const double x = p[axis];
      if (!(x >= a && x < a + c)) return false;
      for (int t = -2; t <= 2; ++t)
        if (Exact(x + c * t) != Exact(x) + ec * t) return false;
    }
  return true;
}

}  // namespace p3dt_fuzz

#endif  // P3DT_FUZZ_COMMON_H
