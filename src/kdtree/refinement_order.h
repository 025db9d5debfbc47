// The data-driven refinement order (docs/FORMAT.md §3.1), shared by encoder and decoder: a cell
// whose decoded property means differ from a neighbour's is split before cells of its size, so
// that colour borders and isotherms get their vertices at low rates (issue 10; where the
// vertices of a prefix go is decided by the order, not by the cut, which only places planes in
// the few largest cells). Only what the decoder has already decoded enters: the cells' exact
// count-weighted means. With the outline pushed (§6.1.2), the cells on an open boundary go
// ahead too (format 12): a silhouette's error is its cells' size.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "complex/complex.h"
#include "salient/stream_info.h"

namespace salient::kdtree {

/// The bucket of a squared length d2 >= 1 (docs/FORMAT.md §3): 4 per octave of d2, the two
/// bits after its leading one between. A box's bucket is that of its squared diagonal.
inline int squared_bucket(uint64_t d2) {
  const int e = std::bit_width(d2) - 1;
  const uint64_t quarter = e >= 2 ? d2 >> (e - 2) : d2 << (2 - e);  // the two bits after the leading one
  return 4 * e + static_cast<int>(quarter & 3);
}

class RefinementPriority {
 public:
  void reset(const StreamHeader& h) {
    scale_.clear();
    gain_ = h.params.order_gain;
    outline_ = h.params.outline != Outline::kKept;
    cell_boost_ = h.params.outline == Outline::kPushed ? kOutlineCellBoost : 0;
    contrast_ = false;
    enabled_ = outline_;
    if (h.params.order != RefinementOrder::kData) return;
    // A component's difference in 1/256 of its range, times the property's weight in
    // sixteenths, over the step: the boost. Divisions by powers of two, and one by the step,
    // are exact or correctly rounded everywhere, so every build agrees.
    for (const PropertyDescriptor& p : h.properties)
      for (uint8_t bits : p.bits) {
        const double range = static_cast<double>(uint64_t{1} << bits);
        scale_.push_back(p.order_weight * 16.0 / (range * h.params.order_step));
        contrast_ = contrast_ || p.order_weight > 0;
      }
    bend_ = h.params.order_bend / (16.0 * h.params.order_step);
    contrast_ = contrast_ || h.params.order_bend > 0;
    enabled_ = enabled_ || contrast_;
    // A power of two: the scaling is exact.
    reach_ = h.params.order_reach > 0 ? std::ldexp(1.0, h.params.position_bits - h.params.order_reach) : 0;
  }

  /// Buckets by which node `c`, of size bucket `bucket`, goes ahead of its size. With the data
  /// order: 0 for a single vertex (its properties are exact already), else from the largest
  /// contrast with a neighbour (summed over the components, in steps), up to the gain: the
  /// contrast itself (order_reach 0), or how far the bucket of a length of
  /// `contrast × 2^(B − order_reach)` grid units lies above the node's own. With the outline
  /// pushed, plus the outline's boost.
  int boost(const complex::Complex& cx, complex::NodeId c, int bucket) const {
    if (!enabled_) return 0;
    return (contrast_ ? contrast_boost(cx, c, bucket) : 0) + (outline_ ? outline_boost(cx, c) : 0);
  }
  bool enabled() const { return enabled_; }

