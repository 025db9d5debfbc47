#include "metrics/distance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include <fmt/format.h>

namespace salient::metrics {
namespace {

// Closest point of segment x–y to p, as the weight of y.
double segment_parameter(const Vec3& p, const Vec3& x, const Vec3& y) {
  const Vec3 xy = y - x;
  const double len2 = dot(xy, xy);
  if (!(len2 > 0)) return 0;
  return std::clamp(dot(p - x, xy) / len2, 0.0, 1.0);
}

double distance2(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, const std::array<double, 3>& w) {
  const Vec3 d = p - barycentric_point(a, b, c, w);
  return dot(d, d);
}

std::mutex error_mutex;  // Embree may report from its worker threads

}  // namespace

// Written by hand because Embree only traverses its BVH: the distance to a primitive is the
// caller's callback. The classification into the seven Voronoi regions of a triangle (three
// corners, three edges, the face) follows C. Ericson, "Real-Time Collision Detection" (2005),
// §5.1.5. We add a fallback to the three edges for (near-)degenerate triangles, where the face
// region's denominator |ab × ac|² vanishes.
TrianglePoint closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, bc = c - b;
  const Vec3 n = cross(ab, ac);
  const double longest2 = std::max({dot(ab, ab), dot(ac, ac), dot(bc, bc)});
  if (!(dot(n, n) > 1e-24 * longest2 * longest2)) {
    TrianglePoint best{{1, 0, 0}, distance2(p, a, b, c, {1, 0, 0})};
    const double tab = segment_parameter(p, a, b), tac = segment_parameter(p, a, c), tbc = segment_parameter(p, b, c);
    for (const std::array<double, 3>& w :
         {std::array<double, 3>{1 - tab, tab, 0}, std::array<double, 3>{1 - tac, 0, tac},
          std::array<double, 3>{0, 1 - tbc, tbc}}) {
      const double d2 = distance2(p, a, b, c, w);
      if (d2 < best.distance2) best = {w, d2};
    }
    return best;
  }

  auto result = [&](const std::array<double, 3>& w) { return TrianglePoint{w, distance2(p, a, b, c, w)}; };
  const Vec3 ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return result({1, 0, 0});
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return result({0, 1, 0});
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double t = d1 / (d1 - d3);
    return result({1 - t, t, 0});
  }
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return result({0, 0, 1});
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double t = d2 / (d2 - d6);
    return result({1 - t, 0, t});
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return result({0, 1 - t, t});
  }
  const double inv = 1.0 / (va + vb + vc);
  const double v = vb * inv, w = vc * inv;
  return result({1 - v - w, v, w});
}

// --- EmbreeDevice

void EmbreeDevice::on_error(void* self, RTCError code, const char* message) {
  auto* d = static_cast<EmbreeDevice*>(self);
  std::lock_guard<std::mutex> lock(error_mutex);
  if (d->code_ == RTC_ERROR_NONE) {
    d->code_ = code;
    d->message_ = message ? message : "unknown error";
  }
}

Expected<std::unique_ptr<EmbreeDevice>> EmbreeDevice::create() {
  std::unique_ptr<EmbreeDevice> d(new EmbreeDevice());
  d->device_ = rtcNewDevice(nullptr);
  if (!d->device_) {
    return Status(rtcGetDeviceError(nullptr) == RTC_ERROR_OUT_OF_MEMORY ? StatusCode::kLimitExceeded
                                                                        : StatusCode::kInvalidArgument,
                  "embree: cannot create a device (is the CPU supported?)");
  }
  rtcSetDeviceErrorFunction(d->device_, &EmbreeDevice::on_error, d.get());
  return d;
}

EmbreeDevice::~EmbreeDevice() {
  if (device_) rtcReleaseDevice(device_);
}

Status EmbreeDevice::take_error(const std::string& during) {
  std::lock_guard<std::mutex> lock(error_mutex);
  if (code_ == RTC_ERROR_NONE) return Status::ok();
  const StatusCode code = code_ == RTC_ERROR_OUT_OF_MEMORY ? StatusCode::kLimitExceeded : StatusCode::kInvalidArgument;
  Status s(code, fmt::format("embree: {} while {}", message_, during));
  code_ = RTC_ERROR_NONE;
  message_.clear();
  return s;
}

// --- MeshScene

