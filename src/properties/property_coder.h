// The property part of a split event (docs/FORMAT.md §5.5), shared by encoder and decoder like
// the rest of src/codec/event_coder.h. For every component of every property, the first
// child's sum is coded as its offset from the share the counts predict (n1 / n of the
// parent's sum); the second child's sum is the rest, so it costs nothing (codec brief §5).
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <vector>

#include "codec/complex.h"
#include "codec/split_models.h"
#include "entropy/binarization.h"
#include "salient/stream_info.h"

namespace salient::properties {

inline constexpr int kCountBuckets = 8;
inline constexpr int kGradientBuckets = 5;

/// Per component: by the smaller child's count (bit length, capped), by how far and which way
/// the previous component of the same property moved (0, small or large, either sign), and by what the neighbours' gradient
/// says about the offset (none, small or large, either sign).
struct PropertyModels {
  std::vector<std::array<std::array<std::array<entropy::SignedGolombModel, kGradientBuckets>, 5>, kCountBuckets>> residual;

  void reset(const std::vector<PropertyDescriptor>& props) {
    size_t c = 0;
    for (const auto& p : props) c += p.components();
    residual.assign(c, {});
  }
};

/// The sum the counts predict for the first child: round(sum * n1 / n).
inline uint64_t predicted_share(uint64_t sum, uint32_t n1, uint32_t n) {
  const unsigned __int128 num = static_cast<unsigned __int128>(sum) * n1 + n / 2;
  return static_cast<uint64_t>(num / n);
}

/// Predicted first-child sums from the neighbours (the G-PCC predicting-transform idea): a
/// linear gradient of each component fitted to the neighbours' cell means around the parent
/// (least squares, positions in 2x grid units), evaluated between the two children's centres.
/// Falls back to the count share when there is nothing to fit. Written in plain double
/// arithmetic in a fixed order: both sides must round identically (docs/FORMAT.md §5).
inline void predict_first_sums(const codec::Complex& cx, codec::NodeId c, const codec::SplitDecisions& d,
                               const std::vector<PropertyDescriptor>& props, std::vector<uint64_t>& pred) {
  const size_t stride = cx.property_stride();
  pred.resize(stride);
  if (stride == 0) return;
  const uint64_t* parent = cx.sums(c);
  const uint32_t n = d.n1 + d.n2;
  const codec::Node& p = cx.node(c);
  const auto pc = codec::center2(cx.cell(c).box), c1 = codec::center2(d.box1), c2 = codec::center2(d.box2);
  const double sep[3] = {c1[0] - c2[0], c1[1] - c2[1], c1[2] - c2[2]};
  const bool apart = sep[0] != 0 || sep[1] != 0 || sep[2] != 0;
  // Normal equations of the fit: A g = b_k for every component k.
  double a[3][3] = {};
  thread_local std::vector<double> b;
  b.assign(3 * stride, 0.0);
  const double pn = static_cast<double>(n);
  if (apart && p.nbrs.size() >= 3) {
    for (codec::NodeId x : p.nbrs) {
      const auto px = codec::center2(cx.cell(x).box);
      const double dx[3] = {px[0] - pc[0], px[1] - pc[1], px[2] - pc[2]};
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) a[i][j] += dx[i] * dx[j];
      const double cnt = cx.cell(x).count;
      const uint64_t* sx = cx.sums(x);
      for (size_t k = 0; k < stride; ++k) {
        const double dv = static_cast<double>(sx[k]) / cnt - static_cast<double>(parent[k]) / pn;
        for (int i = 0; i < 3; ++i) b[3 * k + i] += dx[i] * dv;
      }
    }
  }
  const double reg = 1e-3 * (a[0][0] + a[1][1] + a[2][2]) + 1e-9;
  for (int i = 0; i < 3; ++i) a[i][i] += reg;
  const double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                     a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  size_t k = 0;
  for (const PropertyDescriptor& prop : props) {
    for (size_t j = 0; j < prop.components(); ++j, ++k) {
      const uint64_t top = (uint64_t{1} << prop.bits[j]) - 1;
      const uint64_t lo = parent[k] > uint64_t{d.n2} * top ? parent[k] - uint64_t{d.n2} * top : 0;
      const uint64_t hi = std::min<uint64_t>(uint64_t{d.n1} * top, parent[k]);
      double delta = 0;  // predicted mean1 - mean2
      if (apart && p.nbrs.size() >= 3 && det > 0) {
        const double* bk = &b[3 * k];
        // Cramer's rule.
        const double g0 = (bk[0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (bk[1] * a[2][2] - a[1][2] * bk[2]) +
                           a[0][2] * (bk[1] * a[2][1] - a[1][1] * bk[2])) / det;
        const double g1 = (a[0][0] * (bk[1] * a[2][2] - a[1][2] * bk[2]) - bk[0] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                           a[0][2] * (a[1][0] * bk[2] - bk[1] * a[2][0])) / det;
        const double g2 = (a[0][0] * (a[1][1] * bk[2] - bk[1] * a[2][1]) - a[0][1] * (a[1][0] * bk[2] - bk[1] * a[2][0]) +
                           bk[0] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])) / det;
        delta = g0 * sep[0] + g1 * sep[1] + g2 * sep[2];
      }
      const double mean1 = static_cast<double>(parent[k]) / pn + static_cast<double>(d.n2) / pn * delta;
      const double want = std::round(mean1 * d.n1);
      uint64_t v = want <= 0 ? 0 : (want >= 1.8e19 ? UINT64_MAX : static_cast<uint64_t>(want));
      if (!(apart && p.nbrs.size() >= 3)) v = predicted_share(parent[k], d.n1, n);
      pred[k] = std::clamp(v, lo, std::max(lo, hi));
    }
  }
}

