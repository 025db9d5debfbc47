// Properties: quantization, exact and bounded round trips, and level-of-detail averages,
// always compared with the input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <random>
#include <span>
#include <tuple>

#include "codec/kd_encoder.h"
#include "properties/color.h"
#include "properties/property.h"
#include "salient/decoder.h"
#include "salient/encoder.h"
#include "salient/io.h"
#include "test_meshes.h"

namespace salient {
namespace {

using properties::luv_to_srgb;
using properties::srgb_to_luv;

Mesh with_attribute(Mesh m, const std::string& name, ScalarType type, const std::vector<double>& values) {
  m.attributes.push_back({name, type, values});
  return m;
}

/// A grid whose vertices all have distinct grid points, with random 8-bit colours.
Mesh coloured_grid(uint32_t seed, ScalarType type = ScalarType::kUInt8) {
  Mesh m = testing::grid_mesh(20, 15);
  std::mt19937 rng(seed);
  for (const char* name : {"red", "green", "blue"}) {
    std::vector<double> v(m.vertex_count());
    for (double& x : v) x = type == ScalarType::kUInt8 ? double(rng() % 256) : double(rng() % 256) / 255.0;
    m = with_attribute(std::move(m), name, type, v);
  }
  return m;
}

/// Decoded vertex index for each input vertex, by position (the test meshes have distinct
/// grid points, so the match is unique).
std::vector<size_t> match(const Mesh& in, const Mesh& out) {
  std::map<std::array<double, 3>, size_t> at;
  for (size_t i = 0; i < out.positions.size(); ++i) at[out.positions[i]] = i;
  std::vector<size_t> m(in.positions.size());
  // The decoded position is the centre of the input's grid cell: find the nearest.
  for (size_t i = 0; i < in.positions.size(); ++i) {
    double best = 1e300;
    for (size_t j = 0; j < out.positions.size(); ++j) {
      double d = 0;
      for (int a = 0; a < 3; ++a) d += std::pow(in.positions[i][a] - out.positions[j][a], 2);
      if (d < best) {
        best = d;
        m[i] = j;
      }
    }
  }
  return m;
}

Expected<DecodeResult> round_trip(const Mesh& m, const PropertyParams& pp, uint64_t max_bytes = UINT64_MAX) {
  StreamParams sp;
  sp.properties = pp;
  Expected<EncodeResult> enc = encode(m, sp);
  if (!enc) return enc.status();
  DecodeOptions opt;
  opt.max_bytes = max_bytes;
  return decode(enc->bytes, opt);
}

TEST(Color, LuvConversionMatchesReferenceValues) {
  // sRGB red and white under D65 (published CIE L*u*v* values).
  const auto red = srgb_to_luv({1, 0, 0});
  EXPECT_NEAR(red[0], 53.24, 0.05);
  EXPECT_NEAR(red[1], 175.01, 0.1);
  EXPECT_NEAR(red[2], 37.76, 0.1);
  const auto white = srgb_to_luv({1, 1, 1});
  EXPECT_NEAR(white[0], 100.0, 0.01);
  EXPECT_NEAR(white[1], 0.0, 0.01);
  EXPECT_NEAR(white[2], 0.0, 0.01);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 1000; ++i) {
    const std::array<double, 3> c = {u(rng), u(rng), u(rng)};
    const auto back = luv_to_srgb(srgb_to_luv(c));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], c[k], 1e-9);
  }
}

