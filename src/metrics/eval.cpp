// evaluate(): METRO-style two-sided sampling, colour error at the closest points, rendered views.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "metrics/color_error.h"
#include "metrics/distance.h"
#include "metrics/render.h"
#include "metrics/surface_sampling.h"
#include "salient/metrics.h"

namespace salient {

Status EvalOptions::validate() const {
  if (samples < 1 || samples > 1000000000) {
    return Status(StatusCode::kInvalidArgument, fmt::format("samples must be in 1..1000000000, not {}", samples));
  }
  if (views < 0 || views > metrics::kMaxViews) {
    return Status(StatusCode::kInvalidArgument,
                  fmt::format("views must be in 0..{}, not {}", metrics::kMaxViews, views));
  }
  if (image_size < 16 || image_size > 4096) {
    return Status(StatusCode::kInvalidArgument, fmt::format("image_size must be in 16..4096, not {}", image_size));
  }
  return Status::ok();
}

namespace metrics {
namespace {

struct Box {
  Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  Vec3 hi{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity()};
};

Box bounding_box(const Mesh& m) {
  Box b;
  for (const Position& p : m.positions)
    for (int k = 0; k < 3; ++k) {
      b.lo[k] = std::min(b.lo[k], p[k]);
      b.hi[k] = std::max(b.hi[k], p[k]);
    }
  return b;
}

// What one direction (samples of one mesh against the other's surface) adds up to.
struct Direction {
  double max_distance = 0;
  double sum_squares = 0;  // over the area samples
  uint64_t count = 0;      // area samples
  double mean_delta_e = EvalResult::kNaN;
  double mean_scalar_difference = EvalResult::kNaN;
};

// What is compared at a sample and its closest point besides the distance: colours and one
// scalar attribute, each null when a mesh lacks it.
struct Fields {
  const std::vector<Rgb>* colors = nullptr;
  const std::vector<double>* scalar = nullptr;
};

// A scalar at a place on a mesh, interpolated barycentrically as color_at() does colours.
double scalar_at(const Mesh& mesh, const std::vector<double>& values, const SurfacePoint& where, bool on_triangles) {
  if (!on_triangles) return values[where.primitive];
  const Triangle& t = mesh.triangles[where.primitive];
  return where.weights[0] * values[t[0]] + where.weights[1] * values[t[1]] + where.weights[2] * values[t[2]];
}

double mean(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

Direction measure(const SurfaceSamples& samples, const Mesh& from, const Fields& from_fields, const MeshScene& to,
                  const Fields& to_fields) {
  const size_t n = samples.points.size();
  std::vector<double> distance(n);
  const std::vector<Rgb>* from_colors = from_fields.colors;
  const std::vector<Rgb>* to_colors = to_fields.colors;
  std::vector<double> delta_e(from_colors && to_colors ? samples.area_count : 0);
  const bool colors = !delta_e.empty();
  std::vector<double> scalar_difference(from_fields.scalar && to_fields.scalar ? samples.area_count : 0);
  // Each sample's answer is written to its own slot and summed below in index order, so the
  // result does not depend on the number of threads.
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 512), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) {
      const ClosestPoint cp = to.closest(samples.points[i]);
      distance[i] = cp.distance;
      if (colors && i < samples.area_count) {
        const Lab x = srgb_to_lab(color_at(from, *from_colors, samples.where[i], samples.on_triangles));
        const Lab y = srgb_to_lab(color_at(to.mesh(), *to_colors, cp.where, to.has_triangles()));
        delta_e[i] = delta_e76(x, y);
      }
      if (!scalar_difference.empty() && i < samples.area_count) {
        scalar_difference[i] = std::abs(scalar_at(from, *from_fields.scalar, samples.where[i], samples.on_triangles) -
                                        scalar_at(to.mesh(), *to_fields.scalar, cp.where, to.has_triangles()));
      }
    }
  });
  Direction d;
  for (size_t i = 0; i < n; ++i) {
    d.max_distance = std::max(d.max_distance, distance[i]);
    if (i < samples.area_count) d.sum_squares += distance[i] * distance[i];
  }
  d.count = samples.area_count;
  if (colors) d.mean_delta_e = mean(delta_e);
  if (!scalar_difference.empty()) d.mean_scalar_difference = mean(scalar_difference);
  return d;
}

