// The geometry of a split event (docs/FORMAT.md §5.1–5.2), written once for both sides: the
// cut of a cell (code_cut) and the count of its first child (code_count).
//
// Every coding unit (this one, connectivity_coder.h, properties/property_coder.h) is a template
// over `IO`, the encoder's or the decoder's symbol port:
//   int bit(BitModel&, int value)            encoder codes `value`; decoder returns what it reads
//   uint32_t tree(TreeModel<K>&, uint32_t)   likewise for a K-bit tree symbol
//   int64_t sgolomb(SignedGolombModel&, int64_t)
//   int64_t bounded(BoundedSignedGolomb&, BoundedSignedBins&, int64_t, int64_t lo, int64_t hi)
//   int bit_p(uint32_t p0, int value)        a bit with a given probability of a 0, no model adapted
//   void adapt(BitModel& m, const BitModel& start, int bit)
//                                            m = start adapted to a bit coded by bit_p (undo-logged)
//   bool ok()                                no failure and (decoder) no byte missing so far
//   void category(CostPart)                  cost accounting
//   void fail(const char*)                   decoded symbols contradict the stream's rules
// On the encoder side the value arguments are the truth; on the decoder side they are ignored.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "codec/split_models.h"
#include "core/bit_cast.h"
#include "complex/complex.h"
#include "kdtree/cell.h"
#include "kdtree/data_cut.h"
#include "salient/stream_info.h"

