// Outline points (docs/FORMAT.md §5.8), written once for both sides like the other coding units
// (geometry_coder.h describes the symbol port `IO`).
//
// A coarse node on an open boundary stands for a patch whose outer row is the outline, and
// nothing the decoder has tells where in its cell that row runs: drawn from its centroid, or
// pushed out by a guess (§6.1.2), swirl_colorgradient's outline came out rounded and flared
// (Hausdorff 20 times the simplifier's at 2 bpv). With an oracle that gave each such node the
// mean of its outline vertices to 3 bits per axis of its cell, its SSIM at 2 / 4 bpv went from
// 0.946 / 0.968 to 0.964 / 0.975, and RMS fell by 16–51% (docs/RESULTS.md §4). Here the encoder
// codes that mean for the children that hold outline vertices: a flag per child (only below a
// node that holds some), then a slot per axis predicted from the parent's point.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

#include "codec/centroid.h"
#include "complex/complex.h"
#include "entropy/binarization.h"
#include "entropy/bit_model.h"
#include "salient/stream_info.h"

namespace salient::codec {

/// The flag's contexts: child 1; child 2 beside a child 1 of one vertex (or a unit cell), which
/// codes no flag; child 2 beside a flagged child 1. The slot residual's, as a centroid's (§5.7):
/// the child by whether the axis is the cut's, and the zero, sign and first bucket bins also by
/// the slots allowed.
inline constexpr int kOutlineFlagContexts = 3;
struct OutlinePointModels {
  std::array<entropy::BitModel, kOutlineFlagContexts> holds{};
  CentroidModels slot;
};

/// Whether a child of `count` vertices in `box` may hold an outline point: one vertex is its own
/// point, and a unit cell never moves.
inline bool outline_point_eligible(uint32_t count, const Box& box) { return count >= 2 && !box.is_unit(); }

/// Codes d.outline1 / d.outline2 and their intervals d.outline_point1 / d.outline_point2 for a
/// split of `c` (docs/FORMAT.md §5.8). The encoder's truth is d.outline_count1 / 2 and
/// d.outline_sum1 / 2. Nothing is written unless `c` holds an outline point.
template <typename IO>
void code_outline_points(IO& io, OutlinePointModels& m, const StreamHeader& h, const complex::Complex& cx,
                         complex::NodeId c, int cut_axis, complex::SplitDecisions& d) {
  d.outline1 = d.outline2 = false;
  const CentroidBox* parent = cx.outline_points().find(c);
  if (parent == nullptr) return;
  io.category(CostPart::kGeometry);
  const int bits = h.params.outline_bits;
  const bool eligible1 = outline_point_eligible(d.n1, d.box1), eligible2 = outline_point_eligible(d.n2, d.box2);
  if (eligible1) d.outline1 = io.bit(m.holds[0], d.outline_count1 > 0) != 0;
  if (eligible2) {
    // Beside a child 1 that could hold a point and does not, child 2 holds the parent's.
    if (eligible1 && !d.outline1)
      d.outline2 = true;
    else
      d.outline2 = io.bit(m.holds[eligible1 ? 2 : 1], d.outline_count2 > 0) != 0;
  }
  for (int k = 1; k <= 2; ++k) {
    if (!(k == 1 ? d.outline1 : d.outline2)) continue;
    const Box& box = k == 1 ? d.box1 : d.box2;
    CentroidBox& out = k == 1 ? d.outline_point1 : d.outline_point2;
    for (int a = 0; a < 3; ++a) {
      const int64_t lo = first_point(box, a), hi = last_point(box, a);
      out.lo[a] = lo;
      out.hi[a] = hi;
      // The slots of §5.7 over the child's box.
      const int64_t base = 2 * int64_t{box.lo[a]} * kPlacementScale;
      const int64_t w = (2 * int64_t{box.size(a)} * kPlacementScale) >> bits;
      const int64_t top = (int64_t{1} << bits) - 1;
      const int64_t jlo = std::min((lo - base) / w, top), jhi = std::min((hi - base) / w, top);
      if (jlo == jhi) continue;
      // A child's outline runs on from its parent's: predicted at the parent's point, kept to the box.
      const int64_t mid = std::clamp(parent->lo[a] + (parent->hi[a] - parent->lo[a]) / 2, lo, hi);
      const int64_t pred = std::clamp((mid - base) / w, jlo, jhi);
      const int kind = (k - 1) * 2 + (a == cut_axis);
      const int64_t span = jhi - jlo + 1;
      const int width = span <= 2 ? 0 : (span <= 4 ? 1 : 2);
      const uint32_t count = k == 1 ? d.outline_count1 : d.outline_count2;
      const int64_t truth =
          count == 0 ? pred : centroid_slot(k == 1 ? d.outline_sum1[a] : d.outline_sum2[a], count, box, a, bits);
      const int64_t j = pred + io.bounded(m.slot.golomb[kind], m.slot.bins[kind * kCentroidWidths + width],
                                          std::clamp(truth, jlo, jhi) - pred, jlo - pred, jhi - pred);
      if (j < jlo || j > jhi) {
        io.fail("an outline slot outside its cell");
        continue;
      }
      out.lo[a] = std::max(lo, base + j * w);
      out.hi[a] = std::min(hi, base + (j + 1) * w);
    }
  }
}

/// After the split of `c` into `c` and `c2` is applied: the children's outline points.
inline void apply_outline_points(complex::Complex& cx, complex::NodeId c, complex::NodeId c2,
                                 const complex::SplitDecisions& d) {
  complex::OutlinePoints& points = cx.outline_points();
  if (!points.enabled()) return;
  if (d.outline1)
    points.set(c, d.outline_point1);
  else
    points.erase(c);
  if (d.outline2) points.set(c2, d.outline_point2);
}

}  // namespace salient::codec
