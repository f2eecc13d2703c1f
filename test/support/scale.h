// The sizes of the slow tests, scaled by the environment variable P3DT_TEST_SCALE: a factor in
// (0, 1], 1 when unset. The sanitizer presets set it (CMakePresets.json), so that the suite runs
// there with smaller sets and the same assertions. Each call site names the floor below which
// its test would no longer reach what it is there for (a threshold of the library, such as
// internal::scaffold_min_points, or the size at which a transition happens).
//
// Header-only, test code only.
#ifndef P3DT_TEST_SUPPORT_SCALE_H
#define P3DT_TEST_SUPPORT_SCALE_H

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace p3dt_test {

// The factor of P3DT_TEST_SCALE; throws std::invalid_argument (the test that asks fails) if it
// is not a number in (0, 1].
inline double test_scale() {
  const char* text = std::getenv("P3DT_TEST_SCALE");
  if (text == nullptr || *text == '\0') return 1.0;
  char* end = nullptr;
  const double s = std::strtod(text, &end);
  if (*end != '\0' || !(s > 0 && s <= 1))
    throw std::invalid_argument(std::string("P3DT_TEST_SCALE must be a number in (0, 1], not ") + text);
  return s;
}

// n times the factor, rounded up, but never below floor (nor above n).
inline std::size_t scaled(std::size_t n, std::size_t floor) {
  const auto s = static_cast<std::size_t>(std::ceil(static_cast<double>(n) * test_scale()));
  return std::min(n, std::max(s, floor));
}

// Whether a loop's check after step i of n runs: after every step at full scale; under
// P3DT_TEST_SCALE = s after every ⌈1/s⌉-th step and after the last. For checks that cost
// O(size) per step (is_valid() after each insertion, 27 times the cells in the covering, often
// in exact arithmetic): the sanitizer builds still take every step, and check a share of them.
inline bool check_after_step(std::size_t i, std::size_t n) {
  const auto stride = static_cast<std::size_t>(std::ceil(1 / test_scale()));
  return (i + 1) % stride == 0 || i + 1 == n;
}

// The step between the allocation indices a fault-injection sweep fails in turn: 1 at full
// scale (every index); under P3DT_TEST_SCALE = s, ⌈1/s⌉. A sweep reruns the operation once per
// index, so its cost grows with the square of the operation's allocations: the sanitizer
// builds still fail allocations in every phase of the operation, at a share of the indices.
inline long injection_stride() { return static_cast<long>(std::ceil(1 / test_scale())); }

// The side k of a k×k×k grid or lattice, scaled so that its point count scales by the factor
// (k times its cube root, rounded up), but never below floor (nor above k).
inline int scaled_side(int k, int floor) {
  const int s = static_cast<int>(std::ceil(k * std::cbrt(test_scale()) - 1e-9));
  return std::min(k, std::max(s, floor));
}

}  // namespace p3dt_test

#endif  // P3DT_TEST_SUPPORT_SCALE_H
