// The C ABI of the WebAssembly decoder (web/src/decoder.js wraps it): a ProgressiveDecoder fed
// from JavaScript, and its current level of detail as flat arrays that JavaScript copies out of
// the WASM memory: positions as float32 (as `salient decode` writes them to PLY), indices as
// uint32, each attribute in its own ScalarType.
//
// Hand-written because no packaged tool makes a C ABI for a C++ class; embind would add its
// runtime to the package (issue 11: ≤ 80 KB gzipped) and exceptions to the decoder.
// Every function that can fail returns a StatusCode (0 = ok); the message and byte offset of
// the last failure are kept in the handle. Nothing here traps on hostile bytes: the decoder
// returns a Status for them (include/salient/decoder.h, safety contract).
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <span>
#include <vector>

#include "mesh/stored_value.h"
#include "salient/decoder.h"

namespace {

using salient::ScalarType;

// The level of detail last asked for, in the layouts JavaScript reads.
struct Level {
  std::vector<float> positions;   // x y z per vertex
  std::vector<salient::Triangle> triangles;  // three uint32 indices each, read as one array
  std::vector<std::vector<uint8_t>> attributes;  // values in the attribute's ScalarType
  std::vector<const salient::VertexAttribute*> sources;
};

struct Handle {
  explicit Handle(salient::DecoderLimits limits) : limits(limits), decoder(limits) { decoder.set_cost_tracking(false); }
  salient::DecoderLimits limits;
  salient::ProgressiveDecoder decoder;
  salient::Status status;
  std::vector<uint8_t> staging;  // the chunk JavaScript writes before salient_feed
  uint64_t event_limit = 0;      // where the last salient_feed was to stop
  std::unique_ptr<salient::MeshSource> source;  // of `level`, kept for the attribute names
  Level level;
};

template <typename T>
void store(const std::vector<double>& values, std::vector<uint8_t>& out) {
  out.resize(values.size() * sizeof(T));
  uint8_t* at = out.data();
  for (double v : values) {
    T x;
    if constexpr (std::is_floating_point_v<T>) {
      x = static_cast<T>(v);
    } else {
      x = salient::stored_integer<T>(v);
    }
    std::memcpy(at, &x, sizeof x);
    at += sizeof x;
  }
}

void store_attribute(const salient::VertexAttribute& a, std::vector<uint8_t>& out) {
  switch (a.type) {
    case ScalarType::kInt8: store<int8_t>(a.values, out); break;
    case ScalarType::kUInt8: store<uint8_t>(a.values, out); break;
    case ScalarType::kInt16: store<int16_t>(a.values, out); break;
    case ScalarType::kUInt16: store<uint16_t>(a.values, out); break;
    case ScalarType::kInt32: store<int32_t>(a.values, out); break;
    case ScalarType::kUInt32: store<uint32_t>(a.values, out); break;
    case ScalarType::kFloat32: store<float>(a.values, out); break;
    case ScalarType::kFloat64: store<double>(a.values, out); break;
  }
}

void build_level(Handle& h) {
  h.source = h.decoder.current_source();
  const salient::MeshSource& mesh = *h.source;
  Level& level = h.level;
  const size_t n = mesh.vertex_count();
  level.positions.resize(3 * n);
  // Blocks of positions through a small buffer, as the PLY writer reads them.
  std::vector<salient::Position> block(std::min<size_t>(n, 4096));
  for (size_t first = 0; first < n; first += block.size()) {
    const std::span<salient::Position> part = std::span(block).first(std::min(block.size(), n - first));
    mesh.positions(first, part);
    float* out = level.positions.data() + 3 * first;
    for (const salient::Position& p : part)
      for (double c : p) *out++ = static_cast<float>(c);
  }
  // Straight into the array JavaScript copies (a MeshSource may hand out fewer per call).
  level.triangles.resize(mesh.triangle_count());
  const std::span<salient::Triangle> all(level.triangles);
  size_t cursor = 0;
  for (size_t filled = 0, got; filled < all.size(); filled += got)
    if ((got = mesh.triangles(cursor, all.subspan(filled))) == 0) break;
  const std::vector<salient::VertexAttribute>& attributes = mesh.attributes();
  level.attributes.resize(attributes.size());
  level.sources.clear();
  for (size_t i = 0; i < attributes.size(); ++i) {
    store_attribute(attributes[i], level.attributes[i]);
    level.sources.push_back(&attributes[i]);
  }
}

uint32_t fail(Handle& h, salient::Status status) {
  h.status = std::move(status);
  return static_cast<uint32_t>(h.status.code());
}

}  // namespace

