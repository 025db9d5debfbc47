// Header fields of a stream and where its bits went.
#pragma once

#include <array>
#include <cstdint>

#include "salient/params.h"

namespace salient {

/// The header of a .spm stream, fields named as in docs/FORMAT.md.
struct StreamHeader {
  uint16_t format_version = 0;
  StreamParams params;
  uint64_t vertex_count = 0;   // vertices of the full mesh
  uint64_t triangle_count = 0; // distinct oriented faces of the full mesh
  std::array<double, 3> origin{};  // world position of grid point (0,0,0)
  double cube_size = 1;             // world side of the quantization cube
  uint64_t payload_bytes = 0;       // bytes of arithmetic-coded events after the header
  uint32_t header_bytes = 0;        // size of the header itself
};

/// Cost categories for reporting: what each part of the stream spent.
enum class CostPart : uint8_t { kGeometry = 0, kConnectivity, kOrientation, kCount };
const char* cost_part_name(CostPart part);

struct CostReport {
  std::array<double, static_cast<size_t>(CostPart::kCount)> bits{};  // information content
  double total() const {
    double t = 0;
    for (double b : bits) t += b;
    return t;
  }
};

}  // namespace salient
