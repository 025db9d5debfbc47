#include "properties/color.h"

#include <algorithm>
#include <cmath>

namespace salient::properties {

namespace {

// The L*u*v* box that holds the sRGB gamut (u in [-83.08, 175.02], v in [-134.10, 107.40]),
// rounded out: the quantization grid of kLuv spans it.
constexpr double kLMax = 100, kUMin = -84, kUMax = 176, kVMin = -135, kVMax = 108;
using M3 = std::array<std::array<double, 3>, 3>;

/// Linear sRGB to XYZ (IEC 61966-2-1, D65), its exact inverse, and the white point's u'v'
/// derived from the same matrix, so that the two conversions invert each other.
struct Primaries {
  M3 to_xyz = {{{0.4124, 0.3576, 0.1805}, {0.2126, 0.7152, 0.0722}, {0.0193, 0.1192, 0.9505}}};
  M3 to_rgb{};
  double white_u = 0, white_v = 0;
  Primaries() {
    const M3& m = to_xyz;
    const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                       m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const int a = (j + 1) % 3, b = (j + 2) % 3, c = (i + 1) % 3, d = (i + 2) % 3;
        to_rgb[i][j] = (m[a][c] * m[b][d] - m[a][d] * m[b][c]) / det;
      }
    const double x = m[0][0] + m[0][1] + m[0][2], y = m[1][0] + m[1][1] + m[1][2], z = m[2][0] + m[2][1] + m[2][2];
    white_u = 4 * x / (x + 15 * y + 3 * z);
    white_v = 9 * y / (x + 15 * y + 3 * z);
  }
};
const Primaries& primaries() {
  static const Primaries p;
  return p;
}

double to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
double to_gamma(double c) { return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055; }

const char* const kNames[][4] = {{"red", "green", "blue", "alpha"},
                                 {"r", "g", "b", "a"},
                                 {"diffuse_red", "diffuse_green", "diffuse_blue", "diffuse_alpha"}};

int find(const Mesh& m, const std::vector<bool>& claimed, const char* name) {
  for (size_t i = 0; i < m.attributes.size(); ++i)
    if (!claimed[i] && m.attributes[i].name == name) return static_cast<int>(i);
  return -1;
}

/// A channel as a fraction in [0, 1]: integers over their type's maximum, floats clamped.
double unit(const VertexAttribute& a, size_t v) {
  const double x = a.values[v];
  return std::clamp(is_integer(a.type) ? x / type_max(a.type) : x, 0.0, 1.0);
}

uint32_t grid(double x, double lo, double hi, int bits) {
  const double cells = static_cast<double>((1u << bits) - 1);
  return static_cast<uint32_t>(std::lround(std::clamp((x - lo) / (hi - lo), 0.0, 1.0) * cells));
}
double ungrid(double q, double lo, double hi, int bits) {
  return lo + q / static_cast<double>((1u << bits) - 1) * (hi - lo);
}

/// Mean components to an sRGB triple in [0, 1].
std::array<double, 3> to_rgb(const PropertyDescriptor& d, const double* c) {
  if (d.color_space == ColorSpace::kRgb8) return {c[0] / 255.0, c[1] / 255.0, c[2] / 255.0};
  return luv_to_srgb({ungrid(c[0], 0, kLMax, d.bits[0]), ungrid(c[1], kUMin, kUMax, d.bits[1]),
                      ungrid(c[2], kVMin, kVMax, d.bits[2])});
}

}  // namespace

std::array<double, 3> srgb_to_luv(const std::array<double, 3>& rgb) {
  const Primaries& P = primaries();
  const double lin[3] = {to_linear(rgb[0]), to_linear(rgb[1]), to_linear(rgb[2])};
  double xyz[3];
  for (int i = 0; i < 3; ++i) xyz[i] = P.to_xyz[i][0] * lin[0] + P.to_xyz[i][1] * lin[1] + P.to_xyz[i][2] * lin[2];
  const double x = xyz[0], y = xyz[1], z = xyz[2];
  const double l = y > 216.0 / 24389.0 ? 116.0 * std::cbrt(y) - 16.0 : 24389.0 / 27.0 * y;
  const double den = x + 15 * y + 3 * z;
  if (den <= 0) return {0, 0, 0};
  return {l, 13 * l * (4 * x / den - P.white_u), 13 * l * (9 * y / den - P.white_v)};
}

