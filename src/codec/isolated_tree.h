// The second tree of a stream (docs/FORMAT.md §3.2): the vertices that no face uses, coded after
// the surface. Written once for both sides, as the event skeleton is.
//
// Why a tree of their own: in the surface's tree such vertices share cells with the surface's,
// and every coarse cell's property mean and centroid include them. colored_airplane.ply has
// 1,617 unused pure-red vertices spread over the plane, which turned its coarse colours purple;
// a viewer draws faces, and these vertices belong to none.
#pragma once

#include <vector>

#include "codec/centroid.h"
#include "complex/complex.h"
#include "kdtree/traversal.h"
#include "properties/property_coder.h"
#include "salient/stream_info.h"

namespace salient::codec {

/// The isolated tree's root sums, in the complex's property order.
inline std::vector<uint64_t> isolated_sums(const StreamHeader& h) {
  std::vector<uint64_t> sums;
  for (const PropertyDescriptor& p : h.properties) sums.insert(sums.end(), p.isolated_sum.begin(), p.isolated_sum.end());
  return sums;
}

/// Called when `order` has no event left: if the stream has an isolated tree and the surface
/// tree is done (it then has exactly vertex_count - isolated_count nodes, each a finished
/// vertex), appends the isolated tree's root, which covers the whole grid, queues it and
/// returns it; otherwise returns an invalid id and the stream is done.
inline NodeId start_isolated_tree(Complex& cx, kdtree::Traversal& order, properties::PropertyModels& pm,
                                  const StreamHeader& h) {
  if (h.isolated_count == 0 || cx.node_count() != h.vertex_count - h.isolated_count) return {};
  const uint32_t side = 1u << h.params.position_bits;
  kdtree::Box root;
  root.hi = {side, side, side};
  const std::vector<uint64_t> sums = isolated_sums(h);
  const NodeId id = cx.add_root(root, static_cast<uint32_t>(h.isolated_count), sums.data(), box_range(root));
  properties::root_added(pm.pending_pairs, cx);
  order.add_root(cx, id);
  return id;
}

}  // namespace salient::codec
