// Particle readers of the example programs: Gadget-2 snapshots (format 1 and 2, either byte
// order, single file), HDF5 snapshots (PartType1/Coordinates; only when built with HDF5,
// P3DT_EXAMPLES_HAVE_HDF5), whitespace-separated text, raw float32/float64 triples; and the
// small writers the examples use (.npy arrays, text tables).
//
// Positions are wrapped into the periodic box [0, L) (a coordinate equal to L, or a float
// rounded just outside, is a particle of the box). Errors throw std::runtime_error naming the
// file and the problem.
#ifndef P3DT_EXAMPLES_PARTICLE_IO_H
#define P3DT_EXAMPLES_PARTICLE_IO_H

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#ifdef P3DT_EXAMPLES_HAVE_HDF5
#include <hdf5.h>
#endif

namespace p3dt_examples {

struct Particles {
  double box = 0;                              ///< edge L of the periodic box [0, L)^3
  std::vector<std::array<double, 3>> position; ///< in [0, L)
  std::vector<double> mass;                    ///< empty: equal masses
  std::vector<std::array<double, 3>> velocity; ///< empty if the file has none
  std::string description;
};

/// x wrapped into [0, box).
inline double wrap(double x, double box) {
  double y = std::fmod(x, box);
  if (y < 0) y += box;
  if (y >= box) y = 0; // fmod of a value just below a multiple can round up to box
  return y;
}

inline void wrap_all(Particles& p) {
  for (auto& x : p.position)
    for (double& c : x) c = wrap(c, p.box);
}

[[noreturn]] inline void fail(const std::string& file, const std::string& what) {
  throw std::runtime_error("cannot read '" + file + "': " + what);
}

// ---- Gadget-2 -----------------------------------------------------------------------------

namespace detail {

inline std::uint32_t swap32(std::uint32_t v) {
  return (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
}

/// Reads Fortran-style records (4-byte length, data, 4-byte length) from a Gadget file.
class Record_reader {
public:
  Record_reader(const std::string& file) : file_(file), in_(file, std::ios::binary) {
    if (!in_) fail(file, "cannot open it");
    in_.seekg(0, std::ios::end);
    size_ = std::uint64_t(in_.tellg());
    in_.seekg(0);
    std::uint32_t first;
    if (!in_.read(reinterpret_cast<char*>(&first), 4)) fail(file, "empty file");
    in_.seekg(0);
    if (first == 256 || first == 8) swap_ = false;
    else if (swap32(first) == 256 || swap32(first) == 8) swap_ = true;
    else fail(file, "not a Gadget-2 snapshot (first record length " + std::to_string(first) + ")");
    format_ = (swap_ ? swap32(first) : first) == 8 ? 2 : 1;
  }
  int format() const { return format_; }
  bool swapped() const { return swap_; }
  /// The next record's bytes; false at the end of the file.
  bool next(std::vector<char>& data) {
    std::uint32_t n, m;
    if (!in_.read(reinterpret_cast<char*>(&n), 4)) return false;
    if (swap_) n = swap32(n);
    // A corrupt length is caught before anything is allocated for it.
    if (std::uint64_t(in_.tellg()) + n + 4 > size_) fail(file_, "truncated record (" + std::to_string(n) + " bytes announced)");
    data.resize(n);
    if (!in_.read(data.data(), n) || !in_.read(reinterpret_cast<char*>(&m), 4)) fail(file_, "truncated record");
    if (swap_) m = swap32(m);
    if (m != n) fail(file_, "record markers differ (" + std::to_string(n) + " and " + std::to_string(m) + ")");
    return true;
  }
  /// The next data block; for format 2, reads its label record first and returns the label.
  std::string next_block(std::vector<char>& data) {
    std::string label;
    if (format_ == 2) {
      std::vector<char> head;
      if (!next(head)) return "";
      if (head.size() != 8) fail(file_, "format-2 label record of " + std::to_string(head.size()) + " bytes");
      label.assign(head.data(), 4);
      while (!label.empty() && label.back() == ' ') label.pop_back();
    }
    if (!next(data)) {
      if (format_ == 2) fail(file_, "label " + label + " without its block");
      return "";
    }
    return format_ == 2 ? label : "?";
  }
  template <class T>
  T get(const std::vector<char>& data, std::size_t offset) const {
    T v;
    if (offset + sizeof(T) > data.size()) fail(file_, "block too short");
    std::memcpy(&v, data.data() + offset, sizeof(T));
    if (swap_) {
      char* b = reinterpret_cast<char*>(&v);
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    }
    return v;
  }

private:
  std::string file_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
  bool swap_ = false;
  int format_ = 1;
};

} // namespace detail

/// Reads a Gadget-2 snapshot file (format 1: blocks in the order HEAD, POS, VEL, ID, MASS;
/// format 2: labelled blocks). `type`: the particle type to keep (0..5), or -1 for all.
/// Positions and velocities in float32 or float64 (from the block size). Single-file
/// snapshots only (num_files must be 1).
inline Particles read_gadget(const std::string& file, int type = -1) {
  detail::Record_reader r(file);
  std::vector<char> head;
  const std::string head_label = r.next_block(head);
  if (head.size() != 256) fail(file, "header block of " + std::to_string(head.size()) + " bytes, not 256");
  if (r.format() == 2 && head_label != "HEAD") fail(file, "first block is '" + head_label + "', not HEAD");
  std::array<std::uint32_t, 6> npart;
  std::array<double, 6> mass_table;
  for (int t = 0; t < 6; ++t) {
    npart[std::size_t(t)] = r.get<std::uint32_t>(head, 4 * std::size_t(t));
    mass_table[std::size_t(t)] = r.get<double>(head, 24 + 8 * std::size_t(t));
  }
  const double redshift = r.get<double>(head, 24 + 48 + 8);
  const std::int32_t num_files = r.get<std::int32_t>(head, 24 + 48 + 16 + 8 + 24 + 4);
  const double box = r.get<double>(head, 24 + 48 + 16 + 8 + 24 + 8);
  if (num_files != 1) fail(file, "a snapshot split over " + std::to_string(num_files) + " files (not supported)");
  if (!(box > 0) || !std::isfinite(box)) fail(file, "box size " + std::to_string(box));
  std::size_t total = 0, with_mass_block = 0;
  for (int t = 0; t < 6; ++t) {
    total += npart[std::size_t(t)];
    if (mass_table[std::size_t(t)] == 0) with_mass_block += npart[std::size_t(t)];
  }
  Particles p;
  p.box = box;
  const auto keep = [&](int t) { return type < 0 || type == t; };
  std::vector<char> block;
  bool have_pos = false;
  std::vector<double> block_mass; // per particle of the MASS block
  std::vector<std::string> seen;
  for (int index = 0;; ++index) {
    const std::string label = r.next_block(block);
    if (label.empty()) break;
    // Format 1 has no labels: the order is POS, VEL, ID, MASS.
    const std::string name = r.format() == 2 ? label : index == 0 ? "POS" : index == 1 ? "VEL" : index == 2 ? "ID" : index == 3 ? "MASS" : "";
    if (name == "POS" || name == "VEL" || name == "MASS") {
      if (std::find(seen.begin(), seen.end(), name) != seen.end()) fail(file, "two " + name + " blocks");
      seen.push_back(name);
    }
    if (name == "POS" || name == "VEL") {
      const std::size_t width = block.size() == 12 * total ? 4 : block.size() == 24 * total ? 8 : 0;
      if (width == 0) fail(file, name + " block of " + std::to_string(block.size()) + " bytes for " + std::to_string(total) + " particles");
      std::vector<std::array<double, 3>>& out = name == "POS" ? p.position : p.velocity;
      std::size_t k = 0;
      for (int t = 0; t < 6; ++t)
        for (std::uint32_t i = 0; i < npart[std::size_t(t)]; ++i, ++k) {
          if (!keep(t)) continue;
          std::array<double, 3> x;
          for (std::size_t a = 0; a < 3; ++a)
            x[a] = width == 4 ? double(r.get<float>(block, (3 * k + a) * 4)) : r.get<double>(block, (3 * k + a) * 8);
          out.push_back(x);
        }
      have_pos |= name == "POS";
    } else if (name == "MASS" && with_mass_block > 0) {
      const std::size_t width = block.size() == 4 * with_mass_block ? 4 : block.size() == 8 * with_mass_block ? 8 : 0;
      if (width == 0) fail(file, "MASS block of " + std::to_string(block.size()) + " bytes");
      for (std::size_t i = 0; i < with_mass_block; ++i)
        block_mass.push_back(width == 4 ? double(r.get<float>(block, 4 * i)) : r.get<double>(block, 8 * i));
    }
  }
  if (!have_pos) fail(file, "no POS block");
  bool equal = true;
  std::size_t m = 0;
  for (int t = 0; t < 6; ++t)
    for (std::uint32_t i = 0; i < npart[std::size_t(t)]; ++i) {
      double mi = mass_table[std::size_t(t)];
      if (mi == 0) {
        if (m >= block_mass.size()) fail(file, "type " + std::to_string(t) + " has no mass in the header and no MASS block");
        mi = block_mass[m++];
      }
      if (!(mi > 0) || !std::isfinite(mi)) fail(file, "a particle of type " + std::to_string(t) + " has mass " + std::to_string(mi));
      if (keep(t)) p.mass.push_back(mi);
    }
  for (double mi : p.mass) equal &= mi == p.mass.front();
  if (equal) p.mass.clear();
  wrap_all(p);
  std::ostringstream d;
  d << "Gadget-2 format " << r.format() << (r.swapped() ? " (byte-swapped)" : "") << ", z = " << redshift
    << ", box " << box << ", " << p.position.size() << " particles" << (type >= 0 ? " of type " + std::to_string(type) : "");
  p.description = d.str();
  return p;
}

// ---- HDF5 ---------------------------------------------------------------------------------

#ifdef P3DT_EXAMPLES_HAVE_HDF5
/// Reads PartType1/Coordinates (and PartType1/Velocities if present) and Header/BoxSize of an
/// HDF5 snapshot (Gadget-4, SWIFT, AREPO, Illustris layout).
inline Particles read_hdf5(const std::string& file) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) fail(file, "not an HDF5 file");
  Particles p;
  const auto read_vectors = [&](const char* name, std::vector<std::array<double, 3>>& out, bool required) {
    if (H5Lexists(f, "PartType1", H5P_DEFAULT) <= 0 || H5Lexists(f, name, H5P_DEFAULT) <= 0) {
      if (required) fail(file, std::string("no dataset ") + name);
      return;
    }
    const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
    const hid_t s = H5Dget_space(d);
    hsize_t dims[2] = {0, 0};
    if (H5Sget_simple_extent_ndims(s) != 2 || H5Sget_simple_extent_dims(s, dims, nullptr) < 0 || dims[1] != 3)
      fail(file, std::string(name) + " is not an N x 3 array");
    std::vector<double> buf(std::size_t(dims[0]) * 3);
    if (H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0) fail(file, std::string("cannot read ") + name);
    for (std::size_t i = 0; i < std::size_t(dims[0]); ++i) out.push_back({buf[3 * i], buf[3 * i + 1], buf[3 * i + 2]});
    H5Sclose(s);
    H5Dclose(d);
  };
  read_vectors("PartType1/Coordinates", p.position, true);
  read_vectors("PartType1/Velocities", p.velocity, false);
  const hid_t h = H5Gopen2(f, "Header", H5P_DEFAULT);
  if (h < 0 || H5Aexists(h, "BoxSize") <= 0) fail(file, "no Header/BoxSize attribute");
  const hid_t a = H5Aopen(h, "BoxSize", H5P_DEFAULT);
  const hid_t as = H5Aget_space(a);
  const hssize_t count = H5Sget_simple_extent_npoints(as);
  std::vector<double> box(std::size_t(count > 0 ? count : 1));
  if (H5Aread(a, H5T_NATIVE_DOUBLE, box.data()) < 0) fail(file, "cannot read Header/BoxSize");
  p.box = box[0]; // a scalar, or three equal edges
  for (double b : box)
    if (b != p.box) fail(file, "Header/BoxSize has unequal edges (only cubic boxes are read)");
  H5Sclose(as);
  H5Aclose(a);
  H5Gclose(h);
  H5Fclose(f);
  if (!(p.box > 0) || !std::isfinite(p.box)) fail(file, "box size " + std::to_string(p.box));
  for (const auto& x : p.position)
    for (double c : x)
      if (!std::isfinite(c)) fail(file, "a non-finite coordinate");
  wrap_all(p);
  p.description = "HDF5 PartType1, box " + std::to_string(p.box) + ", " + std::to_string(p.position.size()) + " particles";
  return p;
}
#endif

