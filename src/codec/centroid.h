// Coded centroids of coarse cells (docs/FORMAT.md §5.7), written once for both sides like the
// other coding units (geometry_coder.h describes the symbol port `IO`).
//
// Placement (§6.1) guesses where a coarse node's vertices are from its neighbours alone, and
// the guess draws convex extremities and borders in (issue 10, item 1: Hausdorff +20–50% over
// the cell centres). Here the encoder spends a few bits on the cells that stand for many
// vertices: the centroid of their vertices, to one of 2^bits slots per axis of the cell. Every
// node also keeps an interval per axis that surely holds its centroid, derived for free from
// its parent's and its sibling's: n·P = n1·C1 + n2·C2, the way the property sums are (§5.6).
// A coded slot narrows that interval; placement draws the node inside it.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

#include "codec/placement.h"
#include "complex/complex.h"
#include "entropy/binarization.h"
#include "salient/stream_info.h"

namespace salient::codec {

using complex::Box;
using complex::CentroidBox;

/// The centres of the first and last grid points of a box along axis `a`, in the units of a
/// centroid interval (2x grid units times kPlacementScale, §6.1): where any vertex of it can be.
inline int64_t first_point(const Box& b, int a) { return (2 * int64_t{b.lo[a]} + 1) * kPlacementScale; }
inline int64_t last_point(const Box& b, int a) { return (2 * int64_t{b.hi[a]} - 1) * kPlacementScale; }

/// The interval of a node known only by its box.
inline CentroidBox box_range(const Box& b) {
  CentroidBox r;
  for (int a = 0; a < 3; ++a) {
    r.lo[a] = first_point(b, a);
    r.hi[a] = last_point(b, a);
  }
  return r;
}

/// Contexts of the slot residual: the child (1, 2) by whether the axis is the cut's, and for
/// the zero, sign and first bucket bins also by how many slots the interval allows (2, 3–4, 5+).
/// The cut axis is apart: there the parent's centroid says little about a child's.
inline constexpr int kCentroidKinds = 4;
inline constexpr int kCentroidWidths = 3;
struct CentroidModels {
  std::array<entropy::BoundedSignedGolomb, kCentroidKinds> golomb{};
  std::array<entropy::BoundedSignedBins, kCentroidKinds * kCentroidWidths> bins{};
};

/// What a node's centroid interval (§5.7) says about a cut of its cell on `axis` at `position`
/// (docs/FORMAT.md §5.2), for the count coder: `below` / `above` when the whole interval lies
/// on one side of the cut (for a single vertex, its side; for more, that child is not empty);
/// `narrow` when the interval spans at most a quarter of the cell, with `offset`, its middle
/// from the cut in cell sizes, and `share`, the first child's expected share of the vertices:
/// with each child's vertices spread evenly over its slab, a cut at fraction t puts the
/// centroid at f = (1 + t) / 2 − s / 2, so s = 1 + t − 2f.
struct CentroidHint {
  bool below = false, above = false, narrow = false;
  double offset = 0, share = 0.5;
};
inline CentroidHint centroid_hint(std::array<int64_t, 2> interval, const Box& box, int axis, uint32_t position) {
  CentroidHint h;
  const auto [lo, hi] = interval;
  const int64_t cut = 2 * int64_t{position} * kPlacementScale;
  h.below = hi < cut;
  h.above = lo > cut;
  const int64_t size = 2 * int64_t{box.size(axis)} * kPlacementScale;
  const int64_t width = hi - lo;
  h.narrow = 4 * width <= size;
  if (!h.narrow) return h;
  const int64_t mid = lo + width / 2;
  const double f = static_cast<double>(mid - 2 * int64_t{box.lo[axis]} * kPlacementScale) / static_cast<double>(size);
  const double t = static_cast<double>(position - box.lo[axis]) / static_cast<double>(box.size(axis));
  h.offset = f - t;
  h.share = std::clamp(1.0 + t - 2.0 * f, 0.0, 1.0);
  return h;
}

namespace centroid_detail {
__extension__ using Wide = __int128;  // n × a coordinate passes 2^64 (GCC's and clang's type)
template <typename T>
T floor_div(T a, T b) {
  return a / b - ((a % b != 0) && ((a < 0) != (b < 0)));
}
template <typename T>
T ceil_div(T a, T b) {
  return -floor_div<T>(-a, b);
}
/// Below this many vertices n × a coordinate (at most 2 × 2^30 × 256 = 2^39, §6.1) stays below
/// 2^61, and 64-bit arithmetic is exact: a 128-bit division is a library call (__divmodti4),
/// which took 2.4% of a decode's instructions.
inline constexpr uint32_t kNarrowCount = uint32_t{1} << 22;
}  // namespace centroid_detail

/// The interval of child k's centroid, on axis `a`, that the parent's interval `p` (n vertices)
/// and the sibling's `o` (its `no` vertices) leave for the `nk` vertices of child k within the
/// points of `box`: C_k = (n·P − no·O) / nk. Empty (lo > hi) only in corrupt data.
inline void derive_interval(const CentroidBox& p, const CentroidBox& o, uint32_t nk, uint32_t no, const Box& box, int a,
                            int64_t& lo, int64_t& hi) {
  using centroid_detail::Wide;
  // Rounded outwards: the centroid is a rational, not a grid value.
  if (uint64_t{nk} + no < centroid_detail::kNarrowCount) {
    const int64_t n = int64_t{nk} + no;
    lo = std::max(centroid_detail::floor_div<int64_t>(n * p.lo[a] - int64_t{no} * o.hi[a], nk), first_point(box, a));
    hi = std::min(centroid_detail::ceil_div<int64_t>(n * p.hi[a] - int64_t{no} * o.lo[a], nk), last_point(box, a));
    return;
  }
  const Wide n = Wide{nk} + no;
  const Wide l = centroid_detail::floor_div<Wide>(n * p.lo[a] - Wide{no} * o.hi[a], nk);
  const Wide h = centroid_detail::ceil_div<Wide>(n * p.hi[a] - Wide{no} * o.lo[a], nk);
  lo = static_cast<int64_t>(std::max<Wide>(l, first_point(box, a)));
  hi = static_cast<int64_t>(std::min<Wide>(h, last_point(box, a)));
}

/// The encoder's truth: the slot of the centroid of `count` vertices whose coordinates, in 2x
/// grid units (2q + 1), sum to `sum`, among the 2^bits slots of the box on axis `a`.
inline int64_t centroid_slot(uint64_t sum, uint32_t count, const Box& box, int a, int bits) {
  using centroid_detail::Wide;
  const Wide num = (Wide{sum} - Wide{count} * 2 * box.lo[a]) << bits;
  const Wide s = num / (Wide{count} * 2 * box.size(a));
  return static_cast<int64_t>(std::clamp<Wide>(s, 0, (Wide{1} << bits) - 1));
}

/// Codes the centroid intervals of the two children of a split of `c` into d.centroid1 and
/// d.centroid2 (docs/FORMAT.md §5.7). The encoder's truth is
/// d.position_sum1 and d.position_sum2. Nothing is written when the stream has no centroids.
/// Called between the connectivity and the properties (event.h says why).
template <typename IO>
void code_centroids(IO& io, CentroidModels& m, const StreamHeader& h, const complex::Complex& cx, complex::NodeId c,
                    int cut_axis, complex::SplitDecisions& d) {
  if (!cx.has_centroids()) return;
  io.category(CostPart::kGeometry);
  const CentroidBox parent = cx.centroid(c);
  const int bits = h.params.centroid_bits;
  const CentroidBox sibling2 = box_range(d.box2);  // all child 1 knows of child 2 when it is coded
  for (int k = 1; k <= 2; ++k) {
    const Box& box = k == 1 ? d.box1 : d.box2;
    const uint32_t nk = k == 1 ? d.n1 : d.n2, no = k == 1 ? d.n2 : d.n1;
    const CentroidBox& other = k == 1 ? sibling2 : d.centroid1;
    CentroidBox& out = k == 1 ? d.centroid1 : d.centroid2;
    const bool coded = nk >= h.params.centroid_threshold && !box.is_unit();
    (k == 1 ? d.known1 : d.known2) = coded || box.is_unit();
    for (int a = 0; a < 3; ++a) {
      int64_t lo, hi;
      derive_interval(parent, other, nk, no, box, a, lo, hi);
      if (lo > hi) {
        io.fail("a centroid outside its cell");
        lo = first_point(box, a);
        hi = last_point(box, a);
      }
      out.lo[a] = lo;
      out.hi[a] = hi;
      if (!coded) continue;
      // 2^bits slots of width w over [2 lo, 2 hi] × kPlacementScale: w is an integer (bits <= 8
      // and the scale is 256 × 2), and slot j is [base + j w, base + (j + 1) w].
      const int64_t base = 2 * int64_t{box.lo[a]} * kPlacementScale;
      const int64_t w = (2 * int64_t{box.size(a)} * kPlacementScale) >> bits;
      const int64_t top = (int64_t{1} << bits) - 1;
      const int64_t jlo = std::min((lo - base) / w, top), jhi = std::min((hi - base) / w, top);
      if (jlo == jhi) {  // the interval lies in one slot: nothing to code
        continue;
      }
      // Predicted from the interval's middle on the cut axis; on the others the child's centroid
      // is most likely level with the parent's.
      const int64_t mid =
          a == cut_axis ? lo + (hi - lo) / 2 : std::clamp(parent.lo[a] + (parent.hi[a] - parent.lo[a]) / 2, lo, hi);
      const int64_t pred = std::clamp((mid - base) / w, jlo, jhi);
      const int kind = (k - 1) * 2 + (a == cut_axis);
      const int64_t span = jhi - jlo + 1;
      const int width = span <= 2 ? 0 : (span <= 4 ? 1 : 2);
      const int64_t truth = centroid_slot(k == 1 ? d.position_sum1[a] : d.position_sum2[a], nk, box, a, bits);
      const int64_t j = pred + io.bounded(m.golomb[kind], m.bins[kind * kCentroidWidths + width], truth - pred,
                                          jlo - pred, jhi - pred);
      if (j < jlo || j > jhi) {
        io.fail("a centroid slot outside its interval");
        continue;
      }
      out.lo[a] = std::max(lo, base + j * w);
      out.hi[a] = std::min(hi, base + (j + 1) * w);
    }
  }
}

}  // namespace salient::codec
