// The property part of a split event (docs/FORMAT.md §5.6), shared by encoder and decoder like
// the geometry and connectivity coders of src/codec. For every component of every property, the
// first child's sum is coded as its offset from a prediction, within the range the two children
// can hold; the second child's sum is the rest, so it costs nothing.
//
// What the decoder knows when it reaches the properties of a split: the parent's sums, both
// children's counts and boxes, the neighbours' sums and boxes, and (connectivity comes first)
// which child each neighbour is joined to. Three predictions come from that:
//  - lean: a least-squares gradient of the component over the neighbours' means, evaluated
//    between the children's centres (G-PCC's predicting transform, on our cells);
//  - side: the neighbours joined to the first child only against those joined to the second;
//  - cross: for the second and later components of a property, the residuals already coded
//    for its earlier components (against the share, or against their lean), through a
//    regression of this component on them over the neighbours (the local correlation: along a
//    colormap or across a boundary between two colours, the components move together, each
//    with its own slope).
// lean and cross are added to the prediction at the weight (0, 1/2 or 1) with the best track
// record in their context, so that fields where they mislead (noise, steps) stop using them;
// lean, side and the neighbours' activity then select the first bins' context.
//
// Precision follows the level (issue 10, item 3): a coarse level needs its means to a fraction
// of a grid unit, not the exact sums. A split's residual is coded only to 2^shift
// (bitstream::sum_shift of the smaller child), and its low part waits: it comes first in the
// next property split of either child, which needs the exact sums (a "pending pair"). Until
// then both children stand for the middle of their ranges. The total is the same residual,
// coded in two parts, so the full decode stays exact and a flat field (residual 0) costs no
// more; what a prefix saves is the low parts of the splits at its finest level. With
// mean_slack 0 every shift is 0 and nothing waits.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "bitstream/header.h"
#include "complex/complex.h"
#include "entropy/binarization.h"
#include "properties/pending_pairs.h"
#include "salient/stream_info.h"

namespace salient::properties {

inline constexpr int kActivityBuckets = 8;  // 0..6 by octaves of h·σ, 7: no neighbour
inline constexpr int kLeanBuckets = 5;      // 0, 1..2, >= 3, -1..-2, <= -3
inline constexpr int kRecordCountBuckets = 4;
inline constexpr int kMovedBuckets = 5;
inline constexpr int kWeights = 3;  // lean is taken 0, 1/2 or 1 times
inline constexpr int kCrossChoices = 5;  // cross: none, or either form at 1/2 or 1
inline constexpr size_t kMaxComponents = 4;
static_assert(kLowContexts == 2 * kActivityBuckets * kLeanBuckets * kLeanBuckets);

/// The models of one property component.
struct ComponentModels {
  /// The first bins of the residual, by (activity, lean bucket, side bucket).
  std::array<entropy::BoundedSignedBins, kActivityBuckets * kLeanBuckets * kLeanBuckets> bins{};
  entropy::BoundedSignedGolomb deep;
  /// Track records: per context, the summed bit lengths of the errors each weight would have
  /// left. lean's by (count bucket, lean bucket), cross's by (count bucket, moved).
  std::array<std::array<uint64_t, kWeights>, kRecordCountBuckets * kLeanBuckets> lean_record{};
  std::array<std::array<uint64_t, kCrossChoices>, kRecordCountBuckets * kMovedBuckets> cross_record{};
};

/// What the neighbours say about one component of the event being coded.
struct ComponentForecast {
  int64_t lo = 0, hi = 0;  // the first child's possible sums
  int shift = 0;           // the low bits of the residual left for later (sum_shift)
  int64_t share = 0;       // the first child's sum if it averaged like the parent
  int64_t lean = 0;        // gradient prediction - share
  int64_t side = 0;        // side prediction - share
  int activity = 0;
  // accumulators over the neighbours (deviations from the parent's mean)
  double parent_mean = 0, dev_sum = 0, dev_sum2 = 0, side1 = 0, side2 = 0;
};

struct PropertyModels {
  std::vector<ComponentModels> component;

  // Scratch of one event, kept here so that events allocate nothing once it has grown.
  std::vector<ComponentForecast> forecast;
  std::vector<double> dev;     // [neighbour * stride + component]: its mean - the parent's
  std::vector<double> grad_b;  // [component * 3 + axis]: right-hand sides of the gradient fit
  struct RecordUpdate {
    uint64_t* record;
    int size;
    std::array<uint32_t, kCrossChoices> cost;
  };
  std::vector<RecordUpdate> pending;  // applied only once the event is whole
  PendingPairs pending_pairs;         // splits whose residuals' low parts are still to come

