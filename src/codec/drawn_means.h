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

#include <cstdint>
#include <span>
#include <vector>

#include "complex/complex.h"

namespace salient::codec {

/// Moves `means` (a node's `comps` components at means[node × comps + j], the cells' means in
/// quantized units) to the values at the drawn places `placed` (place_nodes() units, 3 per node),
/// as §6.3 says. Every node's new value is computed from the old ones.
void draw_means_at_place(const complex::Complex& cx, std::span<const int64_t> placed, size_t comps,
                         std::vector<double>& means);

}  // namespace salient::codec
