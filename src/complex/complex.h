// The coarse simplicial complex at the current level of detail (docs/FORMAT.md §3, §5.3–5.5),
// shared by encoder and decoder: both apply the same split decisions through the same code, so both walk
// stars in the same order and derive the same contexts.
//
// A node is a non-empty kd-tree cell. Its id survives splits that leave one child empty (the
// node just shrinks); a split with two non-empty children keeps the id for the first child
// and appends a node for the second. Edges and triangles are never removed by a split.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/huge_page_allocator.h"
#include "core/small_vector.h"
#include "complex/cell.h"
#include "core/strong_id.h"

namespace salient::complex {

using NodeId = StrongId<struct NodeTag>;
using TriId = StrongId<struct TriTag>;

/// Orientation state of a coarse triangle relative to its stored vertex order (a, b, c):
/// kSame: some preimage runs a->b->c; kFlipped: some runs a->c->b; both bits: both occur.
enum Orientation : uint8_t { kNone = 0, kSame = 1, kFlipped = 2, kBoth = 3 };

inline constexpr uint32_t kInlineEntries = 8;  // per adjacency list, inside the node

struct Node {
  SmallVector<NodeId, kInlineEntries> nbrs;  // edges, each stored at both ends
  SmallVector<TriId, kInlineEntries> tris;   // incident triangles
};

/// Where the centroid of a node's vertices surely lies (docs/FORMAT.md §5.7): [lo, hi] per axis,
/// in 2x grid units times 256 (the units of placement, §6.1).
struct CentroidBox {
  std::array<int64_t, 3> lo{};
  std::array<int64_t, 3> hi{};
};
/// The units of a CentroidBox per 2x grid unit (codec::kPlacementScale).
inline constexpr int64_t kCentroidScale = 256;

struct Tri {
  std::array<NodeId, 3> v;
  uint8_t orient = kSame;
};

/// What one split with two non-empty children changes (docs/FORMAT.md §5.5). Vectors are indexed
/// like the parent's `nbrs` and `tris` as they were before the split.
struct SplitDecisions {
  Box box1, box2;
  uint32_t n1 = 0, n2 = 0;
  bool e12 = false;                  // edge between the two children
  std::vector<uint8_t> nbr_state;    // per neighbour: bit 0 edge to child 1, bit 1 to child 2
  std::vector<uint8_t> new_tri;      // per neighbour: Orientation of (c1, c2, x), kNone if absent
  std::vector<uint8_t> child1;       // per triangle: Orientation of its child-1 image, kNone if absent
  std::vector<uint8_t> child2;       // per triangle: Orientation of its child-2 image, kNone if absent
  // Per property component, the children's sums as the decoder knows them (representative
  // sums, docs/FORMAT.md §5.6); the encoder passes the exact sums in.
  std::vector<uint64_t> sums1, sums2;
  CentroidBox centroid1, centroid2;  // the children's centroid intervals (streams with centroids)
  // Whether each child's interval is its own (§5.7: coded, or a unit cell's grid point).
  bool known1 = false, known2 = false;
  // The encoder's truth for the centroids: per axis, the sum of 2q + 1 over each child's vertices.
  std::array<uint64_t, 3> position_sum1{}, position_sum2{};
  // Outline points (streams with outline_bits, docs/FORMAT.md §5.8): whether each child holds
  // one, and its slot; the encoder's truth, the children's outline vertices and their 2q + 1 sums.
  bool outline1 = false, outline2 = false;
  CentroidBox outline_point1, outline_point2;
  uint32_t outline_count1 = 0, outline_count2 = 0;
  std::array<uint64_t, 3> outline_sum1{}, outline_sum2{};

