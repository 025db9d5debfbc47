// Procedural sample meshes. All deterministic (no clock, no random generator), O(n), and built
// with shared vertices so the closed ones are watertight by construction.
//
// The closed surfaces are geodesic spheres: each icosahedron face cut into f^2 triangles, giving
// 10 f^2 + 2 vertices for any f (a repeatedly halved icosahedron only offers powers of 4). Lattice
// points on the 30 edges and 12 corners are numbered once and looked up from every face that
// touches them, so there are no seam duplicates.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "salient/samples.h"

namespace salient {
namespace {

using Vec = std::array<double, 3>;

Vec add(const Vec& a, const Vec& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec sub(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec scale(const Vec& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec normalize(const Vec& a) { return scale(a, 1.0 / std::sqrt(dot(a, a))); }

// Unit geodesic sphere of frequency f >= 1, triangles counter-clockwise seen from outside.
Mesh geodesic_sphere(size_t f) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  const Vec corner[12] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                          {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::array<std::array<uint32_t, 3>, 20> face = {{{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                                   {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                                   {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                                   {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}}};
  // Orientation is derived, not trusted to the table: a face whose normal points inwards is flipped.
  for (auto& fc : face) {
    const Vec n = cross(sub(corner[fc[1]], corner[fc[0]]), sub(corner[fc[2]], corner[fc[0]]));
    if (dot(n, corner[fc[0]]) < 0) std::swap(fc[1], fc[2]);
  }
  // The 30 edges, each with its lower-numbered corner as the start of its lattice points.
  std::vector<std::array<uint32_t, 2>> edges;
  auto edge_id = [&](uint32_t a, uint32_t b) {
    const std::array<uint32_t, 2> key = {std::min(a, b), std::max(a, b)};
    for (size_t e = 0; e < edges.size(); ++e)
      if (edges[e] == key) return e;
    edges.push_back(key);
    return edges.size() - 1;
  };
  for (const auto& fc : face)
    for (int k = 0; k < 3; ++k) edge_id(fc[k], fc[(k + 1) % 3]);

  const size_t per_edge = f - 1;
  const size_t per_face = f >= 3 ? (f - 1) * (f - 2) / 2 : 0;
  const size_t edge_base = 12, face_base = 12 + 30 * per_edge;
  Mesh m;
  m.positions.resize(face_base + 20 * per_face);
  for (size_t c = 0; c < 12; ++c) m.positions[c] = normalize(corner[c]);
  for (size_t e = 0; e < 30; ++e)
    for (size_t k = 1; k < f; ++k) {
      const Vec& a = corner[edges[e][0]];
      const Vec& b = corner[edges[e][1]];
      m.positions[edge_base + e * per_edge + k - 1] = normalize(add(a, scale(sub(b, a), double(k) / f)));
    }
  // Point k of the edge from corner p to corner q (0 < k < f), whichever way the edge is stored.
  auto on_edge = [&](uint32_t p, uint32_t q, size_t k) {
    const size_t e = edge_id(p, q);
    const size_t along = edges[e][0] == p ? k : f - k;
    return static_cast<uint32_t>(edge_base + e * per_edge + along - 1);
  };
  m.triangles.reserve(20 * f * f);
  for (size_t fi = 0; fi < 20; ++fi) {
    const uint32_t A = face[fi][0], B = face[fi][1], C = face[fi][2];
    // Lattice point (i, j) = A + i (B - A)/f + j (C - A)/f, for i + j <= f.
    auto interior = [&](size_t i, size_t j) {  // rows j = 1..f-2, columns i = 1..f-1-j
      const size_t row_start = (j - 1) * (f - 1) - (j - 1) * j / 2;
      return face_base + fi * per_face + row_start + (i - 1);
    };
    auto index = [&](size_t i, size_t j) -> uint32_t {
      if (i == 0 && j == 0) return A;
      if (i == f) return B;
      if (j == f) return C;
      if (j == 0) return on_edge(A, B, i);
      if (i == 0) return on_edge(A, C, j);
      if (i + j == f) return on_edge(B, C, j);
      return static_cast<uint32_t>(interior(i, j));
    };
    for (size_t j = 1; j + 1 < f; ++j)
      for (size_t i = 1; i + j < f; ++i) {
        const Vec p = add(corner[A], add(scale(sub(corner[B], corner[A]), double(i) / f),
                                         scale(sub(corner[C], corner[A]), double(j) / f)));
        m.positions[interior(i, j)] = normalize(p);
      }
    for (size_t j = 0; j < f; ++j)
      for (size_t i = 0; i + j < f; ++i) {
        m.triangles.push_back({index(i, j), index(i + 1, j), index(i, j + 1)});  // "up" triangle
        if (i + j + 1 < f) m.triangles.push_back({index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)});
      }
  }
  return m;
}

size_t frequency_for(size_t target_vertices) {
  const double f = std::sqrt(std::max<double>(0.0, double(target_vertices) - 2.0) / 10.0);
  return std::max<size_t>(2, static_cast<size_t>(std::lround(f)));
}

// Painted: a lumpy, stretched sphere (a radial deformation keeps it embedded: r stays > 0.8)
// with six colour regions: four bands across a tilted axis and two caps. Borders fall between
// neighbouring vertices, so colour jumps are sharp, which is what the codec must preserve.
Mesh painted(size_t target) {
  Mesh m = geodesic_sphere(frequency_for(target));
  static const uint8_t kPalette[6][3] = {{200, 40, 40},  {240, 200, 60},  {40, 110, 200},
                                         {60, 170, 80},  {245, 245, 245}, {30, 30, 30}};
  const Vec band_axis = normalize({0.3, 0.8, 0.5});
  const Vec cap1 = normalize({-0.6, 0.2, 0.77});
  const Vec cap2 = normalize({0.7, -0.65, 0.3});
  VertexAttribute rgb[3] = {{"red", ScalarType::kUInt8, {}},
                            {"green", ScalarType::kUInt8, {}},
                            {"blue", ScalarType::kUInt8, {}}};
  for (auto& a : rgb) a.values.resize(m.positions.size());
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const Vec d = m.positions[i];
    int region;
    if (dot(d, cap1) > 0.88) {
      region = 4;
    } else if (dot(d, cap2) > 0.9) {
      region = 5;
    } else {
      // A gentle wave in the band borders so they are not planar cuts either.
      const double s = dot(d, band_axis) + 0.08 * std::sin(4.0 * std::atan2(d[1], d[0]));
      region = std::clamp(static_cast<int>(std::floor((s + 1.0) * 2.0)), 0, 3);
    }
    for (int c = 0; c < 3; ++c) rgb[c].values[i] = kPalette[region][c];
    const double r = 1.0 + 0.12 * std::sin(3.0 * d[0] + 2.0 * d[1]) * std::cos(2.0 * d[2] - d[0]);
    m.positions[i] = {1.3 * r * d[0], r * d[1], 0.9 * r * d[2]};
  }
  for (auto& a : rgb) m.attributes.push_back(std::move(a));
  return m;
}

// Scalar: an open height-field sheet (so one sample has a boundary) carrying "temperature": a
// smooth field plus two sharp fronts, a hot region past a tilted line and a cold disc. Values are
// rounded to float because the attribute is declared kFloat32.
Mesh scalar_sheet(size_t target) {
  const size_t nx = std::max<size_t>(8, static_cast<size_t>(std::lround(std::sqrt(double(target) * 4.0 / 3.0))));
  const size_t ny = std::max<size_t>(6, static_cast<size_t>(std::lround(double(target) / double(nx))));
  Mesh m;
  m.positions.resize(nx * ny);
  VertexAttribute temp{"temperature", ScalarType::kFloat32, std::vector<double>(nx * ny)};
  for (size_t j = 0; j < ny; ++j)
    for (size_t i = 0; i < nx; ++i) {
      const double x = -1.0 + 2.0 * double(i) / double(nx - 1);
      const double y = -0.75 + 1.5 * double(j) / double(ny - 1);
      const double z = 0.15 * std::sin(2.5 * x) * std::cos(3.0 * y) + 0.04 * std::cos(7.0 * x + 5.0 * y);
      m.positions[j * nx + i] = {x, y, z};
      double t = 300.0 + 40.0 * std::sin(1.7 * x + 0.6) * std::cos(2.3 * y) + 25.0 * (x + y);
      if (0.8 * x - 0.6 * y > 0.1) t += 120.0;                                    // hot front
      if ((x + 0.4) * (x + 0.4) + (y - 0.3) * (y - 0.3) < 0.35 * 0.35) t -= 80.0;  // cold spot
      temp.values[j * nx + i] = static_cast<double>(static_cast<float>(t));
    }
  m.triangles.reserve(2 * (nx - 1) * (ny - 1));
  for (size_t j = 0; j + 1 < ny; ++j)
    for (size_t i = 0; i + 1 < nx; ++i) {
      const auto v00 = static_cast<uint32_t>(j * nx + i), v10 = v00 + 1;
      const auto v01 = static_cast<uint32_t>(v00 + nx), v11 = v01 + 1;
      m.triangles.push_back({v00, v10, v11});  // counter-clockwise seen from +z: normals up
      m.triangles.push_back({v00, v11, v01});
    }
  m.attributes.push_back(std::move(temp));
  return m;
}

}  // namespace

const std::vector<std::string>& sample_kind_names() {
  static const std::vector<std::string> kNames = {"painted", "scalar", "sphere"};
  return kNames;
}

Expected<SampleKind> parse_sample_kind(const std::string& name) {
  if (name == "painted") return SampleKind::kPainted;
  if (name == "scalar") return SampleKind::kScalar;
  if (name == "sphere") return SampleKind::kSphere;
  return Status(StatusCode::kInvalidArgument, "unknown sample '" + name + "' (expected painted, scalar or sphere)");
}

Mesh make_sample(SampleKind kind, size_t target_vertices) {
  switch (kind) {
    case SampleKind::kPainted: return painted(target_vertices);
    case SampleKind::kScalar: return scalar_sheet(target_vertices);
    case SampleKind::kSphere: return geodesic_sphere(frequency_for(target_vertices));
  }
  return geodesic_sphere(frequency_for(target_vertices));
}

}  // namespace salient