TEST(Properties, DistancesAreInJustNoticeableUnits) {
  // Colour: Euclidean L*u*v* distance (paper §3.2); red against blue, from their L*u*v*.
  PropertyDescriptor colour;
  colour.kind = PropertyKind::kColor;
  colour.color_space = ColorSpace::kRgb8;
  colour.bits = {8, 8, 8};
  const double red[3] = {255, 0, 0}, blue[3] = {0, 0, 255};
  const auto lr = srgb_to_luv({1, 0, 0}), lb = srgb_to_luv({0, 0, 1});
  const double want = std::sqrt(std::pow(lr[0] - lb[0], 2) + std::pow(lr[1] - lb[1], 2) + std::pow(lr[2] - lb[2], 2));
  EXPECT_NEAR(properties::property_distance(colour, red, blue), want, 1e-9);
  // Scalar: percent of the range.
  PropertyDescriptor scalar;
  scalar.kind = PropertyKind::kScalar;
  scalar.bits = {10};
  const double a = 0, b = 1023.0 / 4;
  EXPECT_NEAR(properties::property_distance(scalar, &a, &b), 25.0, 1e-9);
  // Normal: +z against +x is 90 degrees; the chord of the degree-scaled unit vectors is 90·√2.
  PropertyDescriptor normal;
  normal.kind = PropertyKind::kNormal;
  normal.bits = {10, 10};
  const double up[2] = {511.5, 511.5}, side[2] = {1023, 511.5};
  EXPECT_NEAR(properties::property_distance(normal, up, side), 180 / M_PI * std::sqrt(2.0), 1e-6);
}

TEST(Properties, Rgb8IsExactForEightBitColours) {
  const Mesh m = coloured_grid(1);
  PropertyParams pp;
  pp.color = ColorSpace::kRgb8;
  Expected<DecodeResult> r = round_trip(m, pp);
  ASSERT_TRUE(r) << r.status().to_string();
  ASSERT_EQ(r->mesh.attributes.size(), 3u);
  const auto map = match(m, r->mesh);
  for (size_t a = 0; a < 3; ++a) {
    const VertexAttribute* out = r->mesh.find_attribute(m.attributes[a].name);
    ASSERT_NE(out, nullptr);
    EXPECT_EQ(out->type, ScalarType::kUInt8);
    for (size_t v = 0; v < m.vertex_count(); ++v) ASSERT_EQ(out->values[map[v]], m.attributes[a].values[v]);
  }
}

TEST(Properties, LuvStaysWithinItsGrid) {
  const Mesh m = coloured_grid(2, ScalarType::kFloat32);
  Expected<DecodeResult> r = round_trip(m, PropertyParams{});
  ASSERT_TRUE(r);
  const auto map = match(m, r->mesh);
  // Half a grid step per component over the L*u*v* box (L 100 / 511, u 260 / 63, v 243 / 63).
  const std::array<double, 3> half = {0.5 * 100 / 511, 0.5 * 260 / 63, 0.5 * 243 / 63};
  const VertexAttribute *R = r->mesh.find_attribute("red"), *G = r->mesh.find_attribute("green"),
                        *B = r->mesh.find_attribute("blue");
  ASSERT_TRUE(R && G && B);
  size_t checked = 0;
  for (size_t v = 0; v < m.vertex_count(); ++v) {
    const auto in = srgb_to_luv({m.attributes[0].values[v], m.attributes[1].values[v], m.attributes[2].values[v]});
    const size_t o = map[v];
    const std::array<double, 3> rgb = {R->values[o], G->values[o], B->values[o]};
    // A grid point outside the sRGB gamut is clamped back into it, which moves it further.
    if (std::any_of(rgb.begin(), rgb.end(), [](double c) { return c <= 0 || c >= 1; })) continue;
    ++checked;
    const auto out = srgb_to_luv(rgb);
    EXPECT_LE(std::fabs(in[0] - out[0]), half[0] + 1e-6) << v;
    EXPECT_LE(std::fabs(in[1] - out[1]), half[1] + 1e-6) << v;
    EXPECT_LE(std::fabs(in[2] - out[2]), half[2] + 1e-6) << v;
  }
  EXPECT_GT(checked, m.vertex_count() / 2);
}

