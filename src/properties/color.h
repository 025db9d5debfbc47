// Colour: red, green, blue and optional alpha, as 8-bit RGB or CIE L*u*v* (paper §3.2).
#pragma once

#include <array>

#include "properties/property.h"

namespace salient::properties {

/// sRGB in [0, 1] (D65) to CIE L*u*v*, and back (clamped to the sRGB cube).
std::array<double, 3> srgb_to_luv(const std::array<double, 3>& rgb);
std::array<double, 3> luv_to_srgb(const std::array<double, 3>& luv);

class ColorType final : public PropertyType {
 public:
  PropertyKind kind() const override { return PropertyKind::kColor; }
  const char* name() const override { return "color"; }
  void dequantize(const PropertyDescriptor& d, const std::vector<double>& means,
                  std::vector<VertexAttribute>& out) const override;
  // Encoder side, out of the vtable (property.h).
  static Status claim(const Mesh& mesh, const PropertyParams& params, std::vector<bool>& claimed,
                      std::vector<PropertyDescriptor>& out);
  static void quantize(const Mesh& mesh, const PropertyDescriptor& d, std::vector<uint32_t>& out);
  static void metric(const PropertyDescriptor& d, const double* mean, double* out);
};

}  // namespace salient::properties
