// The encoder's choices of placement (Placement::kAuto, docs/FORMAT.md §6.1.1) and of the drawn
// means (DrawnMeans::kAuto, §6.3). Thin-plate
// bending draws smooth, densely sampled surfaces nearer their vertices than Taubin's smoothing
// (swirl_colorgradient, frag_115, the generated samples), and coarse levels of small or thin
// shapes farther (monkey2, colored_airplane's wings, the classic models): docs/RESULTS.md §4.
// The encoder knows where each node's vertices are and how the input's faces turn, so it draws
// two of its levels both ways and keeps the nearer: one header byte.
// Means moved to the drawn place are nearer the input's values on smooth fields (swirl, the
// airplane's colormap, the heat field) and farther on noisy or sharp ones (frag_115's scan,
// monkey2's painted regions, color.ply's strip): the same two levels tell which, one more byte.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "codec/drawn_means.h"
#include "codec/kd_encoder.h"
#include "codec/placement.h"
#include "codec/raw_normal.h"

namespace salient::codec {

uint64_t KdEncoder::first_placement_level(uint64_t n) { return std::clamp<uint64_t>(n / 16, 16, kFirstLevel); }

/// Per node, the summed raw normals of its vertices' input faces (grid units).
std::vector<std::array<double, 3>> KdEncoder::input_normals() const {
  const size_t nodes = cx_.node_count();
  std::vector<std::array<double, 3>> sum(nodes, {0, 0, 0});
  const auto grid = [&](uint32_t v) {
    return std::array<double, 3>{static_cast<double>(qpos_[v][0]), static_cast<double>(qpos_[v][1]),
                                 static_cast<double>(qpos_[v][2])};
  };
  for (const Triangle& t : tris_) {
    const std::array<double, 3> f = raw_normal(grid(t[0]), grid(t[1]), grid(t[2]));
    for (uint32_t v : t)
      if (const uint32_t c = vnode_[v].value; c < nodes)
        for (int a = 0; a < 3; ++a) sum[c][a] += f[a];
  }
  return sum;
}

/// How far a level drawn at `placed` shades from the input: at each node, 1 − cos of the angle
/// between its triangles' summed normal (each wound as its record says) and `input` (from
/// input_normals()), weighted by the node's vertex count `count`.
double KdEncoder::shading_error(const std::vector<int64_t>& placed, const std::vector<std::array<double, 3>>& input,
                                const std::vector<double>& count) const {
  const auto at = [&](NodeId x) {
    return std::array<double, 3>{static_cast<double>(placed[3 * x.value]), static_cast<double>(placed[3 * x.value + 1]),
                                 static_cast<double>(placed[3 * x.value + 2])};
  };
  double error = 0;
  for (size_t c = 0; c < input.size(); ++c) {
    std::array<double, 3> level{0, 0, 0};
    for (TriId id : cx_.node(NodeId(static_cast<uint32_t>(c))).tris) {
      const complex::Tri& t = cx_.tri(id);
      if (t.orient == complex::kBoth) continue;  // a collapse, drawn once either way (§6.2)
      const std::array<double, 3> f = raw_normal(at(t.v[0]), at(t.v[1]), at(t.v[2]));
      const double sign = t.orient == complex::kFlipped ? -1.0 : 1.0;
      for (int a = 0; a < 3; ++a) level[a] += sign * f[a];
    }
    const double lengths = length(level) * length(input[c]);
    if (lengths == 0) continue;
    const double cosine = (level[0] * input[c][0] + level[1] * input[c][1] + level[2] * input[c][2]) / lengths;
    error += count[c] * (1.0 - cosine);
  }
  return error;
}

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
  // Measured without the centroid groups' hold (§6.1.3): the measures below were matched to the
  // rendered levels without it, and with it Taubin's levels at these sizes measure nearer on the
  // generated painted and scalar samples, whose fuller levels Taubin's steps ripple (the scalar
  // sample at 8 bpv: SSIM 0.924 against the thin plate's 0.988; docs/RESULTS.md §4).
  std::vector<int64_t> taubin;
  const std::vector<int64_t> bent = place_nodes(cx_, Placement::kThinPlate, header_.params.outline,
                                                header_.params.position_bits, &taubin, NodeOrder::kAuto, false);
  if (bent.empty()) return;  // every node a unit cell: both draw the same
  const std::vector<std::array<double, 3>> input = input_normals();
  const std::vector<int64_t>* drawn[2] = {&taubin, &bent};
  for (int k = 0; k < 2; ++k) {
    shading_error_[k] += shading_error(*drawn[k], input, count);
    double error = 0;
    for (size_t c = 0; c < nodes; ++c) {
      if (count[c] == 0) continue;
      for (int a = 0; a < 3; ++a) {
        const double d = static_cast<double>((*drawn[k])[3 * c + a]) - sum[c][a] / count[c];
        error += count[c] * d * d;
      }
    }
    placement_error_[k] += error;
    if (header_.params.drawn_means == DrawnMeans::kAuto) measure_drawn_means(*drawn[k], means_error_[k]);
  }
}

