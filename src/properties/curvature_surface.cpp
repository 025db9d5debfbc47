// Edges, their dihedral angles and the adjacency the curvature balls walk (paper §4.3). Built
// with counting sorts, and every temporary released before the next is made: on a mesh of a
// million vertices the surface is the estimator's largest allocation.
#include "properties/curvature_surface.h"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>

namespace salient::properties {
namespace {

using Vec = Eigen::Vector3d;

Vec vec(const Position& p) { return {p[0], p[1], p[2]}; }

Vec unit_normal(std::span<const Position> pos, const Triangle& t) {
  const Vec c = (vec(pos[t[1]]) - vec(pos[t[0]])).cross(vec(pos[t[2]]) - vec(pos[t[0]]));
  const double len = c.norm();
  return len > 0 ? Vec(c / len) : Vec::Zero();
}

/// An edge with exactly two faces, and whether each runs it from its lower to its upper vertex.
struct EdgeFaces {
  uint32_t f1 = UINT32_MAX, f2 = UINT32_MAX;
  bool fwd1 = false, fwd2 = false;
  bool manifold() const { return f2 != UINT32_MAX; }
};

/// Orients every face like the first face of its component (breadth first across edges with two
/// faces), flipping faces in place; returns which were flipped. Faces that disagree with their
/// neighbours would otherwise bend their edges with arbitrary signs, which cancel in a ball.
std::vector<bool> orient(std::vector<Triangle>& faces, const std::vector<EdgeFaces>& edges,
                         const std::vector<uint32_t>& face_edges) {
  const size_t nf = faces.size();
  std::vector<int8_t> side(nf, 0);  // +1 kept, -1 flipped, 0 not reached yet
  std::vector<uint32_t> stack;
  for (uint32_t seed = 0; seed < nf; ++seed) {
    if (side[seed] != 0) continue;
    side[seed] = 1;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const uint32_t f = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const EdgeFaces& e = edges[face_edges[3 * f + k]];
        if (!e.manifold()) continue;
        const uint32_t g = e.f1 == f ? e.f2 : e.f1;
        if (side[g] != 0) continue;
        side[g] = static_cast<int8_t>(e.fwd1 != e.fwd2 ? side[f] : -side[f]);  // agreeing faces run it oppositely
        stack.push_back(g);
      }
    }
  }
  std::vector<bool> flipped(nf);
  for (size_t f = 0; f < nf; ++f)
    if (side[f] < 0) {
      flipped[f] = true;
      std::swap(faces[f][1], faces[f][2]);
    }
  return flipped;
}

/// β(e): the signed angle between the normals n1, n2 of the two faces of e, positive where the
/// surface is convex seen from the side the normals point to; `e` runs the edge as the first face
/// does.
double dihedral(const Vec& n1, const Vec& n2, const Vec& e) {
  const double len = e.norm();
  if (n1.squaredNorm() == 0 || n2.squaredNorm() == 0 || len == 0) return 0;
  return std::atan2(n1.cross(n2).dot(e) / len, n1.dot(n2));
}

/// Compressed rows: offsets from per-row counts held at offset[row + 1].
void prefix_sum(std::vector<uint32_t>& offset) {
  for (size_t i = 1; i < offset.size(); ++i) offset[i] += offset[i - 1];
}

}  // namespace

