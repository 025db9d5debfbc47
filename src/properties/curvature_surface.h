// The mesh as the curvature estimator walks it (encoder only, properties/curvature.h): unique
// edges with their length and bending, vertex -> neighbour and vertex -> face adjacency.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "salient/mesh.h"
#include "salient/status.h"

namespace salient::properties {

struct CurvatureSurface {
  struct Neighbour {
    uint32_t vertex, edge;
    double length;  // the edge's, here for Dijkstra's inner loop
  };
  /// Faces with three distinct corners, each component oriented like its first face.
  std::vector<Triangle> faces;
  std::vector<double> edge_bend;     // β(e) / |e|²: β ê êᵀ is edge_bend d dᵀ, d the edge's vector
  std::vector<uint32_t> adj_offset;  // per vertex, into adj (compressed rows)
  std::vector<Neighbour> adj;        // every edge twice, once from each end
  std::vector<uint32_t> vf_offset, vf;  // vertex -> faces
};

/// Builds the surface in O(n + faces); refuses faces naming missing vertices, and (with "curvature
/// needs triangles") a mesh with no face of three distinct corners.
Expected<CurvatureSurface> build_curvature_surface(std::span<const Position> positions,
                                                   std::span<const Triangle> triangles);

}  // namespace salient::properties