  void reset(size_t nbr_count, size_t tri_count) {
    // resize() then a fill: assign() was an out-of-line call each, on every split.
    static_assert(kNone == 0);
    nbr_state.resize(nbr_count);
    new_tri.resize(nbr_count);
    child1.resize(tri_count);
    child2.resize(tri_count);
    std::fill_n(nbr_state.data(), nbr_count, uint8_t{0});
    std::fill_n(new_tri.data(), nbr_count, uint8_t{kNone});
    std::fill_n(child1.data(), tri_count, uint8_t{kNone});
    std::fill_n(child2.data(), tri_count, uint8_t{kNone});
    e12 = false;
  }
};

/// Where the mean of a node's outline vertices lies (docs/FORMAT.md §5.8), for the nodes known
/// to hold any: few, the cells along an open boundary, so they are kept apart from the nodes.
class OutlinePoints {
 public:
  bool enabled() const { return enabled_; }
  /// From now on, with `root` holding outline vertices somewhere in `range`.
  void enable(NodeId root, const CentroidBox& range) {
    enabled_ = true;
    set(root, range);
  }
  void clear() {
    enabled_ = false;
    slot_.clear();
    points_.clear();
  }
  /// The node's interval, or null when it holds no outline vertex (or is not known to).
  const CentroidBox* find(NodeId id) const {
    return id.value < slot_.size() && slot_[id.value] != 0 ? &points_[slot_[id.value] - 1] : nullptr;
  }
  void set(NodeId id, const CentroidBox& b) {
    if (id.value >= slot_.size()) slot_.resize(size_t{id.value} + 1, 0);
    if (slot_[id.value] == 0) {
      points_.push_back(b);
      slot_[id.value] = static_cast<uint32_t>(points_.size());
    } else {
      points_[slot_[id.value] - 1] = b;
    }
  }
  void erase(NodeId id) {
    if (id.value < slot_.size()) slot_[id.value] = 0;  // its entry is left unused
  }
  /// After the node's box shrank to `box`: the interval kept to the box's grid points on axis
  /// `a` (the mean of grid points in it cannot lie outside them). An empty intersection, which
  /// only corrupt data gives, keeps the nearer bound.
  void keep_in_box(NodeId id, const Box& box, int a) {
    if (id.value >= slot_.size() || slot_[id.value] == 0) return;
    CentroidBox& b = points_[slot_[id.value] - 1];
    const int64_t first = (2 * int64_t{box.lo[a]} + 1) * kCentroidScale, last = (2 * int64_t{box.hi[a]} - 1) * kCentroidScale;
    b.lo[a] = std::clamp(b.lo[a], first, last);
    b.hi[a] = std::clamp(b.hi[a], b.lo[a], last);
  }

 private:
  bool enabled_ = false;
  std::vector<uint32_t> slot_;       // per node: 1 + its entry in points_, 0 for none
  std::vector<CentroidBox> points_;  // grows by the nodes that ever held outline vertices
};

class Complex {
 public:
  /// Starts from the root cell holding all `count` vertices (no node if count == 0), whose
  /// property component sums are `root_sums`.
  void reset(const Box& root, uint32_t count, const std::vector<uint64_t>& root_sums = {});
  /// Keeps a centroid interval per node from now on, the root's `root` (docs/FORMAT.md §5.7);
  /// after reset(), before any split.
  void enable_centroids(const CentroidBox& root);
  /// Appends the root of a second tree (docs/FORMAT.md §3.2): a node of `count` vertices in
  /// `box`, with no edges, sums 0 for the caller to set (sums()) and, in a stream with
  /// centroids, the centroid interval `centroid`.
  NodeId add_root(const Box& box, uint32_t count, const CentroidBox& centroid);
  bool has_centroids() const { return has_centroids_; }
  /// Centroid groups (docs/FORMAT.md §5.7.1): nodes whose vertices' mean is known together. A
  /// node whose two children both go uncoded leaves its own interval to the pair and to all
  /// their descendants, none of which is coded either; placement (§6.1.3) moves each group so
  /// that the mean of its nodes lies in that interval, which no node's own interval says.
  /// The node's group, 1-based; 0 for none (and in streams without centroids).
  uint32_t group_of(NodeId id) const { return has_centroids_ ? group_of_[id.value] : 0; }
  size_t group_count() const { return group_interval_.size(); }
  /// Group g's interval and its vertex count.
  const CentroidBox& group_interval(uint32_t g) const { return group_interval_[g - 1]; }
  uint32_t group_vertices(uint32_t g) const { return group_vertices_[g - 1]; }
  /// Groups are made for fewer vertices than this: a count times a coordinate (below 2^39,
  /// §6.1) then stays below 2^61, and a group's sums in int64_t.
  static constexpr uint32_t kMaxGroupVertices = uint32_t{1} << 22;
  OutlinePoints& outline_points() { return outline_points_; }
  const OutlinePoints& outline_points() const { return outline_points_; }
  [[gnu::always_inline]] CentroidBox centroid(NodeId id) const {
    if (wide_) [[unlikely]]
      return wide_centroids_[id.value];
    const Box& box = cells_[id.value].box;
    const PackedCentroid& p = centroids_[id.value];
    CentroidBox b;
    for (int a = 0; a < 3; ++a) {
      const int64_t corner = 2 * int64_t{box.lo[a]} * kCentroidScale;
      b.lo[a] = corner + p.lo[a];
      b.hi[a] = corner + p.hi[a];
    }
    return b;
  }
  /// The interval on axis `a` alone, {lo, hi}.
  [[gnu::always_inline]] std::array<int64_t, 2> centroid_on(NodeId id, int a) const {
    if (wide_) [[unlikely]]
      return {wide_centroids_[id.value].lo[a], wide_centroids_[id.value].hi[a]};
    const int64_t corner = 2 * int64_t{cells_[id.value].box.lo[a]} * kCentroidScale;
    return {corner + centroids_[id.value].lo[a], corner + centroids_[id.value].hi[a]};
  }
  /// Stores the interval against the node's box as it is now: set it again when the box changes.
  [[gnu::always_inline]] void set_centroid(NodeId id, const CentroidBox& b) {
    for (int a = 0; a < 3; ++a) set_centroid_on(id, a, b.lo[a], b.hi[a]);
  }
  /// The same for axis `a` alone: after a change of the box on that axis only.
  [[gnu::always_inline]] void set_centroid_on(NodeId id, int a, int64_t lo, int64_t hi) {
    if (wide_) [[unlikely]] {
      wide_centroids_[id.value].lo[a] = lo;
      wide_centroids_[id.value].hi[a] = hi;
      return;
    }
    // Within the box's points, [(2 lo + 1) × scale, (2 hi − 1) × scale]: below 2^32 from its corner.
    const int64_t corner = 2 * int64_t{cells_[id.value].box.lo[a]} * kCentroidScale;
    centroids_[id.value].lo[a] = static_cast<uint32_t>(lo - corner);
    centroids_[id.value].hi[a] = static_cast<uint32_t>(hi - corner);
  }