// ---- Text and raw -------------------------------------------------------------------------

/// Whitespace-separated "x y z" lines (more columns are ignored; '#' starts a comment).
inline Particles read_text(const std::string& file, double box) {
  std::ifstream in(file);
  if (!in) fail(file, "cannot open it");
  Particles p;
  p.box = box;
  std::string line;
  for (std::size_t n = 1; std::getline(in, line); ++n) {
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream s(line);
    std::string field[3];
    if (!(s >> field[0])) continue; // blank line
    if (!(s >> field[1] >> field[2])) fail(file, "line " + std::to_string(n) + " has fewer than three fields");
    std::array<double, 3> x;
    for (int a = 0; a < 3; ++a) {
      // strtod reads nan, inf and out-of-range values, which are then refused by name.
      char* end = nullptr;
      x[std::size_t(a)] = std::strtod(field[a].c_str(), &end);
      if (end == field[a].c_str() || *end != '\0')
        fail(file, "line " + std::to_string(n) + ": '" + field[a] + "' is not a number");
      if (!std::isfinite(x[std::size_t(a)]))
        fail(file, "line " + std::to_string(n) + " has a non-finite or out-of-range coordinate '" + field[a] + "'");
    }
    p.position.push_back(x);
  }
  wrap_all(p);
  p.description = "text, box " + std::to_string(box) + ", " + std::to_string(p.position.size()) + " particles";
  return p;
}

