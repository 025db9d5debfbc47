#include "codec/node_layout.h"

#include <algorithm>

namespace salient::codec {

namespace {

// In WebAssembly the Morton order gained nothing, and its lookups cost more than that
// (docs/RESULTS.md §2): the WebAssembly decoder keeps the numbering unless asked.
#ifdef __EMSCRIPTEN__
constexpr bool kWasm = true;
#else
constexpr bool kWasm = false;
#endif

// Bits per axis of the Morton key: 2^30 key cells, a few nodes each on a surface of a million.
constexpr int kMortonAxisBits = 10;

/// The bits of `v` (below 2^kMortonAxisBits) spread to every third place.
uint64_t spread3(uint64_t v) {
  uint64_t x = v;
  x = (x | (x << 16)) & 0x030000FF;
  x = (x | (x << 8)) & 0x0300F00F;
  x = (x | (x << 4)) & 0x030C30C3;
  x = (x | (x << 2)) & 0x09249249;
  return x;
}

}  // namespace

NodeLayout node_layout(const complex::Complex& cx, int position_bits, NodeOrder order) {
  const size_t n = cx.node_count();
  NodeLayout l;
  l.count = n;
  if (order == NodeOrder::kAsNumbered || (order == NodeOrder::kAuto && (kWasm || n < kSpatialLayoutNodes))) return l;
  l.numbered = false;
  l.node.resize(n);
  l.slot.resize(n);
  // The key above the node id, sorted in linear time by three counting passes of
  // kMortonAxisBits bits each.
  const int down = std::max(0, position_bits + 1 - kMortonAxisBits);  // center2 < 2^(B + 1)
  std::vector<uint64_t> keys(n), sorted(n);
  for (uint32_t i = 0; i < n; ++i) {
    const complex::Box& b = cx.cells()[i].box;
    uint64_t key = 0;
    for (int a = 0; a < 3; ++a) key |= spread3(static_cast<uint64_t>(b.center2(a)) >> down) << a;
    keys[i] = key << 32 | i;
  }
  constexpr size_t kBuckets = size_t{1} << kMortonAxisBits;
  std::vector<uint32_t> start(kBuckets + 1);
  for (int pass = 0; pass < 3; ++pass) {
    const int shift = 32 + pass * kMortonAxisBits;
    std::fill(start.begin(), start.end(), 0);
    for (uint64_t k : keys) ++start[((k >> shift) & (kBuckets - 1)) + 1];
    for (size_t b = 0; b < kBuckets; ++b) start[b + 1] += start[b];
    for (uint64_t k : keys) sorted[start[(k >> shift) & (kBuckets - 1)]++] = k;
    keys.swap(sorted);
  }
  for (uint32_t j = 0; j < n; ++j) {
    l.node[j] = static_cast<uint32_t>(keys[j]);
    l.slot[l.node[j]] = j;
  }
  return l;
}

}  // namespace salient::codec