  /// After a cut on axis `a` that keeps one child of node `id` (its box already shrunk; `old_lo`
  /// the box's lower bound on `a` before): narrows the interval on `a` to the new box's grid
  /// points, exactly as set_centroid_on(id, a, max(lo, first point), min(hi, last point)) from
  /// centroid_on() before the cut, but on the stored offsets: against the new corner the first
  /// point is at one scale unit and the last at 2 size - 1, and the old offsets move by the
  /// corner's shift. Most events keep one child, and this spares the conversions both ways.
  [[gnu::always_inline]] void keep_centroid_in_box(NodeId id, int a, uint32_t old_lo) {
    const Box& box = cells_[id.value].box;
    if (wide_) [[unlikely]] {
      CentroidBox& w = wide_centroids_[id.value];
      w.lo[a] = std::max(w.lo[a], (2 * int64_t{box.lo[a]} + 1) * kCentroidScale);
      w.hi[a] = std::min(w.hi[a], (2 * int64_t{box.hi[a]} - 1) * kCentroidScale);
      return;
    }
    PackedCentroid& p = centroids_[id.value];
    const int64_t shift = 2 * int64_t{box.lo[a] - old_lo} * kCentroidScale;
    const int64_t lo = std::max(int64_t{p.lo[a]} - shift, kCentroidScale);
    const int64_t hi = std::min(int64_t{p.hi[a]} - shift, (2 * int64_t{box.size(a)} - 1) * kCentroidScale);
    p.lo[a] = static_cast<uint32_t>(lo);
    p.hi[a] = static_cast<uint32_t>(hi);
  }

  /// Reserves room for this many nodes and triangles: growing the big arrays by doubling
  /// touched every page again and again (page faults were 15% of a 1M-vertex decode).
  void reserve(size_t nodes, size_t tris);

  /// Up to this many neighbours, sums of their centre coordinates (2x units) and of their
  /// squares stay below 2^53: summed as integers they are exactly the double sums.
  size_t exact_sum_count() const { return exact_sum_count_; }

  /// Property component sums of a node's vertices (property_stride() values).
  const uint64_t* sums(NodeId id) const { return sums_.data() + id.value * stride_; }
  uint64_t* sums(NodeId id) { return sums_.data() + id.value * stride_; }
  size_t property_stride() const { return stride_; }

  size_t node_count() const { return nodes_.size(); }
  size_t tri_count() const { return tris_.size(); }
  uint64_t edge_count() const { return edges_; }
  Node& node(NodeId id) { return nodes_[id.value]; }
  const Node& node(NodeId id) const { return nodes_[id.value]; }
  /// Scratch of the event being coded, 0 outside events. Apart from the nodes, which it would
  /// grow past 80 bytes (two cache lines).
  uint32_t& mark(NodeId id) { return marks_[id.value]; }
  Cell& cell(NodeId id) { return cells_[id.value]; }
  const Cell& cell(NodeId id) const { return cells_[id.value]; }
  const BigVector<Cell>& cells() const { return cells_; }
  const Tri& tri(TriId id) const { return tris_[id.value]; }
  const BigVector<Tri>& tris() const { return tris_; }