/// Raw native-endian triples of float (`width` 4) or double (8): x0 y0 z0 x1 y1 z1 ...
inline Particles read_raw(const std::string& file, double box, int width) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot open it");
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t triple = 3 * std::size_t(width);
  if (bytes.size() % triple != 0) fail(file, std::to_string(bytes.size()) + " bytes is not a whole number of triples");
  Particles p;
  p.box = box;
  for (std::size_t i = 0; i < bytes.size() / triple; ++i) {
    std::array<double, 3> x;
    for (std::size_t a = 0; a < 3; ++a) {
      const char* b = bytes.data() + i * triple + a * std::size_t(width);
      if (width == 4) {
        float f;
        std::memcpy(&f, b, 4);
        x[a] = f;
      } else {
        std::memcpy(&x[a], b, 8);
      }
      if (!std::isfinite(x[a])) fail(file, "particle " + std::to_string(i) + " has a non-finite coordinate");
    }
    p.position.push_back(x);
  }
  wrap_all(p);
  p.description = std::string("raw float") + (width == 4 ? "32" : "64") + ", box " + std::to_string(box) + ", " +
                  std::to_string(p.position.size()) + " particles";
  return p;
}

// ---- Writers ------------------------------------------------------------------------------

/// A NumPy .npy file of float64 values with the given shape (C order).
inline void write_npy(const std::string& file, const std::vector<double>& v, const std::vector<std::size_t>& shape) {
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (";
  for (std::size_t s : shape) header += std::to_string(s) + ", ";
  header += "), }";
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::ofstream out(file, std::ios::binary);
  const char magic[] = {'\x93', 'N', 'U', 'M', 'P', 'Y', 1, 0};
  out.write(magic, 8);
  const std::uint16_t len = std::uint16_t(header.size());
  const char len_bytes[2] = {char(len & 0xff), char(len >> 8)};
  out.write(len_bytes, 2);
  out.write(header.data(), std::streamsize(header.size()));
  out.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(double)));
  if (!out) throw std::runtime_error("cannot write '" + file + "'");
}

} // namespace p3dt_examples

#endif // P3DT_EXAMPLES_PARTICLE_IO_H
