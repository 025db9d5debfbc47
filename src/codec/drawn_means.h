// Property values drawn where the node is drawn (docs/FORMAT.md §6.3, `drawn_means` = 1).
//
// A node carries its cell's means, which are the values at its vertices' centroid when the field
// is smooth; placement (§6.1) draws the node elsewhere in its cell, and on a colour gradient the
// mean then shows up displaced: on swirl_colorgradient at 4 bpv the colours at the drawn places
// (read from the input) would halve ΔE (0.82 → 0.38, docs/RESULTS.md §4). The decoder does not
// know the centroid either, but it knows where the node started (its centroid interval's middle)
// and how the neighbours' means vary around it, so it moves each mean along that gradient by the
// node's way from start to drawn place.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "complex/complex.h"

namespace salient::codec {

/// A least-squares gradient of values over a node's neighbours (§6.3): the normal equations of
/// the neighbours' offsets from the node, with a ridge, inverted once for all components.
class NeighbourFit {
 public:
  /// Fits over the neighbours of `id` at `site(x)` (3 binary64 coordinates); false (and nothing
  /// to fit) with fewer than 3 neighbours or equations that do not invert.
  template <typename Site>
  bool fit(const complex::Complex& cx, complex::NodeId id, const Site& site);
  /// The gradient of `value(x)` (a neighbour's value minus the node's), neighbours in edge order.
  template <typename Value>
  std::array<double, 3> gradient(const Value& value) const;
  /// The neighbours' offsets from the node, in edge order.
  const std::vector<std::array<double, 3>>& offsets() const { return offsets_; }

 private:
  bool invert();
  std::array<std::array<double, 3>, 3> m_{}, inverse_{};
  std::vector<std::array<double, 3>> offsets_;
};

/// Moves `means` (a node's `comps` components at means[node × comps + j], the cells' means in
/// quantized units) to the values at the drawn places `placed` (place_nodes() units, 3 per node),
/// as §6.3 says. Every node's new value is computed from the old ones.
void draw_means_at_place(const complex::Complex& cx, std::span<const int64_t> placed, size_t comps,
                         std::vector<double>& means);

template <typename Site>
bool NeighbourFit::fit(const complex::Complex& cx, complex::NodeId id, const Site& site) {
  const auto& nbrs = cx.node(id).nbrs;
  offsets_.clear();
  if (nbrs.size() < 3) return false;  // fewer give no gradient over three axes
  const std::array<double, 3> own = site(id);
  m_ = {};
  for (complex::NodeId x : nbrs) {
    std::array<double, 3> d = site(x);
    for (int a = 0; a < 3; ++a) d[a] -= own[a];
    offsets_.push_back(d);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) m_[a][b] += d[a] * d[b];
  }
  return invert();
}

template <typename Value>
std::array<double, 3> NeighbourFit::gradient(const Value& value) const {
  std::array<double, 3> rhs{};
  for (size_t k = 0; k < offsets_.size(); ++k) {
    const double v = value(k);
    for (int a = 0; a < 3; ++a) rhs[a] += offsets_[k][a] * v;
  }
  std::array<double, 3> g;
  for (int a = 0; a < 3; ++a) g[a] = inverse_[a][0] * rhs[0] + inverse_[a][1] * rhs[1] + inverse_[a][2] * rhs[2];
  return g;
}

}  // namespace salient::codec
