// The order in which placement (docs/FORMAT.md §6.1) keeps the nodes' coordinates.
//
// Each of placement's passes reads the positions of every node's neighbours. In the decoder's
// numbering a split's second child takes the next free id, so neighbours lie anywhere in the
// arrays: on a level of a million nodes nearly every such read missed the caches. Slots in the
// Morton order of the cells' centres keep neighbours near each other. Every pass is a Jacobi
// step in integers, so no order changes what is drawn, only how fast.
#pragma once

#include <cstdint>
#include <vector>

#include "complex/complex.h"

namespace salient::codec {

/// Node i's coordinates are at slot `at(i)`; slot j holds node `node_at(j)`, for `count` nodes.
/// A numbered layout (slot i holds node i) keeps no tables: the hottest loops then skip the
/// lookups, which cost the WebAssembly decoder 4–6% of a level (docs/RESULTS.md §2).
struct NodeLayout {
  size_t count = 0;
  bool numbered = true;
  std::vector<uint32_t> node, slot;  // empty when numbered
  uint32_t at(uint32_t i) const { return numbered ? i : slot[i]; }
  uint32_t node_at(uint32_t j) const { return numbered ? j : node[j]; }
};

/// kAuto: the Morton order from kSpatialLayoutNodes nodes on, below it the ids as they are (the
/// arrays stay in the caches). Tests force either.
enum class NodeOrder : uint8_t { kAuto, kAsNumbered, kSpatial };

inline constexpr size_t kSpatialLayoutNodes = size_t{1} << 15;

/// The layout of `cx`'s nodes, for a grid of `position_bits`.
NodeLayout node_layout(const complex::Complex& cx, int position_bits, NodeOrder order = NodeOrder::kAuto);

}  // namespace salient::codec
