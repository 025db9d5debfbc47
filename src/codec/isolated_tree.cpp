// The isolated tree's start (docs/FORMAT.md §3.2), for both sides.
#include "codec/isolated_tree.h"

#include "codec/centroid.h"

namespace salient::codec {

complex::NodeId start_isolated_tree(complex::Complex& cx, kdtree::Traversal& order, properties::PropertyModels& pm,
                                    const StreamHeader& h) {
  if (h.isolated_count == 0 || cx.node_count() != h.vertex_count - h.isolated_count) return {};
  const uint32_t side = 1u << h.params.position_bits;
  kdtree::Box root;
  root.hi = {side, side, side};
  const complex::NodeId id = cx.add_root(root, static_cast<uint32_t>(h.isolated_count), box_range(root));
  uint64_t* sums = cx.sums(id);  // in the complex's property order
  for (const PropertyDescriptor& p : h.properties)
    for (uint64_t s : p.isolated_sum) *sums++ = s;
  properties::root_added(pm.pending_pairs, cx);
  order.add_root(cx, id);
  return id;
}

}  // namespace salient::codec
