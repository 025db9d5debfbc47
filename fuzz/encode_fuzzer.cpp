// The encoder on whatever the readers make of arbitrary bytes (libFuzzer). The first byte picks
// the reader (PLY, OFF, OBJ, legacy VTK, VTP) and the stream parameters. Every mesh a reader
// returns must encode (middle cut: always; data-driven cut: or a Status that is not kInternal),
// with the encoder's own round-trip check on (EncoderOptions::verify), and the stream must
// decode to the input: the same vertex count, each input vertex at the centre of its grid cell
// (docs/FORMAT.md §2, "Quantization"), the same attributes, no more triangles.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <vector>

#include "salient/decoder.h"
#include "salient/encoder.h"
#include "salient/io.h"

namespace {

using salient::Position;

// The decoder's world coordinate of grid index q (FORMAT.md §2), computed as it computes it.
double cell_centre(const salient::StreamHeader& h, int axis, double q) {
  const double step = h.cube_size / static_cast<double>(uint64_t{1} << h.params.position_bits);
  return h.origin[axis] + 0.5 * (2 * q + 1) * step;
}

// Where the decoder must put input position p: the centre of the cell the encoder's quantizer
// puts it in. Aborts when that centre is not within a step (and rounding) of p.
Position expected_position(const salient::StreamHeader& h, const Position& p) {
  const double cells = static_cast<double>(uint64_t{1} << h.params.position_bits);
  const double step = h.cube_size / cells;
  Position out{};
  for (int a = 0; a < 3; ++a) {
    const double g = std::floor((p[a] - h.origin[a]) * (cells / h.cube_size));
    out[a] = cell_centre(h, a, std::clamp(g, 0.0, cells - 1));
    const double slack = 8 * std::numeric_limits<double>::epsilon() * std::max(std::fabs(p[a]), std::fabs(h.origin[a]));
    if (!(std::fabs(out[a] - p[a]) <= step + slack)) std::abort();  // the quantizer lost the vertex
  }
  return out;
}

void compare(const salient::Mesh& input, const std::vector<uint8_t>& stream) {
  const salient::Expected<salient::DecodeResult> decoded = salient::decode(stream);
  if (!decoded || !decoded->complete) std::abort();  // verify said it decodes
  const salient::Mesh& out = decoded->mesh;
  if (!salient::validate(out)) std::abort();
  if (out.positions.size() != input.positions.size()) std::abort();
  if (out.triangles.size() > input.triangles.size()) std::abort();
  std::vector<Position> want;
  want.reserve(input.positions.size());
  for (const Position& p : input.positions) want.push_back(expected_position(decoded->header, p));
  std::vector<Position> got = out.positions;
  std::sort(want.begin(), want.end());
  std::sort(got.begin(), got.end());
  if (want != got) std::abort();
  if (out.attributes.size() != input.attributes.size()) std::abort();
  for (const salient::VertexAttribute& a : input.attributes)
    if (!out.find_attribute(a.name)) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::vector<uint8_t> bytes(data + 1, data + size);
  const uint8_t pick = data[0];
  salient::Expected<salient::Mesh> mesh = [&]() -> salient::Expected<salient::Mesh> {
    switch (pick % 5) {
      case 0: return salient::read_ply(bytes);
      case 1: return salient::read_off(bytes);
      case 2: return salient::read_obj_bytes(bytes);
      case 3: return salient::read_vtk(bytes);
      default: return salient::read_vtp(bytes);
    }
  }();
  if (!mesh) return 0;
  if (!salient::validate(*mesh)) std::abort();  // readers return only valid meshes

  salient::StreamParams params;
  const int choice = pick / 5;  // 0..51
  params.position_bits = 1 + (choice * 7) % 30;
  params.split = choice % 4 == 3 ? salient::SplitMode::kData : salient::SplitMode::kMiddle;
  params.properties.color = choice % 2 ? salient::ColorSpace::kRgb8 : salient::ColorSpace::kLuv;
  salient::EncoderOptions options;
  options.verify = true;
  options.choose_data_cuts = choice % 8 == 7;  // half of the data cuts: the CLI's choice of policy
  const salient::Expected<salient::EncodeResult> enc = salient::encode(*mesh, params, options);
  if (!enc) {
    // A valid mesh always encodes with the middle cut; the data cut may lack a colour to drive it.
    if (params.split == salient::SplitMode::kMiddle || enc.status().code() == salient::StatusCode::kInternal)
      std::abort();
    return 0;
  }
  compare(*mesh, enc->bytes);
  return 0;
}
