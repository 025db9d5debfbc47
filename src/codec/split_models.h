// Context models of a split event and the context derivations (docs/FORMAT.md §5). Shared:
// encoder and decoder own one SplitModels each and derive every context index with the
// functions here, from what the decoder already knows.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "codec/centroid.h"
#include "codec/outline_points.h"
#include "complex/complex.h"
#include "entropy/binarization.h"
#include "entropy/bit_model.h"

namespace salient::codec {

// The codec works on the shared complex's cells, nodes and triangles throughout.
using namespace complex;
using entropy::BitModel;

inline constexpr int kSignedBuckets = 10;
inline constexpr int kAbsBuckets = 6;
inline constexpr int kMaxCountLog = 32;
inline constexpr uint32_t kSmallCountMax = 17;  // counts 3..17 use a full distribution
inline constexpr int kFractionBuckets = 5;
inline constexpr int kHintDistances = 5;

/// Where a signed offset, in units of the parent's half-size along the cut axis, falls: the
/// number of edges {-1.5, -0.75, -0.35, -0.12, 0, 0.12, 0.35, 0.75, 1.5} that are <= d, counted
/// branch-free. Inline: it runs once per event, and a call cost as much as the counting.
inline int signed_bucket(double d) {
  return (d >= -1.5) + (d >= -0.75) + (d >= -0.35) + (d >= -0.12) + (d >= 0.0) + (d >= 0.12) + (d >= 0.35) +
         (d >= 0.75) + (d >= 1.5);
}
/// Likewise for a magnitude: the number of edges {0.5, 1, 1.5, 2.5, 4} that are <= a.
inline int abs_bucket(double a) { return (a >= 0.5) + (a >= 1.0) + (a >= 1.5) + (a >= 2.5) + (a >= 4.0); }

/// Buckets of the neighbours' spread along the cut axis (`spread_bucket`, geometry_coder.h).
inline constexpr int kSpreadBuckets = 6;
/// Contexts of "one child is empty": |offset| (5 buckets) by spread, and one without neighbours.
inline constexpr int kEmptyContexts = 5 * kSpreadBuckets + 1;
inline constexpr int kEmptyNoNeighbours = kEmptyContexts - 1;
/// Where the neighbours of a cell with n >= 3 vertices lie, as `code_count` folds it: 0 on one
/// side of the cut (those above mirrored onto below), 1 across it, 2 no neighbours.
inline constexpr int kCountSides = 3;
/// Ring contexts of the neighbour states (docs/FORMAT.md §5.3). The direction of a neighbour x
/// from the cell's centre against the cut axis, by its squared cosine cos² = along² / dist²
/// (along: x's centre from the cell's along the axis; dist: the whole distance; 2x grid units):
/// 1..5 at the edges {0.0003, 0.002, 0.01, 0.05}, cross-multiplied (no division); 0 is kept
/// for a virtual split, which has no axis. The edges are small: what tells most is whether the
/// neighbour lies level with the cell (a cell of the same extent beside it, along = 0, which
/// straddles the cut) or only nearly so; edges at {0.02, 0.1, 0.3, 0.6} cost 1.5% to 4% more
/// connectivity on the shared meshes. A neighbour whose centre projects onto the cell's extent
/// along the axis (`inside`: |along| <= the cell's size) counts at most 2 however steep its
/// direction: at coarse levels, where cells are as large as the distances, that is what tells
/// (−0.2% to −1.5%).
inline constexpr int kRingDirections = 6;
inline int ring_direction(double along2, double dist2, bool inside) {
  const int dir = 1 + (10000 * along2 >= 3 * dist2) + (500 * along2 >= dist2) + (100 * along2 >= dist2) +
                  (20 * along2 >= dist2);
  return inside ? std::min(dir, 2) : dir;
}
/// The direction with its side: 5 - dir below the cut, 5 + dir above, kRingMiddle without axis.
inline constexpr int kRingSignedDirections = 11;
inline constexpr int kRingMiddle = 5;
inline int signed_ring_direction(int dir, bool below) { return below ? kRingMiddle - dir : kRingMiddle + dir; }
/// A signed direction turned towards a child: 10 = far on its side, 0 = far on the other.
inline int toward_child(int sdir, int child) { return child == 2 ? sdir : 2 * kRingMiddle - sdir; }

/// What the decoder knows when it reaches a neighbour in the ring walk (connectivity_coder.h).
struct RingState {
  bool e12 = false;
  int wings = 0;          // neighbours with state 3 so far in the event
  uint32_t coded = 0;     // neighbours coded so far in the event
  uint32_t remaining = 0; // neighbours not yet coded, this one included
  uint8_t seen = 0;       // union of the states of its coded partners
  uint8_t predecessor = 0;  // state of the neighbour the walk came from, 0 at a start
  uint8_t path_side = 0;  // last single state (1 or 2) on the walk's path to it, 0 if none
  uint32_t edge_tris = 0; // triangles on its edge to the cell
  int dir = 0, sdir = kRingMiddle;  // its direction (ring_direction, signed_ring_direction)
  bool has_successor = false;       // a partner not yet coded (the first in its adjacency)
  int successor_dir = 0, successor_sdir = kRingMiddle;
};

/// The neighbour's direction as seen from the arc the walk is in: without a path side its
/// unsigned direction (0..5), else 6 + toward_child(sdir, path side) (6..16).
inline constexpr int kRingRelative = 17;
inline int ring_relative(const RingState& r) {
  return r.path_side == 0 ? r.dir : kRingDirections + toward_child(r.sdir, r.path_side);
}
/// The successor's side: 0 none; without a path side 1 + (dir >= 3); else 1 near the plane
/// (dir <= 1), 2 on the path side, 3 across.
inline int ring_successor(const RingState& r) {
  if (!r.has_successor) return 0;
  if (r.path_side == 0) return 1 + (r.successor_dir >= 3);
  if (r.successor_dir <= 1) return 1;
  return toward_child(r.successor_sdir, r.path_side) > kRingMiddle ? 2 : 3;
}
inline constexpr int kNbrBoth = 2 * 3 * 3 * 4 * kRingRelative * 4 * 4;
inline constexpr int kNbrSide = 4 * 3 * 3 * kRingSignedDirections;
/// "Both" bit: e12, wings (0, 1, 2+), remaining (1, 2, 3+ → 0..2), the successor's side, the
/// relative direction, triangles on the edge (0..3+), the coded partners' union.
inline int nbr_both_context(const RingState& r) {
  const int wings = std::min(r.wings, 2);
  const int remaining = static_cast<int>(std::min<uint32_t>(r.remaining, 3)) - 1;
  const int tris = static_cast<int>(std::min<uint32_t>(r.edge_tris, 3));
  return (((((((r.e12 ? 3 : 0) + wings) * 3 + remaining) * 4 + ring_successor(r)) * kRingRelative + ring_relative(r)) *
               4 + tris) * 4) + r.seen;
}
/// The coarse context of the "both" bit (docs/FORMAT.md §5.3.1): e12, wings, triangles on the
/// edge, the unsigned direction and the coded partners' union, a few hundred contexts that
/// learn quickly. A detailed context met for the first time starts from its coarse model's
/// estimates (code_with_parent, connectivity_coder.h). (Tried with a mix of the two probabilities:
/// without the triangles it kept half the gain, with remaining and successor instead none; the
/// relative direction instead of the unsigned one changed nothing.)
inline constexpr int kNbrBothCoarse = 2 * 3 * 4 * kRingDirections * 4;
inline int nbr_both_coarse_context(const RingState& r) {
  const int tris = static_cast<int>(std::min<uint32_t>(r.edge_tris, 3));
  return (((((r.e12 ? 3 : 0) + std::min(r.wings, 2)) * 4 + tris) * kRingDirections + r.dir) * 4) + r.seen;
}
/// The root context above it, which a coarse context met for the first time starts from: e12,
/// triangles on the edge and the unsigned direction (48 contexts; a further −0.15% of the file).
inline constexpr int kNbrBothRoot = 2 * 4 * kRingDirections;
inline int nbr_both_root_context(const RingState& r) {
  const int tris = static_cast<int>(std::min<uint32_t>(r.edge_tris, 3));
  return ((r.e12 ? 4 : 0) + tris) * kRingDirections + r.dir;
}
/// For the first kParentUses bits of a detailed context its coarse and root models adapt too,
/// so that they learn what young contexts see; after that the detailed model codes alone. (8 or
/// 16: the same size; always adapting the coarse model cost 0.05%.)
inline constexpr uint8_t kParentUses = 8;

/// "c2" bit: the predecessor's state, the path side, wings, the signed direction.
inline int nbr_side_context(const RingState& r) {
  return ((r.predecessor * 3 + r.path_side) * 3 + std::min(r.wings, 2)) * kRingSignedDirections + r.sdir;
}

/// The split cell's vertex count n = n1 + n2: 0 two, 1 up to 8, 2 more. A coarse split joins
/// clusters, with more edges and triangles both ways than a split of two vertices.
inline int size_class(uint32_t n) { return n <= 2 ? 0 : (n <= 8 ? 1 : 2); }
/// The event's state-3 neighbours once all are coded: 0 for one (or none), 1 two, 2 more. A
/// manifold vertex split has two wings; a lone one is where both children's fans meet.
inline int wing_class(int wings) { return std::min(std::max(wings, 1), 3) - 1; }

/// The e12 bit: the neighbour count (0..3+) and the size class.
inline int e12_context(size_t neighbours, uint32_t n) {
  return static_cast<int>(std::min<size_t>(neighbours, 3)) * 3 + size_class(n);
}
/// The new-triangle bit: triangles on the edge (0..3+), new triangles so far (0, 1, 2+), and
/// the wing class.
inline int new_tri_context(uint32_t edge_tris, int new_so_far, int wings) {
  return (static_cast<int>(std::min<uint32_t>(edge_tris, 3)) * 3 + std::min(new_so_far, 2)) * 3 + wing_class(wings);
}

/// The "both images" bit of a triangle: the mean offset of its corners (abs_bucket), the wing
/// class and the size class.
inline int tri_both_context(double mean_offset, int wings, uint32_t n) {
  return (abs_bucket(std::fabs(mean_offset)) * 3 + wing_class(wings)) * 3 + size_class(n);
}

struct GeometryModels {
  // n = 1: is the vertex in the upper child; by neighbours, spread, offset
  std::array<BitModel, 1 + 3 * kSpreadBuckets * kSignedBuckets> single{};
  // n >= 2, by where the cut lies in the cell (kFractionBuckets; middle cuts all in one):
  std::array<BitModel, kFractionBuckets * 4 * kEmptyContexts> some_empty{};  // does one child get everything
  std::array<BitModel, kFractionBuckets *(kSignedBuckets + 1)> which_empty{};  // ... the upper child, by offset
  // n in [3, 17]: the count of the child on the neighbours' side, less 1
  std::array<entropy::TreeModel<4>, kFractionBuckets *(kSmallCountMax - 2) * kCountSides> small{};
  // n > 17: its offset from the volume share
  std::array<entropy::SignedGolombModel, kMaxCountLog * kCountSides> large{};
  // The same for a cell whose centroid interval is narrow (centroid_hint, §5.2): by |offset| at
  // {0.05, 0.1, 0.2, 0.3}; by the signed offset times 4; by the expected share's bucket; from it.
  std::array<BitModel, kFractionBuckets * 4 * kHintDistances> hint_some_empty{};
  std::array<BitModel, kSignedBuckets> hint_which_empty{};
  std::array<entropy::TreeModel<4>, kFractionBuckets *(kSmallCountMax - 2) * kCountSides> hint_small{};
  std::array<entropy::SignedGolombModel, kMaxCountLog * kCountSides> hint_large{};
};

struct ConnectivityModels {
  std::array<BitModel, 4 * 3> e12{};
  std::array<BitModel, kNbrBoth> nbr_both{};
  std::array<BitModel, kNbrBothCoarse> nbr_both_coarse{};
  std::array<BitModel, kNbrBothRoot> nbr_both_root{};
  std::array<BitModel, kNbrSide> nbr_side{};
  std::array<BitModel, 4 * 3 * 3> new_tri{};
  std::array<BitModel, kAbsBuckets * 3 * 3> tri_both{};
  std::array<BitModel, kSignedBuckets> tri_side{};
};

/// Orientation kinds: a new triangle (c1 c2 x), the first and second image of a split triangle.
enum class OrientKind : uint8_t { kNew = 0, kChild1 = 1, kChild2 = 2 };

/// Predicted orientation of an image, with where the prediction comes from: 0 none; 1 kSame,
/// 2 kFlipped from geometry (predict_orientation); from the edge hints of the event, 3 kSame and
/// 4 kFlipped by one hint, 5 and 6 by two that agree, 7 and 8 by two that disagree (the first
/// one's). `a`, `b`: the two hints' predictions (0 none, 1 kSame, 2 kFlipped).
inline constexpr int kOrientPredictions = 9;
inline int orientation_class(int a, int b) {
  if (a == 0 && b == 0) return 0;
  if (a == 0 || b == 0) return 2 + a + b;
  return (a == b ? 4 : 6) + a;
}
/// Where a prediction comes from: 0 none, 1 geometry, 2 hints.
inline int orientation_source(int pred) { return pred == 0 ? 0 : (pred <= 2 ? 1 : 2); }

/// The event's part of an orientation's "both" context: the size class (a coarse triangle
/// stands for many faces, which may run both ways) and the wing class (a new triangle on a lone
/// wing usually has faces on both sides of the children's edge).
inline int orientation_event_class(uint32_t n, int wings) { return size_class(n) * 3 + wing_class(wings); }

struct OrientationModels {
  std::array<BitModel, 3 * 3 * 9> both{};
  std::array<BitModel, 3 * kOrientPredictions> flipped{};
  std::array<BitModel, 2> second_both{};
};

/// The data-driven plane (paper §3.3): the axis symbol (x, y, z, or 3 = middle cut) by the
/// axes of the last two cuts, the plane index by the cell's voxel count on that axis.
struct CutModels {
  std::array<entropy::TreeModel<2>, 16> axis{};
  std::array<entropy::TreeModel<4>, 17> index{};
};

struct SplitModels {
  CutModels cut;
  GeometryModels geometry;
  ConnectivityModels connectivity;
  OrientationModels orientation;
  CentroidModels centroid;
  OutlinePointModels outline;
};

/// Predicted orientation of the triangle (a, b, c) (positions in 2x grid units) from the
/// triangles around `around` that do not touch `skip` and have a single orientation: 0 no
/// prediction, 1 as stored, 2 flipped. Consistently oriented surfaces make this nearly free.
int predict_orientation(const Complex& cx, const std::array<std::array<double, 3>, 3>& tri,
                        const std::array<NodeId, 2>& around, NodeId skip);

}  // namespace salient::codec
