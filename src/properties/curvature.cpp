// Cohen-Steiner–Morvan curvature tensors over geodesic balls (paper §4.3: its reference [10] for
// the normal-cycle tensor, [1] for the geodesic neighbourhood).
//
// For a ball B around v, T(v) = 1/area(B) · Σ_{edges e} β(e) |e ∩ B| ê êᵀ. On a smooth surface the
// sum approximates the integral over B of κ_min e_max e_maxᵀ + κ_max e_min e_minᵀ: an edge bends
// the surface across itself, so the eigenvalues are the principal curvatures with their
// directions swapped. We only need the values, so the swap never has to be undone.
#include "properties/curvature.h"

#include "properties/curvature_surface.h"

#include <Eigen/Dense>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <utility>

namespace salient::properties {
namespace {

using Vec = Eigen::Vector3d;

Vec vec(const Position& p) { return {p[0], p[1], p[2]}; }

/// The radius when none is given: kCurvatureRadiusInEdges median edges, so that the ball holds
/// about two rings whatever the mesh's scale and resolution. The median rather than the mean: a
/// handful of long slivers must not make every ball huge. A half-integer multiple keeps the
/// rings of a regular mesh off the ball's boundary, where rounding would decide whether a whole
/// ring is in: on a geodesic sphere of 20k vertices the spread of K_max R is 26% at 1 edge, 4.7%
/// at 1.5, 11% at 2, 3.6% at 2.5, 6% at 3 and 2.3% at 5; 2.5 is the first good one, and the cost
/// grows with the square of the radius (about 22 vertices a ball at 2.5).
double default_radius(const CurvatureSurface& s) {
  std::vector<double> len;  // every edge twice: the same median
  len.reserve(s.adj.size());
  for (const CurvatureSurface::Neighbour& nb : s.adj)
    if (nb.length > 0) len.push_back(nb.length);
  if (len.empty()) return 0;
  auto mid = len.begin() + len.size() / 2;
  std::nth_element(len.begin(), mid, len.end());
  return kCurvatureRadiusInEdges * *mid;
}

/// Scratch reused by every ball: stamps instead of clearing, so a ball costs only what it touches.
class BallEstimator {
 public:
  BallEstimator(const CurvatureSurface& s, std::span<const Position> pos) : s_(s), pos_(pos) {
    mark_.assign(pos.size(), Mark{});
  }

  double k_max(uint32_t v, double radius) {
    const uint32_t stamp = v + 1;
    const double r = settle(v, radius, stamp);

    // Tensor: every edge with a corner in the ball, by the length of it inside. Along an edge
    // leaving the ball the geodesic distance grows as that of its inner corner plus the length
    // travelled, so r - d(u) of it is inside. Only the lower triangle is summed: the solver
    // reads no other.
    double xx = 0, yx = 0, zx = 0, yy = 0, zy = 0, zz = 0;
    for (uint32_t u : ball_)
      for (uint32_t a = s_.adj_offset[u]; a < s_.adj_offset[u + 1]; ++a) {
        const auto [w, e, edge_len] = s_.adj[a];
        const double bend = s_.edge_bend[e];
        if (bend == 0) continue;
        double len;
        if (mark_[w].inside == stamp) {
          if (w < u) continue;  // counted from w
          len = edge_len;
        } else {
          len = std::min(edge_len, r - mark_[u].dist);
        }
        const Position& p = pos_[u];
        const Position& q = pos_[w];
        const double dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2], c = bend * len;
        xx += c * dx * dx;
        yx += c * dy * dx;
        zx += c * dz * dx;
        yy += c * dy * dy;
        zy += c * dz * dy;
        zz += c * dz * dz;
      }

    // area(B) and the ball's normal, each face by the share of it inside, read off the same
    // clipped edges: a corner cut off at c leaves 1 - (1 - f_a)(1 - f_b) of the face, a lone
    // corner a inside keeps f_ab · f_ac.
    double area = 0;
    Vec normal = Vec::Zero();
    for (uint32_t u : ball_)
      for (uint32_t i = s_.vf_offset[u]; i < s_.vf_offset[u + 1]; ++i) {
        const uint32_t f = s_.vf[i];
        const Triangle& tri = s_.faces[f];
        int in = 0;
        uint32_t first_in = UINT32_MAX;
        for (uint32_t c : tri)
          if (mark_[c].inside == stamp) {
            ++in;
            first_in = std::min(first_in, c);
          }
        if (first_in != u) continue;  // counted from its lowest inner corner
        const Vec c = (vec(pos_[tri[1]]) - vec(pos_[tri[0]])).cross(vec(pos_[tri[2]]) - vec(pos_[tri[0]]));
        const double twice_area = c.norm();
        if (twice_area == 0) continue;
        double share = 1;
        if (in < 3) {
          int k = 0;  // the odd corner out: the outer one when two are in, the inner one otherwise
          while ((mark_[tri[k]].inside == stamp) != (in == 1)) ++k;
          const uint32_t odd = tri[k], p = tri[(k + 1) % 3], q = tri[(k + 2) % 3];
          const uint32_t inner_p = in == 1 ? odd : p, inner_q = in == 1 ? odd : q;
          const double fp = clipped_share(inner_p, in == 1 ? p : odd, r);
          const double fq = clipped_share(inner_q, in == 1 ? q : odd, r);
          share = in == 1 ? fp * fq : 1 - (1 - fp) * (1 - fq);
        }
        area += 0.5 * share * twice_area;
        normal += (0.5 * share) * c;  // area-weighted: c is twice the area times the unit normal
      }
    if (!(area > 0)) return 0;  // an isolated vertex, or faces without area only