 private:
  // Out of line: the traversal's push() must stay small enough to be inlined into the event
  // loops (docs/RESULTS.md §4, lossless size and speed).
  [[gnu::noinline]] int contrast_boost(const complex::Complex& cx, complex::NodeId c, int bucket) const {
    const double n = cx.cell(c).count;
    if (n < 2) return 0;
    const uint64_t* sc = cx.sums(c);
    double most = 0;
    const auto& nbrs = cx.node(c).nbrs;
    std::array<double, 3> mean{};
    for (complex::NodeId x : nbrs) {
      const double m = cx.cell(x).count;
      const uint64_t* sx = cx.sums(x);
      double contrast = 0;
      for (size_t k = 0; k < scale_.size(); ++k)
        contrast += std::abs(static_cast<double>(sc[k]) / n - static_cast<double>(sx[k]) / m) * scale_[k];
      most = std::max(most, contrast);
      for (int a = 0; a < 3; ++a) mean[a] += static_cast<double>(cx.cell(x).box.center2(a));
    }
    if (bend_ > 0 && !nbrs.empty()) {
      // The bend: the distance from the cell centre to its neighbours' mean centre, over the
      // cell's diagonal (both in 2x units), times 256: 0 on a flat, evenly split surface. Its
      // scale, 1/16 of the colours' (a bend of 1/16 diagonal is one bucket at weight 1 and the
      // default step), measured on fandisk and horse (docs/RESULTS.md §4).
      const complex::Box& box = cx.cell(c).box;
      double d2 = 0, diag2 = 0;
      for (int a = 0; a < 3; ++a) {
        const double off = static_cast<double>(box.center2(a)) - mean[a] / static_cast<double>(nbrs.size());
        d2 += off * off;
        diag2 += 4.0 * static_cast<double>(box.size(a)) * static_cast<double>(box.size(a));
      }
      most += std::sqrt(d2 / diag2) * 256.0 * bend_;
    }
    if (reach_ > 0) return reach_boost(most * reach_, bucket);
    return static_cast<int>(std::min<double>(gain_, most));
  }

  // With order_reach (format 10): a cell goes where a cell of its contrast's reach would. Its
  // error in the field is about the contrast, its error in the surface about its size, and the
  // larger of the two is refined first. Against the contrast's own boost (order_reach 0), heat
  // fields on five more shared meshes and two simulation fields lost 12.6% of their field error
  // against middle cuts on average, where they lost 8.7%; on colours, whose borders are jumps
  // rather than slopes, ΔE fell less (docs/RESULTS.md §4): the encoder takes it for scalar
  // fields only.
  int reach_boost(double length, int bucket) const {
    const double squared = length * length;
    if (!(squared >= 1.0)) return 0;
    constexpr double kTop = 0x1p62;
    const uint64_t d2 = squared >= kTop ? uint64_t{1} << 62 : static_cast<uint64_t>(squared);
    return std::clamp(squared_bucket(d2) - bucket, 0, gain_);
  }

  // The outline's boost (format 12): a node with fewer triangle records than neighbours (an
  // open fan: a vertex on a manifold's boundary has one triangle fewer than edges; inside, as
  // many) goes 32 buckets (four halvings of its box's diagonal) ahead when it holds a single
  // vertex, 4 otherwise (0 with Outline::kThin). The outline is what a rendered view of an open surface shows most:
  // swirl_colorgradient's 2 bpv level with its outline's nodes moved onto the input's outline
  // rendered at SSIM 0.979 instead of 0.932. A single vertex's bits only narrow its box, which
  // is cheap, and put the outline where it is; new vertices along the outline cost what the
  // interior then lacks: boosting every outline cell by 8 to 24 cost frag_115's ΔE 5–22% and
  // color.ply's 11–49% (docs/RESULTS.md §4); on color.ply, a sixth of whose vertices are on the
  // outline, 4 still cost 7% where single vertices alone cost 1%. Counting each edge's records instead cost 50% of
  // frag_115's decode; the two sizes are at hand.
  static constexpr int kOutlineVertexBoost = 32;
  static constexpr int kOutlineCellBoost = 4;
  int outline_boost(const complex::Complex& cx, complex::NodeId c) const {
    const complex::Node& node = cx.node(c);
    if (node.tris.size() >= node.nbrs.size()) return 0;
    return cx.cell(c).count == 1 ? kOutlineVertexBoost : cell_boost_;
  }

  bool enabled_ = false;   // any boost
  bool contrast_ = false;  // the data order's
  bool outline_ = false;   // the outline's
  int cell_boost_ = 0;     // the outline's, for a cell of two vertices or more
  int gain_ = 0;
  std::vector<double> scale_;  // per property component
  double bend_ = 0;            // order_bend / (16 × order_step)
  double reach_ = 0;           // 2^(B − order_reach), or 0
};

}  // namespace salient::kdtree
