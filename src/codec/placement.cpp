// Taubin's λ|μ smoothing (G. Taubin, "A signal processing approach to fair surface design",
// SIGGRAPH 1995) over the edges of the complex, each step clamped to the grid points of the
// node's cell (docs/FORMAT.md §6.1). Plain Laplacian smoothing shrinks a curved surface towards
// its inside; the μ step pushes back, so the level keeps its volume while the staircase of cell
// centres is smoothed away. All in integers: native and WASM decoders must agree to the bit.
#include "codec/placement.h"

#include <algorithm>
#include <array>

namespace salient::codec {

using namespace complex;

namespace {

// λ = 63/100, μ = −67/100 (pass band k_PB = 1/λ + 1/μ ≈ 0.09) and 40 rounds: measured on the
// shared coloured meshes against Taubin's 1/2, −53/100 and 10 to 60 rounds (docs/RESULTS.md §4).
// Jacobi steps converge slowly on the long, flat terraces of a coarse level, so it takes tens
// of rounds; Gauss–Seidel steps drifted (the RMS distance grew with the rounds).
constexpr int kRounds = 40;
constexpr std::array<std::array<int64_t, 2>, 2> kSteps = {{{63, 100}, {-67, 100}}};

// A node of more neighbours than this keeps its centre: the sum of their coordinates
// (below 2^39 each) must stay within 64 bits.
constexpr size_t kMaxDegree = size_t{1} << 20;

int64_t floor_div(int64_t a, int64_t b) {  // b > 0
  const int64_t q = a / b;
  return q - ((a % b) != 0 && a < 0);
}

/// The neighbours whose positions pull node `i`: along a boundary (edges of a single triangle)
/// only the boundary neighbours, so that an open border keeps its curve instead of being drawn
/// into the surface; elsewhere every neighbour.
void smoothing_neighbours(const Complex& cx, NodeId i, std::vector<uint32_t>& counts, std::vector<uint32_t>& out) {
  const auto& nbrs = cx.node(i).nbrs;
  counts.assign(nbrs.size(), 0);
  for (TriId t : cx.node(i).tris)
    for (NodeId x : cx.others(t, i))
      for (size_t k = 0; k < nbrs.size(); ++k)
        if (nbrs[k] == x) ++counts[k];
  size_t border = 0;
  for (uint32_t c : counts) border += c == 1;
  for (size_t k = 0; k < nbrs.size(); ++k)
    if (border < 2 || counts[k] == 1) out.push_back(nbrs[k].value);
}

}  // namespace

std::vector<int64_t> place_nodes(const Complex& cx) {
  const size_t n = cx.node_count();
  // The movable nodes and, for each, its smoothing neighbours from first[k] to first[k + 1].
  std::vector<uint32_t> movable, first{0}, pull, counts;
  bool coarse = false;  // a node that is not a single grid point
  for (size_t i = 0; i < n; ++i) {
    const auto id = NodeId(static_cast<uint32_t>(i));
    const Node& node = cx.node(id);
    if (cx.cells()[i].box.is_unit()) continue;
    coarse = true;
    if (node.nbrs.empty() || node.nbrs.size() > kMaxDegree) continue;
    movable.push_back(id.value);
    smoothing_neighbours(cx, id, counts, pull);
    first.push_back(static_cast<uint32_t>(pull.size()));
  }
  // With coded centroids (§5.7) a node starts at the middle of its centroid's interval and stays
  // in it, even without neighbours to pull it.
  const bool centroids = cx.has_centroids();
  if (movable.empty() && !(centroids && coarse)) return {};
  // Where each movable node may go: its centroid's interval, or the grid points of its cell
  // (grid point g is at 2g + 1 in 2x units: a cell [lo, hi) holds 2 lo + 1 .. 2 hi − 1).
  std::vector<int64_t> p(3 * n), lowest(3 * movable.size()), highest(3 * movable.size());
  for (size_t i = 0; i < n; ++i) {
    if (!centroids) {
      for (int a = 0; a < 3; ++a) p[3 * i + a] = cx.cells()[i].box.center2(a) * kPlacementScale;
      continue;
    }
    const CentroidBox b = cx.centroid(NodeId(static_cast<uint32_t>(i)));
    for (int a = 0; a < 3; ++a) p[3 * i + a] = b.lo[a] + (b.hi[a] - b.lo[a]) / 2;
  }
  for (size_t k = 0; k < movable.size(); ++k) {
    const uint32_t i = movable[k];
    const CentroidBox b = centroids ? cx.centroid(NodeId(i)) : CentroidBox{};
    const Box& box = cx.cells()[i].box;
    for (int a = 0; a < 3; ++a) {
      lowest[3 * k + a] = centroids ? b.lo[a] : (2 * int64_t{box.lo[a]} + 1) * kPlacementScale;
      highest[3 * k + a] = centroids ? b.hi[a] : (2 * int64_t{box.hi[a]} - 1) * kPlacementScale;
    }
  }

  std::vector<int64_t> next(3 * movable.size());
  for (int round = 0; round < kRounds; ++round) {
    for (const auto& [num, den] : kSteps) {
      // Jacobi steps: every node moves from the positions of the step before.
      for (size_t k = 0; k < movable.size(); ++k) {
        const uint32_t i = movable[k];
        std::array<int64_t, 3> sum{};
        for (uint32_t m = first[k]; m < first[k + 1]; ++m)
          for (int a = 0; a < 3; ++a) sum[a] += p[3 * pull[m] + a];
        const int64_t deg = first[k + 1] - first[k];
        for (int a = 0; a < 3; ++a) {
          const int64_t here = p[3 * i + a];
          const int64_t moved = here + floor_div((floor_div(sum[a], deg) - here) * num, den);
          next[3 * k + a] = std::clamp(moved, lowest[3 * k + a], highest[3 * k + a]);
        }
      }
      for (size_t k = 0; k < movable.size(); ++k)
        for (int a = 0; a < 3; ++a) p[3 * movable[k] + a] = next[3 * k + a];
    }
  }
  return p;
}

}  // namespace salient::codec