TEST(Properties, ScalarsStayWithinTheirGrid) {
  Mesh m = testing::grid_mesh(12, 12);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-5, 300);
  std::vector<double> t(m.vertex_count()), label(m.vertex_count());
  for (double& x : t) x = u(rng);
  for (double& x : label) x = static_cast<double>(static_cast<int>(rng() % 4) - 1);
  m = with_attribute(std::move(m), "temperature", ScalarType::kFloat64, t);
  m = with_attribute(std::move(m), "label", ScalarType::kInt32, label);
  PropertyParams pp;
  pp.scalar_bits = 12;
  Expected<DecodeResult> r = round_trip(m, pp);
  ASSERT_TRUE(r);
  const auto map = match(m, r->mesh);
  const VertexAttribute* T = r->mesh.find_attribute("temperature");
  const VertexAttribute* L = r->mesh.find_attribute("label");
  ASSERT_TRUE(T && L);
  EXPECT_EQ(T->type, ScalarType::kFloat64);
  EXPECT_EQ(L->type, ScalarType::kInt32);
  const double step = (*std::max_element(t.begin(), t.end()) - *std::min_element(t.begin(), t.end())) / 4095;
  for (size_t v = 0; v < m.vertex_count(); ++v) {
    EXPECT_LE(std::fabs(T->values[map[v]] - t[v]), 0.5 * step * (1 + 1e-9));
    EXPECT_EQ(L->values[map[v]], label[v]);  // a small integer range is kept exactly
  }
}

TEST(Properties, NormalsStayWithinTheOctahedralGrid) {
  Mesh m = testing::sphere_mesh(3);
  std::vector<double> nx, ny, nz;
  for (const Position& p : m.positions) {
    nx.push_back(p[0]);
    ny.push_back(p[1]);
    nz.push_back(p[2]);
  }
  m = with_attribute(std::move(m), "nx", ScalarType::kFloat32, nx);
  m = with_attribute(std::move(m), "ny", ScalarType::kFloat32, ny);
  m = with_attribute(std::move(m), "nz", ScalarType::kFloat32, nz);
  Expected<DecodeResult> r = round_trip(m, PropertyParams{});
  ASSERT_TRUE(r);
  const auto map = match(m, r->mesh);
  const VertexAttribute *X = r->mesh.find_attribute("nx"), *Y = r->mesh.find_attribute("ny"),
                        *Z = r->mesh.find_attribute("nz");
  ASSERT_TRUE(X && Y && Z);
  for (size_t v = 0; v < m.vertex_count(); ++v) {
    const size_t o = map[v];
    const double dot = X->values[o] * nx[v] + Y->values[o] * ny[v] + Z->values[o] * nz[v];
    EXPECT_LT(std::acos(std::min(1.0, dot)), 0.005) << v;  // 10 bits: a step of 2/1023 on the octahedron
  }
}

// Every level carries its cells' averages of the input: exactly (to the 8-bit output's
// rounding) with mean_slack 0, and within 2^(mean_slack - 3) grid units while a split's low
// parts wait (docs/FORMAT.md §5.6.1).
class LevelOfDetailAverage : public ::testing::TestWithParam<int> {};

