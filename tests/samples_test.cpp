// Sample meshes: valid, near the requested size, deterministic; the closed ones watertight and
// outward-oriented; painted has sharp distinct colour regions, scalar a field with fronts.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <set>
#include <unordered_map>

#include "salient/samples.h"

namespace salient {
namespace {

uint64_t key(uint32_t a, uint32_t b) { return (uint64_t(a) << 32) | b; }

// Counts directed edges. A closed, consistently oriented manifold has every directed edge once
// and its reverse once; an open one may lack the reverse only on the boundary.
struct EdgeCheck {
  size_t duplicated = 0;  // a directed edge used twice: orientation flip or non-manifold edge
  size_t unmatched = 0;   // a directed edge whose reverse is missing: a boundary (or a crack)
};
EdgeCheck check_edges(const Mesh& m) {
  std::unordered_map<uint64_t, int> directed;
  directed.reserve(m.triangles.size() * 3);
  for (const Triangle& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++directed[key(t[k], t[(k + 1) % 3])];
  EdgeCheck c;
  for (const auto& [e, n] : directed) {
    if (n > 1) ++c.duplicated;
    if (!directed.count(key(uint32_t(e & 0xffffffffu), uint32_t(e >> 32)))) ++c.unmatched;
  }
  return c;
}

// Six times the enclosed volume: positive when the triangles face outwards.
double signed_volume6(const Mesh& m) {
  double v = 0;
  for (const Triangle& t : m.triangles) {
    const Position& a = m.positions[t[0]];
    const Position& b = m.positions[t[1]];
    const Position& c = m.positions[t[2]];
    v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return v;
}

bool no_degenerate_triangles(const Mesh& m) {
  for (const Triangle& t : m.triangles)
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return false;
  return true;
}

size_t referenced_vertices(const Mesh& m) {
  std::vector<bool> used(m.positions.size());
  for (const Triangle& t : m.triangles)
    for (uint32_t v : t) used[v] = true;
  return size_t(std::count(used.begin(), used.end(), true));
}

TEST(Samples, NamesParseAndUnknownIsRejected) {
  ASSERT_EQ(sample_kind_names().size(), 3u);
  for (const auto& n : sample_kind_names()) EXPECT_TRUE(parse_sample_kind(n)) << n;
  auto bad = parse_sample_kind("teapot");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(*parse_sample_kind("painted"), SampleKind::kPainted);
  EXPECT_EQ(*parse_sample_kind("scalar"), SampleKind::kScalar);
  EXPECT_EQ(*parse_sample_kind("sphere"), SampleKind::kSphere);
}

TEST(Samples, ValidSizedAndDeterministic) {
  for (SampleKind kind : {SampleKind::kPainted, SampleKind::kScalar, SampleKind::kSphere})
    for (size_t target : {size_t(0), size_t(50), size_t(1000), size_t(20000)}) {
      SCOPED_TRACE(std::to_string(int(kind)) + " @ " + std::to_string(target));
      const Mesh m = make_sample(kind, target);
      EXPECT_TRUE(validate(m));
      EXPECT_GE(m.vertex_count(), 40u);  // "at least a few dozen"
      if (target >= 1000) {
        EXPECT_GT(double(m.vertex_count()), 0.9 * double(target));
        EXPECT_LT(double(m.vertex_count()), 1.1 * double(target));
      }
      EXPECT_EQ(referenced_vertices(m), m.vertex_count());
      EXPECT_TRUE(no_degenerate_triangles(m));
      const Mesh again = make_sample(kind, target);
      EXPECT_EQ(m.positions, again.positions);
      EXPECT_EQ(m.triangles, again.triangles);
    }
}

TEST(Samples, ClosedSamplesAreWatertightAndOutward) {
  for (SampleKind kind : {SampleKind::kPainted, SampleKind::kSphere})
    for (size_t target : {size_t(42), size_t(5000)}) {
      const Mesh m = make_sample(kind, target);
      const EdgeCheck c = check_edges(m);
      EXPECT_EQ(c.duplicated, 0u);
      EXPECT_EQ(c.unmatched, 0u);
      EXPECT_GT(signed_volume6(m), 0);
      // Euler characteristic of a sphere: V - E + F = 2, with E = 3F/2 when closed.
      EXPECT_EQ(int64_t(m.vertex_count()) - int64_t(m.triangles.size()) * 3 / 2 + int64_t(m.triangles.size()), 2);
    }
  // The plain sphere is a unit sphere.
  const Mesh s = make_sample(SampleKind::kSphere, 2000);
  for (const Position& p : s.positions) EXPECT_NEAR(std::hypot(p[0], p[1], p[2]), 1.0, 1e-12);
}

TEST(Samples, PaintedHasDistinctRegionsWithSharpBorders) {
  const Mesh m = make_sample(SampleKind::kPainted, 20000);
  const VertexAttribute* r = m.find_attribute("red");
  const VertexAttribute* g = m.find_attribute("green");
  const VertexAttribute* b = m.find_attribute("blue");
  ASSERT_TRUE(r && g && b);
  for (const VertexAttribute* a : {r, g, b}) EXPECT_EQ(a->type, ScalarType::kUInt8);
  std::set<std::array<double, 3>> colours;
  for (size_t i = 0; i < m.vertex_count(); ++i) colours.insert({r->values[i], g->values[i], b->values[i]});
  EXPECT_GE(colours.size(), 4u);
  // Regions, not noise: most edges join equal colours, but some cross a border.
  size_t same = 0, differ = 0;
  for (const Triangle& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      const uint32_t u = t[k], v = t[(k + 1) % 3];
      (r->values[u] == r->values[v] && g->values[u] == g->values[v] && b->values[u] == b->values[v] ? same : differ)++;
    }
  EXPECT_GT(differ, 0u);
  EXPECT_GT(same, 20 * differ);
}

TEST(Samples, ScalarFieldIsSmoothWithFronts) {
  const Mesh m = make_sample(SampleKind::kScalar, 20000);
  const VertexAttribute* t = m.find_attribute("temperature");
  ASSERT_TRUE(t);
  EXPECT_EQ(t->type, ScalarType::kFloat32);
  for (double v : t->values) EXPECT_EQ(v, double(float(v)));  // float-exact, as declared
  // Across most edges the field barely changes; across the fronts it jumps by tens of degrees.
  std::vector<double> jumps;
  for (const Triangle& tri : m.triangles)
    for (int k = 0; k < 3; ++k) jumps.push_back(std::fabs(t->values[tri[k]] - t->values[tri[(k + 1) % 3]]));
  std::sort(jumps.begin(), jumps.end());
  const double median = jumps[jumps.size() / 2];
  EXPECT_LT(median, 2.0);
  EXPECT_GT(jumps.back(), 50.0);
  // An open sheet: consistently oriented, with a boundary, facing +z.
  const EdgeCheck c = check_edges(m);
  EXPECT_EQ(c.duplicated, 0u);
  EXPECT_GT(c.unmatched, 0u);
  for (const Triangle& tri : m.triangles) {
    const Position& a = m.positions[tri[0]];
    const Position& b = m.positions[tri[1]];
    const Position& cc = m.positions[tri[2]];
    ASSERT_GT((b[0] - a[0]) * (cc[1] - a[1]) - (b[1] - a[1]) * (cc[0] - a[0]), 0);
  }
}

TEST(Samples, MillionVertexSphereIsFast) {
  const auto start = std::chrono::steady_clock::now();
  const Mesh m = make_sample(SampleKind::kSphere, 1000000);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GT(m.vertex_count(), 900000u);
  EXPECT_LT(m.vertex_count(), 1100000u);
  EXPECT_TRUE(validate(m));
  const EdgeCheck c = check_edges(m);
  EXPECT_EQ(c.duplicated + c.unmatched, 0u);
  // Generous: O(n) generation takes a fraction of a second; a quadratic one would take minutes.
  EXPECT_LT(seconds, 10.0);
  RecordProperty("seconds", std::to_string(seconds));
}

}  // namespace
}  // namespace salient
