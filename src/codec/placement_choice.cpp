// The encoder's choice of placement (Placement::kAuto, docs/FORMAT.md §6.1.1). Thin-plate
// bending draws smooth, densely sampled surfaces nearer their vertices than Taubin's smoothing
// (swirl_colorgradient, frag_115), and coarse levels of small or thin shapes farther
// (monkey2, colored_airplane's wings): docs/RESULTS.md §4. The encoder knows where each node's
// vertices are, so it draws two of its levels both ways and keeps the nearer: one header byte.
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "codec/kd_encoder.h"
#include "codec/placement.h"

namespace salient::codec {

uint64_t KdEncoder::first_placement_level(uint64_t n) { return std::clamp<uint64_t>(n / 16, 16, kFirstLevel); }

void KdEncoder::measure_placement() {
  // At n / 16 and n / 4 nodes, the levels a viewer shows for long (2–6 bpv), but at most 2,048
  // and 8,192: both placements of a level of 250,000 nodes took half again the time of a 1M
  // sphere's whole encode; with these caps, 3.5% (user time, best of four).
  const uint64_t n = header_.vertex_count;
  const uint64_t second = std::min<uint64_t>(n / 4, kSecondLevel);
  next_placement_check_ = next_placement_check_ < second ? second : UINT64_MAX;
  // Each node's centroid in placement units, from its vertices' grid points (2q + 1) × scale.
  const size_t nodes = cx_.node_count();
  std::vector<std::array<double, 3>> sum(nodes, {0, 0, 0});
  std::vector<double> count(nodes, 0);
  for (size_t v = 0; v < qpos_.size(); ++v) {
    const uint32_t c = vnode_[v].value;
    if (c >= nodes) continue;  // a vertex of the isolated tree before its root (§3.2)
    for (int a = 0; a < 3; ++a) sum[c][a] += static_cast<double>((2 * int64_t{qpos_[v][a]} + 1) * kPlacementScale);
    count[c] += 1;
  }
  std::vector<int64_t> taubin;
  const std::vector<int64_t> bent =
      place_nodes(cx_, Placement::kThinPlate, header_.params.outline, header_.params.position_bits, &taubin);
  if (bent.empty()) return;  // every node a unit cell: both draw the same
  const std::vector<int64_t>* drawn[2] = {&taubin, &bent};
  for (int k = 0; k < 2; ++k) {
    double error = 0;
    for (size_t c = 0; c < nodes; ++c) {
      if (count[c] == 0) continue;
      for (int a = 0; a < 3; ++a) {
        const double d = static_cast<double>((*drawn[k])[3 * c + a]) - sum[c][a] / count[c];
        error += count[c] * d * d;
      }
    }
    placement_error_[k] += error;
  }
}

void KdEncoder::choose_placement() {
  if (header_.params.placement != Placement::kAuto) return;
  header_.params.placement =
      placement_error_[1] < placement_error_[0] ? Placement::kThinPlate : Placement::kTaubin;
}

}  // namespace salient::codec
