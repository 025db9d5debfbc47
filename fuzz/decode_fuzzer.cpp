// The decoder on arbitrary bytes (libFuzzer): whole-buffer decode and the streaming decoder fed
// in pieces must return a valid mesh or a Status, never crash, hang or read out of bounds.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "salient/decoder.h"

namespace {

salient::DecoderLimits fuzz_limits() {
  // Small enough that a hostile header cannot make one input take seconds or gigabytes.
  salient::DecoderLimits limits;
  limits.max_vertices = 1u << 16;
  limits.max_triangles = 1u << 17;
  return limits;
}

void check(const salient::Mesh& mesh) {
  if (!salient::validate(mesh)) std::abort();  // a decoded mesh must always be valid
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span<const uint8_t> bytes(data, size);
  salient::DecodeOptions options;
  options.limits = fuzz_limits();
  if (salient::Expected<salient::DecodeResult> r = salient::decode(bytes, options)) check(r->mesh);

  // The same bytes as a download: pieces whose sizes follow the first byte.
  salient::ProgressiveDecoder decoder(fuzz_limits());
  const size_t piece = size > 0 ? 1 + data[0] % 97 : 1;
  for (size_t at = 0; at < size; at += piece) {
    if (!decoder.feed(bytes.subspan(at, std::min(piece, size - at)))) return 0;
  }
  if (decoder.has_header()) check(decoder.current_mesh());
  return 0;
}
