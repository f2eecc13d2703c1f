// libFuzzer target: reading a triangulation with operator>>.
//
// The first byte chooses the input:
//   * even: the remaining bytes as they are (arbitrary text);
//   * odd: one of a few valid serialized triangulations (empty; one point, two points and six
//     in the 27-sheeted covering; a 4^3 grid in 1 sheet with long edges (mode "checked"), a BCC
//     lattice in 1 sheet with the guarantee), mutated token by token
//     (whitespace-separated fields) by the remaining bytes: a token replaced by a special value
//     (0, -1, 26, 27, 2^31, 1e308, nan, a subnormal, garbage...) or by another token, deleted,
//     duplicated, incremented, swapped, a run of tokens copied elsewhere, the tail cut off.
// Then `stream >> target`, where the target already holds a triangulation, must either
//   * succeed: the target is valid, its original vertices are distinct, each torus cell is
//     stored 27 times in the covering, writing it and reading that back gives the same text,
//     and where the oracle applies it is the Delaunay triangulation of its points; or
//   * throw std::runtime_error or std::invalid_argument, leaving the target unchanged
//     (byte-identical serialization).
// Any other exception, a crash or a sanitizer report is a finding.
#include "fuzz_common.h"

#include <CGAL/exceptions.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <typeinfo>
#include <vector>

