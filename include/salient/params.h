// Typed options: what is written to the stream (StreamParams) apart from encoder-only choices.
#pragma once

#include <cstdint>
#include <string>

#include "salient/status.h"

namespace salient {

enum class SplitMode : uint8_t {
  kMiddle = 0,  // Gandoin–Devillers: middle cut across the longest side, inferred by the decoder
};

const char* split_mode_name(SplitMode mode);
Expected<SplitMode> parse_split_mode(const std::string& name);

/// Parameters that go into the stream header; the decoder needs all of them.
struct StreamParams {
  int position_bits = 14;  // bits per coordinate over the bounding cube (Draco's -qp)
  SplitMode split = SplitMode::kMiddle;

  Status validate() const;
};

/// Choices that only affect the encoder's work, never the meaning of the stream.
struct EncoderOptions {
  bool progress = false;  // print a progress indication on stderr

  Status validate() const { return Status::ok(); }
};

/// Limits the decoder enforces before allocating anything (hostile input).
struct DecoderLimits {
  uint64_t max_vertices = 1ull << 28;
  uint64_t max_triangles = 1ull << 29;
};

}  // namespace salient
