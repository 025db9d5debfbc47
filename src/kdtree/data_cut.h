// What encoder and decoder share of the data-driven cut (paper §3.1, §3.3): how many voxels a
// cell gets per axis, and where the candidate planes lie. The choice itself (saliency) is the
// encoder's alone, in saliency.h.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>

#include "kdtree/cell.h"

namespace salient::kdtree {

/// N_c = N_max · S^½ · R^½ (paper §3.1, alpha = beta = 1/2) with S the cell's longest side over
/// the root's, R its vertex count over the count a uniform distribution would put in its
/// volume; clamped to [1, N_max], then per axis to the cell's size so voxels span whole grid
/// units. Computed in double with one sqrt (correctly rounded), so both sides agree.
inline std::array<int, 3> voxels_per_axis(const Box& b, uint32_t count, uint64_t total, int position_bits, int nmax) {
  const double side = static_cast<double>(uint64_t{1} << position_bits);
  const double sx = b.size(0), sy = b.size(1), sz = b.size(2);
  const double s = std::max({sx, sy, sz}) / side;
  const double r = (static_cast<double>(count) / static_cast<double>(total)) * ((side / sx) * (side / sy) * (side / sz));
  const double nc = std::floor(static_cast<double>(nmax) * std::sqrt(s * r));
  // A power of two, so that the candidate planes of a dyadic box are dyadic positions: the
  // children stay on the grid the middle cuts refine, and their positions keep sharing bits
  // with their neighbours' (our addition; measured in docs/RESULTS.md §4).
  const int n = static_cast<int>(std::bit_floor(static_cast<unsigned>(nc >= nmax ? nmax : (nc < 1 ? 1 : nc))));
  std::array<int, 3> out{};
  for (int a = 0; a < 3; ++a) out[a] = static_cast<int>(std::min<uint32_t>(static_cast<uint32_t>(n), b.size(a)));
  return out;
}

/// Plane k (1..voxels-1) of `axis`: the boundary between voxel slabs k-1 and k.
inline uint32_t plane_position(const Box& b, int axis, int voxels, int k) {
  return b.lo[axis] + static_cast<uint32_t>(uint64_t{static_cast<uint32_t>(k)} * b.size(axis) / static_cast<uint32_t>(voxels));
}

/// Axis history for the plane-axis context: the axes of a node's last two cuts, 3 = none
/// (complex::kNoAxisHistory before the first).
inline uint8_t next_axis_history(uint8_t history, int axis) {
  return static_cast<uint8_t>(axis * 4 + (history >> 2));
}

/// Cells with fewer vertices take the middle cut, inferred. The paper stops at one vertex
/// (§3.1); measured here, off-centre cuts of small cells cost more in the finest levels' bits
/// than they bring at the low rates where the levels of detail are looked at.
inline constexpr uint32_t kDataCutMinCount = 16;

/// Whether a cell may take a data-driven cut: at least kDataCutMinCount vertices and at least
/// 1/`share` of the mesh's (the header's `data_share`). The levels of detail that matter at 2–6
/// bits per vertex get their shape from the first few cuts; deeper off-centre cuts cost more
/// geometry and connectivity bits than they return in colour (measured in docs/RESULTS.md §4).
inline bool data_cut_allowed(uint32_t count, uint64_t total, uint32_t share) {
  return count >= kDataCutMinCount && uint64_t{count} * share >= total;
}

}  // namespace salient::kdtree
