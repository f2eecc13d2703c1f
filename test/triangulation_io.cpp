// The stream format (internal/Triangulation_io.h) once the vertex container has free slots:
// in the covering a removal frees its point's 27 vertices, and the next point's copies reuse
// those slots last-freed-first, so the data structure may list a copy before its original.
// What operator<< writes must still read back (api's StreamRoundTrip covers fresh states only).
#include "support/p3dt_helpers.h"

#include <gtest/gtest.h>

#include <set>
#include <sstream>
#include <vector>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::triangulation_io_tests {


// How many stored vertices come before their original in the data structure's order.
std::size_t copies_listed_before_their_original(const T& t) {
  std::set<const void*> seen;
  std::size_t n = 0;
  for (auto v = t.vertices_begin(); v != t.vertices_end(); ++v) {
    if (v->copy_index() != 0 && !seen.count(&*t.original(v))) ++n;
    seen.insert(&*v);
  }
  return n;
}

TEST(TriangulationIo, ACoveringAfterARemovalAndAnInsertionReadsBack) {
  std::vector<Point_3> pts = random_dyadic_points(6, unit_cube, 3);
  T t;
  std::vector<T::Vertex_handle> v;
  for (const Point_3& p : pts) v.push_back(t.insert(p));
  t.remove(v[2]);
  pts.erase(pts.begin() + 2);
  pts.push_back(Point_3(0.5, 0.25, 0.125));
  t.insert(pts.back());
  ASSERT_FALSE(t.is_1_cover());
  ASSERT_TRUE(valid(t));
  EXPECT_GT(copies_listed_before_their_original(t), 0u) << "the state this test is about";
  std::stringstream s;
  s << t;
  T u;
  ASSERT_NO_THROW(s >> u);
  ASSERT_TRUE(valid(u));
  EXPECT_EQ(canonical_form(u, pts), canonical_form(t, pts));
}

} // namespace p3dt_test::triangulation_io_tests
