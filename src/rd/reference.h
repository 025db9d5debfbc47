// The reference line of `salient rd` (issue 10, item 5): the original simplified to a given
// vertex count by an existing single-rate simplifier, meshoptimizer's meshopt_simplify
// (quadric-error edge collapse). It keeps a subset of the original vertices, so each kept vertex
// carries its own colour and other attributes unchanged: what a single-rate level of that size
// looks like, to put beside a progressive level with as many vertices.
#pragma once

#include <cstdint>
#include <vector>

#include "salient/mesh.h"
#include "salient/status.h"

namespace salient::rd {

struct SimplifiedMesh {
  Mesh mesh;  // only the vertices its triangles use, in the original's order, with their attributes
  std::vector<uint32_t> original_vertex;  // per vertex of `mesh`: its index in the original
  bool sloppy = false;  // meshopt_simplify stalled above the target; meshopt_simplifySloppy used
  int attempts = 0;     // simplifier calls made to come near the vertex count
};

/// Relative tolerance on the vertex count: the simplifier takes an index-count target, so the
/// vertex count is reached by iteration, within max(kReferenceTolerance × target, 2) vertices
/// when the simplifier allows it, else as near as it gets.
inline constexpr double kReferenceTolerance = 0.02;

/// `mesh` simplified to about `target_vertices` vertices (all vertices that triangles use when the
/// target is at least that many). Errors: kInvalidArgument for a mesh without triangles, a target
/// below 3, or more than 2^32 - 1 vertices.
Expected<SimplifiedMesh> simplify_to_vertex_count(const Mesh& mesh, uint64_t target_vertices);

}  // namespace salient::rd
