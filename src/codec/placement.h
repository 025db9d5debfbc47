// Where the vertices of a level of detail are drawn (docs/FORMAT.md §6.1), shared by the
// decoder and the encoder's reconstruction.
//
// A node stands for all the input vertices of its cell. Drawn at the cell centre, a smooth
// surface comes out as a staircase of centres (issue 10: "they look voxelised"). The decoder
// knows more than the centre: the input vertices lie on a surface that runs through the
// neighbouring cells too, so each node is moved towards the smooth surface through its
// neighbours, never out of the grid points its cell holds. A unit cell is a single grid point
// and never moves, so the full decode stays exact.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "codec/node_layout.h"
#include "complex/complex.h"
#include "salient/params.h"

namespace salient::codec {

/// Fixed-point units of a placed coordinate: 2x grid units (kdtree::Box::center2) times
/// kPlacementScale. Integers, so that every build (native, WASM) draws the same positions.
inline constexpr int64_t kPlacementScale = 256;
static_assert(kPlacementScale == complex::kCentroidScale, "centroid intervals are in placement units");

/// Places every node of `cx`: three coordinates per node, in 2x grid units times
/// kPlacementScale, each within the grid points of the node's box (Taubin's smoothing, with
/// Outline::kPushed or kThin the boundary push of §6.1.2, then with Placement::kThinPlate the thin-plate
/// pass of §6.1.1, for a grid of `position_bits`). Empty when every node is a unit cell (then
/// every node sits at its centre, which is exact). `taubin`, if given, receives the placement
/// before the thin-plate pass (the encoder's choice compares both without smoothing twice).
/// `order` is how the passes keep the nodes (node_layout.h): the result is the same. Without
/// `groups`, Taubin's rounds do not hold the centroid groups (§6.1.3): not what a decoder draws,
/// but what the encoder's choice of placement measures (placement_choice.cpp says why).
std::vector<int64_t> place_nodes(const complex::Complex& cx, Placement mode, Outline outline, int position_bits,
                                 std::vector<int64_t>* taubin = nullptr, NodeOrder order = NodeOrder::kAuto,
                                 bool groups = true);

/// Taubin's round count for a level of `moving` moving nodes (§6.1):
/// min(40, max(8, 2^22 / moving)), 0 without moving nodes.
int taubin_rounds(size_t moving);

/// The thin-plate pass's step count for a level of `moving` moving nodes (§6.1.1):
/// min(200, max(32, 2^21 / moving)), 0 without moving nodes.
int thin_plate_steps(size_t moving);

}  // namespace salient::codec