  /// Cache hints for an event a few places ahead, in three stages (node and cell, then its
  /// adjacency lists, then the neighbours' cells, and for a cell that may split its triangles
  /// and its neighbours' nodes) so that no stage waits on memory. Events follow the kd-tree
  /// order but neighbours sit anywhere in memory: without this the decoder spends much of its
  /// time waiting for neighbour cells. (These loops only prefetch: see src/CMakeLists.txt.)
  void prefetch_node(NodeId c) const {
    // Both ends: a node spans two cache lines, and its lists' headers and inline entries sit in
    // either.
    __builtin_prefetch(&nodes_[c.value]);
    __builtin_prefetch(reinterpret_cast<const char*>(&nodes_[c.value] + 1) - 1);
    __builtin_prefetch(&cells_[c.value]);
    if (has_centroids_) __builtin_prefetch(&group_of_[c.value], 1);  // apply_split's, scattered
  }
  void prefetch_neighbour_list(NodeId c) const {
    __builtin_prefetch(nodes_[c.value].nbrs.data());
    __builtin_prefetch(nodes_[c.value].tris.data());
  }
  /// Only a cell of two or more vertices can split in two, which reads its triangles (scattered
  /// over the triangle array): those are fetched for such cells alone, a tenth of the events.
  void prefetch_neighbour_cells(NodeId c) const {
    const Node& n = nodes_[c.value];
    // Unrolled: this loop runs at every event, over every neighbour (-0.6% instructions).
#pragma GCC unroll 2
    for (NodeId x : n.nbrs) __builtin_prefetch(&cells_[x.value]);
    if (cells_[c.value].count < 2) return;
    for (TriId t : n.tris) __builtin_prefetch(&tris_[t.value]);
    for (NodeId x : n.nbrs) {
      __builtin_prefetch(&nodes_[x.value], 1);
      __builtin_prefetch(reinterpret_cast<const char*>(&nodes_[x.value] + 1) - 1, 1);
    }
  }

  /// The two vertices of triangle t other than c, in the stored cyclic order after c.
  std::array<NodeId, 2> others(TriId t, NodeId c) const {
    const auto& v = tris_[t.value].v;
    if (v[0] == c) return {v[1], v[2]};
    if (v[1] == c) return {v[2], v[0]};
    return {v[0], v[1]};
  }

  /// Applies a two-child split of `c`; returns the new node (the second child). Both children
  /// take `history` as their axis history.
  NodeId apply_split(NodeId c, const SplitDecisions& d, uint8_t history);

 private:
  TriId add_tri(NodeId a, NodeId b, NodeId c, uint8_t orient);

  BigVector<Node> nodes_;
  BigVector<uint32_t> marks_;
  BigVector<Cell> cells_;
  BigVector<Tri> tris_;
  uint64_t edges_ = 0;
  size_t exact_sum_count_ = 0;
  BigVector<uint64_t> sums_;
  // Centroid intervals as offsets from the corner of the node's box: 32 bits while the root's
  // side is at most 2^23 grid points (24 bytes a node instead of 48, which issue 12's memory
  // budget of 400 bytes a vertex needs); finer grids keep them whole in `wide_centroids_`.
  struct PackedCentroid {
    std::array<uint32_t, 3> lo{}, hi{};
  };
  static constexpr uint32_t kPackedSide = uint32_t{1} << 23;
  BigVector<PackedCentroid> centroids_;  // one per node when has_centroids_ and not wide_
  BigVector<CentroidBox> wide_centroids_;  // one per node when wide_
  bool wide_ = false;
  void append_centroid() {
    if (wide_) {
      wide_centroids_.emplace_back();
    } else {
      centroids_.emplace_back();
    }
    group_of_.push_back(0);
  }
  bool has_centroids_ = false;
  BigVector<uint32_t> group_of_;  // per node when has_centroids_
  BigVector<CentroidBox> group_interval_;
  BigVector<uint32_t> group_vertices_;
  OutlinePoints outline_points_;
  size_t stride_ = 0;
  std::vector<NodeId> fans_;  // scratch of apply_split
};

}  // namespace salient::complex
