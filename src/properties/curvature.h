// Per-vertex curvature for driving the data-driven cut (paper §4.3), encoder only: computed from
// the input mesh, never written to the stream.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "salient/mesh.h"
#include "salient/status.h"

namespace salient::properties {

/// Default geodesic radius of the neighbourhood, in median edge lengths of the mesh: scale-free,
/// and about two rings of neighbours whatever the resolution (curvature.cpp says why 2.5).
inline constexpr double kCurvatureRadiusInEdges = 2.5;
/// The most vertices one neighbourhood settles: beyond it the ball shrinks to the distance of the
/// last vertex settled, so that the cost stays O(n) whatever the sampling.
inline constexpr uint32_t kCurvatureMaxBallVertices = 512;

struct CurvatureOptions {
  double radius = 0;  // geodesic radius of the neighbourhood; <= 0: kCurvatureRadiusInEdges x median edge
};

/// Per vertex: K_max, the principal curvature of larger magnitude, with its sign (positive where
/// the surface is convex seen from the side the counter-clockwise faces face; faces that disagree
/// with their neighbours are first oriented like the first face of their component), estimated
/// by the Cohen-Steiner–Morvan normal-cycle tensor averaged over a geodesic ball (paper §4.3, its
/// references [10] and [1]). Curvature is in inverse units of length: scaling the mesh by s
/// scales it by 1/s. Boundary and non-manifold edges bend nothing (curvature.cpp says why).
/// Vertices on no triangle get 0. Faces with a repeated vertex are ignored; it is an error
/// (kInvalidArgument, "curvature needs triangles") when no face is left. O(n · ball), with
/// scratch reused from ball to ball.
Expected<std::vector<double>> max_principal_curvature(std::span<const Position> positions,
                                                      std::span<const Triangle> triangles,
                                                      const CurvatureOptions& options = {});

/// The robust scale of a curvature field for the drive's metric: the kCurvatureScalePercentile-th
/// percentile of |K|, but at least kFlatCurvature / `size` (size: the mesh's extent).
inline constexpr double kCurvatureScalePercentile = 95;
inline constexpr double kFlatCurvature = 1e-3;
double curvature_scale(std::span<const double> k, double size);

/// K in the drive's metric space (kdtree::DriveData): percent of the range [-scale, scale], K
/// clamped to it, so that the distance of two vertices is 50 |K1 - K2| / scale (paper §4.3).
inline double curvature_metric(double k, double scale) {
  return scale > 0 ? 50.0 * std::clamp(k / scale, -1.0, 1.0) : 0.0;
}

}  // namespace salient::properties
