// Normal: nx, ny, nz, octahedral quantization (docs/FORMAT.md §2.1).
#pragma once

#include "properties/property.h"

namespace salient::properties {

class NormalType final : public PropertyType {
 public:
  PropertyKind kind() const override { return PropertyKind::kNormal; }
  const char* name() const override { return "normal"; }
  void dequantize(const PropertyDescriptor& d, const std::vector<double>& means,
                  std::vector<VertexAttribute>& out) const override;
  // Encoder side, out of the vtable (property.h).
  static Status claim(const Mesh& mesh, const PropertyParams& params, std::vector<bool>& claimed,
                      std::vector<PropertyDescriptor>& out);
  static void quantize(const Mesh& mesh, const PropertyDescriptor& d, std::vector<uint32_t>& out);
  static void metric(const PropertyDescriptor& d, const double* mean, double* out);
};

}  // namespace salient::properties
