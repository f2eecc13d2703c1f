// The offset arithmetic of internal/Offset_arithmetic.h, checked against definitions written
// independently here (floor of a quotient, brute-force searches, std::bitset):
//  * floor_div/floor_mod, lift/split, copy_shift/copy_index as inverses over every sheet count
//    the covering can have (cube: 3 or 1 per axis; cuboids: any count per axis);
//  * is_canonical_lift_set(): exactly one translate per class;
//  * the cell word: the four offsets round-trip over the whole packable range, each field keeps
//    the others' bits, the masks partition the word, fits_normalized() and its boundary.
// No triangulation is involved.
#include <p3dt/internal/Offset_arithmetic.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bitset>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <stdexcept>
#include <vector>

// Inside p3dt_test, in a namespace of its own: a unity build joins test files, and names from
// p3dt_test must not lose to another file's.
namespace p3dt_test::offset_arithmetic_tests {

namespace {

namespace pi = p3dt::internal;
using pi::Offset;
using pi::Sheets;

// A cube's covering (3 per axis), the 1-sheeted torus, the covering of a 1x1x2 box (the
// smallest h with h·c_a > 2|c| = 2·sqrt(6): 5, 5, 3; see Covering_sheets.h), and uneven counts.
const std::vector<Sheets> sheet_counts = {{3, 3, 3}, {1, 1, 1}, {5, 5, 3}, {2, 1, 7}, {1, 4, 1}};

TEST(OffsetArithmetic, FloorDivisionAndRemainder) {
  static_assert(pi::floor_div(-1, 3) == -1 && pi::floor_mod(-1, 3) == 2, "usable in constexpr");
  for (int b = -7; b <= 7; ++b) {
    if (b == 0) continue;
    for (int a = -60; a <= 60; ++a) {
      const int q = int(std::floor(double(a) / double(b)));
      EXPECT_EQ(pi::floor_div(a, b), q) << a << " / " << b;
      const int r = pi::floor_mod(a, b);
      EXPECT_EQ(r, a - b * q) << a << " mod " << b;
      EXPECT_TRUE(b > 0 ? (0 <= r && r < b) : (b < r && r <= 0)) << a << " mod " << b;
    }
  }
}

TEST(OffsetArithmetic, SplitAndLiftAreInverse) {
  for (const Sheets& h : sheet_counts) {
    // Every lift in a box of two periods either side splits into a copy shift in [0, h) and a
    // cell offset that lift back to it.
    for (int x = -2 * h[0]; x < 2 * h[0]; ++x)
      for (int y = -2 * h[1]; y < 2 * h[1]; ++y)
        for (int z = -2 * h[2]; z < 2 * h[2]; ++z) {
          const Offset k(x, y, z);
          Offset zeta, o;
          pi::split(k, h, zeta, o);
          for (int a = 0; a < 3; ++a) ASSERT_TRUE(0 <= zeta[a] && zeta[a] < h[a]) << k;
          ASSERT_EQ(pi::lift(zeta, o, h), k);
        }
    // And every (copy shift, cell offset) pair is what the split of its lift gives back.
    for (int i = 0; i < pi::number_of_copies(h); ++i)
      for (int ox = -2; ox <= 2; ++ox)
        for (int oy = -2; oy <= 2; ++oy)
          for (int oz = -2; oz <= 2; ++oz) {
            const Offset zeta = pi::copy_shift(i, h), o(ox, oy, oz);
            const Offset k = pi::lift(zeta, o, h);
            ASSERT_EQ(k, zeta + pi::scale(o, h));
            ASSERT_EQ(pi::scale(o, h), Offset(h[0] * ox, h[1] * oy, h[2] * oz));
            Offset z2, o2;
            pi::split(k, h, z2, o2);
            ASSERT_EQ(z2, zeta);
            ASSERT_EQ(o2, o);
          }
  }
}

TEST(OffsetArithmetic, CopyIndexAndShiftAreInverse) {
  for (const Sheets& h : sheet_counts) {
    const int n = pi::number_of_copies(h);
    EXPECT_EQ(n, h[0] * h[1] * h[2]);
    EXPECT_EQ(pi::is_one_sheet(h), n == 1);
    EXPECT_TRUE(pi::copy_shift(0, h).is_zero()) << "copy 0 is the original";
    std::set<Offset> seen;
    for (int i = 0; i < n; ++i) {
      const Offset zeta = pi::copy_shift(i, h);
      for (int a = 0; a < 3; ++a) ASSERT_TRUE(0 <= zeta[a] && zeta[a] < h[a]);
      ASSERT_EQ(pi::copy_index(zeta, h), i);
      seen.insert(zeta);
    }
    EXPECT_EQ(int(seen.size()), n) << "every copy shift of {0..h-1}^3 is one copy";
  }
}

TEST(OffsetArithmetic, OneCanonicalTranslatePerClass) {
  std::mt19937 rng(20240611);
  std::uniform_int_distribution<int> d(-6, 6);
  for (const Sheets& h : sheet_counts)
    for (int trial = 0; trial < 200; ++trial) {
      std::array<Offset, 4> k;
      for (Offset& ki : k) ki = Offset(d(rng), d(rng), d(rng));
      EXPECT_EQ(pi::min_offset(k[0], k[1]), Offset(std::min(k[0][0], k[1][0]), std::min(k[0][1], k[1][1]),
                                                  std::min(k[0][2], k[1][2])));
      // The translates of a simplex of the torus in the stored covering: by every copy shift.
      int canonical = 0;
      for (int i = 0; i < pi::number_of_copies(h); ++i) {
        std::array<Offset, 4> t = k;
        for (Offset& ti : t) ti += pi::copy_shift(i, h);
        const bool c = pi::is_canonical_lift_set(t.begin(), t.end(), h);
        canonical += c;
        for (Offset& ti : t) ti += pi::scale(Offset(-1, 2, 1), h); // a period: the same translate
        EXPECT_EQ(pi::is_canonical_lift_set(t.begin(), t.end(), h), c);
      }
      EXPECT_EQ(canonical, 1) << "sheets " << h[0] << h[1] << h[2];
    }
}

TEST(OffsetArithmetic, MasksPartitionTheCellWord) {
  EXPECT_EQ(pi::low_bits(0), 0u);
  EXPECT_EQ(pi::low_bits(6), 63u);
  std::uint32_t offsets = 0;
  std::set<int> shifts;
  for (int v = 0; v < 4; ++v) {
    const std::uint32_t m = pi::vertex_offset_mask(v);
    EXPECT_EQ(m, pi::pack_offset(0, v, Offset(pi::cell_offset_max, pi::cell_offset_max, pi::cell_offset_max)));
    EXPECT_EQ(offsets & m, 0u) << "two vertices share a bit";
    offsets |= m;
    for (int a = 0; a < 3; ++a) shifts.insert(pi::axis_shift(v, a));
  }
  EXPECT_EQ(shifts.size(), 12u);
  EXPECT_EQ(offsets, pi::cell_offsets_field());
  const std::uint32_t edges = pi::long_edge_mask_field(), flags = pi::cell_flags_field();
  EXPECT_EQ(edges, pi::pack_long_edge_mask(0, 63u));
  EXPECT_EQ(std::bitset<32>(edges).count(), 6u);
  EXPECT_EQ(offsets & edges, 0u);
  EXPECT_EQ(flags & (offsets | edges), 0u);
  EXPECT_EQ(offsets | edges | flags, ~std::uint32_t(0));
  EXPECT_NE(flags, 0u) << "room for an algorithm's flags";
}

TEST(OffsetArithmetic, EveryPackableWordRoundTrips) {
  // All 2^24 combinations of four offsets in {0..3}^3, with the other fields set.
  const std::uint32_t others = ~pi::cell_offsets_field();
  for (std::uint32_t w = 0; w <= pi::cell_offsets_field(); ++w) {
    std::uint32_t word = others;
    for (int v = 0; v < 4; ++v) {
      const Offset o = pi::unpack_offset(w, v);
      if (!pi::fits_cell_offset(o)) FAIL() << "unpacked an unpackable offset from " << w;
      word = pi::pack_offset(word, v, o);
    }
    if (word != (w | others)) FAIL() << "word " << w << " does not round-trip";
  }
}

TEST(OffsetArithmetic, FieldsKeepEachOthersBits) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 2000; ++trial) {
    const std::uint32_t word = std::uint32_t(rng());
    const int v = trial % 4;
    const Offset o(int(rng() % 4), int(rng() % 4), int(rng() % 4));
    const std::uint32_t p = pi::pack_offset(word, v, o);
    EXPECT_EQ(pi::unpack_offset(p, v), o);
    EXPECT_EQ(p & ~pi::vertex_offset_mask(v), word & ~pi::vertex_offset_mask(v));
    const unsigned mask = unsigned(rng() % 64);
    const std::uint32_t q = pi::pack_long_edge_mask(word, mask);
    EXPECT_EQ(pi::unpack_long_edge_mask(q), mask);
    EXPECT_EQ(q & ~pi::long_edge_mask_field(), word & ~pi::long_edge_mask_field());
    EXPECT_EQ(pi::popcount6(mask), int(std::bitset<6>(mask).count()));
  }
}

