// Per-vertex properties (paper §3.2, docs/FORMAT.md §2.1 and §5.6): what each type supplies, in one place.
//
// A property is quantized to C non-negative integer components per vertex. The stream carries,
// for every cell, the SUM of its vertices' quantized components: the parent's value is the
// count-weighted average of its children by construction, the second child's sum follows
// exactly from the first (sum2 = sum - sum1), and a single-vertex cell holds the exact value.
// Each type supplies the rest: which input attributes it takes, quantization, the attribute
// values for a cell's mean (dequantization), and a distance (for the data-driven cut).
// Adding a type: one file with a PropertyType, plus its lines in property_types.cpp.
// Only dequantize() is virtual: what the encoder alone runs (claim, quantize, metric) is
// dispatched by kind (describe_properties, quantize_property, property_metric), so that a
// decoder, which never calls it, does not carry it: through the vtable it was 2 KB of the
// WebAssembly package (issue 11's limit of 80 KB).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "salient/mesh.h"
#include "salient/params.h"
#include "salient/status.h"
#include "salient/stream_info.h"

namespace salient::properties {


class PropertyType {
 public:
  virtual ~PropertyType() = default;
  virtual PropertyKind kind() const = 0;
  virtual const char* name() const = 0;

  /// Decoder: attribute values (one vector per source, n entries) for per-vertex mean
  /// components (n x C, row-major).
  virtual void dequantize(const PropertyDescriptor& d, const std::vector<double>& means,
                          std::vector<VertexAttribute>& out) const = 0;
  // Each type also has, as static members (see above):
  //   Status claim(const Mesh&, const PropertyParams&, std::vector<bool>& claimed,
  //                std::vector<PropertyDescriptor>& out)
  //     encoder: takes the attributes it codes among those not yet `claimed`, and appends
  //     their descriptors (root sums are filled in later);
  //   void quantize(const Mesh&, const PropertyDescriptor&, std::vector<uint32_t>& out)
  //     encoder: the quantized components of every vertex, row-major n x C;
  //   void metric(const PropertyDescriptor&, const double* mean, double* out)
  //     the distance of paper §3.2 as a Euclidean embedding (property_metric below).
};

/// The distance of paper §3.2 as a Euclidean embedding: mean components to kMetricDims
/// coordinates whose differences are just-noticeable units (colour: L*u*v*, so 1 = ΔE 1;
/// normal: the unit vector in degrees, chord ≈ angle; scalar: percent of its range). Voxel
/// averages for the data-driven cut are taken in this space (the paper averages colours in
/// L*u*v*).
inline constexpr int kMetricDims = 3;
void property_metric(const PropertyDescriptor& d, const double* mean, double* out);
/// |metric(a) - metric(b)|.
double property_distance(const PropertyDescriptor& d, const double* a, const double* b);
/// Encoder: the quantized components of every vertex for descriptor `d`, row-major n x C.
void quantize_property(const Mesh& mesh, const PropertyDescriptor& d, std::vector<uint32_t>& out);

/// The registered types, in claiming order (colour, normal, then scalar takes the rest).
const std::vector<const PropertyType*>& property_types();
const PropertyType* property_type(PropertyKind kind);

/// Encoder: the descriptors of every attribute of `mesh` (each attribute in exactly one).
Expected<std::vector<PropertyDescriptor>> describe_properties(const Mesh& mesh, const PropertyParams& params);

/// Value of an integer-typed source, read as a double in [0, type max] and its maximum.
double type_max(ScalarType t);
bool is_integer(ScalarType t);
/// Decoder: a dequantized value as its type holds it (integers rounded, every value clamped to
/// the type's range), so a decoded mesh always passes validate() even from a hostile header.
double to_type(ScalarType t, double v);

}  // namespace salient::properties