void KdEncoder::measure_drawn_means(const std::vector<int64_t>& placed, std::array<double, 2>& error) const {
  const size_t nodes = cx_.node_count(), comps = stride_;
  if (comps == 0) return;
  std::vector<double> cell(nodes * comps);
  for (size_t c = 0; c < nodes; ++c) {
    const auto id = NodeId(static_cast<uint32_t>(c));
    for (size_t j = 0; j < comps; ++j)
      cell[c * comps + j] = static_cast<double>(cx_.sums(id)[j]) / static_cast<double>(cx_.cell(id).count);
  }
  std::vector<double> moved(cell);
  draw_means_at_place(cx_, placed, comps, moved);
  // A vertex's offset from its node's drawn place (a vertex of the isolated tree before its root
  // has no node yet).
  const auto offset = [&](size_t v, uint32_t c) {
    std::array<double, 3> d;
    for (int a = 0; a < 3; ++a)
      d[a] = static_cast<double>((2 * int64_t{qpos_[v][a]} + 1) * kPlacementScale - placed[3 * c + a]);
    return d;
  };
  // The level as it is drawn, to first order around each node (its value plus the gradient of the
  // drawn values over its neighbours' drawn places), at each of its vertices, against the vertex's
  // own values: absolute differences, as ΔE and the field error are means of. Squared, the few
  // large errors at a colour border outweighed swirl's whole gradient; at the node alone (its
  // vertex nearest its place), a value right at the node can be wrong over the patch it is drawn
  // across (color.ply's strip of 26–142 nodes at 2–6 bpv): docs/RESULTS.md §4.
  const auto place = [&](NodeId x) {
    std::array<double, 3> p;
    for (int a = 0; a < 3; ++a) p[a] = static_cast<double>(placed[3 * x.value + a]);
    return p;
  };
  const std::vector<double>* drawn[2] = {&cell, &moved};
  std::vector<double> gradient[2];  // per kind, node and component: 3 coordinates
  for (auto& g : gradient) g.assign(nodes * comps * 3, 0.0);
  NeighbourFit fit;
  for (size_t c = 0; c < nodes; ++c) {
    const auto id = NodeId(static_cast<uint32_t>(c));
    if (!fit.fit(cx_, id, place)) continue;
    const auto& nbrs = cx_.node(id).nbrs;
    for (int kind = 0; kind < 2; ++kind) {
      const std::vector<double>& value = *drawn[kind];
      for (size_t j = 0; j < comps; ++j) {
        const auto dev = [&](size_t k) { return value[nbrs[k].value * comps + j] - value[c * comps + j]; };
        const std::array<double, 3> g = fit.gradient(dev);
        std::copy(g.begin(), g.end(), gradient[kind].begin() + static_cast<long>((c * comps + j) * 3));
      }
    }
  }
  for (size_t v = 0; v < qpos_.size(); ++v) {
    const uint32_t c = vnode_[v].value;
    if (c >= nodes) continue;
    const auto d = offset(v, c);
    for (int kind = 0; kind < 2; ++kind)
      for (size_t j = 0; j < comps; ++j) {
        const double* g = &gradient[kind][(c * comps + j) * 3];
        const double e = (*drawn[kind])[c * comps + j] + g[0] * d[0] + g[1] * d[1] + g[2] * d[2] - pq_[v * comps + j];
        error[kind] += std::abs(e);
      }
  }
}

namespace {
// The moved means are kept when their error is below kMovedMarginNum / kMovedMarginDen of the
// cells' means'.
constexpr double kMovedMarginNum = 49, kMovedMarginDen = 50;
}  // namespace

void KdEncoder::choose_placement() {
  // Thin-plate when its nodes lie nearer their centroids, or when its levels shade clearly
  // nearer the input (by kShadingMargin). The centroids alone chose Taubin on the README's
  // painted sample and on the generated scalar sample and 20k sphere, whose levels the thin
  // plate renders better at 2–6 bpv (SSIM up to +0.007, +0.044, +0.022); the shading alone chose
  // Taubin on frag_115's colour-driven stream (SSIM −0.004 to −0.010) and on color.ply. Over 17
  // meshes (the shared ones, the generated samples) the rule took the placement that renders
  // better on every one with format 17; it missed the painted sample's colour-driven stream, and
  // with format 18's groups cowHead's too (docs/RESULTS.md §4).
  constexpr double kShadingMargin = 0.92;
  if (header_.params.placement == Placement::kAuto)
    header_.params.placement = placement_error_[1] < placement_error_[0] ||
                                       shading_error_[1] < kShadingMargin * shading_error_[0]
                                   ? Placement::kThinPlate
                                   : Placement::kTaubin;
  if (header_.params.drawn_means == DrawnMeans::kAuto) {
    // Moved only when nearer by a margin: monkey2's painted regions measure within 1% either way,
    // and lose ΔE with the moved means (docs/RESULTS.md §4).
    const auto& error = means_error_[header_.params.placement == Placement::kThinPlate ? 1 : 0];
    header_.params.drawn_means =
        error[1] * kMovedMarginDen < error[0] * kMovedMarginNum ? DrawnMeans::kAtPlace : DrawnMeans::kCell;
  }
}

}  // namespace salient::codec
