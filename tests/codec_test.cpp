// Round trips and prefix decoding of the core codec, always compared with the input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "codec/kd_encoder.h"
#include "mesh_compare.h"
#include "salient/decoder.h"
#include "salient/encoder.h"
#include "salient/io.h"
#include "test_meshes.h"

namespace salient {
namespace {

using testing::GridPoint;

struct Grid {
  std::array<double, 3> origin;
  double step;
  int64_t cells;
};

Grid grid_of(const StreamHeader& h) {
  const int64_t cells = int64_t{1} << h.params.position_bits;
  return {h.origin, h.cube_size / static_cast<double>(cells), cells};
}

std::vector<GridPoint> grid_points(const Mesh& m, const Grid& g) {
  std::vector<GridPoint> out;
  for (const Position& p : m.positions) out.push_back(testing::grid_point(p, g.origin, g.step, g.cells));
  return out;
}

/// The full decode equals the quantized input: same vertex count, every input vertex has a
/// decoded vertex on its grid point within half a step, identical oriented face set.
void expect_lossless(const Mesh& input, int bits) {
  StreamParams params;
  params.position_bits = bits;
  Expected<EncodeResult> enc = encode(input, params);
  ASSERT_TRUE(enc) << enc.status().to_string();
  Expected<DecodeResult> dec = decode(enc->bytes);
  ASSERT_TRUE(dec) << dec.status().to_string();
  ASSERT_TRUE(dec->complete);
  const Mesh& out = dec->mesh;
  ASSERT_EQ(out.positions.size(), input.positions.size());
  ASSERT_TRUE(validate(out));
  const Grid g = grid_of(dec->header);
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

/// The decoder's mesh after `events` events equals the encoder's own image of the input.
void expect_matches_reconstruction(const Mesh& input, const StreamParams& params, const Mesh& lod, uint64_t events) {
  codec::KdEncoder kd;
  ASSERT_TRUE(kd.prepare(input, params));
  entropy::RangeEncoder sink;
  ASSERT_EQ(kd.run(sink, events, false), events);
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

void expect_prefixes_valid(const Mesh& input, int bits, size_t stride) {
  StreamParams params;
  params.position_bits = bits;
  Expected<EncodeResult> enc = encode(input, params);
  ASSERT_TRUE(enc);
  size_t last_vertices = 0;
  uint64_t last_events = 0;
  const Expected<StreamHeader> h = read_header(enc->bytes);
  ASSERT_TRUE(h);
  for (size_t len = h->header_bytes; len <= enc->bytes.size(); len += stride) {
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
    expect_matches_reconstruction(input, params, dec->mesh, dec->events);
    if (::testing::Test::HasFatalFailure()) return;
  }
  EXPECT_EQ(last_vertices, input.positions.size());
}

TEST(Codec, EmptyMesh) { expect_lossless(Mesh{}, 14); }
TEST(Codec, OneVertex) { expect_lossless(testing::random_points(1, 1), 14); }
TEST(Codec, PointCloud) { expect_lossless(testing::random_points(500, 2), 12); }
TEST(Codec, Grid) { expect_lossless(testing::grid_mesh(12, 9), 14); }
TEST(Codec, Sphere) { expect_lossless(testing::sphere_mesh(4), 14); }
TEST(Codec, NonManifoldFan) { expect_lossless(testing::nonmanifold_fan(), 10); }
TEST(Codec, TwoComponents) { expect_lossless(testing::merge(testing::sphere_mesh(2), testing::grid_mesh(5, 5), 3.0), 14); }
TEST(Codec, LowPrecisionMergesManyPointsIntoOneCell) { expect_lossless(testing::sphere_mesh(4), 3); }

TEST(Codec, DuplicatePositionsAreKept) {
  Mesh m = testing::grid_mesh(4, 4);
  // A seam: vertex 25 duplicates vertex 12's position and takes over two of its faces.
  m.positions.push_back(m.positions[12]);
  m.positions.push_back(m.positions[12]);
  int moved = 0;
  for (Triangle& t : m.triangles)
    for (uint32_t& v : t)
      if (v == 12 && moved < 2) {
        v = 25;
        ++moved;
      }
  expect_lossless(m, 14);
}

TEST(Codec, DegenerateFaces) {
  Mesh m = testing::grid_mesh(3, 3);
  m.triangles.push_back({0, 0, 1});                                   // repeated index: dropped
  m.triangles.push_back(m.triangles[0]);                              // exact duplicate: dropped
  m.triangles.push_back({m.triangles[1][0], m.triangles[1][2], m.triangles[1][1]});  // opposite: kept
  m.positions.push_back(m.positions[5]);                              // zero-area face on a shared point
  m.triangles.push_back({5, 16, 6});
  StreamParams p;
  Expected<EncodeResult> enc = encode(m, p);
  ASSERT_TRUE(enc);
  EXPECT_EQ(enc->dropped_triangles, 2u);
  expect_lossless(m, 14);
}

TEST(Codec, EveryPrefixOfSmallStreams) {
  expect_prefixes_valid(testing::nonmanifold_fan(), 10, 1);
  expect_prefixes_valid(testing::grid_mesh(4, 3), 12, 1);
  expect_prefixes_valid(testing::sphere_mesh(2), 14, 1);
}

TEST(Codec, SampledPrefixesOfLargerStream) { expect_prefixes_valid(testing::sphere_mesh(5), 14, 97); }

TEST(Codec, StreamingFeedMatchesWholeDecode) {
  const Mesh m = testing::sphere_mesh(4);
  Expected<EncodeResult> enc = encode(m, StreamParams{});
  ASSERT_TRUE(enc);
  Expected<DecodeResult> whole = decode(enc->bytes);
  ASSERT_TRUE(whole);
  for (size_t chunk : {1, 13, 4096}) {
    ProgressiveDecoder dec;
    size_t last = 0;
    for (size_t pos = 0; pos < enc->bytes.size(); pos += chunk) {
      const size_t len = std::min(chunk, enc->bytes.size() - pos);
      ASSERT_TRUE(dec.feed(std::span(enc->bytes).subspan(pos, len)));
      ASSERT_GE(dec.events_decoded(), last);
      last = dec.events_decoded();
    }
    ASSERT_TRUE(dec.complete());
    const Mesh out = dec.current_mesh();
    EXPECT_EQ(out.positions, whole->mesh.positions);
    EXPECT_EQ(out.triangles, whole->mesh.triangles);
  }
}

}  // namespace
}  // namespace salient

namespace salient {
namespace {

std::vector<std::string> shared_meshes() {
  std::vector<std::string> out;
  const std::filesystem::path dir(SALIENT_SHARED_MESHES);
  if (!std::filesystem::is_directory(dir)) return out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".ply" || ext == ".off" || ext == ".obj") out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(CodecSharedMeshes, EveryMeshRoundTripsLosslessly) {
  const auto files = shared_meshes();
  if (files.empty()) GTEST_SKIP() << "no shared meshes at " << SALIENT_SHARED_MESHES;
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    Expected<Mesh> m = read_mesh(f);
    ASSERT_TRUE(m) << m.status().to_string();
    expect_lossless(*m, 14);
  }
}

TEST(CodecSharedMeshes, SampledPrefixesMatchTheEncodersReconstruction) {
  const auto files = shared_meshes();
  if (files.empty()) GTEST_SKIP() << "no shared meshes at " << SALIENT_SHARED_MESHES;
  for (const char* name : {"triceratops.off", "monkey2.obj"}) {
    const std::string path = std::string(SALIENT_SHARED_MESHES) + "/" + name;
    if (!std::filesystem::exists(path)) continue;
    SCOPED_TRACE(path);
    Expected<Mesh> m = read_mesh(path);
    ASSERT_TRUE(m);
    expect_prefixes_valid(*m, 14, 997);
  }
}

}  // namespace
}  // namespace salient