Expected<CurvatureSurface> build_curvature_surface(std::span<const Position> pos, std::span<const Triangle> triangles) {
  const size_t n = pos.size();
  CurvatureSurface s;
  s.faces.reserve(triangles.size());
  for (const Triangle& t : triangles) {
    if (t[0] >= n || t[1] >= n || t[2] >= n)
      return Status(StatusCode::kInvalidArgument, "curvature: a face refers to a vertex that does not exist");
    if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) s.faces.push_back(t);
  }
  if (s.faces.empty()) return Status(StatusCode::kInvalidArgument, "curvature needs triangles");
  const auto nf = static_cast<uint32_t>(s.faces.size());

  // Unique edges: half-edges bucketed by their lower vertex, each bucket sorted by the upper one,
  // so that the faces of an edge are adjacent.
  std::vector<std::array<uint32_t, 2>> ends;
  std::vector<EdgeFaces> edge_faces;
  std::vector<uint32_t> face_edges(3 * size_t{nf});
  {
    struct HalfEdge {
      uint32_t hi, face;
      uint8_t slot;  // the face's k-th edge, from corner k to corner k + 1
      bool fwd;      // the face runs the edge from lo to hi
    };
    std::vector<uint32_t> offset(n + 1, 0);
    for (const Triangle& t : s.faces)
      for (int k = 0; k < 3; ++k) ++offset[std::min(t[k], t[(k + 1) % 3]) + 1];
    prefix_sum(offset);
    std::vector<HalfEdge> he(offset[n]);
    std::vector<uint32_t> fill(offset.begin(), offset.end() - 1);
    for (uint32_t f = 0; f < nf; ++f)
      for (uint8_t k = 0; k < 3; ++k) {
        const uint32_t a = s.faces[f][k], b = s.faces[f][(k + 1) % 3];
        he[fill[std::min(a, b)]++] = {std::max(a, b), f, k, a < b};
      }
    ends.reserve(he.size() / 2 + 1);
    edge_faces.reserve(he.size() / 2 + 1);
    for (uint32_t lo = 0; lo < n; ++lo) {
      HalfEdge* first = he.data() + offset[lo];
      HalfEdge* last = he.data() + offset[lo + 1];
      std::sort(first, last, [](const HalfEdge& x, const HalfEdge& y) {
        return x.hi < y.hi || (x.hi == y.hi && x.face < y.face);
      });
      for (HalfEdge* run = first; run != last;) {
        HalfEdge* end = run;
        while (end != last && end->hi == run->hi) ++end;
        const auto e = static_cast<uint32_t>(ends.size());
        for (HalfEdge* h = run; h != end; ++h) face_edges[3 * size_t{h->face} + h->slot] = e;
        ends.push_back({lo, run->hi});
        edge_faces.push_back(end - run == 2 ? EdgeFaces{run[0].face, run[1].face, run[0].fwd, run[1].fwd} : EdgeFaces{});
        run = end;
      }
    }
  }

  // Bending. An edge on one face (boundary) or on more than two (non-manifold, where no pair is
  // the right one) gets β = 0, as does an edge of a face without area and one where a
  // non-orientable component closes on itself: the normal cycle there is undefined, and 0 only
  // makes the curvature nearby an underestimate.
  const std::vector<bool> flipped = orient(s.faces, edge_faces, face_edges);
  face_edges = {};
  std::vector<double> length(ends.size());
  s.edge_bend.resize(ends.size());
  for (size_t e = 0; e < ends.size(); ++e) {
    const Vec d = vec(pos[ends[e][1]]) - vec(pos[ends[e][0]]);
    const double len = d.norm();
    double beta = 0;
    if (const EdgeFaces& ef = edge_faces[e]; ef.manifold()) {
      const bool fwd1 = ef.fwd1 != flipped[ef.f1], fwd2 = ef.fwd2 != flipped[ef.f2];
      if (fwd1 != fwd2)
        beta = dihedral(unit_normal(pos, s.faces[ef.f1]), unit_normal(pos, s.faces[ef.f2]), fwd1 ? d : Vec(-d));
    }
    length[e] = len;
    s.edge_bend[e] = len > 0 ? beta / (len * len) : 0.0;
  }
  edge_faces = {};

  s.adj_offset.assign(n + 1, 0);
  for (const auto& e : ends) {
    ++s.adj_offset[e[0] + 1];
    ++s.adj_offset[e[1] + 1];
  }
  prefix_sum(s.adj_offset);
  s.adj.resize(s.adj_offset[n]);
  {
    std::vector<uint32_t> fill(s.adj_offset.begin(), s.adj_offset.end() - 1);
    for (uint32_t e = 0; e < ends.size(); ++e) {
      s.adj[fill[ends[e][0]]++] = {ends[e][1], e, length[e]};
      s.adj[fill[ends[e][1]]++] = {ends[e][0], e, length[e]};
    }
  }
  ends = {};
  length = {};

  s.vf_offset.assign(n + 1, 0);
  for (const Triangle& t : s.faces)
    for (uint32_t v : t) ++s.vf_offset[v + 1];
  prefix_sum(s.vf_offset);
  s.vf.resize(s.vf_offset[n]);
  std::vector<uint32_t> fill(s.vf_offset.begin(), s.vf_offset.end() - 1);
  for (uint32_t f = 0; f < nf; ++f)
    for (uint32_t v : s.faces[f]) s.vf[fill[v]++] = f;
  return s;
}

}  // namespace salient::properties