extern "C" {

/// A decoder with these limits (vertex and triangle counts a header may announce).
Handle* salient_create(double max_vertices, double max_triangles) {
  salient::DecoderLimits limits;
  limits.max_vertices = static_cast<uint64_t>(max_vertices);
  limits.max_triangles = static_cast<uint64_t>(max_triangles);
  return new Handle(limits);
}
void salient_destroy(Handle* h) { delete h; }

/// Room for the next chunk of `n` bytes; JavaScript writes it there, then calls salient_feed.
uint8_t* salient_staging(Handle* h, uint32_t n) {
  h->staging.resize(n);
  return h->staging.data();
}
/// Feeds the staged bytes (none on a second call) and decodes at most `max_events` more events;
/// salient_paused says whether it stopped there. JavaScript calls it again until not paused:
/// V8 runs a WASM function in its baseline code until that call returns (it has no on-stack
/// replacement for WASM), so one call decoding a whole stream ran the event loop unoptimised
/// throughout, a seventh of the decode time.
uint32_t salient_feed(Handle* h, double max_events) {
  h->event_limit = h->decoder.events_decoded() + static_cast<uint64_t>(max_events);
  h->decoder.set_event_limit(h->event_limit);
  salient::Status status = h->decoder.feed(h->staging);
  h->staging.clear();
  if (!status) return fail(*h, std::move(status));
  return 0;
}
uint32_t salient_paused(const Handle* h) {
  return !h->decoder.complete() && h->decoder.events_decoded() == h->event_limit;
}

/// Parses just the header of the staged bytes (read_header) into `fields`: vertex_count,
/// triangle_count, header_bytes, split.
uint32_t salient_read_header(Handle* h, double* fields) {
  salient::Expected<salient::StreamHeader> header = salient::read_header(h->staging, h->limits);
  if (!header) return fail(*h, header.status());
  fields[0] = static_cast<double>(header->vertex_count);
  fields[1] = static_cast<double>(header->triangle_count);
  fields[2] = header->header_bytes;
  fields[3] = static_cast<double>(header->params.split);
  return 0;
}

const char* salient_error_message(const Handle* h) { return h->status.message().c_str(); }
double salient_error_offset(const Handle* h) { return static_cast<double>(h->status.byte_offset()); }

uint32_t salient_has_header(const Handle* h) { return h->decoder.has_header(); }
uint32_t salient_complete(const Handle* h) { return h->decoder.complete(); }
double salient_events(const Handle* h) { return static_cast<double>(h->decoder.events_decoded()); }
double salient_bytes_consumed(const Handle* h) { return static_cast<double>(h->decoder.bytes_consumed()); }
// Header fields (docs/FORMAT.md §2); only once salient_has_header.
double salient_vertex_count(const Handle* h) { return static_cast<double>(h->decoder.header().vertex_count); }
double salient_triangle_count(const Handle* h) { return static_cast<double>(h->decoder.header().triangle_count); }
uint32_t salient_header_bytes(const Handle* h) { return h->decoder.header().header_bytes; }
uint32_t salient_split_mode(const Handle* h) { return static_cast<uint32_t>(h->decoder.header().params.split); }

/// Builds the current level of detail; the accessors below read it until the next call.
void salient_build_level(Handle* h) { build_level(*h); }
uint32_t salient_level_vertices(const Handle* h) { return static_cast<uint32_t>(h->level.positions.size() / 3); }
uint32_t salient_level_triangles(const Handle* h) { return static_cast<uint32_t>(h->level.triangles.size()); }
const float* salient_level_positions(const Handle* h) { return h->level.positions.data(); }
// std::array has no padding, so the triangles are 3 × count uint32 values in a row.
static_assert(sizeof(salient::Triangle) == 3 * sizeof(uint32_t));
const uint32_t* salient_level_indices(const Handle* h) {
  return reinterpret_cast<const uint32_t*>(h->level.triangles.data());
}
uint32_t salient_level_attribute_count(const Handle* h) { return static_cast<uint32_t>(h->level.sources.size()); }
const char* salient_level_attribute_name(const Handle* h, uint32_t i) { return h->level.sources[i]->name.c_str(); }
/// The attribute's ScalarType (include/salient/mesh.h order: int8 .. float64).
uint32_t salient_level_attribute_type(const Handle* h, uint32_t i) {
  return static_cast<uint32_t>(h->level.sources[i]->type);
}
const uint8_t* salient_level_attribute_data(const Handle* h, uint32_t i) { return h->level.attributes[i].data(); }
/// Frees the level's arrays once JavaScript has copied them.
void salient_release_level(Handle* h) {
  h->level = Level{};
  h->source.reset();
}

}  // extern "C"
