#include "metrics/render.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace salient::metrics {

Vec3 view_direction(int k) {
  static const Vec3 dirs[kMaxViews] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},   {0, -1, 0},  {0, 0, 1},
                                       {0, 0, -1}, {1, 1, 1},  {-1, 1, -1}, {1, -1, -1}, {-1, -1, 1}};
  return normalized(dirs[k]);
}

RgbImage render_view(const MeshScene& scene, const std::vector<Rgb>* colors, const Framing& framing, int k, int size) {
  const Vec3 towards_camera = view_direction(k);
  const Vec3 up_hint = std::abs(towards_camera[2]) > 0.9 ? Vec3{0, 1, 0} : Vec3{0, 0, 1};
  const Vec3 forward = towards_camera * -1.0;
  const Vec3 right = normalized(cross(forward, up_hint));
  const Vec3 up = cross(right, forward);
  const Vec3 eye = framing.centre + towards_camera * framing.distance;
  const Mesh& mesh = scene.mesh();

  RgbImage img;
  img.width = img.height = size;
  img.rgb.assign(static_cast<size_t>(size) * size * 3, 0);
  // Rows are independent and each pixel is written once, so the image does not depend on how
  // the rows are split among threads.
  tbb::parallel_for(tbb::blocked_range<int>(0, size, 8), [&](const tbb::blocked_range<int>& rows) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    for (int j = rows.begin(); j < rows.end(); ++j) {
      const double y = 1.0 - (j + 0.5) * 2.0 / size;
      for (int i = 0; i < size; ++i) {
        const double x = (i + 0.5) * 2.0 / size - 1.0;
        const Vec3 o = eye + right * (x * framing.radius) + up * (y * framing.radius);
        RTCRayHit rh;
        rh.ray.org_x = static_cast<float>(o[0]);
        rh.ray.org_y = static_cast<float>(o[1]);
        rh.ray.org_z = static_cast<float>(o[2]);
        rh.ray.dir_x = static_cast<float>(forward[0]);
        rh.ray.dir_y = static_cast<float>(forward[1]);
        rh.ray.dir_z = static_cast<float>(forward[2]);
        rh.ray.tnear = 0;
        rh.ray.tfar = std::numeric_limits<float>::infinity();
        rh.ray.time = 0;
        rh.ray.mask = 0xFFFFFFFFu;
        rh.ray.id = 0;
        rh.ray.flags = 0;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene.scene(), &context, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;

        const Vec3 ng{rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z};
        const double len = norm(ng);
        const double cosine = len > 0 ? std::abs(dot(ng, towards_camera)) / len : 0.0;
        const double shade = kAmbient + (1.0 - kAmbient) * cosine;
        Rgb c{kGrey, kGrey, kGrey};
        if (colors) {
          const double u = rh.hit.u, v = rh.hit.v;
          c = color_at(mesh, *colors, {rh.hit.primID, {1.0 - u - v, u, v}}, true);
        }
        uint8_t* px = &img.rgb[(static_cast<size_t>(j) * size + i) * 3];
        for (int ch = 0; ch < 3; ++ch)
          px[ch] = static_cast<uint8_t>(std::lround(std::clamp(c[ch] * shade, 0.0, 1.0) * 255.0));
      }
    }
  });
  return img;
}

Expected<RgbImage> render_mesh_view(const Mesh& mesh, const Mesh& frame, int k, int size, bool use_colors) {
  if (k < 0 || k >= kMaxViews) return Status(StatusCode::kInvalidArgument, "render_mesh_view: view out of range");
  if (size < 16 || size > 4096) return Status(StatusCode::kInvalidArgument, "render_mesh_view: size out of range");
  SALIENT_RETURN_IF_ERROR(validate(mesh));
  SALIENT_RETURN_IF_ERROR(validate(frame));
  // The same framing as evaluate(): centred on frame's box, radius half its diagonal, the
  // image plane beyond both meshes.
  Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  Vec3 hi = lo * -1.0;
  for (const Position& p : frame.positions)
    for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], p[c]), hi[c] = std::max(hi[c], p[c]);
  const double diagonal = norm(hi - lo);
  if (!(diagonal > 0) || !std::isfinite(diagonal))
    return Status(StatusCode::kInvalidArgument, "render_mesh_view: the framing mesh has no extent");
  const Vec3 centre = (lo + hi) * 0.5;
  double bound = 0;
  for (const Mesh* m : {&frame, &mesh})
    for (const Position& p : m->positions)
      for (int c = 0; c < 3; ++c) bound = std::max(bound, std::abs(p[c] - centre[c]));

  Expected<std::optional<std::vector<Rgb>>> colors = vertex_colors(mesh);
  if (!colors) return colors.status();
  if (mesh.triangles.empty()) {  // nothing a ray can hit (evaluate() renders no views then)
    RgbImage black;
    black.width = black.height = size;
    black.rgb.assign(static_cast<size_t>(size) * size * 3, 0);
    return black;
  }
  Expected<std::unique_ptr<EmbreeDevice>> device = EmbreeDevice::create();
  if (!device) return device.status();
  Expected<std::unique_ptr<MeshScene>> scene = MeshScene::build(**device, mesh, centre, bound);
  if (!scene) return scene.status();
  Framing framing;
  framing.radius = 0.5 * diagonal;
  framing.distance = 2.0 * bound * std::sqrt(3.0) + framing.radius;
  RgbImage img = render_view(**scene, use_colors && colors->has_value() ? &**colors : nullptr, framing, k, size);
  SALIENT_RETURN_IF_ERROR((*device)->take_error("rendering"));
  return img;
}

