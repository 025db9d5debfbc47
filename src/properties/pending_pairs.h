// Pending pairs (docs/FORMAT.md §5.6.1): the splits whose property residuals were coded only to
// 2^shift, their low parts still to come. The property coder (property_coder.h) starts a pair
// when it codes a split at a shift; the first property split of either node of the pair
// resolves it, before its own properties, which need the exact sums. Kept apart from the
// coder's predictions: this is bookkeeping of what is known, not modelling.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "complex/complex.h"
#include "entropy/binarization.h"
#include "salient/stream_info.h"

namespace salient::properties {

/// Contexts of a low part: the split's bins context at full precision (property_coder.h) and
/// whether its high part was zero.
inline constexpr size_t kLowContexts = 2 * 8 * 5 * 5;

/// One component of a split whose residual's low part is still to come.
struct PendingPart {
  int64_t base = 0;        // share + prediction: the residual's origin
  int64_t high = 0;        // the residual rounded to a multiple of 2^shift, in those units
  int64_t lo = 0, hi = 0;  // the first child's possible sums
  uint64_t parent = 0;     // the parent's exact sum
  int shift = 0;           // 0: base is the exact first sum, nothing waits
  int context = 0;         // of the low part
};

struct PendingPairs {
  /// Per component: the low parts' models.
  struct LowModels {
    std::array<entropy::BoundedSignedBins, kLowContexts> bins{};
    entropy::BoundedSignedGolomb deep;
  };
  std::vector<LowModels> low;
  std::vector<uint32_t> pair_of;  // per node: 1 + its pending pair, or 0
  std::vector<std::array<complex::NodeId, 2>> nodes;  // per pair
  std::vector<PendingPart> parts;                     // per pair, one per component
  std::vector<uint32_t> free;                         // pairs resolved, for reuse

  // What the event changes, applied by apply_pending once it is whole (an event cut short by
  // missing bytes is decoded again; FORMAT §4).
  std::vector<uint64_t> split_sums;    // the split node's exact sums, its pair resolved
  std::vector<uint64_t> sibling_sums;  // the exact sums of the other node of that pair
  complex::NodeId sibling{0};
  bool resolves = false;               // the split node was pending
  std::vector<PendingPart> new_parts;  // the split's own parts
  bool new_pending = false;            // some component waits

  void reset(size_t components) {
    low.assign(components, {});
    pair_of.assign(1, 0);
    nodes.clear();
    parts.clear();
    free.clear();
    resolves = new_pending = false;
  }
};

/// The low parts of the pending pair of `c`, if it is one of a pair, every property in header
/// order. Returns the exact sums of `c`; the sibling's go into pp.sibling_sums. The encoder's
/// truth: d.sums1 + d.sums2, c's exact sums.
template <typename IO>
const uint64_t* resolve_pending(IO& io, PendingPairs& pp, const complex::Complex& cx, complex::NodeId c,
                                const std::vector<PropertyDescriptor>& props, const complex::SplitDecisions& d) {
  const uint32_t pair = pp.pair_of[c.value];
  if (pair == 0) return cx.sums(c);
  const size_t stride = cx.property_stride();
  const auto [first, second] = pp.nodes[pair - 1];
  const bool is_first = c == first;
  pp.resolves = true;
  pp.sibling = is_first ? second : first;
  pp.split_sums.resize(stride);
  pp.sibling_sums.resize(stride);
  size_t k = 0;
  for (size_t p = 0; p < props.size(); ++p) {
    io.category(property_category(p));
    for (size_t j = 0; j < props[p].components(); ++j, ++k) {
      const PendingPart& part = pp.parts[(pair - 1) * stride + k];
      const int64_t origin = part.base + part.high * (int64_t{1} << part.shift);
      int64_t low = 0;
      if (part.shift > 0) {
        const int64_t half = int64_t{1} << (part.shift - 1);
        const int64_t llo = std::max(-half, part.lo - origin), lhi = std::min(half - 1, part.hi - origin);
        // Coded about 0, or about the nearer end where the child's range cuts 0 off.
        const int64_t centre = std::clamp<int64_t>(0, llo, lhi);
        const int64_t exact_c = static_cast<int64_t>(d.sums1[k] + d.sums2[k]);
        const int64_t truth = (is_first ? exact_c : static_cast<int64_t>(part.parent) - exact_c) - origin;
        PendingPairs::LowModels& lm = pp.low[k];
        low = centre + io.bounded(lm.deep, lm.bins[static_cast<size_t>(part.context)], truth - centre, llo - centre,
                                  lhi - centre);
        if (low < llo || low > lhi) {
          io.fail("a property sum outside the values its children can hold");
          return cx.sums(c);
        }
      }
      const uint64_t s1 = static_cast<uint64_t>(origin + low), s2 = part.parent - s1;
      pp.split_sums[k] = is_first ? s1 : s2;
      pp.sibling_sums[k] = is_first ? s2 : s1;
    }
  }
  return pp.split_sums.data();
}

/// After cx.add_root() appended a node outside any split: it has no pending pair.
inline void root_added(PendingPairs& pp, const complex::Complex& cx) { pp.pair_of.resize(cx.node_count(), 0); }

/// After cx.apply_split(c, ...) appended c2: the resolved pair's other node takes its exact
/// sums, and the split's own pending pair, if any, is recorded.
inline void apply_pending(PendingPairs& pp, complex::Complex& cx, complex::NodeId c, complex::NodeId c2) {
  const size_t stride = cx.property_stride();
  pp.pair_of.resize(cx.node_count(), 0);
  if (pp.resolves) {
    std::copy(pp.sibling_sums.begin(), pp.sibling_sums.end(), cx.sums(pp.sibling));
    pp.free.push_back(pp.pair_of[c.value] - 1);
    pp.pair_of[pp.sibling.value] = pp.pair_of[c.value] = 0;
  }
  if (!pp.new_pending) return;
  uint32_t pair;
  if (pp.free.empty()) {
    pair = static_cast<uint32_t>(pp.nodes.size());
    pp.nodes.push_back({c, c2});
    pp.parts.resize(pp.parts.size() + stride);
  } else {
    pair = pp.free.back();
    pp.free.pop_back();
    pp.nodes[pair] = {c, c2};
  }
  std::copy(pp.new_parts.begin(), pp.new_parts.end(), pp.parts.begin() + static_cast<ptrdiff_t>(pair * stride));
  pp.pair_of[c.value] = pp.pair_of[c2.value] = pair + 1;
}

}  // namespace salient::properties
