// Test helpers on the engine's internal Triangulation_core (include/p3dt/internal): the core of
// the default test triangulation T, and its stored cells in the oracle's canonical form.
#ifndef P3DT_TEST_SUPPORT_CORE_HELPERS_H
#define P3DT_TEST_SUPPORT_CORE_HELPERS_H

#include "support/p3dt_helpers.h"

#include <p3dt/internal/Triangulation_core.h>

#include <gtest/gtest.h>

#include <map>
#include <vector>

namespace p3dt_test {

using Test_core = p3dt::internal::Triangulation_core<Gt, T::Tds>;

/// The torus cells of the stored cells (lifts from the core); each class must be stored
/// copies() times (a failed expectation otherwise).
template <class Core = Test_core>
Canonical_triangulation canonical_core_cells(const Core& core, const Point_ids<>& id) {
  std::map<Canonical_cell, std::size_t> count;
  for (auto c = core.tds().cells_begin(); c != core.tds().cells_end(); ++c) {
    Canonical_cell cell;
    for (int j = 0; j < 4; ++j) {
      const p3dt::internal::Offset k = core.get_offset(c, j);
      cell[std::size_t(j)] = Periodic_vertex{id(c->vertex(j)->point()), Int3{k[0], k[1], k[2]}};
    }
    ++count[canonicalize(cell)];
  }
  std::vector<Canonical_cell> cells;
  for (const auto& e : count) {
    EXPECT_EQ(e.second, core.copies()) << "a torus cell is not stored once per sheet: " << e.first;
    cells.push_back(e.first);
  }
  return sorted_unique(cells);
}

} // namespace p3dt_test

#endif // P3DT_TEST_SUPPORT_CORE_HELPERS_H