namespace {

struct QueryState {
  const MeshScene* scene;
  Vec3 p;
  double best_d2;
  SurfacePoint best;
};

// The query radius after finding a primitive at distance sqrt(d2), rounded up to float.
float radius_for(double d2, double margin) {
  const double r = std::sqrt(d2) + margin;
  float f = static_cast<float>(r);
  if (static_cast<double>(f) < r) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

bool improve(RTCPointQueryFunctionArguments* args, QueryState* s, double d2, const SurfacePoint& where) {
  if (d2 < s->best_d2 || (d2 == s->best_d2 && where.primitive < s->best.primitive)) {
    s->best_d2 = d2;
    s->best = where;
    const float r = radius_for(d2, s->scene->margin());
    if (r < args->query->radius) {
      args->query->radius = r;
      return true;
    }
  }
  return false;
}

bool triangle_query(RTCPointQueryFunctionArguments* args) {
  auto* s = static_cast<QueryState*>(args->userPtr);
  const Mesh& m = s->scene->mesh();
  const Triangle& t = m.triangles[args->primID];
  const TrianglePoint tp = closest_on_triangle(s->p, m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]);
  return improve(args, s, tp.distance2, {args->primID, tp.weights});
}

bool vertex_query(RTCPointQueryFunctionArguments* args) {
  auto* s = static_cast<QueryState*>(args->userPtr);
  const Vec3 d = s->p - s->scene->mesh().positions[args->primID];
  return improve(args, s, dot(d, d), {args->primID, {1, 0, 0}});
}

std::array<float, 3> to_float(const Vec3& p, const Vec3& origin) {
  return {static_cast<float>(p[0] - origin[0]), static_cast<float>(p[1] - origin[1]),
          static_cast<float>(p[2] - origin[2])};
}

void vertex_bounds(const RTCBoundsFunctionArguments* args) {
  const auto* scene = static_cast<const MeshScene*>(args->geometryUserPtr);
  const std::array<float, 3> f = to_float(scene->mesh().positions[args->primID], scene->origin());
  RTCBounds* b = args->bounds_o;
  b->lower_x = b->upper_x = f[0];
  b->lower_y = b->upper_y = f[1];
  b->lower_z = b->upper_z = f[2];
}

}  // namespace

Expected<std::unique_ptr<MeshScene>> MeshScene::build(EmbreeDevice& device, const Mesh& mesh, const Vec3& origin,
                                                      double coordinate_bound) {
  std::unique_ptr<MeshScene> s(new MeshScene(mesh, origin));
  // Embree's BVH and query point are floats: each coordinate is off by at most half an ulp,
  // 2^-24 × coordinate_bound, so the float distance from query to triangle exceeds the exact
  // one by less than 2 √3 2^-24 coordinate_bound. Growing the radius by twice that keeps every
  // primitive that could be closest in the search; distances themselves are computed in double.
  s->margin_ = 8.0 * 0x1.0p-24 * coordinate_bound;
  RTCDevice dev = device.get();
  s->scene_ = rtcNewScene(dev);
  if (!s->scene_) return device.take_error("creating a scene");
  rtcSetSceneBuildQuality(s->scene_, RTC_BUILD_QUALITY_HIGH);

  RTCGeometry geom = nullptr;
  if (!mesh.triangles.empty()) {
    geom = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), mesh.vertex_count()));
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), mesh.triangles.size()));
    if (!v || !idx) {
      rtcReleaseGeometry(geom);
      return device.take_error("allocating geometry buffers");
    }
    for (size_t i = 0; i < mesh.vertex_count(); ++i) {
      const std::array<float, 3> f = to_float(mesh.positions[i], origin);
      std::copy(f.begin(), f.end(), v + 3 * i);
    }
    for (size_t t = 0; t < mesh.triangles.size(); ++t)
      std::copy(mesh.triangles[t].begin(), mesh.triangles[t].end(), idx + 3 * t);
    rtcSetGeometryPointQueryFunction(geom, &triangle_query);
  } else {
    geom = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(geom, static_cast<unsigned>(mesh.vertex_count()));
    rtcSetGeometryUserData(geom, s.get());
    rtcSetGeometryBoundsFunction(geom, &vertex_bounds, s.get());
    rtcSetGeometryPointQueryFunction(geom, &vertex_query);
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(s->scene_, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(s->scene_);
  SALIENT_RETURN_IF_ERROR(device.take_error("building the scene"));
  return s;
}

MeshScene::~MeshScene() {
  if (scene_) rtcReleaseScene(scene_);
}

ClosestPoint MeshScene::closest(const Vec3& p) const {
  QueryState state{this, p, std::numeric_limits<double>::infinity(), {}};
  const std::array<float, 3> f = to_float(p, origin_);
  RTCPointQuery query;
  query.x = f[0];
  query.y = f[1];
  query.z = f[2];
  query.time = 0;
  query.radius = std::numeric_limits<float>::infinity();
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(scene_, &query, &context, nullptr, &state);
  return {std::sqrt(state.best_d2), state.best};
}

}  // namespace salient::metrics
