// Context models of a split event and the context derivations (codec brief §3–4). Shared:
// encoder and decoder own one SplitModels each and derive every context index with the
// functions here, from what the decoder already knows.
#pragma once

#include <array>
#include <cstdint>

#include "codec/complex.h"
#include "entropy/binarization.h"
#include "entropy/bit_model.h"

namespace salient::codec {

using entropy::BitModel;

inline constexpr int kSignedBuckets = 10;
inline constexpr int kAbsBuckets = 6;
inline constexpr int kMaxCountLog = 32;
inline constexpr uint32_t kSmallCountMax = 17;  // counts 3..17 use a full distribution
inline constexpr int kFractionBuckets = 5;

/// Where a signed offset, in units of the parent's half-size along the cut axis, falls: the
/// number of edges {-1.5, -0.75, -0.35, -0.12, 0, 0.12, 0.35, 0.75, 1.5} that are <= d, counted
/// branch-free. Inline: it runs once per event, and a call cost as much as the counting.
inline int signed_bucket(double d) {
  return (d >= -1.5) + (d >= -0.75) + (d >= -0.35) + (d >= -0.12) + (d >= 0.0) + (d >= 0.12) + (d >= 0.35) +
         (d >= 0.75) + (d >= 1.5);
}
/// Likewise for a magnitude: the number of edges {0.5, 1, 1.5, 2.5, 4} that are <= a.
inline int abs_bucket(double a) { return (a >= 0.5) + (a >= 1.0) + (a >= 1.5) + (a >= 2.5) + (a >= 4.0); }

/// Buckets of the neighbours' spread along the cut axis (`spread_bucket`, event_coder.h).
inline constexpr int kSpreadBuckets = 6;
/// Contexts of "one child is empty": |offset| (5 buckets) by spread, and one without neighbours.
inline constexpr int kEmptyContexts = 5 * kSpreadBuckets + 1;
inline constexpr int kEmptyNoNeighbours = kEmptyContexts - 1;
/// Where the neighbours of a cell with n >= 3 vertices lie, as `code_count` folds it: 0 on one
/// side of the cut (those above mirrored onto below), 1 across it, 2 no neighbours.
inline constexpr int kCountSides = 3;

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
};

struct ConnectivityModels {
  std::array<BitModel, 4> e12{};
  std::array<BitModel, 2 * kAbsBuckets * 4 * 4> nbr_both{};
  std::array<BitModel, kSignedBuckets * 4> nbr_side{};
  std::array<BitModel, 4 * 3> new_tri{};
  std::array<BitModel, kAbsBuckets> tri_both{};
  std::array<BitModel, kSignedBuckets> tri_side{};
};

/// Orientation kinds: a new triangle (c1 c2 x), the first and second image of a split triangle.
enum class OrientKind : uint8_t { kNew = 0, kChild1 = 1, kChild2 = 2 };

struct OrientationModels {
  std::array<BitModel, 3> both{};
  std::array<BitModel, 3 * 3> flipped{};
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
};

/// Predicted orientation of the triangle (a, b, c) (positions in 2x grid units) from the
/// triangles around `around` that do not touch `skip` and have a single orientation: 0 no
/// prediction, 1 as stored, 2 flipped. Consistently oriented surfaces make this nearly free.
int predict_orientation(const Complex& cx, const std::array<std::array<double, 3>, 3>& tri,
                        const std::array<NodeId, 2>& around, NodeId skip);

/// Twice the centre of a box, as doubles.
inline std::array<double, 3> center2(const kdtree::Box& b) {
  return {static_cast<double>(b.center2(0)), static_cast<double>(b.center2(1)),
          static_cast<double>(b.center2(2))};
}

}  // namespace salient::codec
