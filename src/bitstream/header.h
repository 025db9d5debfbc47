// The stream header (docs/FORMAT.md §2): written by the encoder, parsed by the decoder.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "salient/params.h"
#include "salient/status.h"
#include "salient/stream_info.h"

namespace salient::bitstream {

inline constexpr uint8_t kMagic[4] = {'S', 'P', 'M', '1'};
inline constexpr uint16_t kFormatVersion = 6;

/// Parses and checks a header; on success header_bytes is set.
Expected<StreamHeader> parse_header(std::span<const uint8_t> bytes, const DecoderLimits& limits);
/// Serialises a header (header_bytes is ignored and recomputed by the parser).
std::vector<uint8_t> write_header(const StreamHeader& header);

}  // namespace salient::bitstream
