// The journal of star replacements (internal/Tds_journal.h) holds what the triangulation's
// undo and commit need; its own contract is that recording cannot throw once room is made:
//  * reserve_room(v, k): room for k more elements without a reallocation, growing at least by
//    doubling (amortised constant), and nothing changes when the room is there;
//  * reserve_more(): the pushes of one replacement of the announced sizes do not reallocate,
//    also when replacements accumulate (the copies of one point in the covering, a motion);
//  * clear(): every record gone, the buffers kept (the next journal of the same size does not
//    allocate).
// Whether the triangulation records the right things is checked by its undo: see
// exception_safety.cpp (every allocation of an insertion, a removal and a motion fails in turn).
#include <p3dt/internal/Tds_journal.h>

#include <CGAL/Triangulation_data_structure_3.h>

#include <gtest/gtest.h>

#include <array>
#include <random>
#include <vector>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::tds_journal_tests {

namespace {

using Tds = CGAL::Triangulation_data_structure_3<>;
using Vertex_handle = Tds::Vertex_handle;
using Cell_handle = Tds::Cell_handle;
using Journal = p3dt::internal::Tds_journal<Vertex_handle, Cell_handle>;

TEST(TdsJournal, ReserveRoomMakesRoomByDoubling) {
  std::vector<int> v;
  std::mt19937 rng(11);
  for (int step = 0; step < 300; ++step) {
    const std::size_t k = rng() % 40, before = v.capacity();
    const int* data = v.data();
    p3dt::internal::reserve_room(v, k);
    ASSERT_GE(v.capacity(), v.size() + k);
    if (before >= v.size() + k) {
      ASSERT_EQ(v.capacity(), before) << "room was there: nothing changes";
      ASSERT_EQ(v.data(), data);
    } else {
      ASSERT_GE(v.capacity(), 2 * before) << "grows at least by doubling";
    }
    data = v.data();
    const std::size_t n = k == 0 ? 0 : 1 + rng() % k; // then up to k pushes
    for (std::size_t i = 0; i < n; ++i) v.push_back(step);
    ASSERT_EQ(v.data(), data) << "a push within the room reallocated";
  }
}

// The six buffers' data pointers and capacities: equal before and after pushes means no
// reallocation, hence no allocation that could throw.
struct Buffers {
  std::array<const void*, 6> data;
  std::array<std::size_t, 6> capacity;
  explicit Buffers(const Journal& j)
      : data{j.created_vertices.data(), j.removed_vertices.data(), j.created.data(), j.replaced.data(),
             j.relinked.data(), j.vertex_cells.data()},
        capacity{j.created_vertices.capacity(), j.removed_vertices.capacity(), j.created.capacity(),
                 j.replaced.capacity(), j.relinked.capacity(), j.vertex_cells.capacity()} {}
  bool operator==(const Buffers& b) const { return data == b.data && capacity == b.capacity; }
};

struct Sizes {
  std::size_t cells, facets, vertices, taken_out;
};

// One replacement of the given sizes, recorded as the triangulation does after reserve_more().
::testing::AssertionResult record(Journal& j, const Sizes& s, Tds& tds) {
  j.reserve_more(s.cells, s.facets, s.vertices, s.taken_out);
  const Buffers room(j);
  const Vertex_handle v = tds.create_vertex();
  const Cell_handle c = tds.create_cell();
  j.created_vertices.push_back(v);
  j.removed_vertices.push_back(v);
  for (std::size_t i = 0; i < s.cells; ++i) j.created.push_back(c);
  for (std::size_t i = 0; i < s.taken_out; ++i) j.replaced.push_back(c);
  for (std::size_t i = 0; i < s.facets; ++i) j.relinked.push_back({c, int(i % 4), c});
  for (std::size_t i = 0; i < s.vertices; ++i) j.vertex_cells.push_back({v, c});
  if (Buffers(j) == room) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "recording a replacement of " << s.cells << " cells, " << s.facets
                                       << " facets, " << s.vertices << " vertices, " << s.taken_out
                                       << " taken out reallocated";
}

TEST(TdsJournal, RecordingAfterReserveMoreDoesNotReallocate) {
  Tds tds;
  Journal j;
  std::mt19937 rng(12);
  std::vector<Sizes> done;
  for (int r = 0; r < 200; ++r) { // replacements accumulate until a commit or an undo
    const Sizes s{1 + rng() % 60, 1 + rng() % 60, 4 + rng() % 30, 1 + rng() % 30};
    ASSERT_TRUE(record(j, s, tds)) << "replacement #" << r;
    done.push_back(s);
  }
  std::size_t cells = 0, facets = 0, vertices = 0, taken_out = 0;
  for (const Sizes& s : done) {
    cells += s.cells;
    facets += s.facets;
    vertices += s.vertices;
    taken_out += s.taken_out;
  }
  EXPECT_EQ(j.created_vertices.size(), done.size());
  EXPECT_EQ(j.removed_vertices.size(), done.size());
  EXPECT_EQ(j.created.size(), cells);
  EXPECT_EQ(j.relinked.size(), facets);
  EXPECT_EQ(j.vertex_cells.size(), vertices);
  EXPECT_EQ(j.replaced.size(), taken_out);
  EXPECT_EQ(j.relinked.back().index, int((done.back().facets - 1) % 4)) << "records kept as pushed";
}

TEST(TdsJournal, ClearKeepsTheBuffers) {
  static_assert(noexcept(std::declval<Journal&>().clear()), "undo and commit end with clear()");
  Tds tds;
  Journal j;
  const std::vector<Sizes> run = {{30, 30, 12, 8}, {5, 7, 6, 2}, {44, 40, 20, 17}};
  for (const Sizes& s : run) ASSERT_TRUE(record(j, s, tds));
  const Buffers full(j);
  j.clear();
  EXPECT_TRUE(j.created_vertices.empty() && j.removed_vertices.empty() && j.created.empty() &&
              j.replaced.empty() && j.relinked.empty() && j.vertex_cells.empty());
  EXPECT_TRUE(Buffers(j) == full) << "clear() gave a buffer back";
  for (const Sizes& s : run) ASSERT_TRUE(record(j, s, tds)); // the same journal again
  EXPECT_TRUE(Buffers(j) == full) << "the same journal after clear() allocated";
}

} // namespace

} // namespace p3dt_test::tds_journal_tests
