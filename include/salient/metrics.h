// How far a level of detail is from its original: surface distance (METRO-style Hausdorff and
// RMS), colour error (CIE76 ΔE in CIELAB) and rendered-view similarity (PSNR, SSIM).
//
// References: P. Cignoni, C. Rocchini, R. Scopigno, "Metro: measuring error on simplified
// surfaces", Computer Graphics Forum 17(2), 1998 (sampling both surfaces, both directions);
// Z. Wang, A. C. Bovik, H. R. Sheikh, E. P. Simoncelli, "Image quality assessment: from error
// visibility to structural similarity", IEEE TIP 13(4), 2004 (SSIM, its constants and window).
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "salient/mesh.h"
#include "salient/status.h"

namespace salient {

struct EvalOptions {
  /// Points sampled uniformly by area on each surface (Monte Carlo, as METRO's default). Each
  /// surface is measured at these points and, for the maxima only, also at every vertex that a
  /// triangle uses. A mesh without triangles (a point cloud, or only zero-area triangles) is
  /// measured at its vertices instead.
  uint64_t samples = 100000;
  /// Seeds the sampling (std::mt19937_64, whose sequence the C++ standard fixes): equal seeds give
  /// equal results on every platform and with any number of threads.
  uint64_t seed = 1;
  /// Rendered views, the first `views` of: +x -x +y -y +z -z, then four diagonals (1,1,1),
  /// (-1,1,-1), (1,-1,-1), (-1,-1,1). 0 renders nothing (psnr and ssim are then NaN).
  int views = 10;
  int image_size = 256;  // width = height of every view, in pixels
  /// Render vertex colours; false renders both meshes grey, so the views compare shape only
  /// (for example against a decoded level of detail that carries no colours).
  bool render_colors = true;
  /// Keep the rendered images in EvalResult (views_a, views_b), for example to write them as PNG.
  bool keep_images = false;
  /// A scalar vertex attribute (e.g. "temperature") to compare: EvalResult::scalar_err. Empty:
  /// none.
  std::string scalar;

  /// kInvalidArgument unless samples is in 1..1e9, views in 0..10 and image_size in 16..4096.
  Status validate() const;
};

/// An 8-bit sRGB image, rows top to bottom, 3 bytes per pixel.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;
};

/// Distances are "relative" (divided by the length of the bounding-box diagonal of a, the
/// original) unless named *_abs. "Forward" measures a's samples against b's surface, "backward"
/// b's against a's; the symmetric values combine both sample sets.
struct EvalResult {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  double diagonal = 0;   // bounding-box diagonal of a, in a's units
  double hausdorff = 0;  // max(hausdorff_forward, hausdorff_backward)
  double rms = 0;        // sqrt of the mean squared distance over both sample sets
  double hausdorff_abs = 0;
  double rms_abs = 0;
  double hausdorff_forward = 0;
  double hausdorff_backward = 0;
  double rms_forward = 0;
  double rms_backward = 0;
  uint64_t samples_forward = 0;   // area samples (or vertices) of a that entered the RMS
  uint64_t samples_backward = 0;  // same for b

  /// Mean CIE76 ΔE (sRGB with D65 white → CIELAB) between the colour of each sample and the
  /// colour interpolated at its closest point on the other mesh, over both sample sets. NaN when
  /// either mesh has no red, green and blue attributes.
  double color_dE = kNaN;
  double color_dE_forward = kNaN;
  double color_dE_backward = kNaN;

  /// With EvalOptions::scalar: the mean |s_a − s_b| between the scalar at each area sample and
  /// at its closest point on the other mesh (interpolated barycentrically), over both sample
  /// sets, divided by the range (max − min) of a's values. NaN when either mesh lacks it.
  double scalar_err = kNaN;

  /// Over all views' 8-bit RGB values: 10 log10(255² / MSE) in dB; +infinity for identical
  /// images; NaN when nothing was rendered (views = 0, or a mesh without triangles).
  double psnr = kNaN;
  /// Mean over views of the mean SSIM of luminance (Gaussian 11×11 window, σ = 1.5, K1 = 0.01,
  /// K2 = 0.03, windows inside the image only); 1 for identical images; NaN as psnr.
  double ssim = kNaN;
  int views_rendered = 0;
  /// Of b's triangles, those whose normal points against the summed (area-weighted) normals of
  /// b's triangles at two or more of their corners, and their share of b's area: what a viewer
  /// that shades both sides with smooth normals draws dark, and one that culls back faces drops
  /// (a triangle wound against the surface around it; the views above render both sides alike).
  uint64_t dark_triangles = 0;
  double dark_area = 0;
  std::vector<RgbImage> views_a;  // with keep_images: a's views, in the order of EvalOptions::views
  std::vector<RgbImage> views_b;
};

/// Compares `a`, the original, with `b`, for example a decoded level of detail of it.
///
/// Distances: the exact distance from each sample to the closest point on the other mesh's
/// triangles (or, for a point cloud, its closest vertex). Colours: attributes red, green and
/// blue, uchar (0..255), ushort (0..65535) or float/double (0..1, clamped), interpolated
/// barycentrically in sRGB. Views: orthographic, framing the bounding sphere of a's bounding box
/// for both meshes, one ray per pixel centre; colour (or grey 0.7 for a mesh without colours)
/// times 0.15 + 0.85 |n·v|, Lambert lighting from the camera on both sides of each face, on a
/// black background.
///
/// Errors: kInvalidArgument for options out of range, a mesh failing validate(), a mesh without
/// vertices, an `a` whose bounding box has zero diagonal, or colour attributes of another type;
/// kLimitExceeded when Embree runs out of memory.
Expected<EvalResult> evaluate(const Mesh& a, const Mesh& b, const EvalOptions& options = {});

/// PNG bytes of an image (via stb_image_write).
Expected<std::vector<uint8_t>> encode_png(const RgbImage& image);

}  // namespace salient
