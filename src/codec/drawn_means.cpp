#include "codec/drawn_means.h"

#include <algorithm>

#include "codec/placement.h"

namespace salient::codec {

namespace {

// The ridge added to the normal equations, as a share of their trace: a node whose neighbours
// lie nearly in one plane (any surface) gets no gradient across it.
constexpr double kRidge = 0.01;
// The share of the gradient's move that is made. The node's start is not its centroid either;
// over bench/rd_claim.sh, 11/16 of the move gave ΔE ×0.86 on the smooth fields where the whole
// gave ×0.87 and half ×0.88 (docs/RESULTS.md §4). Exact in binary64.
constexpr double kShare = 11.0 / 16;

/// Where a node's means are taken to lie: where placement starts it (§6.1), the middle of its
/// centroid's interval, or its cell's centre without centroids.
std::array<double, 3> start_of(const complex::Complex& cx, complex::NodeId id) {
  std::array<double, 3> s;
  for (int a = 0; a < 3; ++a) {
    if (cx.has_centroids()) {
      const auto r = cx.centroid_on(id, a);
      s[a] = static_cast<double>(r[0] + (r[1] - r[0]) / 2);
    } else {
      s[a] = static_cast<double>(cx.cell(id).box.center2(a) * kPlacementScale);
    }
  }
  return s;
}

}  // namespace

bool NeighbourFit::invert() {
  const double trace = m_[0][0] + m_[1][1] + m_[2][2];
  if (!(trace > 0)) return false;
  for (int a = 0; a < 3; ++a) m_[a][a] += kRidge * trace;
  // The inverse by cofactors (the matrix is symmetric and, with the ridge, positive definite
  // unless rounding says otherwise).
  const double det = m_[0][0] * (m_[1][1] * m_[2][2] - m_[1][2] * m_[2][1]) -
                     m_[0][1] * (m_[1][0] * m_[2][2] - m_[1][2] * m_[2][0]) +
                     m_[0][2] * (m_[1][0] * m_[2][1] - m_[1][1] * m_[2][0]);
  if (!(det > 0)) return false;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      const int r1 = (c + 1) % 3, r2 = (c + 2) % 3, c1 = (r + 1) % 3, c2 = (r + 2) % 3;
      inverse_[r][c] = (m_[r1][c1] * m_[r2][c2] - m_[r1][c2] * m_[r2][c1]) / det;
    }
  return true;
}

void draw_means_at_place(const complex::Complex& cx, std::span<const int64_t> placed, size_t comps,
                         std::vector<double>& means) {
  const size_t n = cx.node_count();
  std::vector<double> out(means);
  NeighbourFit fit;
  const auto start = [&](complex::NodeId x) { return start_of(cx, x); };
  for (size_t i = 0; i < n; ++i) {
    const auto id = complex::NodeId(static_cast<uint32_t>(i));
    if (cx.cell(id).box.is_unit()) continue;  // a grid point is drawn where its vertex is
    if (!fit.fit(cx, id, start)) continue;
    const auto& nbrs = cx.node(id).nbrs;
    const std::array<double, 3> own = start_of(cx, id);
    std::array<double, 3> way;
    for (int a = 0; a < 3; ++a) way[a] = static_cast<double>(placed[3 * i + a]) - own[a];
    for (size_t j = 0; j < comps; ++j) {
      const double mine = means[i * comps + j];
      const auto dev = [&](size_t k) { return means[nbrs[k].value * comps + j] - mine; };
      const std::array<double, 3> g = fit.gradient(dev);
      // How much of the neighbours' spread the gradient explains (R²): a noisy field (an RGB-D
      // scan's colours) or a sharp border explains little, and moves little; squared, since at
      // R² itself frag_115 and monkey2 lost 10% of ΔE (docs/RESULTS.md §4).
      double lo = mine, hi = mine, total = 0, residual = 0;
      for (size_t k = 0; k < nbrs.size(); ++k) {
        const double v = dev(k);
        const auto& d = fit.offsets()[k];
        const double f = g[0] * d[0] + g[1] * d[1] + g[2] * d[2];
        lo = std::min(lo, means[nbrs[k].value * comps + j]);
        hi = std::max(hi, means[nbrs[k].value * comps + j]);
        total += v * v;
        residual += (v - f) * (v - f);
      }
      if (!(total > 0)) continue;
      const double explained = std::max(0.0, 1 - residual / total);
      const double move = (g[0] * way[0] + g[1] * way[1] + g[2] * way[2]) * (explained * explained) * kShare;
      out[i * comps + j] = std::clamp(mine + move, lo, hi);
    }
  }
  means = std::move(out);
}

}  // namespace salient::codec
