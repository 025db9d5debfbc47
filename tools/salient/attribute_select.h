// encode's --skip and --keep (Draco's habit: `draco_encoder --skip NORMAL`): which input
// attributes go into the stream.
#pragma once

#include <string>
#include <vector>

#include "salient/mesh.h"
#include "salient/status.h"

namespace salient::cli {

/// Removes the attributes `skip` names, or all but those `keep` names (at most one of the two is
/// non-empty). A name is an attribute's own (`quality`) or one of Draco's groups: NORMAL (nx ny nz,
/// normal_x ...), COLOR (red green blue alpha, r g b a, diffuse_*) or GENERIC (every other).
/// A name that matches nothing is kInvalidArgument, so a typo does not go unnoticed. Returns the
/// names of the attributes removed, in their order.
Expected<std::vector<std::string>> select_attributes(Mesh& mesh, const std::vector<std::string>& skip,
                                                     const std::vector<std::string>& keep);

}  // namespace salient::cli