TEST(OffsetArithmetic, PackableRangeBoundary) {
  for (int a = 0; a < 3; ++a)
    for (int x = -2; x <= pi::cell_offset_max + 2; ++x) {
      Offset o(1, 1, 1);
      o[a] = x;
      const bool fits = 0 <= x && x <= 3;
      EXPECT_EQ(pi::fits_cell_offset(o), fits) << o;
      if (!fits) {
        EXPECT_THROW(pi::pack_offset(0, 2, o), std::logic_error) << o;
      }
    }
}

TEST(OffsetArithmetic, FitsNormalizedBoundary) {
  // A spread of cell_offset_max along one axis fits, one more does not, wherever it lies.
  for (int a = 0; a < 3; ++a)
    for (int lo = -5; lo <= 5; ++lo)
      for (int spread = 0; spread <= pi::cell_offset_max + 1; ++spread) {
        std::array<Offset, 4> o = {Offset(0, 1, 0), Offset(1, 0, 1), Offset(1, 1, 0), Offset(0, 0, 1)};
        o[0][a] = lo + spread / 2;
        o[1][a] = lo + spread;
        o[2][a] = lo;
        o[3][a] = lo + std::min(spread, 1);
        EXPECT_EQ(pi::fits_normalized(o), spread <= 3) << "axis " << a << " from " << lo << " spread " << spread;
      }
}

