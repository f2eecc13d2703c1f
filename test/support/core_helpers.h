// Test helpers on the engine's internal Triangulation_core (include/p3dt/internal): the core of
// the default test triangulation T, and its stored cells in the oracle's canonical form.
#ifndef P3DT_TEST_SUPPORT_CORE_HELPERS_H
#define P3DT_TEST_SUPPORT_CORE_HELPERS_H

#include "support/p3dt_helpers.h"

#include <p3dt/internal/Triangulation_core.h>
#include <p3dt/internal/Triangulation_io.h>
#include <p3dt/internal/Validity_test.h>

#include <gtest/gtest.h>

#include <map>
#include <sstream>
#include <vector>

namespace p3dt_test {

using Test_core = p3dt::internal::Triangulation_core<Gt, T::Tds>;

/// Reads the engine's state of t into core through t's stream (operator<<, Triangulation_io).
template <class Tr, class Core>
void load_core(const Tr& t, Core& core) {
  std::stringstream s;
  s << t;
  p3dt::internal::Triangulation_io<Core>::read(s, core);
}

/// The engine's exact validity test on a core, re-run verbosely (to stderr) when it fails.
template <class Core = Test_core>
::testing::AssertionResult valid_core(const Core& core) {
  if (p3dt::internal::is_valid_triangulation(core, false)) return ::testing::AssertionSuccess();
  p3dt::internal::is_valid_triangulation(core, true);
  return ::testing::AssertionFailure() << "invalid (see stderr)";
}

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
