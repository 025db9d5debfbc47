// Closest points on a mesh: exact point–triangle distance in double precision, found through
// an Embree BVH (rtcPointQuery). The same Embree scene also answers rays for render.h.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include <embree3/rtcore.h>

#include "metrics/surface_sampling.h"
#include "metrics/vec3.h"
#include "salient/mesh.h"
#include "salient/status.h"

namespace salient::metrics {

/// The closest point of triangle (a, b, c) to p, as barycentric weights of a, b, c, and its
/// squared distance. Exact up to rounding; degenerate triangles (segments, points) included.
struct TrianglePoint {
  std::array<double, 3> weights;
  double distance2;
};
TrianglePoint closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// One Embree device; its error callback keeps the last message for Status.
class EmbreeDevice {
 public:
  static Expected<std::unique_ptr<EmbreeDevice>> create();
  ~EmbreeDevice();
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;

  RTCDevice get() const { return device_; }
  /// kOk, or the error Embree reported since the last call (and clears it).
  Status take_error(const std::string& during);

 private:
  EmbreeDevice() = default;
  static void on_error(void* self, RTCError code, const char* message);
  RTCDevice device_ = nullptr;
  std::string message_;
  RTCError code_ = RTC_ERROR_NONE;
};

struct ClosestPoint {
  double distance = 0;
  SurfacePoint where;  // on the mesh of the scene
};

/// An Embree scene of one mesh: its triangles, or, for a mesh without triangles, its vertices
/// (a user geometry of points). Embree works in float; the scene holds the mesh's coordinates
/// minus `origin`, while distances are computed from the mesh's own doubles.
class MeshScene {
 public:
  /// `coordinate_bound` is at least every |coordinate - origin| of this mesh and of any point
  /// that will be queried: it sizes the margin that makes culling in float conservative.
  static Expected<std::unique_ptr<MeshScene>> build(EmbreeDevice& device, const Mesh& mesh, const Vec3& origin,
                                                    double coordinate_bound);
  ~MeshScene();
  MeshScene(const MeshScene&) = delete;
  MeshScene& operator=(const MeshScene&) = delete;

  /// The closest point of the mesh to p (in the mesh's coordinates). Thread-safe. Ties between
  /// primitives go to the lower index, so the answer does not depend on traversal order.
  ClosestPoint closest(const Vec3& p) const;

  RTCScene scene() const { return scene_; }
  bool has_triangles() const { return !mesh_.triangles.empty(); }
  const Mesh& mesh() const { return mesh_; }
  const Vec3& origin() const { return origin_; }
  double margin() const { return margin_; }

 private:
  MeshScene(const Mesh& mesh, const Vec3& origin) : mesh_(mesh), origin_(origin) {}

  const Mesh& mesh_;
  Vec3 origin_;
  double margin_ = 0;  // added to the query radius (see distance.cpp)
  RTCScene scene_ = nullptr;
};

}  // namespace salient::metrics