TEST_P(LevelOfDetailAverage, CarriesTheCellAverage) {
  const Mesh m = coloured_grid(5);
  StreamParams sp;
  sp.properties.color = ColorSpace::kRgb8;
  sp.properties.mean_slack = GetParam();
  const double slack = GetParam() == 0 ? 0 : std::ldexp(1.0, GetParam() - 3);
  Expected<EncodeResult> enc = encode(m, sp);
  ASSERT_TRUE(enc);
  for (uint64_t events : {5, 40, 200, 800}) {
    DecodeOptions opt;
    opt.max_events = events;
    Expected<DecodeResult> r = decode(enc->bytes, opt);
    ASSERT_TRUE(r);
    // Which input vertices each decoded vertex stands for, from the encoder's cells.
    codec::KdEncoder kd;
    ASSERT_TRUE(kd.prepare(m, sp));
    entropy::RangeEncoder sink;
    ASSERT_EQ(kd.run(sink, events), events);
    const size_t nodes = r->mesh.vertex_count();
    for (size_t a = 0; a < 3; ++a) {
      std::vector<double> sum(nodes, 0), count(nodes, 0);
      for (size_t v = 0; v < m.vertex_count(); ++v) {
        const complex::NodeId node = kd.vertex_node(static_cast<uint32_t>(v));
        sum[node.value] += m.attributes[a].values[v];
        count[node.value] += 1;
      }
      const VertexAttribute* out = r->mesh.find_attribute(m.attributes[a].name);
      ASSERT_NE(out, nullptr);
      for (size_t i = 0; i < nodes; ++i) {
        ASSERT_GT(count[i], 0);
        EXPECT_LE(std::fabs(out->values[i] - sum[i] / count[i]), 0.5 + slack + 1e-9)
            << "node " << i << " after " << events;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(MeanSlack, LevelOfDetailAverage, ::testing::Values(0, 2, 3, 6));

// The encoder's slack grows with a property's bits (encoder.cpp, coarse_mean_slack), so that
// coarse means are known to about the same share of every property's range; the full decode
// stays exact at the widest slack.
TEST(Properties, MeanSlackFollowsThePropertysBits) {
  Mesh m = coloured_grid(7);
  std::vector<double> heat(m.vertex_count()), depth(m.vertex_count());
  for (size_t v = 0; v < m.vertex_count(); ++v) {
    const Position& p = m.positions[v];
    heat[v] = std::sin(3 * p[0]) + 0.5 * p[1];
    depth[v] = std::cos(2 * p[1]) * p[0];
  }
  m = with_attribute(std::move(m), "heat", ScalarType::kFloat32, heat);
  m = with_attribute(std::move(m), "depth", ScalarType::kFloat32, depth);
  struct Case {
    int given, color, heat, depth;  // --mean-slack, then what each property is written with
  };
  for (const Case c : {Case{3, 3, 8, 5}, Case{0, 0, 0, 0}, Case{1, 1, 7, 3}, Case{7, 7, 8, 8}}) {
    StreamParams sp;
    sp.properties.mean_slack = c.given;
    sp.properties.scalar_bits_by_name = {{"depth", 12}};  // heat keeps the default 16
    Expected<EncodeResult> enc = encode(m, sp);
    ASSERT_TRUE(enc);
    const Expected<StreamHeader> h = read_header(enc->bytes);
    ASSERT_TRUE(h);
    std::map<std::string, int> slack;
    for (const PropertyDescriptor& d : h->properties) slack[d.sources.front().name] = d.mean_slack;
    EXPECT_EQ(slack["red"], c.color) << c.given;
    EXPECT_EQ(slack["heat"], c.heat) << c.given;
    EXPECT_EQ(slack["depth"], c.depth) << c.given;
    Expected<DecodeResult> r = decode(enc->bytes);
    ASSERT_TRUE(r);
    const auto map = match(m, r->mesh);
    for (const auto& [name, values, bits] : {std::tuple{"heat", &heat, 16}, std::tuple{"depth", &depth, 12}}) {
      const auto [lo, hi] = std::minmax_element(values->begin(), values->end());
      const double step = (*hi - *lo) / std::ldexp(1.0, bits);  // at most one grid step of the range
      const VertexAttribute* out = r->mesh.find_attribute(name);
      ASSERT_NE(out, nullptr);
      for (size_t v = 0; v < m.vertex_count(); ++v)
        ASSERT_LE(std::fabs(out->values[map[v]] - (*values)[v]), step) << name << " vertex " << v;
    }
  }
}

TEST(Properties, PrefixesWithPropertiesAreValid) {
  const Mesh m = coloured_grid(6);
  StreamParams sp;
  Expected<EncodeResult> enc = encode(m, sp);
  ASSERT_TRUE(enc);
  const Expected<StreamHeader> h = read_header(enc->bytes);
  ASSERT_TRUE(h);
  for (size_t len = h->header_bytes; len <= enc->bytes.size(); len += 7) {
    DecodeOptions opt;
    opt.max_bytes = len;
    Expected<DecodeResult> r = decode(enc->bytes, opt);
    ASSERT_TRUE(r) << len;
    ASSERT_TRUE(validate(r->mesh));
    ASSERT_EQ(r->mesh.attributes.size(), 3u);
  }
}

/// A sphere with a smooth colour ramp crossed by a step (the components move together, each
/// with its own slope), RGBA with a constant alpha, and its unit normals.
Mesh coloured_sphere() {
  Mesh m = testing::sphere_mesh(4);
  const size_t n = m.vertex_count();
  std::vector<double> r(n), g(n), b(n), a(n, 255), nx(n), ny(n), nz(n);
  for (size_t v = 0; v < n; ++v) {
    const Position& p = m.positions[v];
    const double t = 0.5 + 0.5 * std::sin(2.0 * p[0] + p[1]);
    const double step = p[2] > 0.3 ? 1.0 : 0.0;
    r[v] = std::round(std::clamp(255 * t - 60 * step, 0.0, 255.0));
    g[v] = std::round(std::clamp(40 + 150 * t + 70 * step, 0.0, 255.0));
    b[v] = std::round(std::clamp(230 - 200 * t, 0.0, 255.0));
    nx[v] = p[0];
    ny[v] = p[1];
    nz[v] = p[2];
  }
  for (auto& [name, values] : std::vector<std::pair<const char*, std::vector<double>*>>{
           {"red", &r}, {"green", &g}, {"blue", &b}, {"alpha", &a}})
    m = with_attribute(std::move(m), name, ScalarType::kUInt8, *values);
  m = with_attribute(std::move(m), "nx", ScalarType::kFloat32, nx);
  m = with_attribute(std::move(m), "ny", ScalarType::kFloat32, ny);
  m = with_attribute(std::move(m), "nz", ScalarType::kFloat32, nz);
  return m;
}

// The property models keep statistics besides their bit models; an event cut short by missing
// bytes and decoded again must not count twice.
TEST(Properties, StreamingFeedMatchesWholeDecode) {
  const Mesh m = coloured_sphere();
  StreamParams sp;
  sp.position_bits = 12;
  sp.properties.color = ColorSpace::kRgb8;
  Expected<EncodeResult> enc = encode(m, sp);
  ASSERT_TRUE(enc);
  Expected<DecodeResult> whole = decode(enc->bytes);
  ASSERT_TRUE(whole);
  ASSERT_TRUE(whole->complete);
  for (size_t chunk : {1, 5, 4096}) {
    SCOPED_TRACE(chunk);
    ProgressiveDecoder dec;
    for (size_t pos = 0; pos < enc->bytes.size(); pos += chunk) {
      const Status fed = dec.feed(std::span(enc->bytes).subspan(pos, std::min(chunk, enc->bytes.size() - pos)));
      ASSERT_TRUE(fed) << "at byte " << pos << ": " << fed.to_string();
    }
    ASSERT_TRUE(dec.complete());
    const Mesh out = dec.current_mesh();
    EXPECT_EQ(out.positions, whole->mesh.positions);
    EXPECT_EQ(out.triangles, whole->mesh.triangles);
    ASSERT_EQ(out.attributes.size(), whole->mesh.attributes.size());
    for (size_t i = 0; i < out.attributes.size(); ++i) EXPECT_EQ(out.attributes[i].values, whole->mesh.attributes[i].values);
  }
  // And the whole decode is the input, within the grids (colours exact).
  const auto map = match(m, whole->mesh);
  for (const char* name : {"red", "green", "blue", "alpha"}) {
    const VertexAttribute* in = m.find_attribute(name);
    const VertexAttribute* out = whole->mesh.find_attribute(name);
    ASSERT_NE(out, nullptr);
    for (size_t v = 0; v < m.vertex_count(); ++v) ASSERT_EQ(out->values[map[v]], in->values[v]) << name << " " << v;
  }
}

TEST(Properties, CorruptedStreamsWithPropertiesNeverCrash) {
  StreamParams rgb;
  rgb.properties.color = ColorSpace::kRgb8;
  for (const auto& [m, sp] : std::vector<std::pair<Mesh, StreamParams>>{{coloured_grid(7), StreamParams{}},
                                                                        {coloured_sphere(), rgb}}) {
    Expected<EncodeResult> enc = encode(m, sp);
    ASSERT_TRUE(enc);
    std::mt19937 rng(9);
    for (int trial = 0; trial < 300; ++trial) {
      std::vector<uint8_t> bad = enc->bytes;
      const size_t at = rng() % bad.size();
      bad[at] ^= static_cast<uint8_t>(1 + rng() % 255);
      Expected<DecodeResult> r = decode(bad);
      if (r) {
        EXPECT_TRUE(validate(r->mesh));
      }
    }
  }
}

std::string shared(const char* name) { return std::string(SALIENT_SHARED_MESHES) + "/" + name; }

TEST(PropertiesSharedMeshes, EveryAttributeRoundTrips) {
  if (!std::filesystem::is_directory(SALIENT_SHARED_MESHES)) GTEST_SKIP() << "no shared meshes";
  for (const char* name : {"monkey2.obj", "color.ply", "frag_115.ply", "swirl_colorgradient.off", "colored_airplane.ply",
                           "reference.obj", "bun_zipper.ply", "monkey_points_with_color_and_normal.ply",
                           "b9_training.ply"}) {
    SCOPED_TRACE(name);
    Expected<Mesh> m = read_mesh(shared(name));
    ASSERT_TRUE(m);
    PropertyParams pp;
    pp.color = ColorSpace::kRgb8;
    StreamParams sp;
    sp.properties = pp;
    Expected<EncodeResult> enc = encode(*m, sp);
    ASSERT_TRUE(enc) << enc.status().to_string();
    Expected<DecodeResult> r = decode(enc->bytes);
    ASSERT_TRUE(r) << r.status().to_string();
    ASSERT_EQ(r->mesh.attributes.size(), m->attributes.size());
    // Compare value multisets per attribute: the codec reorders vertices, not values.
    for (const VertexAttribute& a : m->attributes) {
      const VertexAttribute* out = r->mesh.find_attribute(a.name);
      ASSERT_NE(out, nullptr) << a.name;
      ASSERT_EQ(out->values.size(), a.values.size());
      std::vector<double> want = a.values, got = out->values;
      std::sort(want.begin(), want.end());
      std::sort(got.begin(), got.end());
      const bool colour = a.name == "red" || a.name == "green" || a.name == "blue" || a.name == "alpha";
      const bool normal = a.name == "nx" || a.name == "ny" || a.name == "nz";
      const double lo = want.front(), hi = want.back();
      // 8-bit colours exactly, float colours to 1/255, unit normals to the 10-bit octahedral
      // grid (a step of 2/1023 there), scalars (and non-unit normals) within half their step.
      const double scalar_tol = properties::is_integer(a.type) && hi - lo < 65536 ? 0 : 0.5 * (hi - lo) / 65535 * (1 + 1e-6) + 1e-12;
      const double tol = colour ? (a.type == ScalarType::kUInt8 ? 0 : 0.5 / 255 + 1e-6)
                                : (normal ? std::max(scalar_tol, 0.005) : scalar_tol);
      for (size_t i = 0; i < want.size(); ++i) ASSERT_NEAR(got[i], want[i], tol) << a.name << " value " << i;
    }
  }
}

}  // namespace
}  // namespace salient
