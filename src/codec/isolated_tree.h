// The second tree of a stream (docs/FORMAT.md §3.2): the vertices that no face uses, coded after
// the surface. Written once for both sides, as the event skeleton is.
//
// Why a tree of their own: in the surface's tree such vertices share cells with the surface's,
// and every coarse cell's property mean and centroid include them. colored_airplane.ply has
// 1,617 unused pure-red vertices spread over the plane, which turned its coarse colours purple;
// a viewer draws faces, and these vertices belong to none.
#pragma once

#include "complex/complex.h"
#include "kdtree/traversal.h"
#include "properties/property_coder.h"
#include "salient/stream_info.h"

namespace salient::codec {

/// Called when `order` has no event left: if the stream has an isolated tree and the surface
/// tree is done (it then has exactly vertex_count - isolated_count nodes, each a finished
/// vertex), appends the isolated tree's root, which covers the whole grid, queues it and
/// returns it; otherwise returns an invalid id and the stream is done. Out of line (in a file
/// compiled for size in the WASM build): it runs once a stream.
complex::NodeId start_isolated_tree(complex::Complex& cx, kdtree::Traversal& order, properties::PropertyModels& pm,
                                    const StreamHeader& h);

}  // namespace salient::codec
