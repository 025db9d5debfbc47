#include "properties/scalar.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace salient::properties {

Status ScalarPropertyType::claim(const Mesh& mesh, const PropertyParams& params, std::vector<bool>& claimed,
                                 std::vector<PropertyDescriptor>& out) {
  for (size_t i = 0; i < mesh.attributes.size(); ++i) {
    if (claimed[i]) continue;
    const VertexAttribute& a = mesh.attributes[i];
    int bits = params.scalar_bits;
    if (auto it = params.scalar_bits_by_name.find(a.name); it != params.scalar_bits_by_name.end()) bits = it->second;
    double lo = 0, hi = 0;
    if (!a.values.empty()) {
      const auto [mn, mx] = std::minmax_element(a.values.begin(), a.values.end());
      lo = *mn;
      hi = *mx;
    }
    if (!std::isfinite(lo) || !std::isfinite(hi))
      return Status(StatusCode::kInvalidArgument, "attribute '" + a.name + "' has non-finite values");
    PropertyDescriptor d;
    d.kind = PropertyKind::kScalar;
    d.sources.push_back({a.name, a.type});
    const double cells = static_cast<double>((1u << bits) - 1);
    d.scalar_min = lo;
    // Integers whose whole range fits the grid keep step 1: they round-trip exactly.
    if (hi == lo) {
      d.scalar_step = 1;
    } else if (is_integer(a.type) && hi - lo <= cells) {
      d.scalar_step = 1;
      bits = std::max(1, static_cast<int>(std::ceil(std::log2(hi - lo + 1))));
    } else {
      // The header requires step > 0 and scalar_min + (2^bits - 1) step finite (FORMAT.md
      // §2.1): a range too small for `cells` steps of a double takes the smallest step, one
      // ending at the largest double is brought down by the ulp its rounding may have added.
      d.scalar_step = std::max((hi - lo) / cells, std::numeric_limits<double>::denorm_min());
      while (!std::isfinite(lo + cells * d.scalar_step)) d.scalar_step = std::nextafter(d.scalar_step, 0.0);
    }
    d.bits = {static_cast<uint8_t>(bits)};
    claimed[i] = true;
    out.push_back(std::move(d));
  }
  return Status::ok();
}

void ScalarPropertyType::quantize(const Mesh& mesh, const PropertyDescriptor& d, std::vector<uint32_t>& out) {
  const VertexAttribute& a = *mesh.find_attribute(d.sources[0].name);
  const double cells = static_cast<double>((1u << d.bits[0]) - 1);
  out.resize(a.values.size());
  for (size_t v = 0; v < a.values.size(); ++v)
    out[v] = static_cast<uint32_t>(std::clamp(std::round((a.values[v] - d.scalar_min) / d.scalar_step), 0.0, cells));
}

void ScalarPropertyType::dequantize(const PropertyDescriptor& d, const std::vector<double>& means,
                                    std::vector<VertexAttribute>& out) const {
  VertexAttribute a;
  a.name = d.sources[0].name;
  a.type = d.sources[0].type;
  a.values.resize(means.size());
  for (size_t v = 0; v < means.size(); ++v) {
    const double x = d.scalar_min + means[v] * d.scalar_step;
    a.values[v] = to_type(a.type, x);
  }
  out.push_back(std::move(a));
}

void ScalarPropertyType::metric(const PropertyDescriptor& d, const double* mean, double* out) {
  // Absolute difference (paper §3.2) in percent of the range.
  const double range = std::max(1.0, static_cast<double>((1u << d.bits[0]) - 1));
  out[0] = 100.0 * mean[0] / range;
  out[1] = out[2] = 0;
}

}  // namespace salient::properties
