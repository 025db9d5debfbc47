// Typed options: what is written to the stream (StreamParams) apart from encoder-only choices.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>

#include "salient/status.h"

namespace salient {

enum class SplitMode : uint8_t {
  kMiddle = 0,  // Gandoin–Devillers: middle cut across the longest side, inferred by the decoder
};

const char* split_mode_name(SplitMode mode);
Expected<SplitMode> parse_split_mode(const std::string& name);

/// How colours are quantized (docs/FORMAT.md §2.1).
enum class ColorSpace : uint8_t {
  kRgb8 = 0,  // 8 bits per channel: exact for 8-bit inputs
  kLuv = 1,   // CIE L*u*v* (sRGB, D65), the paper's 9/6/6 bits by default
};
const char* color_space_name(ColorSpace space);
Expected<ColorSpace> parse_color_space(const std::string& name);

/// How per-vertex properties are quantized; each attribute of the input becomes part of a
/// colour, a normal or a scalar property (nothing is dropped).
struct PropertyParams {
  ColorSpace color = ColorSpace::kLuv;
  std::array<int, 3> color_bits = {9, 6, 6};  // L, u, v (kLuv only)
  int normal_bits = 10;                       // per octahedral coordinate
  int scalar_bits = 16;
  std::map<std::string, int> scalar_bits_by_name;  // overrides, e.g. temperature=20
  // nx ny nz that are not unit vectors are kept as three scalars unless this says to code
  // their directions (lengths are then lost, as in Draco). Encoder-only: not in the stream.
  bool normals_as_directions = false;

  Status validate() const;
};

/// Parameters that go into the stream header; the decoder needs all of them.
struct StreamParams {
  int position_bits = 14;  // bits per coordinate over the bounding cube (Draco's -qp)
  SplitMode split = SplitMode::kMiddle;
  PropertyParams properties;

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
