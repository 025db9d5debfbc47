#include "properties/normal.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace salient::properties {

namespace {

using V3 = std::array<double, 3>;

const char* const kNames[][3] = {{"nx", "ny", "nz"}, {"normal_x", "normal_y", "normal_z"}};

int find(const Mesh& m, const std::vector<bool>& claimed, const char* name) {
  for (size_t i = 0; i < m.attributes.size(); ++i)
    if (!claimed[i] && m.attributes[i].name == name) return static_cast<int>(i);
  return -1;
}

double sign(double x) { return x < 0 ? -1.0 : 1.0; }

/// Unit vector to the octahedron's square [-1, 1]^2 (lower hemisphere folded over the diagonals).
std::array<double, 2> to_octahedron(V3 n) {
  const double s = std::fabs(n[0]) + std::fabs(n[1]) + std::fabs(n[2]);
  if (!(s > 0)) return {0, 0};  // a zero normal maps to +z
  double x = n[0] / s, y = n[1] / s;
  if (n[2] < 0) {
    const double fx = (1 - std::fabs(y)) * sign(x), fy = (1 - std::fabs(x)) * sign(y);
    x = fx;
    y = fy;
  }
  return {x, y};
}

V3 from_octahedron(double x, double y) {
  V3 n{x, y, 1 - std::fabs(x) - std::fabs(y)};
  if (n[2] < 0) {
    const double fx = (1 - std::fabs(y)) * sign(x), fy = (1 - std::fabs(x)) * sign(y);
    n[0] = fx;
    n[1] = fy;
  }
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  return {n[0] / len, n[1] / len, n[2] / len};
}

double cells(int bits) { return static_cast<double>((1u << bits) - 1); }

V3 decode(const PropertyDescriptor& d, const double* m) {
  return from_octahedron(m[0] / cells(d.bits[0]) * 2 - 1, m[1] / cells(d.bits[1]) * 2 - 1);
}

}  // namespace

Status NormalType::claim(const Mesh& mesh, const PropertyParams& params, std::vector<bool>& claimed,
                         std::vector<PropertyDescriptor>& out) {
  for (const auto& names : kNames) {
    const int x = find(mesh, claimed, names[0]), y = find(mesh, claimed, names[1]), z = find(mesh, claimed, names[2]);
    if (x < 0 || y < 0 || z < 0) continue;
    // Octahedral coding keeps directions only: vectors that are not unit length (some files
    // store unnormalised or scaled normals) are left to the scalar type, which keeps them.
    const auto &ax = mesh.attributes[x].values, &ay = mesh.attributes[y].values, &az = mesh.attributes[z].values;
    bool unit = true;  // or the caller accepts losing the lengths
    for (size_t v = 0; v < ax.size() && unit && !params.normals_as_directions; ++v) {
      const double len2 = ax[v] * ax[v] + ay[v] * ay[v] + az[v] * az[v];
      unit = len2 == 0 || std::fabs(len2 - 1) < 2e-3;
    }
    if (!unit) continue;
    PropertyDescriptor d;
    d.kind = PropertyKind::kNormal;
    for (int i : {x, y, z}) {
      claimed[i] = true;
      d.sources.push_back({mesh.attributes[i].name, mesh.attributes[i].type});
    }
    d.bits = {static_cast<uint8_t>(params.normal_bits), static_cast<uint8_t>(params.normal_bits)};
    out.push_back(std::move(d));
  }
  return Status::ok();
}

void NormalType::quantize(const Mesh& mesh, const PropertyDescriptor& d, std::vector<uint32_t>& out) {
  const size_t n = mesh.vertex_count();
  const VertexAttribute* a[3] = {mesh.find_attribute(d.sources[0].name), mesh.find_attribute(d.sources[1].name),
                                 mesh.find_attribute(d.sources[2].name)};
  out.assign(n * 2, 0);
  for (size_t v = 0; v < n; ++v) {
    const auto o = to_octahedron({a[0]->values[v], a[1]->values[v], a[2]->values[v]});
    for (int k = 0; k < 2; ++k)
      out[v * 2 + k] = static_cast<uint32_t>(std::lround(std::clamp((o[k] + 1) / 2, 0.0, 1.0) * cells(d.bits[k])));
  }
}

void NormalType::dequantize(const PropertyDescriptor& d, const std::vector<double>& means,
                            std::vector<VertexAttribute>& out) const {
  // A cell's normal is the one of its mean octahedral point, renormalised.
  const size_t n = means.size() / 2;
  std::vector<VertexAttribute> attrs(3);
  for (size_t k = 0; k < 3; ++k) {
    attrs[k].name = d.sources[k].name;
    attrs[k].type = d.sources[k].type;
    attrs[k].values.resize(n);
  }
  for (size_t v = 0; v < n; ++v) {
    const V3 nv = decode(d, &means[v * 2]);
    for (size_t k = 0; k < 3; ++k) attrs[k].values[v] = to_type(attrs[k].type, nv[k]);
  }
  for (auto& a : attrs) out.push_back(std::move(a));
}

void NormalType::metric(const PropertyDescriptor& d, const double* mean, double* out) {
  // The unit vector scaled to degrees: the chord between two such points is the angle in
  // degrees to within 1% up to 25 degrees.
  const V3 n = decode(d, mean);
  for (int k = 0; k < 3; ++k) out[k] = n[k] * (180.0 / M_PI);
}

}  // namespace salient::properties
