#include "codec/complex.h"

#include <algorithm>
#include <cassert>

namespace salient::codec {

void Complex::reset(const kdtree::Box& root, uint32_t count, const std::vector<uint64_t>& root_sums) {
  nodes_.clear();
  cells_.clear();
  tris_.clear();
  sums_.clear();
  stride_ = root_sums.size();
  edges_ = 0;
  if (count == 0) return;
  nodes_.emplace_back();
  cells_.push_back({root, count});
  sums_.assign(root_sums.begin(), root_sums.end());
}

void Complex::reserve(size_t nodes, size_t tris) {
  nodes_.reserve(nodes);
  cells_.reserve(nodes);
  sums_.reserve(nodes * stride_);
  tris_.reserve(tris);
}

std::array<NodeId, 2> Complex::others(TriId t, NodeId c) const {
  const auto& v = tris_[t.value].v;
  if (v[0] == c) return {v[1], v[2]};
  if (v[1] == c) return {v[2], v[0]};
  return {v[0], v[1]};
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
  cells_[c.value] = {d.box1, d.n1, history};
  cells_.push_back({d.box2, d.n2, history});
  // The second child's sums follow from the parent's (docs/FORMAT.md §5.5).
  for (size_t k = 0; k < stride_; ++k) {
    const uint64_t parent = sums_[c.value * stride_ + k];
    sums_[c.value * stride_ + k] = d.sums1[k];
    sums_.push_back(parent - d.sums1[k]);
  }
  Node& p = nodes_[c.value];
  Node& q = nodes_.back();

  // Edges: cx becomes c1x, c2x or both.
  // Work on copies in reused scratch buffers: the node's own lists keep their capacity, so a
  // split allocates only for growth (allocation dominated the decoder's profile otherwise).
  std::vector<NodeId>& old_nbrs = scratch_nbrs_;
  old_nbrs.assign(p.nbrs.begin(), p.nbrs.end());
  p.nbrs.clear();
  // The new node's lists are sized once, with room for the splits of its neighbours to come.
  size_t q_nbrs = d.e12 ? 1 : 0, q_tris = 0;
  for (uint8_t s : d.nbr_state) q_nbrs += (s & 2) != 0;
  for (size_t j = 0; j < d.new_tri.size(); ++j) q_tris += d.new_tri[j] != kNone;
  for (uint8_t o : d.child2) q_tris += o != kNone;
  q.nbrs.reserve(q_nbrs + 2);
  q.tris.reserve(q_tris + 2);
  for (size_t j = 0; j < old_nbrs.size(); ++j) {
    const NodeId x = old_nbrs[j];
    const uint8_t s = d.nbr_state[j];
    if (s & 1) p.nbrs.push_back(x);
    if (s & 2) q.nbrs.push_back(x);
    if (s == 2) replace_in(nodes_[x.value].nbrs, c, c2);
    if (s == 3) {
      nodes_[x.value].nbrs.push_back(c2);
      ++edges_;
    }
  }
  if (d.e12) {
    p.nbrs.push_back(c2);
    q.nbrs.push_back(c);
    ++edges_;
  }

  // Triangles cxy become c1xy, c2xy or both; the child-1 image keeps the record.
  std::vector<TriId>& old_tris = scratch_tris_;
  old_tris.assign(p.tris.begin(), p.tris.end());
  p.tris.clear();
  for (size_t i = 0; i < old_tris.size(); ++i) {
    const TriId t = old_tris[i];
    const uint8_t o1 = d.child1[i], o2 = d.child2[i];
    if (o1 != kNone) {
      tris_[t.value].orient = o1;
      p.tris.push_back(t);
      if (o2 != kNone) {
        Tri copy = tris_[t.value];
        for (auto& v : copy.v)
          if (v == c) v = c2;
        const TriId t2 = add_tri(copy.v[0], copy.v[1], copy.v[2], o2);
        q.tris.push_back(t2);
        for (NodeId v : copy.v)
          if (v != c2) nodes_[v.value].tris.push_back(t2);
      }
    } else {
      Tri& tr = tris_[t.value];
      for (auto& v : tr.v)
        if (v == c) v = c2;
      tr.orient = o2;
      q.tris.push_back(t);
    }
  }

  // New triangles c1 c2 x, from edges cx that now reach both children.
  for (size_t j = 0; j < old_nbrs.size(); ++j) {
    if (d.new_tri[j] == kNone) continue;
    const NodeId x = old_nbrs[j];
    const TriId t = add_tri(c, c2, x, d.new_tri[j]);
    p.tris.push_back(t);
    q.tris.push_back(t);
    nodes_[x.value].tris.push_back(t);
  }
  return c2;
}

}  // namespace salient::codec
