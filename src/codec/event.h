// One split event (docs/FORMAT.md §5), the skeleton both sides run: the unit-cell test, the cut
// and the count, the empty child kept, the axis history, the child boxes, the connectivity and
// the centroids and outline points, the properties, the split applied, the event done. Written once, as the coders are, so that
// encoder and decoder cannot drift apart.
//
// `Side` is a handle on the state both sides keep, and supplies its own steps:
//   const StreamHeader& header()   SplitModels& models()   properties::PropertyModels& property_models()
//   Complex& cx()   kdtree::Traversal& order()   SplitDecisions& decisions()   ConnectivityScratch& scratch()
//   std::pair<int, int> plane(NodeId c)        the encoder's data-driven choice (code_cut's symbol
//                                              and index); the decoder's is ignored
//   uint32_t first_count(NodeId c, const Cut&) the encoder's truth for code_count: it partitions
//                                              the cell's vertices (the decoder's is ignored)
//   Check check_geometry(IO&)                  the decoder stops on missing bytes or corrupt data
//   void derive_split(NodeId c, NodeId c2, uint32_t n1)
//                                              the encoder's truth of the split, into decisions()
//   bool code_properties_now(IO&)              the decoder skips them after a failure
//   Check check_split(IO&)                     the decoder's checks before applying
//   void split_applied(NodeId c, uint32_t n1)  the encoder's vertex bookkeeping
// The encoder's checks are constant kGo: they compile away.
#pragma once

#include <cstdint>
#include <utility>

#include "codec/centroid.h"
#include "codec/connectivity_coder.h"
#include "codec/geometry_coder.h"
#include "codec/outline_points.h"
#include "codec/split_models.h"
#include "complex/complex.h"
#include "kdtree/cell.h"
#include "kdtree/data_cut.h"
#include "kdtree/traversal.h"
#include "properties/property_coder.h"

namespace salient::codec {

/// What a side's check says about the event: go on, stop and wait for bytes (the decoder's
/// caller sees the overrun and undoes the event), or stop on corrupt data.
enum class Check : uint8_t { kGo, kWait, kCorrupt };

/// Codes the event of node `c`. False on corrupt data (the side has recorded why). `side` is a
/// handle on the side's state (one reference), taken by value: by reference, every access to
/// the state went through it, +1% instructions in a decode.
template <typename Side, typename IO>
bool code_event(Side side, IO& io, NodeId c) {
  // Decisions are collected first and applied only when the event is whole and valid.
  Complex& cx = side.cx();
  Cell& p = cx.cell(c);
  const uint32_t n = p.count;
  uint32_t n1;
  kdtree::Cut cut{-1, 0};
  const bool unit = p.box.is_unit();
  if (unit) {
    n1 = 1;  // a virtual split peels one vertex off a shared grid point (docs/FORMAT.md §3)
  } else {
    const auto [symbol, index] = side.plane(c);
    cut = code_cut(io, side.models().cut, side.header(), p, symbol, index);
    n1 = code_count(io, side.models().geometry, cx, c, cut, n, side.first_count(c, cut));
  }
  if (const Check g = side.check_geometry(io); g != Check::kGo) return g == Check::kWait;
  const uint8_t history = unit ? p.history : kdtree::next_axis_history(p.history, cut.axis);
  if (n1 == 0 || n1 == n) {
    // (A unit cell always splits in two.) The centroid interval is narrowed to the box (§5.7)
    // on the cut's axis, the only one that changes; it is stored against the box's corner, so
    // the corner before the cut goes with it.
    const uint32_t old_lo = p.box.lo[cut.axis];
    kdtree::keep_child(p.box, cut, n1 == 0);
    if (cx.has_centroids()) cx.keep_centroid_in_box(c, cut.axis, old_lo);
    cx.outline_points().keep_in_box(c, p.box, cut.axis);
    p.history = history;
    side.order().done(cx, c);
    return true;
  }
  SplitDecisions& d = side.decisions();
  d.box1 = unit ? p.box : kdtree::lower_child(p.box, cut);
  d.box2 = unit ? p.box : kdtree::upper_child(p.box, cut);
  d.n1 = n1;
  d.n2 = n - n1;
  d.reset(cx.node(c).nbrs.size(), cx.node(c).tris.size());
  const NodeId c2(static_cast<uint32_t>(cx.node_count()));  // the node apply_split appends
  side.derive_split(c, c2, n1);
  code_connectivity(io, side.models(), cx, c, cut.axis, d, side.scratch());
  // Before the properties: their records count an event once it is whole, at their end
  // (docs/FORMAT.md §5.6), so they must stay the event's last symbols.
  code_centroids(io, side.models().centroid, side.header(), cx, c, cut.axis, d);
  code_outline_points(io, side.models().outline, side.header(), cx, c, cut.axis, d);
  if (side.code_properties_now(io))
    properties::code_properties(io, side.property_models(), cx, c, side.header().properties, d);
  if (const Check s = side.check_split(io); s != Check::kGo) return s == Check::kWait;
  cx.apply_split(c, d, history);
  apply_outline_points(cx, c, c2, d);
  properties::apply_pending(side.property_models().pending_pairs, cx, c, c2);
  side.split_applied(c, n1);
  side.order().done(cx, c, c2);
  return true;
}

}  // namespace salient::codec
