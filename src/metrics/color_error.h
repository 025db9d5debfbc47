// Vertex colours of a mesh and the CIE76 colour difference in CIELAB.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "metrics/surface_sampling.h"
#include "salient/mesh.h"
#include "salient/status.h"

namespace salient::metrics {

using Rgb = std::array<double, 3>;  // non-linear sRGB, each channel in [0, 1]
struct Lab {
  double L, a, b;
};

/// The colours of attributes red, green and blue as sRGB in [0, 1]: uchar / 255, ushort / 65535,
/// float and double clamped to [0, 1]. nullopt when any of the three is missing; kInvalidArgument
/// for any other type.
Expected<std::optional<std::vector<Rgb>>> vertex_colors(const Mesh& mesh);

/// The colour at a place on a mesh: its corners' colours weighted barycentrically, in sRGB
/// (as a renderer interpolates vertex colours).
Rgb color_at(const Mesh& mesh, const std::vector<Rgb>& colors, const SurfacePoint& where, bool on_triangles);

/// sRGB (IEC 61966-2-1, D65) → CIE XYZ → CIELAB with the D65 white the sRGB matrix maps white to,
/// so that sRGB white is exactly L = 100, a = b = 0.
Lab srgb_to_lab(const Rgb& c);

/// CIE76: the Euclidean distance in CIELAB.
double delta_e76(const Lab& x, const Lab& y);

}  // namespace salient::metrics