  void reset(const std::vector<PropertyDescriptor>& props) {
    size_t c = 0;
    for (const auto& p : props) c += p.components();
    component.assign(c, {});
    pending_pairs.reset(c);
  }
};

/// The sum the counts predict for the first child: round(sum * n1 / n).
inline uint64_t predicted_share(uint64_t sum, uint32_t n1, uint32_t n) {
  // 128 bits: sum * n1 can pass 2^64. (__extension__: GCC's and clang's type, which -Wpedantic flags.)
  __extension__ using Wide = unsigned __int128;
  const Wide num = static_cast<Wide>(sum) * n1 + n / 2;
  return static_cast<uint64_t>(num / n);
}

namespace detail {

inline int value_bucket(int64_t v) { return v == 0 ? 0 : (v > 0 ? (v <= 2 ? 1 : 2) : (v >= -2 ? 3 : 4)); }

/// round(x) (halves away from zero) clamped to [lo, hi]; NaN gives lo. |lo|, |hi| < 2^53.
inline int64_t clamp_round(double x, int64_t lo, int64_t hi) {
  if (!(x > static_cast<double>(lo))) return lo;
  if (!(x < static_cast<double>(hi))) return hi;
  // std::round without the library call: below 2^53 the fraction x - trunc(x) is exact.
  int64_t i = static_cast<int64_t>(x);
  const double frac = x - static_cast<double>(i);
  i += (frac >= 0.5) - (frac <= -0.5);
  return i;
}

/// std::round(x) (halves away from zero) without the library call, which ran at every split of
/// a stream with properties. Below 2^52 in magnitude the fraction x - trunc(x) is exact; from
/// 2^52 on every double is an integer already, and infinities and NaN stay as they are. (A
/// result of -0.0 comes out as +0.0; callers compare it with 0, where the two are equal.)
inline double round_half_away(double x) {
  if (!(std::fabs(x) < 4503599627370496.0)) return x;  // 2^52
  auto i = static_cast<int64_t>(x);
  const double frac = x - static_cast<double>(i);
  i += (frac >= 0.5) - (frac <= -0.5);
  return static_cast<double>(i);
}

/// v / 2 rounded away from zero.
inline int64_t half(int64_t v) { return v >= 0 ? (v + 1) / 2 : -((1 - v) / 2); }

/// The choice with the smallest record (the lowest on ties).
template <size_t N>
int best_choice(const std::array<uint64_t, N>& r) {
  size_t w = 0;
  for (size_t i = 1; i < N; ++i)
    if (r[i] < r[w]) w = i;
  return static_cast<int>(w);
}

/// The bit length of |a - b| >> shift: an error in the units the sum is coded in.
inline uint32_t error_bits(int64_t a, int64_t b, int shift) {
  const int64_t e = a - b;
  return static_cast<uint32_t>(std::bit_width(static_cast<uint64_t>(e < 0 ? -e : e) >> shift));
}

/// v / 2^shift rounded to nearest (halves up, an arithmetic shift): symmetric about zero, so a
/// small value either way falls in the zero bucket.
inline int64_t scaled(int64_t v, int shift) {
  return shift == 0 ? v : (v + (int64_t{1} << (shift - 1))) >> shift;
}

/// The slopes of component `j` of the property whose first component is `first` on its
/// components 0..j-1: least squares of the neighbours' deviations (normal equations with 1e-3
/// of their trace added to the diagonal, Gaussian elimination in index order). False, and no
/// slopes, when the neighbours do not vary.
inline bool cross_slopes(const double* dev, size_t stride, size_t nbrs, size_t first, size_t j,
                         std::array<double, kMaxComponents>& beta) {
  double a[kMaxComponents][kMaxComponents] = {};
  double b[kMaxComponents] = {};
  for (size_t x = 0; x < nbrs; ++x) {
    const double* dx = dev + x * stride + first;
    for (size_t u = 0; u < j; ++u) {
      for (size_t v = 0; v < j; ++v) a[u][v] += dx[u] * dx[v];
      b[u] += dx[u] * dx[j];
    }
  }
  double trace = 0;
  for (size_t u = 0; u < j; ++u) trace += a[u][u];
  if (!(trace > 0)) return false;
  for (size_t u = 0; u < j; ++u) a[u][u] += 1e-3 * trace + 1e-9;
  // The system is symmetric positive definite: elimination needs no pivoting.
  for (size_t u = 0; u < j; ++u)
    for (size_t v = u + 1; v < j; ++v) {
      const double f = a[v][u] / a[u][u];
      for (size_t w = u; w < j; ++w) a[v][w] -= f * a[u][w];
      b[v] -= f * b[u];
    }
  for (size_t u = j; u-- > 0;) {
    double s = b[u];
    for (size_t w = u + 1; w < j; ++w) s -= a[u][w] * beta[w];
    beta[u] = s / a[u][u];
  }
  return true;
}

inline double apply_slopes(const std::array<double, kMaxComponents>& beta, size_t j,
                           const std::array<int64_t, kMaxComponents>& residual) {
  double s = 0;
  for (size_t u = 0; u < j; ++u) s += beta[u] * static_cast<double>(residual[u]);
  return s;
}

}  // namespace detail

/// Fills `m.forecast` (one per component) and `m.dev` for a split of `c`. The gradient: a
/// linear fit of each component to the neighbours' cell means around the parent (least
/// squares, positions in 2x grid units), evaluated between the two children's centres; the
/// count share when there is nothing to fit. Plain double arithmetic in a fixed order: both
/// sides must round identically (docs/FORMAT.md §5).
inline void forecast_first_sums(PropertyModels& m, const complex::Complex& cx, complex::NodeId c,
                                const complex::SplitDecisions& d, const std::vector<PropertyDescriptor>& props,
                                const uint64_t* parent) {
  const size_t stride = cx.property_stride();
  m.forecast.assign(stride, {});
  if (stride == 0) return;
  const uint32_t n = d.n1 + d.n2;
  const complex::Node& p = cx.node(c);
  const size_t nbrs = p.nbrs.size();
  const auto pc = complex::center2(cx.cell(c).box), c1 = complex::center2(d.box1), c2 = complex::center2(d.box2);
  const double sep[3] = {c1[0] - c2[0], c1[1] - c2[1], c1[2] - c2[2]};
  const bool fit = (sep[0] != 0 || sep[1] != 0 || sep[2] != 0) && nbrs >= 3;
  // Normal equations of the fit: A g = b_k for every component k.
  double a[3][3] = {};
  m.grad_b.assign(3 * stride, 0.0);
  m.dev.resize(nbrs * stride);
  const double pn = static_cast<double>(n);
  // Sums stay far below 2^63 (counts times 2^24 at most): converting them as signed integers
  // gives the same doubles without the unsigned conversion's extra steps.
  auto real = [](uint64_t v) { return static_cast<double>(static_cast<int64_t>(v)); };
  for (size_t k = 0; k < stride; ++k) m.forecast[k].parent_mean = real(parent[k]) / pn;
  uint32_t count1 = 0, count2 = 0;  // neighbours joined to one child only
  for (size_t x = 0; x < nbrs; ++x) {
    const complex::NodeId id = p.nbrs[x];
    const auto px = complex::center2(cx.cell(id).box);
    const double dx[3] = {px[0] - pc[0], px[1] - pc[1], px[2] - pc[2]};
    if (fit)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) a[i][j] += dx[i] * dx[j];
    const uint8_t state = d.nbr_state[x];
    count1 += state == 1;
    count2 += state == 2;
    const double cnt = cx.cell(id).count;
    const uint64_t* sx = cx.sums(id);
    // The three arrays do not overlap: said with __restrict, each store to one no longer
    // makes the compiler reload the accumulators of the others (the same operations, in the
    // same order).
    ComponentForecast* __restrict forecast = m.forecast.data();
    double* __restrict dev = m.dev.data() + x * stride;
    double* __restrict grad_b = m.grad_b.data();
    for (size_t k = 0; k < stride; ++k) {
      ComponentForecast& f = forecast[k];
      const double dv = real(sx[k]) / cnt - f.parent_mean;
      dev[k] = dv;
      f.dev_sum += dv;
      f.dev_sum2 += dv * dv;
      if (state == 1) f.side1 += dv;
      if (state == 2) f.side2 += dv;
      if (fit)
        for (int i = 0; i < 3; ++i) grad_b[3 * k + i] += dx[i] * dv;
    }
  }
  const double reg = 1e-3 * (a[0][0] + a[1][1] + a[2][2]) + 1e-9;
  for (int i = 0; i < 3; ++i) a[i][i] += reg;
  const double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                     a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  const double h = static_cast<double>(d.n1) * static_cast<double>(d.n2) / pn;
  // Activity thresholds on (h·σ)^2: h·σ at 1/2, 1, 2, 4, 8 and 16.
  static constexpr double kActivity[] = {0.25, 1, 4, 16, 64, 256};
  size_t k = 0;
  for (const PropertyDescriptor& prop : props) {
    for (size_t j = 0; j < prop.components(); ++j, ++k) {
      ComponentForecast& f = m.forecast[k];
      f.shift = bitstream::sum_shift(std::min(d.n1, d.n2), prop.mean_slack);
      const uint64_t top = (uint64_t{1} << prop.bits[j]) - 1;
      const uint64_t lo = parent[k] > uint64_t{d.n2} * top ? parent[k] - uint64_t{d.n2} * top : 0;
      const uint64_t hi = std::min<uint64_t>(uint64_t{d.n1} * top, parent[k]);
      const uint64_t share = predicted_share(parent[k], d.n1, n);
      f.lo = static_cast<int64_t>(lo);
      f.hi = static_cast<int64_t>(hi);
      f.share = static_cast<int64_t>(share);
      uint64_t v = share;
      if (fit) {
        double delta = 0;  // predicted mean1 - mean2
        if (det > 0) {
          const double* bk = &m.grad_b[3 * k];
          // Cramer's rule.
          const double g0 = (bk[0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (bk[1] * a[2][2] - a[1][2] * bk[2]) +
                             a[0][2] * (bk[1] * a[2][1] - a[1][1] * bk[2])) / det;
          const double g1 = (a[0][0] * (bk[1] * a[2][2] - a[1][2] * bk[2]) - bk[0] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                             a[0][2] * (a[1][0] * bk[2] - bk[1] * a[2][0])) / det;
          const double g2 = (a[0][0] * (a[1][1] * bk[2] - bk[1] * a[2][1]) - a[0][1] * (a[1][0] * bk[2] - bk[1] * a[2][0]) +
                             bk[0] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])) / det;
          delta = g0 * sep[0] + g1 * sep[1] + g2 * sep[2];
        }
        const double mean1 = f.parent_mean + static_cast<double>(d.n2) / pn * delta;
        const double want = detail::round_half_away(mean1 * d.n1);
        v = want <= 0 ? 0 : (want >= 1.8e19 ? UINT64_MAX : static_cast<uint64_t>(want));
      }
      v = std::clamp(v, lo, std::max(lo, hi));
      f.lean = static_cast<int64_t>(v) - f.share;
      if (count1 > 0 && count2 > 0)
        f.side = detail::clamp_round(h * (f.side1 / count1 - f.side2 / count2), f.lo - f.share,
                                     std::max(f.lo, f.hi) - f.share);
      if (nbrs == 0) {
        f.activity = kActivityBuckets - 1;
      } else {
        // Spread of the neighbours' means and the parent's (deviation 0) about their mean.
        const double cnt = static_cast<double>(nbrs + 1);
        const double mean = f.dev_sum / cnt;
        // In the units the first child's sum is coded in.
        const double unit = static_cast<double>(uint64_t{1} << f.shift);
        const double spread = h * h * (f.dev_sum2 / cnt - mean * mean) / (unit * unit);
        f.activity = 0;
        for (double t : kActivity) f.activity += spread >= t;
      }
    }
  }
}