namespace {

using namespace p3dt_fuzz;

// n distinct dyadic points of [a, a+c)^3 on a grid of 2^bits per axis (mt19937: portable).
std::vector<Point> dyadic_points(std::size_t n, double a, double c, int bits, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<Point> pts;
  const double s = std::ldexp(1.0, -bits);
  while (pts.size() < n) {
    std::uint32_t m[3];
    for (std::uint32_t& mi : m) mi = std::uint32_t(rng() >> (32 - bits));
    const Point p(a + c * (m[0] * s), a + c * (m[1] * s), a + c * (m[2] * s));
    if (std::find(pts.begin(), pts.end(), p) == pts.end()) pts.push_back(p);
  }
  return pts;
}

T make(double a, double c, const std::vector<Point>& pts) {
  T t(Gt::Iso_cuboid_3(a, a, a, a + c, a + c, a + c));
  t.insert(pts.begin(), pts.end());
  return t;
}

// The valid triangulations that the mutations start from, written once.
const std::vector<std::string>& bases() {
  static const std::vector<std::string> texts = [] {
    std::vector<std::string> out;
    out.push_back(serialize(T()));                                                   // empty
    out.push_back(serialize(make(-1, 2, {Point(0.5, -0.25, 0)})));                   // 1 point, covering
    out.push_back(serialize(make(0, 100, dyadic_points(2, 0, 100, 4, 1))));          // 2 points, covering
    out.push_back(serialize(make(0, 1, dyadic_points(6, 0, 1, 6, 2))));              // covering
    std::vector<Point> grid, bcc;  // spacing 4 in [-8, 8)^3
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        for (int k = 0; k < 4; ++k) {
          grid.emplace_back(-8 + 4 * i, -8 + 4 * j, -8 + 4 * k);
          bcc.emplace_back(-8 + 4 * i, -8 + 4 * j, -8 + 4 * k);
          bcc.emplace_back(-6 + 4 * i, -6 + 4 * j, -6 + 4 * k);
        }
    out.push_back(serialize(make(-8, 16, grid)));  // 1 sheet, checked (long edges remain)
    out.push_back(serialize(make(-8, 16, bcc)));   // 1 sheet, guaranteed
    return out;
  }();
  return texts;
}

// The target's content before the read: empty, or a small triangulation of another domain.
const std::string& target_text(int k) {
  static const std::string empty = serialize(T());
  static const std::string small = serialize(make(0, 8, dyadic_points(5, 0, 8, 3, 4)));
  return k == 0 ? empty : small;
}

std::vector<std::string> tokens_of(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream is(s);
  std::string w;
  while (is >> w) out.push_back(w);
  return out;
}

const char* const specials[] = {"0",     "1",     "-1",   "2",     "3",        "4",  "26",  "27", "28",
                                "-2",    "2147483647", "2147483648", "-2147483649", "9223372036854775807",
                                "1e308", "-1e308", "1e400", "nan",  "inf",     "-inf", "4.9406564584124654e-324",
                                "0.5",   "-0.5",  "1e-320", "x",     "-0",      "+1", "0x10", "1.0000000000000002",
                                "0.99999999999999989", "100", "-8", "8", "16",  "64", "p3dt-periodic-3-delaunay",
                                "255",   "256",   "65536", "1e-9"};

std::string mutate(const std::string& base, Bytes& in) {
  std::vector<std::string> tok = tokens_of(base);
  const int ops = 1 + in.byte() % 8;
  for (int op = 0; op < ops && !tok.empty(); ++op) {
    const std::uint8_t what = in.byte();
    const std::size_t i = in.u16() % tok.size();
    switch (what % 9) {
      case 0: tok[i] = specials[in.byte() % (sizeof specials / sizeof specials[0])]; break;
      case 1: tok[i] = tok[in.u16() % tok.size()]; break;
      case 2: tok.erase(tok.begin() + std::ptrdiff_t(i)); break;
      case 3: tok.insert(tok.begin() + std::ptrdiff_t(i), tok[i]); break;
      case 4: {  // +-1 on an integer, one ulp on a decimal
        const int step = (in.byte() & 1) ? 1 : -1;
        if (tok[i].find_first_of(".e") == std::string::npos) {
          try {
            const long long v = std::stoll(tok[i]);
            if (v > -9000000000000000000LL && v < 9000000000000000000LL) tok[i] = std::to_string(v + step);
          } catch (const std::exception&) {
          }
        } else {
          std::istringstream is(tok[i]);
          double x;
          if (is >> x) {
            std::ostringstream os;
            os.precision(17);
            os << std::nextafter(x, step * HUGE_VAL);
            tok[i] = os.str();
          }
        }
        break;
      }
      case 5: std::swap(tok[i], tok[in.u16() % tok.size()]); break;
      case 6: {  // copy a run of tokens (a vertex is 5, a cell 16) to another place
        const std::size_t len = std::min<std::size_t>(1 + in.byte() % 20, tok.size() - i);
        const std::vector<std::string> run(tok.begin() + std::ptrdiff_t(i), tok.begin() + std::ptrdiff_t(i + len));
        const std::size_t j = in.u16() % (tok.size() + 1);
        tok.insert(tok.begin() + std::ptrdiff_t(j), run.begin(), run.end());
        break;
      }
      case 7: tok.resize(i); break;
      default: tok[i] += specials[in.byte() % (sizeof specials / sizeof specials[0])]; break;  // glue garbage on
    }
  }
  std::string s;
  for (const std::string& w : tok) s += w + ((in.byte() & 7) == 0 ? "\n" : " ");
  return s;
}

// A successfully read triangulation must be a genuine one.
void check_read(const T& t) {
  require(t.is_valid(), "operator>> accepted a triangulation that is_valid() rejects");
  require(t.dimension() == (t.number_of_stored_vertices() == 0 ? -2 : 3),
          "after operator>>, dimension() is " + std::to_string(t.dimension()) + " with " +
              std::to_string(t.number_of_stored_vertices()) + " stored vertices");
  const std::vector<Point> pts = vertex_points(t);  // fails on duplicate originals
  require(t.number_of_vertices() == pts.size(), "number_of_vertices() is not the number of originals");
  if (pts.empty()) return;
  const Ids ids(pts);
  const p3dt_test::Canonical_triangulation form = canonical_unique(t, ids);
  require(canonical_stored(t, ids) == form, "the unique cells are not the stored cells' classes");
  const std::string s = serialize(t);
  T back;
  std::istringstream is(s);
  try {
    is >> back;
  } catch (const std::exception& e) {
    fail(std::string("reading back what operator<< wrote threw: ") + e.what());
  }
  require(serialize(back) == s, "write, read, write gives a different text");
  // Is it the Delaunay triangulation of its points? (Where the oracle applies.)
  const double a = t.domain().xmin(), c = t.domain().xmax() - t.domain().xmin();
  if (pts.size() <= 80 && oracle_accepts(pts, a, c)) {
    p3dt_test::Canonical_triangulation oracle;
    try {
      oracle = p3dt_test::oracle_delaunay(pts, {a, a, a}, c);
    } catch (const std::runtime_error&) {
      return;  // the oracle could not certify (extreme magnitudes): no verdict
    } catch (const CGAL::Failure_exception&) {
      return;  // with CGAL's assertions on, its circumcentre asserts on underflow: no verdict
    }
    require(form == oracle, "operator>> accepted cells that are not the Delaunay triangulation of their points");
  }
}

void run(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  const std::uint8_t head = in.byte();
  std::string text;
  if (head % 2 == 0) {
    text.assign(reinterpret_cast<const char*>(data) + (size ? 1 : 0), size ? size - 1 : 0);
  } else {
    const auto& b = bases();
    text = mutate(b[(head >> 1) % b.size()], in);
  }
  T target;
  {
    const std::string& before = target_text((head >> 4) & 1);
    std::istringstream is(before);
    is >> target;
  }
  const std::string before = serialize(target);

  std::istringstream is(text);
  bool ok = false;
  try {
    is >> target;
    ok = true;
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  } catch (const std::exception& e) {
    fail(std::string("operator>> threw an unexpected ") + typeid(e).name() + ": " + e.what());
  }
  if (ok)
    check_read(target);
  else
    require(serialize(target) == before, "a failed operator>> changed the target");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  run(data, size);
  return 0;
}