    // The eigenvector along the ball's normal is the normal cycle's own direction (eigenvalue
    // near 0); the other two eigenvalues are the principal curvatures. Choosing it by the normal
    // rather than by the smallest |λ| matters on a cylinder, where a tangent eigenvalue is 0 too.
    Eigen::Matrix3d t;
    t << xx, 0, 0, yx, yy, 0, zx, zy, zz;
    solver_.computeDirect(t / area, Eigen::ComputeEigenvectors);
    const Vec& lambda = solver_.eigenvalues();
    int drop = 0;
    if (normal.squaredNorm() > 0) {
      double best = -1;
      for (int i = 0; i < 3; ++i)
        if (const double c = std::abs(solver_.eigenvectors().col(i).dot(normal)); c > best) {
          best = c;
          drop = i;
        }
    } else {
      for (int i = 1; i < 3; ++i)
        if (std::abs(lambda[i]) < std::abs(lambda[drop])) drop = i;
    }
    const double k1 = lambda[(drop + 1) % 3], k2 = lambda[(drop + 2) % 3];
    return std::abs(k1) >= std::abs(k2) ? k1 : k2;
  }

 private:
  /// Dijkstra from v over edge lengths, up to `radius` or kCurvatureMaxBallVertices vertices;
  /// fills ball_ and returns the radius reached (the distance of the last vertex, when capped).
  double settle(uint32_t v, double radius, uint32_t stamp) {
    ball_.clear();
    heap_.clear();
    mark_[v].dist = 0;
    mark_[v].seen = stamp;
    heap_.push_back({0.0, v});
    const auto later = std::greater<std::pair<double, uint32_t>>();
    while (!heap_.empty()) {
      std::pop_heap(heap_.begin(), heap_.end(), later);
      const auto [d, u] = heap_.back();
      heap_.pop_back();
      if (mark_[u].inside == stamp || d > mark_[u].dist) continue;  // settled, or a stale entry
      mark_[u].inside = stamp;
      ball_.push_back(u);
      if (ball_.size() == kCurvatureMaxBallVertices) return d;
      for (uint32_t a = s_.adj_offset[u]; a < s_.adj_offset[u + 1]; ++a) {
        const CurvatureSurface::Neighbour& nb = s_.adj[a];
        const double nd = d + nb.length;
        Mark& m = mark_[nb.vertex];
        if (nd > radius || m.inside == stamp || (m.seen == stamp && nd >= m.dist)) continue;
        m.dist = nd;
        m.seen = stamp;
        heap_.push_back({nd, nb.vertex});
        std::push_heap(heap_.begin(), heap_.end(), later);
      }
    }
    return radius;
  }

  /// The share of edge (inner, outer) inside a ball of radius r.
  double clipped_share(uint32_t inner, uint32_t outer, double r) const {
    const double len = (vec(pos_[outer]) - vec(pos_[inner])).norm();
    return len > 0 ? std::min(1.0, (r - mark_[inner].dist) / len) : 1.0;
  }

  struct Mark {
    double dist = 0;      // geodesic distance from the ball's centre, valid when seen
    uint32_t seen = 0;    // stamps: the ball's centre + 1 when valid for this ball
    uint32_t inside = 0;  // settled within the radius
  };

  const CurvatureSurface& s_;
  std::span<const Position> pos_;
  std::vector<Mark> mark_;  // together: one load brings all of a vertex's marks
  std::vector<uint32_t> ball_;
  std::vector<std::pair<double, uint32_t>> heap_;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver_;
};

}  // namespace

Expected<std::vector<double>> max_principal_curvature(std::span<const Position> positions,
                                                      std::span<const Triangle> triangles,
                                                      const CurvatureOptions& options) {
  if (positions.size() >= std::numeric_limits<uint32_t>::max())
    return Status(StatusCode::kLimitExceeded, "curvature: more than 2^32 - 1 vertices");
  Expected<CurvatureSurface> s = build_curvature_surface(positions, triangles);
  if (!s) return s.status();
  const double radius = options.radius > 0 ? options.radius : default_radius(*s);
  // Each vertex's value depends on the input alone, so the vertices are shared among threads
  // with an estimator (and its scratch) per thread, and the result is the same for any count.
  tbb::enumerable_thread_specific<BallEstimator> balls([&] { return BallEstimator(*s, positions); });
  std::vector<double> k(positions.size(), 0.0);
  tbb::parallel_for(tbb::blocked_range<uint32_t>(0, static_cast<uint32_t>(positions.size()), 1024),
                    [&](const tbb::blocked_range<uint32_t>& range) {
                      BallEstimator& ball = balls.local();
                      for (uint32_t v = range.begin(); v < range.end(); ++v)
                        if (s->vf_offset[v + 1] > s->vf_offset[v]) k[v] = ball.k_max(v, radius);
                    });
  return k;
}

// A high percentile rather than the largest |K|: creases, spikes and slivers give a few values
// many times the rest (on the shared meshes the maximum is 1.5 to 4 times the 95th percentile),
// which would squeeze every other difference below the saliency threshold. The few above it are
// clamped: they are all "very curved" alike. The floor, a radius of curvature a thousand times
// the mesh's size, keeps the rounding noise of a plane (|K| ~ 1e-16 / edge) from being scaled up
// into a drive.
double curvature_scale(std::span<const double> k, double size) {
  const double floor = size > 0 ? kFlatCurvature / size : 0;
  std::vector<double> a;
  a.reserve(k.size());
  for (double x : k) a.push_back(std::abs(x));
  if (a.empty()) return floor;
  auto at = a.begin() + static_cast<ptrdiff_t>(kCurvatureScalePercentile / 100 * static_cast<double>(a.size() - 1));
  std::nth_element(a.begin(), at, a.end());
  return std::max(*at, floor);
}

}  // namespace salient::properties