TEST(OffsetArithmetic, NormalisationAndFitsNormalized) {
  std::mt19937 rng(99);
  std::uniform_int_distribution<int> d(-2, 2); // spreads 0..4 per axis: both sides of the bound
  int fitting = 0;
  const int trials = 5000;
  for (int trial = 0; trial < trials; ++trial) {
    std::array<Offset, 4> o;
    for (Offset& oi : o) oi = Offset(d(rng), d(rng), d(rng));
    // Oracle: some translation brings all four into the packable range.
    bool some = false;
    for (int tx = -6; tx <= 6 && !some; ++tx) // enough: |o| <= 2
      for (int ty = -6; ty <= 6 && !some; ++ty)
        for (int tz = -6; tz <= 6 && !some; ++tz) {
          bool all = true;
          for (const Offset& oi : o) all = all && pi::fits_cell_offset(oi + Offset(tx, ty, tz));
          some = all;
        }
    ASSERT_EQ(pi::fits_normalized(o), some) << o[0] << " | " << o[1] << " | " << o[2] << " | " << o[3];
    if (!some) {
      EXPECT_THROW(pi::pack_normalized(o), std::logic_error);
      continue;
    }
    ++fitting;
    const std::uint32_t w = pi::pack_normalized(o);
    EXPECT_EQ(w & ~pi::cell_offsets_field(), 0u);
    Offset m = pi::unpack_offset(w, 0);
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(pi::unpack_offset(w, i) - pi::unpack_offset(w, 0), o[i] - o[0]) << "same relative offsets";
      m = pi::min_offset(m, pi::unpack_offset(w, i));
    }
    EXPECT_TRUE(m.is_zero()) << "normalised: the minimum is 0";
    std::array<Offset, 4> t = o;
    for (Offset& ti : t) ti += Offset(5, -3, 1);
    EXPECT_EQ(pi::pack_normalized(t), w) << "translation invariant";
  }
  EXPECT_GT(fitting, trials / 20); // both outcomes are well represented
  EXPECT_LT(fitting, trials - trials / 20);
}

TEST(OffsetArithmetic, EdgeIndexAndOtherTwo) {
  // The documented order 01 02 03 12 13 23 -> 0..5, either way round.
  const int pairs[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  for (int e = 0; e < 6; ++e) {
    EXPECT_EQ(pi::edge_index(pairs[e][0], pairs[e][1]), e);
    EXPECT_EQ(pi::edge_index(pairs[e][1], pairs[e][0]), e);
  }
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      if (i == j) continue;
      const std::pair<int, int> ab = pi::other_two(i, j);
      EXPECT_LT(ab.first, ab.second);
      EXPECT_EQ(std::set<int>({i, j, ab.first, ab.second}), std::set<int>({0, 1, 2, 3})) << i << j;
    }
}

} // namespace

} // namespace p3dt_test::offset_arithmetic_tests
