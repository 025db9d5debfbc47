// Curvature (paper §4.3): K_max of shapes whose curvature is known, scale behaviour, and the
// meshes the estimator must survive; the drive's parser.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include <tbb/global_control.h>

#include "properties/curvature.h"
#include "salient/params.h"
#include "salient/samples.h"
#include "test_meshes.h"

namespace salient {
namespace {

using properties::max_principal_curvature;

std::vector<double> k_max(const Mesh& m, double radius = 0) {
  Expected<std::vector<double>> k = max_principal_curvature(m.positions, m.triangles, {radius});
  EXPECT_TRUE(k) << k.status().to_string();
  return k ? *k : std::vector<double>(m.positions.size(), NAN);
}

Mesh scaled(Mesh m, double s) {
  for (Position& p : m.positions)
    for (double& c : p) c *= s;
  return m;
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(p / 100 * static_cast<double>(v.size() - 1))];
}

/// An open cylinder of radius r around z: `around` vertices a ring, rings one chord apart
/// (near-equilateral triangles), each quad cut along a diagonal that alternates.
Mesh cylinder(double r, int around, int rings) {
  Mesh m;
  const double step = 2 * std::numbers::pi / around, h = 2 * r * std::sin(step / 2);
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < around; ++i) {
      const double a = step * (i + 0.5 * (j % 2));
      m.positions.push_back({r * std::cos(a), r * std::sin(a), h * j});
    }
  auto id = [&](int i, int j) { return static_cast<uint32_t>(j * around + (i % around)); };
  for (int j = 0; j + 1 < rings; ++j)
    for (int i = 0; i < around; ++i) {
      // Outward: counter-clockwise seen from outside the cylinder.
      if (j % 2 == 0) {
        m.triangles.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
        m.triangles.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      } else {
        m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
  return m;
}

TEST(Curvature, SphereIsOneOverItsRadius) {
  for (const double radius : {1.0, 3.0}) {
    SCOPED_TRACE(radius);
    const Mesh m = scaled(make_sample(SampleKind::kSphere, 20000), radius);
    std::vector<double> err;
    for (double k : k_max(m)) err.push_back(std::abs(k * radius - 1));
    EXPECT_LT(percentile(err, 50), 0.05);
    EXPECT_LT(percentile(err, 95), 0.10);
  }
  // The octahedral sphere of the tests, coarser and less regular.
  std::vector<double> err;
  for (double k : k_max(testing::sphere_mesh(5))) err.push_back(std::abs(k - 1));
  EXPECT_LT(percentile(err, 50), 0.05);
  EXPECT_LT(percentile(err, 95), 0.10);
}

TEST(Curvature, SameForAnyThreadCount) {
  const Mesh m = make_sample(SampleKind::kPainted, 20000);
  std::vector<double> one;
  {
    tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    one = k_max(m);
  }
  const std::vector<double> many = k_max(m);
  ASSERT_EQ(one.size(), many.size());
  for (size_t v = 0; v < one.size(); ++v) ASSERT_EQ(one[v], many[v]) << v;  // bit for bit
}

TEST(Curvature, SignFollowsOrientation) {
  // Convex seen from the side the faces face: positive outward, negative once every face flips.
  Mesh m = make_sample(SampleKind::kSphere, 5000);
  for (double k : k_max(m)) EXPECT_GT(k, 0.8);
  for (Triangle& t : m.triangles) std::swap(t[1], t[2]);
  for (double k : k_max(m)) EXPECT_LT(k, -0.8);
  // Faces that disagree with their neighbours still bend their edges: the magnitude survives.
  for (size_t f = 0; f < m.triangles.size(); f += 3) std::swap(m.triangles[f][1], m.triangles[f][2]);
  std::vector<double> err;
  for (double k : k_max(m)) err.push_back(std::abs(std::abs(k) - 1));
  EXPECT_LT(percentile(err, 50), 0.10);
}

TEST(Curvature, CylinderIsOneOverItsRadius) {
  const double r = 2.0;
  const int around = 96, rings = 60;
  const Mesh m = cylinder(r, around, rings);
  const std::vector<double> k = k_max(m);
  std::vector<double> err;
  // Away from the open ends, where the ball is cut short by the boundary.
  for (int j = 10; j < rings - 10; ++j)
    for (int i = 0; i < around; ++i) err.push_back(std::abs(k[j * around + i] * r - 1));
  EXPECT_LT(percentile(err, 50), 0.05);
  EXPECT_LT(percentile(err, 95), 0.10);
  // At the ends the estimate only loses some of the bending: still the right sign and order.
  for (int i = 0; i < around; ++i) EXPECT_GT(k[i] * r, 0.3);
}

TEST(Curvature, PlaneIsFlat) {
  for (double k : k_max(testing::grid_mesh(30, 30, 0.0))) EXPECT_EQ(k, 0.0);
  // Tilted: only rounding is left.
  Mesh m = testing::grid_mesh(30, 30, 0.0);
  for (Position& p : m.positions) p = {p[0], 0.6 * p[1], 0.8 * p[1] + 0.3 * p[0]};
  for (double k : k_max(m)) EXPECT_LT(std::abs(k), 1e-9);
}

TEST(Curvature, ScalesAsOneOverLength) {
  // Powers of two scale every length exactly, so the balls are the same and K exactly 1/s.
  const Mesh m = make_sample(SampleKind::kPainted, 4000);
  const std::vector<double> k = k_max(m);
  for (const double s : {64.0, 1.0 / 1024}) {
    const std::vector<double> ks = k_max(scaled(m, s));
    ASSERT_EQ(ks.size(), k.size());
    for (size_t v = 0; v < k.size(); ++v) EXPECT_NEAR(ks[v] * s, k[v], 1e-9 * (1 + std::abs(k[v])));
  }
  // Any other factor: the same field up to the rounding of a few ball boundaries.
  const std::vector<double> k3 = k_max(scaled(m, 3.0));
  std::vector<double> err;
  for (size_t v = 0; v < k.size(); ++v) err.push_back(std::abs(k3[v] * 3 - k[v]) / (1 + std::abs(k[v])));
  EXPECT_LT(percentile(err, 99), 1e-6);
  // An explicit radius scales with the mesh too.
  const std::vector<double> kr = k_max(m, 0.1), kr2 = k_max(scaled(m, 2), 0.2);
  for (size_t v = 0; v < k.size(); ++v) EXPECT_NEAR(kr2[v] * 2, kr[v], 1e-9 * (1 + std::abs(kr[v])));
}

TEST(Curvature, IsolatedVerticesGetZero) {
  Mesh m = testing::sphere_mesh(3);
  const std::vector<double> before = k_max(m);
  m.positions.push_back({5, 5, 5});
  m.positions.push_back({0, 0, 0});  // inside the sphere, on no face
  const std::vector<double> k = k_max(m);
  ASSERT_EQ(k.size(), before.size() + 2);
  EXPECT_EQ(k[before.size()], 0.0);
  EXPECT_EQ(k[before.size() + 1], 0.0);
  for (size_t v = 0; v < before.size(); ++v) EXPECT_EQ(k[v], before[v]);
}

TEST(Curvature, NeedsTriangles) {
  const Mesh cloud = testing::random_points(100, 1);
  Expected<std::vector<double>> k = max_principal_curvature(cloud.positions, cloud.triangles);
  ASSERT_FALSE(k);
  EXPECT_EQ(k.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(k.status().message().find("curvature needs triangles"), std::string::npos);
  // Faces with a repeated corner are no triangles either.
  Mesh repeated = cloud;
  repeated.triangles = {{0, 0, 1}, {2, 3, 3}};
  EXPECT_FALSE(max_principal_curvature(repeated.positions, repeated.triangles));
  // A face naming a vertex that does not exist is refused, not read.
  Mesh bad = cloud;
  bad.triangles = {{0, 1, 100}};
  EXPECT_FALSE(max_principal_curvature(bad.positions, bad.triangles));
  const std::vector<Position> none;
  EXPECT_FALSE(max_principal_curvature(none, {}));
}

TEST(Curvature, SurvivesDegenerateAndNonManifoldMeshes) {
  auto all_finite = [](const std::vector<double>& k) {
    return std::all_of(k.begin(), k.end(), [](double x) { return std::isfinite(x); });
  };
  EXPECT_TRUE(all_finite(k_max(testing::nonmanifold_fan())));
  // Zero-area faces: collinear corners, a repeated position, a corner on its neighbour.
  Mesh m = testing::grid_mesh(6, 6, 0.0);
  const auto base = static_cast<uint32_t>(m.positions.size());
  m.positions.push_back({0.5, 0.5, 2});
  m.positions.push_back({0.5, 0.5, 2});
  m.positions.push_back({0.5, 0.5, 3});
  m.triangles.push_back({base, base + 1, base + 2});
  m.triangles.push_back({0, 1, 2});  // three collinear grid vertices
  m.triangles.push_back({0, 1, 0});  // a repeated corner: ignored
  EXPECT_TRUE(all_finite(k_max(m)));
  EXPECT_EQ(k_max(m)[base], 0.0);  // on faces without area only
  // Every vertex at the same place.
  Mesh point;
  point.positions.assign(3, {1, 1, 1});
  point.triangles = {{0, 1, 2}};
  EXPECT_EQ(k_max(point), std::vector<double>(3, 0.0));
  // Two triangles folded onto each other.
  Mesh folded;
  folded.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.5, 0.5, 0}};
  folded.triangles = {{0, 1, 2}, {1, 0, 3}};
  EXPECT_TRUE(all_finite(k_max(folded)));
}

TEST(Curvature, ScaleIsARobustPercentileWithAFloor) {
  std::vector<double> k(100, 1.0);
  k[3] = -1000;  // one outlier does not move the 95th percentile
  EXPECT_EQ(properties::curvature_scale(k, 1.0), 1.0);
  EXPECT_EQ(properties::curvature_scale(std::vector<double>(10, 1e-17), 2.0), properties::kFlatCurvature / 2);
  EXPECT_EQ(properties::curvature_metric(0.5, 1.0), 25.0);
  EXPECT_EQ(properties::curvature_metric(-7.0, 1.0), -50.0);  // clamped
  EXPECT_EQ(properties::curvature_metric(3.0, 0.0), 0.0);
}

TEST(ParseDrive, Curvature) {
  Expected<std::vector<DriveTerm>> d = parse_drive("curvature");
  ASSERT_TRUE(d) << d.status().to_string();
  ASSERT_EQ(d->size(), 1u);
  EXPECT_EQ((*d)[0].kind, DriveTerm::Kind::kCurvature);
  EXPECT_EQ((*d)[0].weight, 1.0);
  d = parse_drive("curvature=2");
  ASSERT_TRUE(d);
  ASSERT_EQ(d->size(), 1u);
  EXPECT_EQ((*d)[0].kind, DriveTerm::Kind::kCurvature);
  EXPECT_EQ((*d)[0].weight, 2.0);
  d = parse_drive("color=0.5,curvature=1.5");
  ASSERT_TRUE(d);
  ASSERT_EQ(d->size(), 2u);
  EXPECT_EQ((*d)[0].kind, DriveTerm::Kind::kColor);
  EXPECT_EQ((*d)[1].kind, DriveTerm::Kind::kCurvature);
  EXPECT_EQ((*d)[1].weight, 1.5);
  for (const char* bad :
       {"curvature=0", "curvature=-1", "curvature=", "curvature=x", "curvature=2x", "curvature=nan", "curvature=inf"}) {
    SCOPED_TRACE(bad);
    d = parse_drive(bad);
    ASSERT_FALSE(d);
    EXPECT_EQ(d.status().code(), StatusCode::kInvalidArgument);
  }
  d = parse_drive("curvatures");
  ASSERT_FALSE(d);
  EXPECT_NE(d.status().message().find("curvature"), std::string::npos);  // the known drives are listed
}

}  // namespace
}  // namespace salient
