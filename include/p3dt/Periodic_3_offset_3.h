// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
#ifndef P3DT_PERIODIC_3_OFFSET_3_H
#define P3DT_PERIODIC_3_OFFSET_3_H

#include <iostream>

namespace p3dt {

/// An integer translation vector: the periodic copy `p + (x·cx, y·cy, z·cz)` of a point `p`
/// of the domain. Offsets returned by the triangulation are in units of the domain's edge
/// lengths, as in CGAL.
class Periodic_3_offset_3 {
public:
  constexpr Periodic_3_offset_3() : c_{0, 0, 0} {}
  constexpr Periodic_3_offset_3(int x, int y, int z) : c_{x, y, z} {}

  constexpr int x() const { return c_[0]; }
  constexpr int y() const { return c_[1]; }
  constexpr int z() const { return c_[2]; }
  constexpr int operator[](int i) const { return c_[i]; }
  constexpr int& operator[](int i) { return c_[i]; }

  /// True for the zero translation.
  constexpr bool is_null() const { return c_[0] == 0 && c_[1] == 0 && c_[2] == 0; }
  constexpr bool is_zero() const { return is_null(); }

  constexpr Periodic_3_offset_3& operator+=(const Periodic_3_offset_3& o) {
    c_[0] += o.c_[0]; c_[1] += o.c_[1]; c_[2] += o.c_[2];
    return *this;
  }
  constexpr Periodic_3_offset_3& operator-=(const Periodic_3_offset_3& o) {
    c_[0] -= o.c_[0]; c_[1] -= o.c_[1]; c_[2] -= o.c_[2];
    return *this;
  }
  friend constexpr Periodic_3_offset_3 operator+(Periodic_3_offset_3 a, const Periodic_3_offset_3& b) {
    return a += b;
  }
  friend constexpr Periodic_3_offset_3 operator-(Periodic_3_offset_3 a, const Periodic_3_offset_3& b) {
    return a -= b;
  }
  friend constexpr Periodic_3_offset_3 operator-(const Periodic_3_offset_3& a) {
    return Periodic_3_offset_3(-a.c_[0], -a.c_[1], -a.c_[2]);
  }
  friend constexpr bool operator==(const Periodic_3_offset_3& a, const Periodic_3_offset_3& b) {
    return a.c_[0] == b.c_[0] && a.c_[1] == b.c_[1] && a.c_[2] == b.c_[2];
  }
  friend constexpr bool operator!=(const Periodic_3_offset_3& a, const Periodic_3_offset_3& b) {
    return !(a == b);
  }
  /// Lexicographic order (x, then y, then z).
  friend constexpr bool operator<(const Periodic_3_offset_3& a, const Periodic_3_offset_3& b) {
    if (a.c_[0] != b.c_[0]) return a.c_[0] < b.c_[0];
    if (a.c_[1] != b.c_[1]) return a.c_[1] < b.c_[1];
    return a.c_[2] < b.c_[2];
  }

  friend std::ostream& operator<<(std::ostream& os, const Periodic_3_offset_3& o) {
    return os << o.c_[0] << ' ' << o.c_[1] << ' ' << o.c_[2];
  }
  friend std::istream& operator>>(std::istream& is, Periodic_3_offset_3& o) {
    return is >> o.c_[0] >> o.c_[1] >> o.c_[2];
  }

private:
  int c_[3];
};

} // namespace p3dt

#endif // P3DT_PERIODIC_3_OFFSET_3_H
