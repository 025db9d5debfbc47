#include "complex/complex.h"

#include <algorithm>
#include <cassert>
#include <cstdint>

namespace salient::complex {

void Complex::reset(const Box& root, uint32_t count, const std::vector<uint64_t>& root_sums) {
  nodes_.clear();
  marks_.clear();
  cells_.clear();
  tris_.clear();
  sums_.clear();
  centroids_.clear();
  wide_centroids_.clear();
  has_centroids_ = wide_ = false;
  group_of_.clear();
  group_interval_.clear();
  group_vertices_.clear();
  outline_points_.clear();
  stride_ = root_sums.size();
  edges_ = 0;
  // A centre coordinate in 2x units is lo + hi <= 2 * the root's extent (at most 2^31).
  const uint64_t extent = std::max({root.hi[0], root.hi[1], root.hi[2]});
  const uint64_t square = 4 * extent * extent;
  exact_sum_count_ = square == 0 ? SIZE_MAX : static_cast<size_t>(((uint64_t{1} << 53) - 1) / square);
  if (count == 0) return;
  nodes_.emplace_back();
  marks_.push_back(0);
  cells_.push_back({root, count});
  sums_.assign(root_sums.begin(), root_sums.end());
}

void Complex::enable_centroids(const CentroidBox& root) {
  has_centroids_ = true;
  centroids_.clear();
  wide_centroids_.clear();
  group_of_.clear();
  if (cells_.empty()) return;
  const Box& box = cells_[0].box;
  wide_ = box.size(0) > kPackedSide || box.size(1) > kPackedSide || box.size(2) > kPackedSide;
  append_centroid();
  set_centroid(NodeId(0), root);
}

NodeId Complex::add_root(const Box& box, uint32_t count, const CentroidBox& centroid) {
  const NodeId id(static_cast<uint32_t>(nodes_.size()));
  nodes_.emplace_back();
  marks_.push_back(0);
  cells_.push_back({box, count});
  sums_.resize(sums_.size() + stride_);  // zeros, for the caller to fill
  if (has_centroids_) {
    append_centroid();
    set_centroid(id, centroid);
  }
  return id;
}

void Complex::reserve(size_t nodes, size_t tris) {
  if (has_centroids_) {
    (wide_ ? wide_centroids_.reserve(nodes) : centroids_.reserve(nodes));
    group_of_.reserve(nodes);
  }
  nodes_.reserve(nodes);
  marks_.reserve(nodes);
  cells_.reserve(nodes);
  sums_.reserve(nodes * stride_);
  tris_.reserve(tris);
}

TriId Complex::add_tri(NodeId a, NodeId b, NodeId c, uint8_t orient) {
  const TriId id(static_cast<uint32_t>(tris_.size()));
  tris_.push_back(Tri{{a, b, c}, orient});
  return id;
}

namespace {
template <typename List>
void replace_in(List& list, NodeId from, NodeId to) {
  auto it = std::find(list.begin(), list.end(), from);
  assert(it != list.end());
  if (it != list.end()) *it = to;
}
}  // namespace

NodeId Complex::apply_split(NodeId c, const SplitDecisions& d, uint8_t history) {
  const NodeId c2(static_cast<uint32_t>(nodes_.size()));
  nodes_.emplace_back();
  marks_.push_back(0);
  const CentroidBox parent = has_centroids_ ? centroid(c) : CentroidBox{};  // against the old box
  cells_[c.value] = {d.box1, d.n1, history};
  cells_.push_back({d.box2, d.n2, history});
  if (has_centroids_) {
    // The centroid groups (§5.7.1): both children join the parent's, or a new one when neither
    // child's interval is its own.
    uint32_t& g = group_of_[c.value];
    if (g == 0 && !d.known1 && !d.known2 && d.n1 + d.n2 < kMaxGroupVertices) {
      group_interval_.emplace_back(parent);
      group_vertices_.push_back(d.n1 + d.n2);
      g = static_cast<uint32_t>(group_interval_.size());
    }
    const uint32_t group = g;
    append_centroid();
    group_of_.back() = group;
    set_centroid(c, d.centroid1);
    set_centroid(c2, d.centroid2);
  }
  for (size_t k = 0; k < stride_; ++k) {
    sums_[c.value * stride_ + k] = d.sums1[k];
    sums_.push_back(d.sums2[k]);
  }
  Node& p = nodes_[c.value];
  Node& q = nodes_.back();

  // Edges: cx becomes c1x, c2x or both. The parent's lists are filtered in place (the first
  // child keeps a subsequence of them): no copies, and a split allocates only for growth.
  // A list of the new node that will not fit inline is sized once, with room for the splits of
  // its neighbours to come; one that fits stays inline (reserving that room for it too meant a
  // heap block for every list of 7 or 8: 0.4 mallocs per vertex).
  size_t q_nbrs = d.e12 ? 1 : 0, q_tris = 0;
  for (uint8_t s : d.nbr_state) q_nbrs += (s & 2) != 0;
  for (size_t j = 0; j < d.new_tri.size(); ++j) q_tris += d.new_tri[j] != kNone;
  for (uint8_t o : d.child2) q_tris += o != kNone;
  if (q_nbrs > kInlineEntries) q.nbrs.reserve(q_nbrs + 2);
  if (q_tris > kInlineEntries) q.tris.reserve(q_tris + 2);
  // The neighbours that get a new triangle c1 c2 x, in neighbour order, for after the images.
  std::vector<NodeId>& fans = fans_;
  fans.clear();
  const size_t k = p.nbrs.size();
  size_t kept = 0;
  for (size_t j = 0; j < k; ++j) {
    const NodeId x = p.nbrs[j];
    const uint8_t s = d.nbr_state[j];
    if (s & 1) p.nbrs[kept++] = x;
    if (s & 2) q.nbrs.push_back(x);
    if (s == 2) replace_in(nodes_[x.value].nbrs, c, c2);
    if (s == 3) {
      nodes_[x.value].nbrs.push_back(c2);
      ++edges_;
    }
    if (d.new_tri[j] != kNone) fans.push_back(x);
  }
  p.nbrs.resize(kept);
  if (d.e12) {
    p.nbrs.push_back(c2);
    q.nbrs.push_back(c);
    ++edges_;
  }

  // Triangles cxy become c1xy, c2xy or both; the child-1 image keeps the record.
  const size_t tc = p.tris.size();
  kept = 0;
  for (size_t i = 0; i < tc; ++i) {
    const TriId t = p.tris[i];
    const uint8_t o1 = d.child1[i], o2 = d.child2[i];
    if (o1 != kNone) {
      tris_[t.value].orient = o1;
      p.tris[kept++] = t;
      if (o2 != kNone) {
        Tri copy = tris_[t.value];
        for (auto& v : copy.v)
          if (v == c) v = c2;
        const TriId t2 = add_tri(copy.v[0], copy.v[1], copy.v[2], o2);
        q.tris.push_back(t2);
        for (NodeId v : copy.v)
          if (v != c2) nodes_[v.value].tris.push_back(t2);  // x and y, never c: p.tris is not grown here
      }
    } else {
      Tri& tr = tris_[t.value];
      for (auto& v : tr.v)
        if (v == c) v = c2;
      tr.orient = o2;
      q.tris.push_back(t);
    }
  }
  p.tris.resize(kept);

  // New triangles c1 c2 x, from edges cx that now reach both children.
  size_t f = 0;
  for (size_t j = 0; j < k; ++j) {
    if (d.new_tri[j] == kNone) continue;
    const NodeId x = fans[f++];
    const TriId t = add_tri(c, c2, x, d.new_tri[j]);
    p.tris.push_back(t);
    q.tris.push_back(t);
    nodes_[x.value].tris.push_back(t);
  }
  return c2;
}

}  // namespace salient::complex