template <typename IO>
void code_properties(IO& io, PropertyModels& m, const codec::Complex& cx, codec::NodeId c,
                     const std::vector<PropertyDescriptor>& props, codec::SplitDecisions& d) {
  if (props.empty()) return;
  const uint64_t* parent = cx.sums(c);
  const uint32_t n = d.n1 + d.n2;
  thread_local std::vector<uint64_t> predicted;
  predict_first_sums(cx, c, d, props, predicted);
  // The residual is coded against the count share; the gradient's prediction selects the
  // context, so flat regions (gradient 0) and ramps (signed) learn apart.
  const int bucket = std::min(static_cast<int>(std::bit_width(std::min(d.n1, d.n2))), kCountBuckets - 1);
  d.sums1.resize(cx.property_stride());
  size_t k = 0;
  for (size_t p = 0; p < props.size(); ++p) {
    io.category(property_category(p));
    int moved = 0;

    for (size_t j = 0; j < props[p].components(); ++j, ++k) {
      const uint64_t top = (uint64_t{1} << props[p].bits[j]) - 1;
      const uint64_t pred = predicted_share(parent[k], d.n1, n);
      const int64_t lean = static_cast<int64_t>(predicted[k] - pred);
      const int g = lean == 0 ? 0 : (lean > 0 ? (lean <= 2 ? 1 : 2) : (lean >= -2 ? 3 : 4));
      const int64_t r = io.sgolomb(m.residual[k][bucket][moved][g], static_cast<int64_t>(d.sums1[k] - pred));
      const uint64_t v = pred + static_cast<uint64_t>(r);  // wraps for r < 0, checked below
      if ((r < 0 && static_cast<uint64_t>(-r) > pred) || v > uint64_t{d.n1} * top || parent[k] - v > uint64_t{d.n2} * top ||
          v > parent[k]) {
        io.fail("a property sum outside the values its children can hold");
        return;
      }
      d.sums1[k] = v;
      const uint64_t mag = static_cast<uint64_t>(r < 0 ? -r : r);
      moved = mag == 0 ? 0 : (mag <= 2 ? 1 : 3) + (r < 0 ? 1 : 0);
    }
  }
}

}  // namespace salient::properties
