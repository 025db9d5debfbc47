#include "metrics/color_error.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace salient::metrics {
namespace {

// Linear sRGB → XYZ for the sRGB primaries and D65 white (IEC 61966-2-1's chromaticities,
// the matrix to seven decimals). Its row sums are the white point, 0.95047, 1.0, 1.08883.
constexpr double kM[3][3] = {
    {0.4124564, 0.3575761, 0.1804375}, {0.2126729, 0.7151522, 0.0721750}, {0.0193339, 0.1191920, 0.9503041}};

double linearize(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

// CIELAB's f(t): a cube root, with the linear segment below (6/29)^3.
double lab_f(double t) {
  constexpr double d = 6.0 / 29.0;
  return t > d * d * d ? std::cbrt(t) : t / (3 * d * d) + 4.0 / 29.0;
}

double channel_value(const VertexAttribute& a, size_t v) {
  const double x = a.values[v];
  switch (a.type) {
    case ScalarType::kUInt8:
      return std::clamp(x / 255.0, 0.0, 1.0);
    case ScalarType::kUInt16:
      return std::clamp(x / 65535.0, 0.0, 1.0);
    default:
      return std::isnan(x) ? 0.0 : std::clamp(x, 0.0, 1.0);  // kFloat32, kFloat64
  }
}

}  // namespace

Expected<std::optional<std::vector<Rgb>>> vertex_colors(const Mesh& mesh) {
  const VertexAttribute* ch[3] = {mesh.find_attribute("red"), mesh.find_attribute("green"),
                                  mesh.find_attribute("blue")};
  if (!ch[0] || !ch[1] || !ch[2]) return std::optional<std::vector<Rgb>>();
  for (const VertexAttribute* a : ch) {
    if (a->type != ScalarType::kUInt8 && a->type != ScalarType::kUInt16 && a->type != ScalarType::kFloat32 &&
        a->type != ScalarType::kFloat64) {
      return Status(StatusCode::kInvalidArgument,
                    fmt::format("colour attribute {} has type {}; expected uchar, ushort, float or double", a->name,
                                ply_type_name(a->type)));
    }
  }
  std::vector<Rgb> colors(mesh.vertex_count());
  for (size_t v = 0; v < colors.size(); ++v)
    for (int k = 0; k < 3; ++k) colors[v][k] = channel_value(*ch[k], v);
  return std::optional<std::vector<Rgb>>(std::move(colors));
}

Rgb color_at(const Mesh& mesh, const std::vector<Rgb>& colors, const SurfacePoint& where, bool on_triangles) {
  if (!on_triangles) return colors[where.primitive];
  const Triangle& t = mesh.triangles[where.primitive];
  Rgb c{0, 0, 0};
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 3; ++i) c[i] += where.weights[k] * colors[t[k]][i];
  return c;
}

Lab srgb_to_lab(const Rgb& c) {
  const double lin[3] = {linearize(c[0]), linearize(c[1]), linearize(c[2])};
  double xyz[3], white[3];
  for (int r = 0; r < 3; ++r) {
    xyz[r] = kM[r][0] * lin[0] + kM[r][1] * lin[1] + kM[r][2] * lin[2];
    white[r] = kM[r][0] + kM[r][1] + kM[r][2];
  }
  const double fx = lab_f(xyz[0] / white[0]), fy = lab_f(xyz[1] / white[1]), fz = lab_f(xyz[2] / white[2]);
  return {116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)};
}

double delta_e76(const Lab& x, const Lab& y) {
  const double dl = x.L - y.L, da = x.a - y.a, db = x.b - y.b;
  return std::sqrt(dl * dl + da * da + db * db);
}

}  // namespace salient::metrics
