#include "metrics/surface_sampling.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "metrics/vec3.h"

namespace salient::metrics {
namespace {

double triangle_area(const Mesh& mesh, const Triangle& t) {
  const Vec3& a = mesh.positions[t[0]];
  return 0.5 * norm(cross(mesh.positions[t[1]] - a, mesh.positions[t[2]] - a));
}

// A double uniform in [0, 1) from the top 53 bits: std::uniform_real_distribution is not
// specified exactly by the standard, this is.
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

double surface_area(const Mesh& mesh) {
  double total = 0;
  for (const Triangle& t : mesh.triangles) total += triangle_area(mesh, t);
  return total;
}

SurfaceSamples sample_surface(const Mesh& mesh, uint64_t count, uint64_t seed) {
  SurfaceSamples s;
  // Prefix sums of the triangle areas; a triangle is drawn where a uniform value in [0, total)
  // falls. Zero-area triangles have an empty interval and are never drawn.
  std::vector<double> prefix(mesh.triangles.size());
  double total = 0;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    total += triangle_area(mesh, mesh.triangles[t]);
    prefix[t] = total;
  }

  if (!(total > 0)) {
    // No surface to sample: the vertices are the samples.
    s.on_triangles = !mesh.triangles.empty();
    std::vector<char> used(mesh.vertex_count(), mesh.triangles.empty() ? 1 : 0);
    std::vector<SurfacePoint> where(mesh.vertex_count());
    for (uint32_t v = 0; v < mesh.vertex_count(); ++v) where[v] = {v, {1, 0, 0}};
    for (size_t t = mesh.triangles.size(); t-- > 0;) {  // backwards: the first user wins
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = mesh.triangles[t][k];
        used[v] = 1;
        where[v] = {static_cast<uint32_t>(t), {k == 0 ? 1.0 : 0.0, k == 1 ? 1.0 : 0.0, k == 2 ? 1.0 : 0.0}};
      }
    }
    for (uint32_t v = 0; v < mesh.vertex_count(); ++v) {
      if (!used[v]) continue;
      s.points.push_back(mesh.positions[v]);
      s.where.push_back(where[v]);
    }
    s.area_count = s.points.size();
    return s;
  }

  s.on_triangles = true;
  std::mt19937_64 rng(seed);
  s.points.reserve(count + mesh.vertex_count());
  s.where.reserve(count + mesh.vertex_count());
  size_t last_positive = 0;
  for (size_t t = 0; t < prefix.size(); ++t)
    if (t == 0 ? prefix[0] > 0 : prefix[t] > prefix[t - 1]) last_positive = t;
  for (uint64_t i = 0; i < count; ++i) {
    const double x = unit(rng) * total;
    size_t t = static_cast<size_t>(std::upper_bound(prefix.begin(), prefix.end(), x) - prefix.begin());
    if (t >= prefix.size()) t = last_positive;  // x rounded up to total
    // Uniform in the triangle: with s = sqrt(r1), weights (1 - s, s (1 - r2), s r2).
    const double r1 = unit(rng), r2 = unit(rng);
    const double sq = std::sqrt(r1);
    const std::array<double, 3> w = {1.0 - sq, sq * (1.0 - r2), sq * r2};
    const Triangle& tri = mesh.triangles[t];
    s.points.push_back(barycentric_point(mesh.positions[tri[0]], mesh.positions[tri[1]], mesh.positions[tri[2]], w));
    s.where.push_back({static_cast<uint32_t>(t), w});
  }
  s.area_count = s.points.size();

  // Every used vertex once, for the maxima: with piecewise-linear surfaces the largest distance
  // is often at a vertex, which area sampling hits with probability zero.
  std::vector<char> seen(mesh.vertex_count(), 0);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = mesh.triangles[t][k];
      if (seen[v]) continue;
      seen[v] = 1;
      s.points.push_back(mesh.positions[v]);
      s.where.push_back({static_cast<uint32_t>(t), {k == 0 ? 1.0 : 0.0, k == 1 ? 1.0 : 0.0, k == 2 ? 1.0 : 0.0}});
    }
  }
  return s;
}

}  // namespace salient::metrics
