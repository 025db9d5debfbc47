// Headless, deterministic rendering of a mesh by ray casting with Embree, and the image
// comparisons PSNR and SSIM.
#pragma once

#include <optional>
#include <vector>

#include "metrics/color_error.h"
#include "metrics/distance.h"
#include "metrics/vec3.h"
#include "salient/metrics.h"

namespace salient::metrics {

constexpr int kMaxViews = 10;

/// Unit vector from the framed centre towards the camera of view k (0..9): +x -x +y -y +z -z,
/// then (1,1,1), (-1,1,-1), (1,-1,-1), (-1,-1,1) normalized.
Vec3 view_direction(int k);

/// Orthographic framing, in the scene's coordinates (mesh minus MeshScene::origin()).
struct Framing {
  Vec3 centre{0, 0, 0};
  double radius = 1;    // half the width of the image plane
  double distance = 2;  // of the image plane from centre, beyond everything rendered
};

constexpr double kGrey = 0.7;      // the colour of a mesh without colours
constexpr double kAmbient = 0.15;  // shade = kAmbient + (1 - kAmbient) |n·v|

/// One ray per pixel centre along -view_direction(k); `colors` may be null (grey). Rows run
/// top to bottom; "up" is +z, or +y for the views along ±z; background black.
RgbImage render_view(const MeshScene& scene, const std::vector<Rgb>* colors, const Framing& framing, int k, int size);

/// View k (0..9) of `mesh` at size × size pixels, exactly as evaluate(frame, mesh) renders its
/// second mesh (evaluate(mesh, mesh) its first): framed on the bounding sphere of `frame`'s
/// bounding box, so meshes rendered with the same `frame` share the viewpoint. Vertex colours
/// when `use_colors` and the mesh has them, else grey. Errors: kInvalidArgument for a mesh
/// failing validate(), an empty or flat `frame`, k or size out of range, or colour attributes of
/// another type; kLimitExceeded when Embree runs out of memory.
Expected<RgbImage> render_mesh_view(const Mesh& mesh, const Mesh& frame, int k, int size, bool use_colors);

/// 10 log10(255² / MSE) over every byte of every image pair; +inf when all are equal.
/// Images must pair up with equal sizes.
double images_psnr(const std::vector<RgbImage>& a, const std::vector<RgbImage>& b);

/// Mean SSIM of the luminance 0.299 R + 0.587 G + 0.114 B (ITU-R BT.601, as in Wang et al.'s
/// reference code), Gaussian 11×11 window with σ = 1.5, K1 = 0.01, K2 = 0.03, L = 255, over the
/// windows that lie inside the image. Both images of equal size, at least 11×11.
double image_ssim(const RgbImage& a, const RgbImage& b);

}  // namespace salient::metrics
