#include "codec/drawn_means.h"

#include <algorithm>
#include <array>

#include "codec/placement.h"

namespace salient::codec {

namespace {

// The ridge added to the normal equations, as a share of their trace: a node whose neighbours
// lie nearly in one plane (any surface) gets no gradient across it.
constexpr double kRidge = 0.01;
// The share of the gradient's move that is made. The node's start is not its centroid either;
// over bench/rd_claim.sh, 0.7 of the move gave ΔE ×0.86 on the smooth fields where 1 gave ×0.87
// and 0.5 ×0.88 (docs/RESULTS.md §4). 11/16, exact in binary64.
constexpr double kShare = 11.0 / 16;
// Fewer neighbours than this give no gradient over three axes.
constexpr size_t kMinNeighbours = 3;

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

/// The inverse of the symmetric 3×3 `m` by its cofactors, or false when its determinant is not
/// positive.
bool invert(const std::array<std::array<double, 3>, 3>& m, std::array<std::array<double, 3>, 3>& inv) {
  const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                     m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                     m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  if (!(det > 0)) return false;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      const int r1 = (c + 1) % 3, r2 = (c + 2) % 3, c1 = (r + 1) % 3, c2 = (r + 2) % 3;
      inv[r][c] = (m[r1][c1] * m[r2][c2] - m[r1][c2] * m[r2][c1]) / det;
    }
  return true;
}

}  // namespace

void draw_means_at_place(const complex::Complex& cx, std::span<const int64_t> placed, size_t comps,
                         std::vector<double>& means) {
  const size_t n = cx.node_count();
  std::vector<double> out(means);
  std::vector<std::array<double, 3>> offsets;
  for (size_t i = 0; i < n; ++i) {
    const auto id = complex::NodeId(static_cast<uint32_t>(i));
    if (cx.cell(id).box.is_unit()) continue;  // a grid point is drawn where its vertex is
    const auto& nbrs = cx.node(id).nbrs;
    if (nbrs.size() < kMinNeighbours) continue;
    // The normal equations of a least-squares gradient over the neighbours' starts.
    const std::array<double, 3> own = start_of(cx, id);
    std::array<std::array<double, 3>, 3> m{};
    offsets.clear();
    for (complex::NodeId x : nbrs) {
      std::array<double, 3> d = start_of(cx, x);
      for (int a = 0; a < 3; ++a) d[a] -= own[a];
      offsets.push_back(d);
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) m[a][b] += d[a] * d[b];
    }
    const double trace = m[0][0] + m[1][1] + m[2][2];
    if (!(trace > 0)) continue;
    for (int a = 0; a < 3; ++a) m[a][a] += kRidge * trace;
    std::array<std::array<double, 3>, 3> inv;
    if (!invert(m, inv)) continue;
    std::array<double, 3> way;
    for (int a = 0; a < 3; ++a) way[a] = static_cast<double>(placed[3 * i + a]) - own[a];
    for (size_t j = 0; j < comps; ++j) {
      const double mine = means[i * comps + j];
      double lo = mine, hi = mine;
      std::array<double, 3> rhs{};
      for (size_t k = 0; k < nbrs.size(); ++k) {
        const double v = means[nbrs[k].value * comps + j];
        lo = std::min(lo, v);
        hi = std::max(hi, v);
        for (int a = 0; a < 3; ++a) rhs[a] += offsets[k][a] * (v - mine);
      }
      std::array<double, 3> g;
      for (int a = 0; a < 3; ++a) g[a] = inv[a][0] * rhs[0] + inv[a][1] * rhs[1] + inv[a][2] * rhs[2];
      // How much of the neighbours' spread the gradient explains (R²): a noisy field (an RGB-D
      // scan's colours) or a sharp border explains little, and moves little; squared, since at
      // R² itself frag_115 and monkey2 lost 10% of ΔE (docs/RESULTS.md §4).
      double total = 0, residual = 0;
      for (size_t k = 0; k < nbrs.size(); ++k) {
        const double v = means[nbrs[k].value * comps + j] - mine;
        const double fit = g[0] * offsets[k][0] + g[1] * offsets[k][1] + g[2] * offsets[k][2];
        total += v * v;
        residual += (v - fit) * (v - fit);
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
