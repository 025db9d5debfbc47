// A cell of the kd-tree as the complex stores it: its box of grid points, how many vertices it
// holds and the axes of its last cuts (docs/FORMAT.md §3). The kd-tree (src/kdtree) cuts these
// boxes; the complex (complex.h) keeps one per node.
#pragma once

#include <array>
#include <cstdint>

namespace salient::complex {

/// A box of grid points [lo, hi) per axis, in quantized integer coordinates.
struct Box {
  std::array<uint32_t, 3> lo{};
  std::array<uint32_t, 3> hi{};

  uint32_t size(int axis) const { return hi[axis] - lo[axis]; }
  bool is_unit() const { return size(0) == 1 && size(1) == 1 && size(2) == 1; }
  /// Twice the centre along `axis`: exact in integers (docs/FORMAT.md §3, "2x units").
  int64_t center2(int axis) const { return int64_t{lo[axis]} + hi[axis]; }
};

/// Twice the centre of a box, as doubles.
inline std::array<double, 3> center2(const Box& b) {
  return {static_cast<double>(b.center2(0)), static_cast<double>(b.center2(1)), static_cast<double>(b.center2(2))};
}

/// The axis history of a cell that was never cut (kdtree::next_axis_history).
inline constexpr uint8_t kNoAxisHistory = 15;

/// Where a node is and how many vertices it holds. Kept apart from the adjacency lists in a
/// compact array: the geometry contexts read the cells of all neighbours at every level, and
/// 28-byte records miss the cache far less than whole nodes.
struct Cell {
  Box box;
  uint32_t count = 0;                // input vertices in the cell
  uint8_t history = kNoAxisHistory;  // axes of the last two cuts (kdtree::next_axis_history)
};

}  // namespace salient::complex