/// Out of line: where the compiler chose to inline it into the decoder's event, a decode took
/// 1.7% more instructions.
template <typename IO>
[[gnu::noinline]] void code_properties(IO& io, PropertyModels& m, const complex::Complex& cx, complex::NodeId c,
                     const std::vector<PropertyDescriptor>& props, complex::SplitDecisions& d) {
  m.pending_pairs.resolves = m.pending_pairs.new_pending = false;
  if (props.empty()) return;
  const size_t stride = cx.property_stride();
  d.sums1.resize(stride);  // the encoder's truth is in them already
  d.sums2.resize(stride);
  const uint64_t* parent = resolve_pending(io, m.pending_pairs, cx, c, props, d);
  if (!io.ok()) return;
  forecast_first_sums(m, cx, c, d, props, parent);
  const size_t nbrs = cx.node(c).nbrs.size();
  const int cb = std::min(static_cast<int>(std::bit_width(std::min(d.n1, d.n2))), kRecordCountBuckets - 1);
  std::vector<PendingPart>& new_parts = m.pending_pairs.new_parts;
  new_parts.assign(stride, {});
  m.pending.clear();
  size_t k = 0;
  for (size_t p = 0; p < props.size(); ++p) {
    io.category(property_category(p));
    const size_t first = k;
    // Residuals of this property's components so far: against the share, and against the
    // share plus the lean each took.
    std::array<int64_t, kMaxComponents> raw{}, after_lean{};
    int moved = 0;
    for (size_t j = 0; j < props[p].components(); ++j, ++k) {
      const ComponentForecast& f = m.forecast[k];
      ComponentModels& cm = m.component[k];
      if (f.lo > f.hi) {
        io.fail("a property sum larger than its cell can hold");
        return;
      }
      const int64_t rlo = f.lo - f.share, rhi = f.hi - f.share;
      if (rlo == rhi) {  // every value at 0 or at the top: nothing to code
        d.sums1[k] = static_cast<uint64_t>(f.lo);
        d.sums2[k] = parent[k] - d.sums1[k];
        new_parts[k] = {f.lo, 0, f.lo, f.hi, parent[k], 0, 0};  // exact: nothing waits
        raw[j] = after_lean[j] = 0;
        moved = 0;
        continue;
      }
      const int s = f.shift;
      const int lb = detail::value_bucket(detail::scaled(f.lean, s));
      auto& lean_record = cm.lean_record[static_cast<size_t>(cb * kLeanBuckets + lb)];
      const std::array<int64_t, kWeights> with_lean = {0, detail::half(f.lean), f.lean};
      const int64_t own = with_lean[static_cast<size_t>(detail::best_choice(lean_record))];
      int64_t pred = own;
      std::array<uint64_t, kCrossChoices>* cross_record = nullptr;
      std::array<int64_t, kCrossChoices> with_cross{};
      std::array<double, kMaxComponents> beta{};
      if (j > 0 && nbrs >= 2) {
        cross_record = &cm.cross_record[static_cast<size_t>(cb * kMovedBuckets + moved)];
        with_cross.fill(own);
        if (detail::cross_slopes(m.dev.data(), stride, nbrs, first, j, beta)) {
          const double x[2] = {detail::apply_slopes(beta, j, raw), detail::apply_slopes(beta, j, after_lean)};
          for (size_t i = 1; i < kCrossChoices; ++i)  // x[0] at 1/2 and 1, then x[1]
            with_cross[i] =
                detail::clamp_round(static_cast<double>(own) + (i % 2 ? 0.5 : 1.0) * x[(i - 1) / 2], rlo, rhi);
        }
        pred = with_cross[static_cast<size_t>(detail::best_choice(*cross_record))];
      }
      entropy::BoundedSignedBins& bins =
          cm.bins[static_cast<size_t>((f.activity * kLeanBuckets + lb) * kLeanBuckets +
                                      detail::value_bucket(detail::scaled(f.side, s)))];
      // The residual about the prediction, rounded to a multiple of 2^s: its high part now, its
      // low part with the pair's next split (resolve_pending). r is where it leaves the first
      // child: the middle of its range.
      const int64_t truth = static_cast<int64_t>(d.sums1[k]) - f.share - pred;
      const int64_t hlo = detail::scaled(rlo - pred, s), hhi = detail::scaled(rhi - pred, s);
      const int64_t high = io.bounded(cm.deep, bins, detail::scaled(truth, s), hlo, hhi);
      if (high < hlo || high > hhi) {
        io.fail("a property sum outside the values its children can hold");
        return;
      }
      const int64_t r = std::clamp(pred + high * (int64_t{1} << s), rlo, rhi);
      // With s = 0 the part holds the exact sum, for the pair's other components' sake.
      const int unscaled = (f.activity * kLeanBuckets + detail::value_bucket(f.lean)) * kLeanBuckets +
                           detail::value_bucket(f.side);
      new_parts[k] = {f.share + pred, high, f.lo, f.hi, parent[k], s, 2 * unscaled + (high == 0)};
      m.pending_pairs.new_pending = m.pending_pairs.new_pending || s > 0;
      d.sums1[k] = static_cast<uint64_t>(f.share + r);
      d.sums2[k] = parent[k] - d.sums1[k];
      PropertyModels::RecordUpdate u{lean_record.data(), kWeights, {}};
      for (size_t w = 0; w < kWeights; ++w) u.cost[w] = detail::error_bits(r, with_lean[w], s);
      m.pending.push_back(u);
      if (cross_record) {
        u = {cross_record->data(), kCrossChoices, {}};
        for (size_t w = 0; w < kCrossChoices; ++w) u.cost[w] = detail::error_bits(r, with_cross[w], s);
        m.pending.push_back(u);
      }
      raw[j] = r;
      after_lean[j] = r - own;
      const int64_t rq = detail::scaled(r, s);
      const uint64_t mag = static_cast<uint64_t>(rq < 0 ? -rq : rq);
      moved = mag == 0 ? 0 : (mag <= 2 ? 1 : 3) + (rq < 0 ? 1 : 0);
    }
  }
  // The records change only with an event the decoder keeps (one cut short by missing bytes
  // is decoded again; docs/FORMAT.md §4).
  if (!io.ok()) return;
  for (const auto& u : m.pending)
    for (int w = 0; w < u.size; ++w) u.record[w] += u.cost[static_cast<size_t>(w)];
}

}  // namespace salient::properties
