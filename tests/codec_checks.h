// Checks shared by the codec tests: the full decode equals the quantized input, and every
// prefix equals the encoder's own reconstruction after the same number of events.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "codec/kd_encoder.h"
#include "mesh_compare.h"
#include "salient/decoder.h"
#include "salient/encoder.h"

namespace salient::testing {



struct Grid {
  std::array<double, 3> origin;
  double step;
  int64_t cells;
};

inline Grid grid_of(const StreamHeader& h) {
  const int64_t cells = int64_t{1} << h.params.position_bits;
  return {h.origin, h.cube_size / static_cast<double>(cells), cells};
}

inline std::vector<GridPoint> grid_points(const Mesh& m, const Grid& g) {
  std::vector<GridPoint> out;
  for (const Position& p : m.positions) out.push_back(testing::grid_point(p, g.origin, g.step, g.cells));
  return out;
}

/// `dec`, a full decode, equals the quantized `input`: same vertex count, every input vertex
/// has a decoded vertex on its grid point within half a step, identical oriented face set.
inline void expect_decodes_to(const Mesh& input, const DecodeResult& dec) {
  ASSERT_TRUE(dec.complete);
  const Mesh& out = dec.mesh;
  ASSERT_EQ(out.positions.size(), input.positions.size());
  ASSERT_TRUE(validate(out));
  const Grid g = grid_of(dec.header);
  std::vector<GridPoint> gin = grid_points(input, g), gout = grid_points(out, g);
  // Decoded positions sit at grid-cell centres within half a step of the input.
  std::vector<std::pair<GridPoint, Position>> decoded;
  for (size_t i = 0; i < out.positions.size(); ++i) decoded.push_back({gout[i], out.positions[i]});
  std::sort(decoded.begin(), decoded.end());
  for (size_t i = 0; i < input.positions.size(); ++i) {
    auto it = std::lower_bound(decoded.begin(), decoded.end(), std::make_pair(gin[i], Position{-1e300, -1e300, -1e300}));
    ASSERT_TRUE(it != decoded.end() && it->first == gin[i]) << "input vertex " << i << " has no decoded vertex";
    for (int a = 0; a < 3; ++a) EXPECT_LE(std::fabs(it->second[a] - input.positions[i][a]), 0.5 * g.step * (1 + 1e-9));
  }
  std::vector<GridPoint> sin = gin, sout = gout;
  std::sort(sin.begin(), sin.end());
  std::sort(sout.begin(), sout.end());
  EXPECT_EQ(sin, sout);
  EXPECT_EQ(testing::face_keys(testing::without_degenerate_faces(input), gin), testing::face_keys(out, gout));
}

/// Encoding `input` and decoding the whole stream gives back the quantized input.
inline void expect_lossless(const Mesh& input, const StreamParams& params, const EncoderOptions& options = {}) {
  Expected<EncodeResult> enc = encode(input, params, options);
  ASSERT_TRUE(enc) << enc.status().to_string();
  Expected<DecodeResult> dec = decode(enc->bytes);
  ASSERT_TRUE(dec) << dec.status().to_string();
  expect_decodes_to(input, *dec);
}

/// The decoder's mesh after `events` events equals the encoder's own image of the input.
inline void expect_matches_reconstruction(const Mesh& input, const StreamParams& params, const EncoderOptions& options,
                                          const Mesh& lod, uint64_t events) {
  codec::KdEncoder kd;
  ASSERT_TRUE(kd.prepare(input, params, options));
  entropy::RangeEncoder sink;
  ASSERT_EQ(kd.run(sink, events), events);
  const Mesh image = kd.image_mesh();
  ASSERT_EQ(image.positions, lod.positions) << "after " << events << " events";
  std::vector<std::array<uint32_t, 3>> faces;
  for (Triangle t : lod.triangles) {
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    faces.push_back(t);
  }
  std::sort(faces.begin(), faces.end());
  std::vector<std::array<uint32_t, 3>> want(image.triangles.begin(), image.triangles.end());
  ASSERT_EQ(faces, want) << "after " << events << " events";
}

inline void expect_prefixes_valid(const Mesh& input, const StreamParams& params, size_t stride,
                                  const EncoderOptions& options = {}) {
  Expected<EncodeResult> enc = encode(input, params, options);
  ASSERT_TRUE(enc);
  size_t last_vertices = 0;
  uint64_t last_events = 0;
  const Expected<StreamHeader> h = read_header(enc->bytes);
  ASSERT_TRUE(h);
  // Every `stride` bytes, and the whole stream last.
  for (size_t len = h->header_bytes;; len = std::min(len + stride, enc->bytes.size())) {
    DecodeOptions opt;
    opt.max_bytes = len;
    Expected<DecodeResult> dec = decode(enc->bytes, opt);
    ASSERT_TRUE(dec) << "prefix " << len << ": " << dec.status().to_string();
    ASSERT_TRUE(validate(dec->mesh));
    ASSERT_GE(dec->mesh.positions.size(), last_vertices) << "prefix " << len;
    ASSERT_GE(dec->events, last_events);
    ASSERT_LE(dec->bytes_used, len);
    last_vertices = dec->mesh.positions.size();
    last_events = dec->events;
    // The encoder's placement choice (kAuto) is made at the end of its walk; mid-walk images
    // are drawn with the one the stream says.
    StreamParams drawn = params;
    drawn.placement = h->params.placement;
    expect_matches_reconstruction(input, drawn, options, dec->mesh, dec->events);
    if (::testing::Test::HasFatalFailure()) return;
    if (len == enc->bytes.size()) break;
  }
  EXPECT_EQ(last_vertices, input.positions.size());
}


inline StreamParams bits_params(int bits) {
  StreamParams p;
  p.position_bits = bits;
  return p;
}

/// The input's grid points, quantized here from the header's grid (FORMAT §2), not by the codec.
inline std::vector<std::array<int64_t, 3>> input_grid(const Mesh& m, const StreamHeader& h) {
  const double cells = std::ldexp(1.0, h.params.position_bits);
  std::vector<std::array<int64_t, 3>> q(m.positions.size());
  for (size_t v = 0; v < q.size(); ++v)
    for (int a = 0; a < 3; ++a) {
      const double g = std::floor((m.positions[v][a] - h.origin[a]) * cells / h.cube_size);
      q[v][a] = static_cast<int64_t>(std::clamp(g, 0.0, cells - 1));
    }
  return q;
}

}  // namespace salient::testing