namespace salient::codec {

/// Offset of the mean neighbour centre from the cut, in units of the cell's half-size; `has`
/// is false for a cell without neighbours.
/// `spread2` receives the variance of the neighbour centres along the axis, in the same unit
/// squared: small when the surface crosses the axis (the prediction is sharp), large when the
/// axis runs along the surface. (The variance, not the deviation: no square root per event.)
inline double neighbour_offset(const Complex& cx, NodeId c, const kdtree::Cut& cut, bool& has,
                               double& spread2) {
  const Node& p = cx.node(c);
  has = !p.nbrs.empty();
  spread2 = 0;
  if (!has) return 0;
  double sum = 0, sum2 = 0;
  if (p.nbrs.size() <= cx.exact_sum_count()) {
    // The same sums in integers (exact, see exact_sum_count): no conversion per neighbour, and
    // the additions' chain is not the floating-point latency that held up every event.
    uint64_t isum = 0, isum2 = 0;
    // Unrolled by two: this loop runs at nearly every event (-0.8% of a sphere decode's
    // instructions, callgrind).
#pragma GCC unroll 2
    for (NodeId x : p.nbrs) {
      const auto v = static_cast<uint64_t>(cx.cell(x).box.center2(cut.axis));
      isum += v;
      isum2 += v * v;
    }
    // Below 2^53, so converted as signed integers: the same doubles, without the unsigned
    // conversion's test of the top bit.
    sum = static_cast<double>(static_cast<int64_t>(isum));
    sum2 = static_cast<double>(static_cast<int64_t>(isum2));
  } else {
    for (NodeId x : p.nbrs) {
      const auto v = static_cast<double>(cx.cell(x).box.center2(cut.axis));
      sum += v;
      sum2 += v * v;
    }
  }
  const double k = static_cast<double>(p.nbrs.size());
  const double mean = sum / k;
  const uint32_t size = cx.cell(c).box.size(cut.axis);
  const double half = size;
  const double variance = std::max(0.0, sum2 / k - mean * mean);
  const double offset = mean - 2.0 * cut.position;
  if ((size & (size - 1)) == 0) {
    // A power of two (every cell of middle cuts): dividing by it is multiplying by its exact
    // reciprocal, the same result without two divisions' latency at the end of each event.
    const double inverse = bit_cast<double>(uint64_t{1023u - std::countr_zero(size)} << 52);  // 2^-j
    spread2 = variance * (inverse * inverse);
    return offset * inverse;
  }
  spread2 = variance / (half * half);
  return offset / half;
}

/// The deviation bucketed at {1/4, 1/2, 1, 2, 4}, from the variance (6 values): the number of
/// the edges 2^-4, 2^-2, 1, 2^2, 2^4 that are <= s2. The edges are powers of two, so s2 >= 2^k
/// exactly when s2's binary exponent is at least k, and the bucket is read off the exponent
/// bits: the same values as the five comparisons, in a third of the instructions (this runs at
/// every event). s2 is a clamped variance, finite and >= +0 (no sign bit); zero and subnormals
/// have exponent bits 0, below every edge.
inline int spread_bucket(double s2) {
  const int e = static_cast<int>(bit_cast<uint64_t>(s2) >> 52) - 1023;
  return std::clamp((e + 6) >> 1, 0, 5);
}

/// Where the neighbours of a multi-vertex cell lie from the cut, by |offset| at
/// {0.12, 0.35, 0.75, 1.5} (5 values): near it the surface likely crosses the cut.
inline int distance_bucket(double d) {
  const double a = std::fabs(d);
  return (a >= 0.12) + (a >= 0.35) + (a >= 0.75) + (a >= 1.5);
}

/// The cut of a cell that is not a unit cell (docs/FORMAT.md §5.1). With data-driven splits,
/// the encoder's choice is `symbol` (0..2 an axis, 3 the middle cut, when no plane was salient
/// enough) and `index` (1..voxels-1); the decoder ignores both. Nothing is coded where the
/// decoder can infer the middle cut: a single vertex, or a single voxel per axis (paper §3.1).
template <typename IO>
kdtree::Cut code_cut(IO& io, CutModels& m, const StreamHeader& h, const Cell& cell, int symbol, int index) {
  if (h.params.split != SplitMode::kData || !kdtree::data_cut_allowed(cell.count, h.vertex_count, h.params.data_share))
    return kdtree::middle_cut(cell.box);
  const auto vox = kdtree::voxels_per_axis(cell.box, cell.count, h.vertex_count, h.params.position_bits, h.params.nmax);
  if (vox[0] < 2 && vox[1] < 2 && vox[2] < 2) return kdtree::middle_cut(cell.box);
  io.category(CostPart::kPlanes);
  const auto s = static_cast<int>(io.tree(m.axis[cell.history], static_cast<uint32_t>(symbol)));
  if (s == 3) return kdtree::middle_cut(cell.box);
  if (vox[s] < 2) {
    io.fail("a data-driven cut on an axis without planes");
    return kdtree::middle_cut(cell.box);
  }
  const auto k = static_cast<int>(io.tree(m.index[vox[s]], static_cast<uint32_t>(index - 1))) + 1;
  if (k > vox[s] - 1) {
    io.fail("a data-driven plane index beyond the cell's planes");
    return kdtree::middle_cut(cell.box);
  }
  return {s, kdtree::plane_position(cell.box, s, vox[s], k)};
}

/// Codes n1, the count of the lower child, for a middle cut of a cell with n > 0 vertices.
template <typename IO>
uint32_t code_count(IO& io, GeometryModels& m, const Complex& cx, NodeId c, const kdtree::Cut& cut,
                    uint32_t n, uint32_t n1) {
  const Node& p = cx.node(c);
  io.category(CostPart::kGeometry);
  bool has = false;
  double spread = 0;
  const double d = neighbour_offset(cx, c, cut, has, spread);
  // Where the centroid interval (§5.7) lies: a single vertex on one side of the cut is known;
  // a narrow interval predicts the counts better than the neighbours do.
  CentroidHint hint;
  if (cx.has_centroids()) hint = centroid_hint(cx.centroid_on(c, cut.axis), cx.cell(c).box, cut.axis, cut.position);
  if (n == 1 && (hint.below || hint.above)) return hint.below ? 1 : 0;
  if (n == 1) {
    const int k = static_cast<int>(std::min<size_t>(p.nbrs.size(), 3));
    const int ctx = has ? 1 + ((k - 1) * kSpreadBuckets + spread_bucket(spread)) * kSignedBuckets + signed_bucket(d) : 0;
    return io.bit(m.single[ctx], n1 == 0) ? 0 : 1;
  }
  const int side = !has ? 3 : (d < -0.35 ? 0 : (d > 0.35 ? 2 : 1));
  const int nb = static_cast<int>(std::min<uint32_t>(n, 5)) - 2;
  // The lower child's share of the cell: 1/2 for middle cuts; a data-driven plane (paper §3.1)
  // can sit anywhere, and the counts follow the volumes.
  const kdtree::Box& box = cx.cell(c).box;
  const double frac = static_cast<double>(cut.position - box.lo[cut.axis]) / box.size(cut.axis);
  const int fb = frac < 0.3 ? 0 : (frac < 0.45 ? 1 : (frac <= 0.55 ? 2 : (frac <= 0.7 ? 3 : 4)));
  // Whether the surface leaves one child empty: unlikely when the neighbours lie near the cut,
  // or spread far along the axis (the surface runs along it, across the cut). Which child then
  // has them all follows the neighbours' offset, bucketed finely: with three sides, those
  // across the cut cost 0.93 bit per such event on the 1M-vertex sphere.
  const int empty_ctx = has ? distance_bucket(d) * kSpreadBuckets + spread_bucket(spread) : kEmptyNoNeighbours;
  const double near = std::fabs(hint.offset);
  const int hint_ctx = (near >= 0.05) + (near >= 0.1) + (near >= 0.2) + (near >= 0.3);
  BitModel& some = hint.narrow ? m.hint_some_empty[(fb * 4 + nb) * kHintDistances + hint_ctx]
                               : m.some_empty[(fb * 4 + nb) * kEmptyContexts + empty_ctx];
  if (io.bit(some, n1 == 0 || n1 == n)) {
    // A centroid on one side of the cut has vertices on that side: that child is the full one.
    if (hint.below || hint.above) return hint.below ? n : 0;
    BitModel& which = hint.narrow
                          ? m.hint_which_empty[signed_bucket(4 * hint.offset)]
                          : m.which_empty[fb * (kSignedBuckets + 1) + (has ? signed_bucket(d) : kSignedBuckets)];
    return io.bit(which, n1 == 0) ? 0 : n;
  }
  if (n == 2) return 1;
  const uint32_t span = n - 2;  // n1 - 1 lies in [0, span]
  // Where the neighbours lie says where the surface goes on: more of the cell's vertices are
  // on their side. A cell whose neighbours lie above is coded as the mirror image of one whose
  // neighbours lie below (the upper child's count under the cut's mirrored share), so the two
  // share their models: the sides alone split them too thinly for the smaller meshes.
  const bool mirror = side == 2;
  const int cs = mirror ? 0 : (side == 3 ? 2 : side);  // 0 a side, 1 across the cut, 2 none
  const uint32_t n_near = mirror ? n - n1 : n1;  // the count of the child on the neighbours' side
  // The share of the cell on the near side, and its bucket.
  const int fm = mirror ? kFractionBuckets - 1 - fb : fb;
  // With a narrow centroid interval, its expected share of the near side instead of the cut's.
  const double share_near = mirror ? 1.0 - hint.share : hint.share;
  const int sb =
      share_near < 0.3 ? 0 : (share_near < 0.45 ? 1 : (share_near <= 0.55 ? 2 : (share_near <= 0.7 ? 3 : 4)));
  uint32_t v;
  if (n <= kSmallCountMax) {
    const int ctx = ((hint.narrow ? sb : fm) * (kSmallCountMax - 2) + (n - 3)) * kCountSides + cs;
    v = io.tree(hint.narrow ? m.hint_small[ctx] : m.small[ctx], n_near - 1);
  } else {
    const double frac_near = mirror ? 1.0 - frac : frac;
    const uint32_t mid = hint.narrow ? static_cast<uint32_t>(std::floor(share_near * span + 0.5))
                         : fm == 2   ? span / 2
                                     : static_cast<uint32_t>(std::floor(frac_near * span + 0.5));
    const int log = std::bit_width(n);
    const int64_t delta =
        io.sgolomb((hint.narrow ? m.hint_large : m.large)[log * kCountSides + cs], int64_t{n_near - 1} - mid);
    const int64_t value = int64_t{mid} + delta;
    v = (value < 0 || value > span) ? span + 1 : static_cast<uint32_t>(value);
  }
  if (v > span) {
    io.fail("decoded count is larger than the cell's");
    return 1;
  }
  return mirror ? n - 1 - v : v + 1;
}

}  // namespace salient::codec
