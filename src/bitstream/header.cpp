#include "bitstream/header.h"

#include <cmath>
#include <cstring>
#include <string>

#include "bitstream/byte_io.h"

namespace salient::bitstream {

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
  if (split != static_cast<uint8_t>(SplitMode::kMiddle))
    return Status(StatusCode::kUnsupportedVersion, "unknown split mode " + std::to_string(split), 7);
  h.params.split = static_cast<SplitMode>(split);
  if (Status s = h.params.validate(); !s) return Status(StatusCode::kCorruptData, s.message(), 6);
  if (!r.varint(h.vertex_count) || !r.varint(h.triangle_count)) return r.status();
  if (h.vertex_count > limits.max_vertices)
    return Status(StatusCode::kLimitExceeded, "vertex_count " + std::to_string(h.vertex_count) + " above the limit");
  if (h.triangle_count > limits.max_triangles)
    return Status(StatusCode::kLimitExceeded,
                  "triangle_count " + std::to_string(h.triangle_count) + " above the limit");
  for (double& o : h.origin)
    if (!r.f64(o)) return r.status();
  if (!r.f64(h.cube_size)) return r.status();
  for (double o : h.origin)
    if (!std::isfinite(o)) return Status(StatusCode::kCorruptData, "origin is not finite");
  if (!std::isfinite(h.cube_size) || h.cube_size <= 0)
    return Status(StatusCode::kCorruptData, "cube_size is not a positive number");
  if (!r.u8(property_count)) return r.status();
  if (property_count != 0)
    return Status(StatusCode::kUnsupportedVersion, "property descriptors are not supported by this build");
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
  w.varint(h.vertex_count);
  w.varint(h.triangle_count);
  for (double o : h.origin) w.f64(o);
  w.f64(h.cube_size);
  w.u8(0);  // property_count: properties are coded from format version 2 on
  w.varint(h.payload_bytes);
  return std::move(w.bytes());
}

}  // namespace salient::bitstream
