// p3dt — periodic Delaunay triangulations of the 3D flat torus.
// SPDX-License-Identifier: MIT
//
// The sorted copy of a range insertion's input, held in blocks that are freed as soon as their
// points are in. A range insertion copies its points (they are validated and spatially sorted
// before the first change); held whole to the end, that copy would add 24 bytes per point to
// the peak memory, on top of a triangulation of about 500 bytes per point. Freed block by block,
// the memory of the points already in goes back to the allocator while the cells grow, so the
// peak is the triangulation's alone.
#ifndef P3DT_INTERNAL_DRAINING_SEQUENCE_H
#define P3DT_INTERNAL_DRAINING_SEQUENCE_H

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace p3dt {
namespace internal {

template <class T>
class Draining_sequence {
public:
  /// Elements per block: 16384 points of three doubles are 384 KiB.
  static constexpr std::size_t block_size = std::size_t(1) << 14;

  /// Takes the elements `source[index(0)], source[index(1)], …` for i < n, in that order, and
  /// frees `source` afterwards. Every block is allocated before the first element moves; should
  /// an element's move throw, this sequence is unchanged and `source` keeps its size.
  template <class Index>
  void assign(std::vector<T>& source, std::size_t n, Index index) {
    std::vector<std::vector<T>> blocks((n + block_size - 1) / block_size);
    for (std::size_t b = 0; b < blocks.size(); ++b) blocks[b].reserve(std::min(n, (b + 1) * block_size) - b * block_size);
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      const std::size_t end = std::min(n, (b + 1) * block_size);
      for (std::size_t i = b * block_size; i < end; ++i) blocks[b].push_back(std::move(source[index(i)]));
    }
    blocks_.swap(blocks);
    size_ = n;
    std::vector<T>().swap(source);
  }

  std::size_t size() const { return size_; }
  typename std::vector<T>::const_reference operator[](std::size_t i) const { return blocks_[i / block_size][i % block_size]; }

  /// Frees the blocks whose elements all come before i; they must not be read again.
  void release_before(std::size_t i) noexcept {
    for (std::size_t b = released_; (b + 1) * block_size <= i && b < blocks_.size(); b = ++released_)
      std::vector<T>().swap(blocks_[b]);
  }

private:
  std::vector<std::vector<T>> blocks_;
  std::size_t size_ = 0;
  std::size_t released_ = 0; // blocks [0, released_) are freed
};

} // namespace internal
} // namespace p3dt

#endif // P3DT_INTERNAL_DRAINING_SEQUENCE_H
