// Edge flips of a coarse level (docs/FORMAT.md §6.4), shared by the decoder (LodSource) and the
// encoder's reconstruction (image_mesh).
//
// A coarse level's triangles are the input's faces whose corners fell into three different
// cells: a vertex clustering, whose diagonals run wherever the input's happened to, so flat-shaded
// levels show folds and saw-toothed colour borders that a simplifier's edge collapses never
// make. Each flip swaps the diagonal of two triangles for the other one where that bends the
// surface less and breaks the colours' linear interpolation less (a data-dependent
// triangulation: Dyn, Levin and Rippa 1990). The nodes and their values stay; no bits are spent.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "salient/mesh.h"

namespace salient::codec {

/// How many times the flips sweep a level's triangles at most (§6.4): a second sweep flips a
/// sixth as many as the first, a third and fourth changed no measure (docs/RESULTS.md §4).
inline constexpr int kFlipSweeps = 2;

/// An edge flips only when one of its ends stands for this many vertices or more (§6.4). With 2
/// the levels of docs/RESULTS.md §4 had ΔE ×0.985 instead of ×0.989 and the same SSIM, and drawing
/// the 150k painted sample's 105 KB prefix took ×1.21 of the CPU time without flips, not ×1.07.
inline constexpr uint32_t kFlipMinCount = 4;

/// The weight of each colour or scalar component's values (over 2^bits) against the surface's
/// bend in an edge's cost (§6.4). On docs/RESULTS.md §4's levels colours moved little from 1/4
/// to 3/2; heavier weights help the heat field and cost the shapes of meshes with many scalar
/// components (colored_airplane's quality, color.ply's normals as scalars).
inline constexpr double kFlipDataWeight = 0.5;

/// Flips the diagonals of `triangles` in place as §6.4 says, then reverses the triangles wound
/// against the surface around them (§6.4's last step). `triangles` are the level's drawn
/// triangles, each rotated to start at its smallest index and sorted (LodSource::flip_edges
/// numbers the nodes by their rank first); `placed` holds three coordinates per node in placement
/// units (placement.h); `counts[u]` is the number of vertices node u stands for, at most 255 (only
/// an edge with an end of kFlipMinCount or more flips, and only a triangle with a corner of 2 or
/// more is reversed, so the input's own faces between single vertices stay); `data` holds
/// `components` values per node, each scaled by its weight against the surface's term (none:
/// geometry alone).
void flip_level_edges(std::vector<Triangle>& triangles, std::span<const int64_t> placed,
                      std::span<const uint8_t> counts, std::span<const double> data, size_t components);

}  // namespace salient::codec
