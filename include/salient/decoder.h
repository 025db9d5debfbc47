// Decoding .spm streams, whole or any prefix of them, and as the bytes arrive.
//
// Safety contract: every function here treats its input as hostile. Any byte sequence either
// decodes to a valid mesh or yields a Status; none crashes, hangs or allocates beyond the
// DecoderLimits. Work is bounded by vertex_count × (3 × position_bits + 1) events.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "salient/mesh.h"
#include "salient/params.h"
#include "salient/status.h"
#include "salient/stream_info.h"

namespace salient {

/// Parses just the header.
Expected<StreamHeader> read_header(std::span<const uint8_t> bytes, const DecoderLimits& limits = {});

class ProgressiveDecoder {
 public:
  explicit ProgressiveDecoder(DecoderLimits limits = {});
  ~ProgressiveDecoder();
  ProgressiveDecoder(const ProgressiveDecoder&) = delete;
  ProgressiveDecoder& operator=(const ProgressiveDecoder&) = delete;

  /// Appends bytes as they arrive and decodes every event they complete. An event is applied
  /// only once all the bytes it depends on are here; a partial event waits for more bytes.
  Status feed(std::span<const uint8_t> bytes);
  /// Stops after this many events in total (for tests and rate control); default: no limit.
  void set_event_limit(uint64_t max_events);
  /// Whether cost() is kept up to date (default yes); off, decoding is a little faster.
  void set_cost_tracking(bool on);

  bool has_header() const;
  const StreamHeader& header() const;  // only when has_header()
  uint64_t events_decoded() const;
  uint64_t bytes_consumed() const;     // header + payload bytes the applied events depend on
  bool complete() const;               // every event of the stream has been applied
  const CostReport& cost() const;      // information content of the applied events

  /// The current level of detail: one vertex per non-empty cell at its centre, the triangles
  /// of the current complex (a triangle seen with both orientations is written twice).
  Mesh current_mesh() const;
  /// The same level of detail, read straight from the decoder's state (no copy); valid while
  /// this decoder lives and is not fed.
  std::unique_ptr<MeshSource> current_source() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

struct DecodeOptions {
  uint64_t max_bytes = UINT64_MAX;   // use only this prefix of the input
  uint64_t max_events = UINT64_MAX;  // stop after this many events
  bool track_cost = true;            // fill DecodeResult::cost (a little slower)
  bool build_mesh = true;            // fill DecodeResult::mesh; if not, DecodeResult::source
  // When set, the input is fed in about a hundred steps, each followed by a call with the bytes
  // fed so far and the bytes to feed (the CLI draws a bar); the result is the same.
  std::function<void(uint64_t done, uint64_t total)> progress;
  DecoderLimits limits;
};

struct DecodeResult {
  Mesh mesh;  // empty unless DecodeOptions::build_mesh
  /// Unless DecodeOptions::build_mesh: the level of detail as a MeshSource (write_ply_file
  /// writes it without a Mesh copy), which holds the decoder's state.
  std::shared_ptr<const MeshSource> source;
  StreamHeader header;
  uint64_t events = 0;
  uint64_t bytes_used = 0;
  bool complete = false;
  CostReport cost;
};

/// Decodes a whole stream or a prefix of it. A prefix that holds the header always decodes to
/// a valid (coarser) mesh; a prefix without a complete header is kTruncated.
Expected<DecodeResult> decode(std::span<const uint8_t> bytes, const DecodeOptions& options = {});

}  // namespace salient
