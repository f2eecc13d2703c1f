// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
#ifndef P3DT_PERIODIC_3_DELAUNAY_TRIANGULATION_TRAITS_3_H
#define P3DT_PERIODIC_3_DELAUNAY_TRIANGULATION_TRAITS_3_H

#include <p3dt/Periodic_3_offset_3.h>
#include <p3dt/internal/Lifted_predicates.h>

#include <array>
#include <sstream>
#include <stdexcept>

namespace p3dt {

/// Geometric traits of a periodic Delaunay triangulation, built from any CGAL kernel `K`
/// (EPICK is the fast path; EPECK and other exact kernels work too). It is the kernel itself
/// (all of `K`'s types and functors are inherited) plus the periodic domain and the exact
/// predicates on (point, offset) pairs.
///
/// The domain is an axis-aligned cube `[a, a+c)^3`; the data structures are written per axis,
/// ready for cuboids.
template <class K>
class Periodic_3_Delaunay_triangulation_traits_3 : public K {
public:
  using Kernel = K;
  using FT = typename K::FT;
  using Point_3 = typename K::Point_3;
  using Iso_cuboid_3 = typename K::Iso_cuboid_3;
  using Offset = Periodic_3_offset_3;
  using Lifted_predicates = internal::Lifted_predicates<K>;

  /// The unit cube `[0,1)^3`.
  Periodic_3_Delaunay_triangulation_traits_3()
      : Periodic_3_Delaunay_triangulation_traits_3(Iso_cuboid_3(0, 0, 0, 1, 1, 1)) {}

  /// \pre `domain` is a cube with positive edge length. Throws `std::invalid_argument` otherwise.
  explicit Periodic_3_Delaunay_triangulation_traits_3(const Iso_cuboid_3& domain,
                                                      const K& k = K())
      : K(k) {
    set_domain(domain);
  }

  /// \pre `domain` is a cube with positive, finite edge length; throws `std::invalid_argument`.
  void set_domain(const Iso_cuboid_3& domain) {
    std::array<FT, 3> c;
    for (int a = 0; a < 3; ++a) {
      c[a] = domain.max_coord(a) - domain.min_coord(a);
      if (!CGAL::is_finite(CGAL::to_double(domain.min_coord(a))) ||
          !CGAL::is_finite(CGAL::to_double(domain.max_coord(a))) || !(c[a] > 0))
        throw std::invalid_argument(describe("p3dt: the domain must have finite bounds and a "
                                             "positive edge length",
                                             domain));
    }
    // The period must be exactly max − min, or the translations p + k·c would not map the
    // domain's faces onto each other exactly.
    for (int a = 0; a < 3; ++a) {
      using Exact = typename Lifted_predicates::Exact;
      const CGAL::NT_converter<FT, Exact> to_exact;
      if (to_exact(domain.max_coord(a)) - to_exact(domain.min_coord(a)) != to_exact(c[a]))
        throw std::invalid_argument(describe("p3dt: the domain's edge length max - min is not "
                                             "exactly representable; choose bounds whose "
                                             "difference is exact (e.g. integers or dyadic)",
                                             domain));
    }
    if (c[0] != c[1] || c[0] != c[2])
      throw std::invalid_argument(
          describe("p3dt: the domain must be a cube (equal edge lengths)", domain));
    domain_ = domain;
    predicates_.set_edge_lengths(c);
  }

  const Iso_cuboid_3& get_domain() const { return domain_; }
  const Lifted_predicates& lifted_predicates() const { return predicates_; }

  /// The point `p + o∘c` (a construction: rounded with an inexact kernel).
  Point_3 construct_point(const Point_3& p, const Offset& o) const {
    const auto& c = predicates_.edge_lengths();
    return Point_3(p.x() + FT(o.x()) * c[0], p.y() + FT(o.y()) * c[1], p.z() + FT(o.z()) * c[2]);
  }

private:
  static std::string describe(const char* what, const Iso_cuboid_3& d) {
    std::ostringstream s;
    s.precision(17);
    s << what << "; got [" << d.min() << "] .. [" << d.max() << "]";
    return s.str();
  }

  Iso_cuboid_3 domain_;
  Lifted_predicates predicates_;
};

} // namespace p3dt

#endif // P3DT_PERIODIC_3_DELAUNAY_TRIANGULATION_TRAITS_3_H
