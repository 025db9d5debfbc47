#include <algorithm>
#include <cmath>
#include <limits>

#include "properties/color.h"
#include "properties/normal.h"
#include "properties/property.h"
#include "properties/scalar.h"

namespace salient::properties {

const std::vector<const PropertyType*>& property_types() {
  static const ColorType color;
  static const NormalType normal;
  static const ScalarPropertyType scalar;
  static const std::vector<const PropertyType*> types = {&color, &normal, &scalar};
  return types;
}

const PropertyType* property_type(PropertyKind kind) {
  for (const PropertyType* t : property_types())
    if (t->kind() == kind) return t;
  return nullptr;
}

}  // namespace salient::properties

namespace salient {

std::string PropertyDescriptor::label() const {
  using namespace properties;
  const PropertyType* t = property_type(kind);
  std::string s = t ? t->name() : "unknown";
  s += "(";
  for (size_t i = 0; i < sources.size(); ++i) s += (i ? "," : "") + sources[i].name;
  return s + ")";
}

}  // namespace salient

namespace salient::properties {

Expected<std::vector<PropertyDescriptor>> describe_properties(const Mesh& mesh, const PropertyParams& params) {
  SALIENT_RETURN_IF_ERROR(params.validate());
  std::vector<bool> claimed(mesh.attributes.size(), false);
  std::vector<PropertyDescriptor> out;
  // In claiming order: colour, normal, then scalar takes the rest.
  SALIENT_RETURN_IF_ERROR(ColorType::claim(mesh, params, claimed, out));
  SALIENT_RETURN_IF_ERROR(NormalType::claim(mesh, params, claimed, out));
  SALIENT_RETURN_IF_ERROR(ScalarPropertyType::claim(mesh, params, claimed, out));
  for (size_t i = 0; i < claimed.size(); ++i)
    if (!claimed[i])
      return Status(StatusCode::kInvalidArgument, "attribute '" + mesh.attributes[i].name + "' cannot be coded");
  if (out.size() > 200) return Status(StatusCode::kLimitExceeded, "more than 200 properties");
  return out;
}

void property_metric(const PropertyDescriptor& d, const double* mean, double* out) {
  switch (d.kind) {
    case PropertyKind::kColor: return ColorType::metric(d, mean, out);
    case PropertyKind::kNormal: return NormalType::metric(d, mean, out);
    case PropertyKind::kScalar: return ScalarPropertyType::metric(d, mean, out);
  }
}

void quantize_property(const Mesh& mesh, const PropertyDescriptor& d, std::vector<uint32_t>& out) {
  switch (d.kind) {
    case PropertyKind::kColor: return ColorType::quantize(mesh, d, out);
    case PropertyKind::kNormal: return NormalType::quantize(mesh, d, out);
    case PropertyKind::kScalar: return ScalarPropertyType::quantize(mesh, d, out);
  }
}

double property_distance(const PropertyDescriptor& d, const double* a, const double* b) {
  double ma[kMetricDims] = {}, mb[kMetricDims] = {};
  property_metric(d, a, ma);
  property_metric(d, b, mb);
  double s = 0;
  for (int i = 0; i < kMetricDims; ++i) s += (ma[i] - mb[i]) * (ma[i] - mb[i]);
  return std::sqrt(s);
}

bool is_integer(ScalarType t) { return t != ScalarType::kFloat32 && t != ScalarType::kFloat64; }

double type_max(ScalarType t) {
  switch (t) {
    case ScalarType::kInt8: return 127;
    case ScalarType::kUInt8: return 255;
    case ScalarType::kInt16: return 32767;
    case ScalarType::kUInt16: return 65535;
    case ScalarType::kInt32: return 2147483647.0;
    case ScalarType::kUInt32: return 4294967295.0;
    case ScalarType::kFloat32:
    case ScalarType::kFloat64: return 1.0;
  }
  return 1.0;
}

double to_type(ScalarType t, double v) {
  double lo = 0, hi = 0;
  switch (t) {
    case ScalarType::kInt8: lo = -128, hi = 127; break;
    case ScalarType::kUInt8: hi = 255; break;
    case ScalarType::kInt16: lo = -32768, hi = 32767; break;
    case ScalarType::kUInt16: hi = 65535; break;
    case ScalarType::kInt32: lo = -2147483648.0, hi = 2147483647.0; break;
    case ScalarType::kUInt32: hi = 4294967295.0; break;
    case ScalarType::kFloat32: hi = std::numeric_limits<float>::max(), lo = -hi; break;
    case ScalarType::kFloat64: return v;
  }
  return std::clamp(is_integer(t) ? std::round(v) : v, lo, hi);
}

}  // namespace salient::properties