std::array<double, 3> luv_to_srgb(const std::array<double, 3>& luv) {
  const double l = luv[0];
  if (l <= 0) return {0, 0, 0};
  const Primaries& P = primaries();
  const double up = luv[1] / (13 * l) + P.white_u, vp = luv[2] / (13 * l) + P.white_v;
  const double y = l > 8 ? std::pow((l + 16) / 116, 3) : l * 27.0 / 24389.0;
  if (vp <= 0) return {0, 0, 0};
  const double x = y * 9 * up / (4 * vp), z = y * (12 - 3 * up - 20 * vp) / (4 * vp);
  const double r = P.to_rgb[0][0] * x + P.to_rgb[0][1] * y + P.to_rgb[0][2] * z;
  const double g = P.to_rgb[1][0] * x + P.to_rgb[1][1] * y + P.to_rgb[1][2] * z;
  const double b = P.to_rgb[2][0] * x + P.to_rgb[2][1] * y + P.to_rgb[2][2] * z;
  return {std::clamp(to_gamma(std::max(r, 0.0)), 0.0, 1.0), std::clamp(to_gamma(std::max(g, 0.0)), 0.0, 1.0),
          std::clamp(to_gamma(std::max(b, 0.0)), 0.0, 1.0)};
}

Status ColorType::claim(const Mesh& mesh, const PropertyParams& params, std::vector<bool>& claimed,
                        std::vector<PropertyDescriptor>& out) {
  for (const auto& names : kNames) {
    const int r = find(mesh, claimed, names[0]), g = find(mesh, claimed, names[1]), b = find(mesh, claimed, names[2]);
    if (r < 0 || g < 0 || b < 0) continue;
    const int a = find(mesh, claimed, names[3]);
    PropertyDescriptor d;
    d.kind = PropertyKind::kColor;
    d.color_space = params.color;
    for (int i : {r, g, b, a}) {
      if (i < 0) continue;
      claimed[i] = true;
      d.sources.push_back({mesh.attributes[i].name, mesh.attributes[i].type});
    }
    if (params.color == ColorSpace::kRgb8) {
      d.bits = {8, 8, 8};
    } else {
      d.bits = {static_cast<uint8_t>(params.color_bits[0]), static_cast<uint8_t>(params.color_bits[1]),
                static_cast<uint8_t>(params.color_bits[2])};
    }
    if (a >= 0) d.bits.push_back(8);
    out.push_back(std::move(d));
  }
  return Status::ok();
}

void ColorType::quantize(const Mesh& mesh, const PropertyDescriptor& d, std::vector<uint32_t>& out) {
  const size_t n = mesh.vertex_count(), c = d.components();
  std::vector<const VertexAttribute*> src;
  for (const auto& s : d.sources) src.push_back(mesh.find_attribute(s.name));
  out.assign(n * c, 0);
  for (size_t v = 0; v < n; ++v) {
    const std::array<double, 3> rgb = {unit(*src[0], v), unit(*src[1], v), unit(*src[2], v)};
    uint32_t* q = &out[v * c];
    if (d.color_space == ColorSpace::kRgb8) {
      for (int k = 0; k < 3; ++k) q[k] = static_cast<uint32_t>(std::lround(rgb[k] * 255.0));
    } else {
      const auto luv = srgb_to_luv(rgb);
      q[0] = grid(luv[0], 0, kLMax, d.bits[0]);
      q[1] = grid(luv[1], kUMin, kUMax, d.bits[1]);
      q[2] = grid(luv[2], kVMin, kVMax, d.bits[2]);
    }
    if (c == 4) q[3] = static_cast<uint32_t>(std::lround(unit(*src[3], v) * 255.0));
  }
}

void ColorType::dequantize(const PropertyDescriptor& d, const std::vector<double>& means,
                           std::vector<VertexAttribute>& out) const {
  const size_t c = d.components(), n = means.size() / c;
  std::vector<VertexAttribute> attrs(d.sources.size());
  for (size_t k = 0; k < attrs.size(); ++k) {
    attrs[k].name = d.sources[k].name;
    attrs[k].type = d.sources[k].type;
    attrs[k].values.resize(n);
  }
  for (size_t v = 0; v < n; ++v) {
    const double* m = &means[v * c];
    std::array<double, 4> unit_value{};
    const auto rgb = to_rgb(d, m);
    for (int k = 0; k < 3; ++k) unit_value[k] = rgb[k];
    if (c == 4) unit_value[3] = m[3] / 255.0;
    for (size_t k = 0; k < attrs.size(); ++k) {
      const ScalarType t = attrs[k].type;
      attrs[k].values[v] = to_type(t, is_integer(t) ? unit_value[k] * type_max(t) : unit_value[k]);
    }
  }
  for (auto& a : attrs) out.push_back(std::move(a));
}

void ColorType::metric(const PropertyDescriptor& d, const double* mean, double* out) {
  // Euclidean distance in L*u*v* (paper §3.2, after Waschbüsch et al.).
  if (d.color_space == ColorSpace::kLuv) {
    out[0] = ungrid(mean[0], 0, kLMax, d.bits[0]);
    out[1] = ungrid(mean[1], kUMin, kUMax, d.bits[1]);
    out[2] = ungrid(mean[2], kVMin, kVMax, d.bits[2]);
    return;
  }
  const auto luv = srgb_to_luv(to_rgb(d, mean));
  for (int k = 0; k < 3; ++k) out[k] = luv[k];
}

}  // namespace salient::properties
