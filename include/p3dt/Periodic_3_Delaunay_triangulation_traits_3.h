// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
#ifndef P3DT_PERIODIC_3_DELAUNAY_TRIANGULATION_TRAITS_3_H
#define P3DT_PERIODIC_3_DELAUNAY_TRIANGULATION_TRAITS_3_H

#include <p3dt/Periodic_3_offset_3.h>
#include <p3dt/internal/Covering_sheets.h>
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
/// The domain is an axis-aligned box `[a, a+c)` with any positive edge lengths
/// `c = (cx, cy, cz)`, a cube or a cuboid; the triangulation is the Delaunay triangulation of
/// that box's flat torus (no rescaling to a cube). A cuboid starts in a covering with more
/// sheets than a cube's 3×3×3 (see covering_sheets() and doc/cuboid.md).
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

  /// \pre `domain` has positive, finite edge lengths, each exactly `max − min`, and is not
  /// absurdly flat (see set_domain()). Throws `std::invalid_argument` otherwise.
  explicit Periodic_3_Delaunay_triangulation_traits_3(const Iso_cuboid_3& domain,
                                                      const K& k = K())
      : K(k) {
    set_domain(domain);
  }

  /// \pre `domain` has finite bounds and positive edge lengths, each exactly representable as
  /// `max − min`, and needs at most internal::max_covering_copies copies of a point in its
  /// starting covering (an aspect ratio up to about 1:1:60); throws `std::invalid_argument`.
  void set_domain(const Iso_cuboid_3& domain) {
    std::array<FT, 3> c;
    for (int a = 0; a < 3; ++a) {
      c[a] = domain.max_coord(a) - domain.min_coord(a);
      if (!CGAL::is_finite(CGAL::to_double(domain.min_coord(a))) ||
          !CGAL::is_finite(CGAL::to_double(domain.max_coord(a))) || !(c[a] > 0))
        throw std::invalid_argument(describe("p3dt: the domain must have finite bounds and a "
                                             "positive edge length",
                                             domain));
      if (!CGAL::is_finite(CGAL::to_double(c[a])))
        throw std::invalid_argument(describe("p3dt: the domain's edge length max - min overflows", domain));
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
    Lifted_predicates predicates(c);
    internal::Sheets sheets;
    try {
      sheets = internal::covering_sheets(predicates.exact_edge_lengths());
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(describe(e.what(), domain));
    }
    domain_ = domain;
    predicates_ = predicates;
    covering_sheets_ = sheets;
  }

  const Iso_cuboid_3& get_domain() const { return domain_; }
  const Lifted_predicates& lifted_predicates() const { return predicates_; }
  /// Sheets per axis of the covering that the first point starts: {3,3,3} for a cube, more on
  /// the short axes of a cuboid (internal::covering_sheets()).
  const std::array<int, 3>& covering_sheets() const { return covering_sheets_; }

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
  std::array<int, 3> covering_sheets_ = {3, 3, 3};
};

} // namespace p3dt

#endif // P3DT_PERIODIC_3_DELAUNAY_TRIANGULATION_TRAITS_3_H
