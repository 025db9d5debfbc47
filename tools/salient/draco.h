// The Draco harness of the CLI: what `convert --draco-compatible` and `rd`'s reference point do
// to meet Draco's tools, apart from the subcommands.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

#include "salient/mesh.h"
#include "salient/rd.h"

namespace salient::cli {

// Draco's settings for the reference point of `salient rd`: the same -qp, its best level.
inline constexpr int kDracoLevel = 10;

/// Keeps what Draco's PLY reader takes, nx ny nz and red green blue alpha, colours as uchar;
/// drops the rest.
void make_draco_compatible(Mesh& mesh);

/// Removes the vertices no triangle uses, keeping the others in order; returns how many went
/// (Draco's mesh coder drops them).
size_t drop_unreferenced(Mesh& mesh);

/// Runs `draco_encoder -i IN.ply -o OUT.drc -qp QP -cl 10` on the draco-compatible conversion of
/// `mesh` in a temporary folder (removed afterwards), its output discarded. nullopt, with a note
/// unless quiet, when draco_encoder is not on PATH or fails: the sweep goes on without it.
std::optional<DracoReference> run_draco(const Mesh& mesh, int position_bits, uint64_t vertex_count, bool quiet);

}  // namespace salient::cli
