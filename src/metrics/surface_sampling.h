// Uniform, area-weighted point samples on a triangle mesh (METRO's Monte Carlo face sampling).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "salient/mesh.h"

namespace salient::metrics {

/// A place on a mesh: a triangle and barycentric weights of its three corners, or, on a mesh
/// without triangles, a vertex (weights {1, 0, 0}). Colours and positions are interpolated
/// from it the same way for samples and for closest points.
struct SurfacePoint {
  uint32_t primitive = 0;
  std::array<double, 3> weights = {1, 0, 0};
};

struct SurfaceSamples {
  bool on_triangles = false;     // primitives are triangle indices (else vertex indices)
  std::vector<Position> points;  // the first `area_count` are the area samples, then the vertices
  std::vector<SurfacePoint> where;
  size_t area_count = 0;  // samples that enter means (RMS, ΔE); the rest count for maxima
};

/// `count` points with density uniform in area, then every vertex that a triangle uses (each
/// once, as a corner of the first triangle that uses it). A mesh without triangles of positive
/// area is sampled at its vertices instead (all of them, each counting as an area sample; used
/// vertices only when it has triangles). Deterministic: std::mt19937_64 seeded with `seed`, and
/// doubles made from its top 53 bits, so no library-defined distribution is involved.
SurfaceSamples sample_surface(const Mesh& mesh, uint64_t count, uint64_t seed);

/// Total area of the triangles of `mesh`.
double surface_area(const Mesh& mesh);

}  // namespace salient::metrics