// EvalResult::dark_triangles and dark_area of `m`.
std::pair<uint64_t, double> wound_against_surface(const Mesh& m) {
  const auto normal = [&](const Triangle& t) {
    return cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]);
  };
  std::vector<Vec3> around(m.positions.size(), Vec3{0, 0, 0});
  for (const Triangle& t : m.triangles) {
    const Vec3 n = normal(t);
    for (uint32_t v : t) around[v] = around[v] + n;
  }
  uint64_t dark = 0;
  double dark_area = 0, area = 0;
  for (const Triangle& t : m.triangles) {
    const Vec3 n = normal(t);
    area += norm(n);
    int against = 0;
    for (uint32_t v : t) against += dot(n, around[v]) < 0;
    if (against >= 2) {
      ++dark;
      dark_area += norm(n);
    }
  }
  return {dark, area > 0 ? dark_area / area : 0.0};
}

Status check_mesh(const Mesh& m, const char* which) {
  Status s = validate(m);
  if (!s) return Status(s.code(), fmt::format("{}: {}", which, s.message()));
  if (m.positions.empty()) return Status(StatusCode::kInvalidArgument, fmt::format("{} has no vertices", which));
  return Status::ok();
}

}  // namespace
}  // namespace metrics

Expected<EvalResult> evaluate(const Mesh& a, const Mesh& b, const EvalOptions& options) {
  using namespace metrics;
  SALIENT_RETURN_IF_ERROR(options.validate());
  SALIENT_RETURN_IF_ERROR(check_mesh(a, "original"));
  SALIENT_RETURN_IF_ERROR(check_mesh(b, "compared mesh"));

  const Box box_a = bounding_box(a), box_b = bounding_box(b);
  EvalResult r;
  r.diagonal = norm(box_a.hi - box_a.lo);
  if (!(r.diagonal > 0) || !std::isfinite(r.diagonal)) {
    return Status(StatusCode::kInvalidArgument, "the original's bounding box has no extent: distances have no scale");
  }

  Expected<std::optional<std::vector<Rgb>>> colors_a = vertex_colors(a);
  if (!colors_a) return colors_a.status();
  Expected<std::optional<std::vector<Rgb>>> colors_b = vertex_colors(b);
  if (!colors_b) return colors_b.status();
  const std::vector<Rgb>* ca = colors_a->has_value() ? &**colors_a : nullptr;
  const std::vector<Rgb>* cb = colors_b->has_value() ? &**colors_b : nullptr;

  // Both scenes are centred on a's box, which keeps Embree's float coordinates small.
  const Vec3 centre = (box_a.lo + box_a.hi) * 0.5;
  double bound = 0;
  for (const Box* bx : {&box_a, &box_b})
    for (int k = 0; k < 3; ++k)
      bound = std::max({bound, std::abs(bx->lo[k] - centre[k]), std::abs(bx->hi[k] - centre[k])});

  Expected<std::unique_ptr<EmbreeDevice>> device = EmbreeDevice::create();
  if (!device) return device.status();
  Expected<std::unique_ptr<MeshScene>> scene_a = MeshScene::build(**device, a, centre, bound);
  if (!scene_a) return scene_a.status();
  Expected<std::unique_ptr<MeshScene>> scene_b = MeshScene::build(**device, b, centre, bound);
  if (!scene_b) return scene_b.status();

  // Different streams for the two meshes (the constant is 2^64 / golden ratio).
  const SurfaceSamples samples_a = sample_surface(a, options.samples, options.seed);
  const SurfaceSamples samples_b = sample_surface(b, options.samples, options.seed ^ 0x9E3779B97F4A7C15ull);
  const VertexAttribute* scalar_a = options.scalar.empty() ? nullptr : a.find_attribute(options.scalar);
  const VertexAttribute* scalar_b = options.scalar.empty() ? nullptr : b.find_attribute(options.scalar);
  const Direction fwd = measure(samples_a, a, {ca, scalar_a ? &scalar_a->values : nullptr}, **scene_b,
                                {cb, scalar_b ? &scalar_b->values : nullptr});
  const Direction bwd = measure(samples_b, b, {cb, scalar_b ? &scalar_b->values : nullptr}, **scene_a,
                                {ca, scalar_a ? &scalar_a->values : nullptr});
  SALIENT_RETURN_IF_ERROR((*device)->take_error("measuring distances"));

  const double inv = 1.0 / r.diagonal;
  r.hausdorff_abs = std::max(fwd.max_distance, bwd.max_distance);
  r.rms_abs = std::sqrt((fwd.sum_squares + bwd.sum_squares) / static_cast<double>(fwd.count + bwd.count));
  r.hausdorff = r.hausdorff_abs * inv;
  r.rms = r.rms_abs * inv;
  r.hausdorff_forward = fwd.max_distance * inv;
  r.hausdorff_backward = bwd.max_distance * inv;
  r.rms_forward = std::sqrt(fwd.sum_squares / static_cast<double>(fwd.count)) * inv;
  r.rms_backward = std::sqrt(bwd.sum_squares / static_cast<double>(bwd.count)) * inv;
  r.samples_forward = fwd.count;
  r.samples_backward = bwd.count;
  if (ca && cb) {
    r.color_dE_forward = fwd.mean_delta_e;
    r.color_dE_backward = bwd.mean_delta_e;
    r.color_dE =
        (fwd.mean_delta_e * static_cast<double>(fwd.count) + bwd.mean_delta_e * static_cast<double>(bwd.count)) /
        static_cast<double>(fwd.count + bwd.count);
  }
  if (scalar_a && scalar_b) {
    // Relative to the original's range, so fields of any unit compare; 0 for a constant field
    // reproduced exactly, +inf for a constant one that was not.
    const auto [lo, hi] = std::minmax_element(scalar_a->values.begin(), scalar_a->values.end());
    const double mean_difference = (fwd.mean_scalar_difference * static_cast<double>(fwd.count) +
                                    bwd.mean_scalar_difference * static_cast<double>(bwd.count)) /
                                   static_cast<double>(fwd.count + bwd.count);
    const double range = *hi - *lo;
    r.scalar_err = range > 0 ? mean_difference / range
                   : mean_difference > 0 ? std::numeric_limits<double>::infinity() : 0.0;
  }

  std::tie(r.dark_triangles, r.dark_area) = wound_against_surface(b);
  if (options.views > 0 && (*scene_a)->has_triangles() && (*scene_b)->has_triangles()) {
    Framing framing;
    framing.radius = 0.5 * r.diagonal;                                 // the sphere around a's box
    framing.distance = 2.0 * bound * std::sqrt(3.0) + framing.radius;  // beyond both meshes
    std::vector<RgbImage> views_a, views_b;
    double ssim_sum = 0;
    for (int k = 0; k < options.views; ++k) {
      views_a.push_back(render_view(**scene_a, options.render_colors ? ca : nullptr, framing, k, options.image_size));
      views_b.push_back(render_view(**scene_b, options.render_colors ? cb : nullptr, framing, k, options.image_size));
      ssim_sum += image_ssim(views_a.back(), views_b.back());
    }
    SALIENT_RETURN_IF_ERROR((*device)->take_error("rendering"));
    r.psnr = images_psnr(views_a, views_b);
    r.ssim = ssim_sum / options.views;
    r.views_rendered = options.views;
    if (options.keep_images) {
      r.views_a = std::move(views_a);
      r.views_b = std::move(views_b);
    }
  }
  return r;
}

}  // namespace salient
