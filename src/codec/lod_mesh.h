// The mesh of the current level of detail, from a complex (shared by decoder and encoder tests).
#pragma once

#include "codec/complex.h"
#include "salient/mesh.h"
#include "salient/stream_info.h"

namespace salient::codec {

/// One vertex per node at its cell centre in world coordinates; every triangle record once per
/// orientation it carries.
Mesh lod_mesh(const Complex& cx, const StreamHeader& header);

/// World coordinate of a position given in 2x grid units.
inline double world_coordinate(const StreamHeader& h, int axis, double center2) {
  const double step = h.cube_size / static_cast<double>(uint64_t{1} << h.params.position_bits);
  return h.origin[axis] + 0.5 * center2 * step;
}

}  // namespace salient::codec