double images_psnr(const std::vector<RgbImage>& a, const std::vector<RgbImage>& b) {
  double sum = 0;
  double count = 0;
  for (size_t v = 0; v < a.size() && v < b.size(); ++v) {
    const std::vector<uint8_t>& x = a[v].rgb;
    const std::vector<uint8_t>& y = b[v].rgb;
    for (size_t i = 0; i < x.size() && i < y.size(); ++i) {
      const double d = static_cast<double>(x[i]) - static_cast<double>(y[i]);
      sum += d * d;
    }
    count += static_cast<double>(std::min(x.size(), y.size()));
  }
  if (count == 0) return std::numeric_limits<double>::quiet_NaN();
  if (sum == 0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(255.0 * 255.0 / (sum / count));
}

namespace {

std::vector<double> luminance(const RgbImage& img) {
  std::vector<double> y(static_cast<size_t>(img.width) * img.height);
  for (size_t i = 0; i < y.size(); ++i)
    y[i] = 0.299 * img.rgb[3 * i] + 0.587 * img.rgb[3 * i + 1] + 0.114 * img.rgb[3 * i + 2];
  return y;
}

// Gaussian-weighted means over every 11×11 window inside a w×h image, as a separable filter:
// rows first, then columns. Output (w - 10) × (h - 10).
std::vector<double> window_means(const std::vector<double>& img, int w, int h, const double (&g)[11]) {
  const int ow = w - 10, oh = h - 10;
  std::vector<double> rows(static_cast<size_t>(ow) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < ow; ++x) {
      double s = 0;
      for (int k = 0; k < 11; ++k) s += g[k] * img[static_cast<size_t>(y) * w + x + k];
      rows[static_cast<size_t>(y) * ow + x] = s;
    }
  std::vector<double> out(static_cast<size_t>(ow) * oh);
  for (int y = 0; y < oh; ++y)
    for (int x = 0; x < ow; ++x) {
      double s = 0;
      for (int k = 0; k < 11; ++k) s += g[k] * rows[static_cast<size_t>(y + k) * ow + x];
      out[static_cast<size_t>(y) * ow + x] = s;
    }
  return out;
}

}  // namespace

double image_ssim(const RgbImage& a, const RgbImage& b) {
  const int w = a.width, h = a.height;
  if (w != b.width || h != b.height || w < 11 || h < 11) return std::numeric_limits<double>::quiet_NaN();
  double g[11];
  double gsum = 0;
  for (int k = 0; k < 11; ++k) {
    const double t = k - 5;
    g[k] = std::exp(-t * t / (2 * 1.5 * 1.5));
    gsum += g[k];
  }
  for (double& v : g) v /= gsum;

  const std::vector<double> x = luminance(a), y = luminance(b);
  std::vector<double> xx(x.size()), yy(x.size()), xy(x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    xx[i] = x[i] * x[i];
    yy[i] = y[i] * y[i];
    xy[i] = x[i] * y[i];
  }
  const std::vector<double> mx = window_means(x, w, h, g), my = window_means(y, w, h, g);
  const std::vector<double> mxx = window_means(xx, w, h, g), myy = window_means(yy, w, h, g);
  const std::vector<double> mxy = window_means(xy, w, h, g);
  const double c1 = (0.01 * 255) * (0.01 * 255), c2 = (0.03 * 255) * (0.03 * 255);
  double sum = 0;
  for (size_t i = 0; i < mx.size(); ++i) {
    const double vx = mxx[i] - mx[i] * mx[i], vy = myy[i] - my[i] * my[i], cxy = mxy[i] - mx[i] * my[i];
    sum += ((2 * mx[i] * my[i] + c1) * (2 * cxy + c2)) / ((mx[i] * mx[i] + my[i] * my[i] + c1) * (vx + vy + c2));
  }
  return sum / static_cast<double>(mx.size());
}

}  // namespace salient::metrics
