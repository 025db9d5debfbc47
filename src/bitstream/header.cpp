#include "bitstream/header.h"

#include <cmath>
#include <cstring>
#include <string>

#include "bitstream/byte_io.h"

namespace salient::bitstream {

namespace {

Status bad(const ByteReader& r, const std::string& why) {
  return Status(StatusCode::kCorruptData, "property descriptor: " + why, static_cast<int64_t>(r.position()));
}

/// A u8 header field naming one of `E`'s values up to `last`; a larger one is a newer format's
/// (`unsupported version`, at the field's offset).
template <typename E>
Status read_choice(ByteReader& r, E last, const char* what, E& out) {
  uint8_t v = 0;
  if (!r.u8(v)) return r.status();
  if (v > static_cast<uint8_t>(last))
    return Status(StatusCode::kUnsupportedVersion, std::string("unknown ") + what + " " + std::to_string(v),
                  static_cast<int64_t>(r.position()) - 1);
  out = static_cast<E>(v);
  return {};
}

/// One property descriptor (docs/FORMAT.md §2.1), every field checked.
Expected<PropertyDescriptor> parse_property(ByteReader& r, uint64_t vertex_count, uint64_t isolated_count,
                                            RefinementOrder order) {
  PropertyDescriptor d;
  uint8_t kind = 0, components = 0, sources = 0;
  if (!r.u8(kind) || !r.u8(components)) return r.status();
  if (kind < 1 || kind > 3)
    return Status(StatusCode::kUnsupportedVersion, "unknown property kind " + std::to_string(kind));
  d.kind = static_cast<PropertyKind>(kind);
  const int want_components = d.kind == PropertyKind::kNormal ? 2 : (d.kind == PropertyKind::kScalar ? 1 : 0);
  if (components < 1 || components > 4 || (want_components && components != want_components))
    return bad(r, "wrong component count");
  for (int k = 0; k < components; ++k) {
    uint8_t b = 0;
    if (!r.u8(b)) return r.status();
    if (b < 1 || b > kMaxPropertyBits) return bad(r, "component bits out of range");
    d.bits.push_back(b);
  }
  if (!r.u8(sources)) return r.status();
  const int want_sources = d.kind == PropertyKind::kColor ? components : (d.kind == PropertyKind::kNormal ? 3 : 1);
  if (sources != want_sources || (d.kind == PropertyKind::kColor && components < 3)) return bad(r, "wrong source count");
  for (int k = 0; k < sources; ++k) {
    uint64_t len = 0;
    if (!r.varint(len)) return r.status();
    if (len == 0 || len > 255) return bad(r, "source name length out of range");
    SourceAttribute s;
    for (uint64_t i = 0; i < len; ++i) {
      uint8_t ch;
      if (!r.u8(ch)) return r.status();
      s.name.push_back(static_cast<char>(ch));
    }
    uint8_t type = 0;
    if (!r.u8(type)) return r.status();
    if (type > static_cast<uint8_t>(ScalarType::kFloat64)) return bad(r, "unknown source type");
    s.type = static_cast<ScalarType>(type);
    d.sources.push_back(std::move(s));
  }
  if (d.kind == PropertyKind::kColor) {
    uint8_t space = 0;
    if (!r.u8(space)) return r.status();
    if (space > 1) return bad(r, "unknown colour space");
    d.color_space = static_cast<ColorSpace>(space);
  }
  if (d.kind == PropertyKind::kScalar) {
    if (!r.f64(d.scalar_min) || !r.f64(d.scalar_step)) return r.status();
    if (!std::isfinite(d.scalar_min) || !std::isfinite(d.scalar_step) || !(d.scalar_step > 0))
      return bad(r, "scalar range is not finite");
    // The largest value a component can decode to must be finite too (FORMAT.md §2.1).
    if (!std::isfinite(d.scalar_min + static_cast<double>((1u << d.bits[0]) - 1) * d.scalar_step))
      return bad(r, "scalar range ends beyond the largest double");
  }
  if (!r.u8(d.mean_slack)) return r.status();
  if (d.mean_slack > salient::kMaxMeanSlack) return bad(r, "mean_slack out of range");
  // The sums of the two trees (docs/FORMAT.md §2.1, §3.2), each checked against its own
  // vertex count. Every node's sum is at most its root's: below 2^60 the property coder's signed
  // arithmetic on sums cannot overflow (a real stream stays below 2^28 × 2^24).
  for (int tree = 0; tree < (isolated_count > 0 ? 2 : 1); ++tree) {
    const uint64_t count = tree == 0 ? vertex_count - isolated_count : isolated_count;
    for (int k = 0; k < components; ++k) {
      uint64_t sum = 0;
      if (!r.varint(sum)) return r.status();
      if (sum >= (uint64_t{1} << 60) || (count > 0 && sum / count > (1u << d.bits[k]) - 1))
        return bad(r, tree == 0 ? "root_sum too large" : "isolated_sum too large");
      if (count == 0 && sum != 0) return bad(r, "root_sum of an empty mesh");
      (tree == 0 ? d.root_sum : d.isolated_sum).push_back(sum);
    }
  }
  if (order == RefinementOrder::kData && !r.u8(d.order_weight)) return r.status();
  return d;
}

void write_property(ByteWriter& w, const PropertyDescriptor& d, RefinementOrder order) {
  w.u8(static_cast<uint8_t>(d.kind));
  w.u8(static_cast<uint8_t>(d.components()));
  for (uint8_t b : d.bits) w.u8(b);
  w.u8(static_cast<uint8_t>(d.sources.size()));
  for (const SourceAttribute& s : d.sources) {
    w.varint(s.name.size());
    for (char ch : s.name) w.u8(static_cast<uint8_t>(ch));
    w.u8(static_cast<uint8_t>(s.type));
  }
  if (d.kind == PropertyKind::kColor) w.u8(static_cast<uint8_t>(d.color_space));
  if (d.kind == PropertyKind::kScalar) {
    w.f64(d.scalar_min);
    w.f64(d.scalar_step);
  }
  w.u8(d.mean_slack);
  for (uint64_t s : d.root_sum) w.varint(s);
  for (uint64_t s : d.isolated_sum) w.varint(s);
  if (order == RefinementOrder::kData) w.u8(d.order_weight);
}

}  // namespace

Expected<StreamHeader> parse_header(std::span<const uint8_t> bytes, const DecoderLimits& limits) {
  ByteReader r(bytes);
  StreamHeader h;
  uint8_t magic[4];
  for (auto& m : magic)
    if (!r.u8(m)) return r.status();
  if (std::memcmp(magic, kMagic, 4) != 0)
    return Status(StatusCode::kCorruptData, "not a salient stream (bad magic)", 0);
  if (!r.u16(h.format_version)) return r.status();
  if (h.format_version != kFormatVersion)
    return Status(StatusCode::kUnsupportedVersion,
                  "format version " + std::to_string(h.format_version) + " (this build reads version " +
                      std::to_string(kFormatVersion) + ")",
                  4);
  uint8_t position_bits = 0, split = 0, property_count = 0;
  if (!r.u8(position_bits) || !r.u8(split)) return r.status();
  h.params.position_bits = position_bits;
  if (split > static_cast<uint8_t>(SplitMode::kData))
    return Status(StatusCode::kUnsupportedVersion, "unknown split mode " + std::to_string(split), 7);
  h.params.split = static_cast<SplitMode>(split);
  if (h.params.split == SplitMode::kData) {
    uint8_t nmax = 0;
    uint64_t share = 0;
    if (!r.u8(nmax) || !r.varint(share)) return r.status();
    h.params.nmax = nmax;
    // Checked here, before the narrowing; validate() below checks the range again.
    if (share < 1 || share > 65536)
      return Status(StatusCode::kCorruptData, "data_share out of range", static_cast<int64_t>(r.position()));
    h.params.data_share = static_cast<uint32_t>(share);
  }
  if (Status s = read_choice(r, RefinementOrder::kData, "refinement order", h.params.order); !s) return s;
  if (h.params.order == RefinementOrder::kData) {
    uint8_t gain = 0, step = 0, bend = 0, reach = 0;
    if (!r.u8(gain) || !r.u8(step) || !r.u8(bend) || !r.u8(reach)) return r.status();
    h.params.order_gain = gain;
    h.params.order_step = step;
    h.params.order_bend = bend;
    h.params.order_reach = reach;
  }
  uint64_t threshold = 0;
  if (!r.varint(threshold)) return r.status();
  // Checked here, before the narrowing; validate() below checks the range again (§2).
  if (threshold == 1 || threshold > (uint64_t{1} << 28))
    return Status(StatusCode::kCorruptData, "centroid_threshold out of range", static_cast<int64_t>(r.position()));
  h.params.centroid_threshold = static_cast<uint32_t>(threshold);
  if (threshold > 0) {
    uint8_t bits = 0;
    if (!r.u8(bits)) return r.status();
    h.params.centroid_bits = bits;
  }
  if (Status s = read_choice(r, Placement::kThinPlate, "placement", h.params.placement); !s) return s;
  if (Status s = read_choice(r, Outline::kThin, "outline", h.params.outline); !s) return s;
  h.params.outline_bits = 0;
  if (h.params.outline != Outline::kKept) {
    uint8_t bits = 0;
    if (!r.u8(bits)) return r.status();
    h.params.outline_bits = bits;
  }
  if (Status s = read_choice(r, DrawnMeans::kAtPlace, "drawn means", h.params.drawn_means); !s) return s;
  if (Status s = h.params.validate(); !s) return Status(StatusCode::kCorruptData, s.message(), 6);
  if (!r.varint(h.vertex_count) || !r.varint(h.triangle_count) || !r.varint(h.isolated_count)) return r.status();
  if (h.vertex_count > limits.max_vertices)
    return Status(StatusCode::kLimitExceeded, "vertex_count " + std::to_string(h.vertex_count) + " above the limit");
  if (h.triangle_count > limits.max_triangles)
    return Status(StatusCode::kLimitExceeded,
                  "triangle_count " + std::to_string(h.triangle_count) + " above the limit");
  // A tree of vertices no face uses only beside a surface tree of at least one vertex (§3.2).
  if (h.isolated_count > 0 && (h.isolated_count >= h.vertex_count || h.triangle_count == 0))
    return Status(StatusCode::kCorruptData, "isolated_count without a surface to set it apart from",
                  static_cast<int64_t>(r.position()));
  for (double& o : h.origin)
    if (!r.f64(o)) return r.status();
  if (!r.f64(h.cube_size)) return r.status();
  for (double o : h.origin)
    if (!std::isfinite(o)) return Status(StatusCode::kCorruptData, "origin is not finite");
  if (!std::isfinite(h.cube_size) || h.cube_size <= 0)
    return Status(StatusCode::kCorruptData, "cube_size is not a positive number");
  // The far corner of the cube too, so that every decoded coordinate is finite (FORMAT.md §2).
  for (double o : h.origin)
    if (!std::isfinite(o + h.cube_size)) return Status(StatusCode::kCorruptData, "origin + cube_size is not finite");
  if (!r.u8(property_count)) return r.status();
  for (int i = 0; i < property_count; ++i) {
    Expected<PropertyDescriptor> d = parse_property(r, h.vertex_count, h.isolated_count, h.params.order);
    if (!d) return d.status();
    h.properties.push_back(std::move(*d));
  }
  if (!r.varint(h.payload_bytes)) return r.status();
  if (h.payload_bytes > (uint64_t{1} << 40)) return Status(StatusCode::kLimitExceeded, "payload_bytes too large");
  h.header_bytes = static_cast<uint32_t>(r.position());
  return h;
}

std::vector<uint8_t> write_header(const StreamHeader& h) {
  ByteWriter w;
  for (uint8_t m : kMagic) w.u8(m);
  w.u16(kFormatVersion);
  w.u8(static_cast<uint8_t>(h.params.position_bits));
  w.u8(static_cast<uint8_t>(h.params.split));
  if (h.params.split == SplitMode::kData) {
    w.u8(static_cast<uint8_t>(h.params.nmax));
    w.varint(h.params.data_share);
  }
  w.u8(static_cast<uint8_t>(h.params.order));
  if (h.params.order == RefinementOrder::kData) {
    w.u8(static_cast<uint8_t>(h.params.order_gain));
    w.u8(static_cast<uint8_t>(h.params.order_step));
    w.u8(static_cast<uint8_t>(h.params.order_bend));
    w.u8(static_cast<uint8_t>(h.params.order_reach));
  }
  w.varint(h.params.centroid_threshold);
  if (h.params.centroid_threshold > 0) w.u8(static_cast<uint8_t>(h.params.centroid_bits));
  w.u8(static_cast<uint8_t>(h.params.placement));
  w.u8(static_cast<uint8_t>(h.params.outline));
  if (h.params.outline != Outline::kKept) w.u8(static_cast<uint8_t>(h.params.outline_bits));
  w.u8(static_cast<uint8_t>(h.params.drawn_means));
  w.varint(h.vertex_count);
  w.varint(h.triangle_count);
  w.varint(h.isolated_count);
  for (double o : h.origin) w.f64(o);
  w.f64(h.cube_size);
  w.u8(static_cast<uint8_t>(h.properties.size()));
  for (const PropertyDescriptor& d : h.properties) write_property(w, d, h.params.order);
  w.varint(h.payload_bytes);
  return std::move(w.bytes());
}

}  // namespace salient::bitstream
