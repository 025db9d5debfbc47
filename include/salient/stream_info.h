// Header fields of a stream and where its bits went.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "salient/mesh.h"
#include "salient/params.h"

namespace salient {

enum class PropertyKind : uint8_t { kColor = 1, kNormal = 2, kScalar = 3 };

struct SourceAttribute {
  std::string name;
  ScalarType type = ScalarType::kFloat32;
};

/// One coded per-vertex property (docs/FORMAT.md §2.1, field names as there).
struct PropertyDescriptor {
  PropertyKind kind = PropertyKind::kScalar;
  std::vector<SourceAttribute> sources;        // the input attributes, in output order
  std::vector<uint8_t> bits;                   // per component, 1..24
  ColorSpace color_space = ColorSpace::kRgb8;  // colour only
  double scalar_min = 0, scalar_step = 1;      // scalar only: value = min + q * step
  std::vector<uint64_t> root_sum;              // per component: sum over the surface tree's vertices
  std::vector<uint64_t> isolated_sum;          // per component: sum over the isolated tree's (§3.2)
  uint8_t order_weight = 0;  // data-driven order only: the property's weight in sixteenths
  // How coarsely a split's residuals are coded until its children split (docs/FORMAT.md
  // §5.6.1): 0 exactly; m >= 1 leaves the children's means within 2^(m-3) grid units until then
  // (bitstream::sum_shift).
  uint8_t mean_slack = 0;

  size_t components() const { return bits.size(); }
  std::string label() const;  // "color(red,green,blue)", "scalar(quality)"
};

/// The header of a .spm stream, fields named as in docs/FORMAT.md.
struct StreamHeader {
  uint16_t format_version = 0;
  StreamParams params;
  uint64_t vertex_count = 0;   // vertices of the full mesh
  uint64_t triangle_count = 0; // distinct oriented faces of the full mesh
  uint64_t isolated_count = 0; // vertices no face uses, coded in a tree of their own (FORMAT.md §3.2)
  std::array<double, 3> origin{};  // world position of grid point (0,0,0)
  double cube_size = 1;             // world side of the quantization cube
  std::vector<PropertyDescriptor> properties;
  uint64_t payload_bytes = 0;       // bytes of arithmetic-coded events after the header
  uint32_t header_bytes = 0;        // size of the header itself
};

/// Cost categories for reporting: what each part of the stream spent.
enum class CostPart : uint8_t { kGeometry = 0, kConnectivity, kOrientation, kPlanes, kCount };
const char* cost_part_name(CostPart part);

struct CostReport {
  std::array<double, static_cast<size_t>(CostPart::kCount)> bits{};  // information content
  std::vector<double> property_bits;  // per property of the header, in its order
  double total() const {
    double t = 0;
    for (double b : bits) t += b;
    for (double b : property_bits) t += b;
    return t;
  }
};

/// Cost categories of the entropy coder: the CostParts, then one per property.
inline constexpr unsigned kCostCategories = 16;  // properties past the 13th share the last
inline unsigned property_category(size_t index) {
  const size_t c = static_cast<size_t>(CostPart::kCount) + index;
  return static_cast<unsigned>(c < kCostCategories ? c : kCostCategories - 1);
}

}  // namespace salient
