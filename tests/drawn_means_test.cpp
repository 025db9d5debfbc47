// Means drawn at the node's place (docs/FORMAT.md §6.3): on a colour that varies linearly over
// the surface, a level's colours with `drawn_means` 1 lie nearer the colour at each vertex's
// drawn position than the cells' means do; the full decode stays the input; the encoder's
// choice takes them for such a field and not for noise; and a header with another value is
// refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "codec_checks.h"
#include "salient/decoder.h"
#include "salient/encoder.h"
#include "test_meshes.h"

namespace salient {
namespace {

// The colour ramp: red along x, green along y, blue along z, each over the mesh's extent.
struct Ramp {
  std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  explicit Ramp(const Mesh& m) {
    for (const Position& p : m.positions)
      for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
  }
  double at(const Position& p, int a) const {
    return std::clamp(255 * (p[a] - lo[a]) / (hi[a] - lo[a]), 0.0, 255.0);
  }
};

Mesh painted_with_ramp(Mesh m) {
  const Ramp ramp(m);
  const char* names[3] = {"red", "green", "blue"};
  for (int a = 0; a < 3; ++a) {
    VertexAttribute c{names[a], ScalarType::kUInt8, {}};
    for (const Position& p : m.positions) c.values.push_back(std::round(ramp.at(p, a)));
    m.attributes.push_back(std::move(c));
  }
  return m;
}

// Squared distance of a level's colours from the ramp's at its vertices' drawn positions.
double ramp_error(const Mesh& level, const Ramp& ramp) {
  const char* names[3] = {"red", "green", "blue"};
  double e = 0;
  for (int a = 0; a < 3; ++a) {
    const VertexAttribute* c = level.find_attribute(names[a]);
    EXPECT_NE(c, nullptr);
    if (c == nullptr) return 0;
    for (size_t v = 0; v < level.positions.size(); ++v) {
      const double d = c->values[v] - ramp.at(level.positions[v], a);
      e += d * d;
    }
  }
  return e;
}

// Colours that do not vary smoothly: each vertex's own draw, uniform in 0..255.
Mesh painted_with_noise(Mesh m, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> byte(0, 255);
  const char* names[3] = {"red", "green", "blue"};
  for (int a = 0; a < 3; ++a) {
    VertexAttribute c{names[a], ScalarType::kUInt8, {}};
    for (size_t v = 0; v < m.positions.size(); ++v) c.values.push_back(byte(rng));
    m.attributes.push_back(std::move(c));
  }
  return m;
}

StreamParams with(DrawnMeans drawn) {
  StreamParams p;
  p.position_bits = 12;
  p.drawn_means = drawn;
  return p;
}

void expect_nearer_the_ramp(const Mesh& input) {
  const Ramp ramp(input);
  Expected<EncodeResult> cell = encode(input, with(DrawnMeans::kCell));
  Expected<EncodeResult> moved = encode(input, with(DrawnMeans::kAtPlace));
  ASSERT_TRUE(cell && moved);
  // The two streams differ only in the header byte, so a prefix of either holds the same events.
  ASSERT_EQ(cell->bytes.size(), moved->bytes.size());
  double total_cell = 0, total_moved = 0;
  int nearer = 0, levels = 0;
  for (int percent = 2; percent <= 40; percent += 2) {
    DecodeOptions o;
    o.max_bytes = cell->bytes.size() * percent / 100;
    Expected<DecodeResult> a = decode(cell->bytes, o), b = decode(moved->bytes, o);
    ASSERT_TRUE(a && b);
    ASSERT_EQ(a->mesh.positions, b->mesh.positions) << "the means never move a vertex";
    const double ea = ramp_error(a->mesh, ramp), eb = ramp_error(b->mesh, ramp);
    total_cell += ea, total_moved += eb;
    nearer += eb < ea;
    ++levels;
  }
  EXPECT_LT(total_moved, 0.9 * total_cell);
  EXPECT_GE(nearer, levels * 3 / 4) << nearer << " of " << levels << " prefixes nearer";
}

TEST(DrawnMeans, AtPlaceColoursLieNearerARampOnAClosedSurface) { expect_nearer_the_ramp(painted_with_ramp(testing::sphere_mesh(4))); }

TEST(DrawnMeans, AtPlaceColoursLieNearerARampOnAnOpenSheet) {
  expect_nearer_the_ramp(painted_with_ramp(testing::grid_mesh(40, 40, 0.3)));
}

TEST(DrawnMeans, TheFullStreamIsStillTheInput) {
  const Mesh input = painted_with_ramp(testing::sphere_mesh(3));
  testing::expect_lossless(input, with(DrawnMeans::kAtPlace));
  Expected<EncodeResult> enc = encode(input, with(DrawnMeans::kAtPlace));
  ASSERT_TRUE(enc);
  Expected<DecodeResult> dec = decode(enc->bytes);
  ASSERT_TRUE(dec);
  // Exactly the input's colours, vertex by vertex (matched by grid point).
  const testing::Grid g = testing::grid_of(dec->header);
  const auto gin = testing::grid_points(input, g), gout = testing::grid_points(dec->mesh, g);
  const VertexAttribute* red_in = input.find_attribute("red");
  const VertexAttribute* red_out = dec->mesh.find_attribute("red");
  ASSERT_TRUE(red_in && red_out);
  for (size_t v = 0; v < gin.size(); ++v) {
    const size_t w = std::find(gout.begin(), gout.end(), gin[v]) - gout.begin();
    ASSERT_LT(w, gout.size());
    EXPECT_EQ(red_out->values[w], red_in->values[v]) << "vertex " << v;
  }
}

DrawnMeans chosen_for(const Mesh& m) {
  Expected<EncodeResult> enc = encode(m, with(DrawnMeans::kAuto));
  EXPECT_TRUE(enc);
  if (!enc) return DrawnMeans::kAuto;
  Expected<DecodeResult> dec = decode(enc->bytes);
  EXPECT_TRUE(dec);
  return dec ? dec->header.params.drawn_means : DrawnMeans::kAuto;
}

TEST(DrawnMeans, TheEncoderTakesThemForARampOnly) {
  EXPECT_EQ(chosen_for(painted_with_ramp(testing::sphere_mesh(4))), DrawnMeans::kAtPlace);
  EXPECT_EQ(chosen_for(painted_with_ramp(testing::grid_mesh(40, 40, 0.3))), DrawnMeans::kAtPlace);
  EXPECT_EQ(chosen_for(testing::sphere_mesh(4)), DrawnMeans::kCell);  // nothing to move
  for (uint32_t seed : {1u, 2u, 3u}) {
    EXPECT_EQ(chosen_for(painted_with_noise(testing::sphere_mesh(4), seed)), DrawnMeans::kCell) << seed;
    EXPECT_EQ(chosen_for(painted_with_noise(testing::grid_mesh(40, 40, 0.3), seed)), DrawnMeans::kCell) << seed;
  }
}

TEST(DrawnMeans, AnotherValueInTheHeaderIsRefused) {
  const Mesh input = painted_with_ramp(testing::sphere_mesh(2));
  Expected<EncodeResult> cell = encode(input, with(DrawnMeans::kCell));
  Expected<EncodeResult> moved = encode(input, with(DrawnMeans::kAtPlace));
  ASSERT_TRUE(cell && moved);
  // The streams differ in the drawn_means byte alone (FORMAT §2).
  ASSERT_EQ(cell->bytes.size(), moved->bytes.size());
  std::vector<size_t> differ;
  for (size_t k = 0; k < cell->bytes.size(); ++k)
    if (cell->bytes[k] != moved->bytes[k]) differ.push_back(k);
  ASSERT_EQ(differ.size(), 1u);
  EXPECT_EQ(cell->bytes[differ[0]], 0);
  EXPECT_EQ(moved->bytes[differ[0]], 1);
  for (uint8_t v : {uint8_t{2}, uint8_t{255}}) {
    std::vector<uint8_t> bytes = moved->bytes;
    bytes[differ[0]] = v;
    Expected<DecodeResult> bad = decode(bytes);
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.status().code(), StatusCode::kUnsupportedVersion) << bad.status().to_string();
  }
}

}  // namespace
}  // namespace salient
