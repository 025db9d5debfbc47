// The stream header (docs/FORMAT.md §2): written by the encoder, parsed by the decoder.
#pragma once

#include <bit>
#include <cstdint>
#include <span>
#include <vector>

#include "salient/params.h"
#include "salient/status.h"
#include "salient/stream_info.h"

namespace salient::bitstream {

inline constexpr uint8_t kMagic[4] = {'S', 'P', 'M', '1'};
inline constexpr uint16_t kFormatVersion = 18;

/// How many low bits of a split's property residuals wait for a later event (docs/FORMAT.md
/// §5.6), for a split whose smaller child holds `count` vertices: none for a single vertex or
/// with mean_slack 0, else floor(log2 count) + mean_slack - 2, so that the children's means are
/// known to within 2^(mean_slack - 3) grid units until then.
inline int sum_shift(uint64_t count, uint8_t mean_slack) {
  if (mean_slack == 0 || count <= 1) return 0;
  const int s = static_cast<int>(std::bit_width(count)) - 1 + mean_slack - 2;
  return s > 0 ? s : 0;
}

/// Parses and checks a header; on success header_bytes is set.
Expected<StreamHeader> parse_header(std::span<const uint8_t> bytes, const DecoderLimits& limits);
/// Serialises a header (header_bytes is ignored and recomputed by the parser).
std::vector<uint8_t> write_header(const StreamHeader& header);

}  // namespace salient::bitstream
