// Tests of the metrics (include/salient/metrics.h, src/metrics). Expected values are known
// answers worked out here independently: geometry by hand or from closed forms, CIELAB from
// published reference pairs and from a second formula written in this file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include <tbb/global_control.h>

#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

#include "metrics/color_error.h"
#include "metrics/distance.h"
#include "metrics/render.h"
#include "metrics/surface_sampling.h"
#include "salient/metrics.h"
#include "salient/samples.h"

namespace salient {
namespace {

using metrics::Vec3;
using metrics::operator-;  // Vec3 is a std::array: its operators are found by ordinary lookup only

// A flat grid over [0, 1]² at height z, n × n cells, two triangles each.
Mesh plane(int n, double z) {
  Mesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.positions.push_back({double(i) / n, double(j) / n, z});
  auto id = [&](int i, int j) { return static_cast<uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

// Gives every vertex of m the colour `rgb` (as uchar 0..255, or float 0..1).
void paint(Mesh& m, std::array<double, 3> rgb, ScalarType type) {
  const char* names[3] = {"red", "green", "blue"};
  for (int k = 0; k < 3; ++k) m.attributes.push_back({names[k], type, std::vector<double>(m.vertex_count(), rgb[k])});
}

EvalOptions fast_options() {
  EvalOptions o;
  o.samples = 20000;
  o.image_size = 64;
  return o;
}

EvalResult eval_ok(const Mesh& a, const Mesh& b, const EvalOptions& o = fast_options()) {
  Expected<EvalResult> r = evaluate(a, b, o);
  EXPECT_TRUE(r.has_value()) << (r ? "" : r.status().to_string());
  return r ? *r : EvalResult{};
}

// --- CIELAB

// A second, independent sRGB → CIELAB: the 4-decimal matrix printed in IEC 61966-2-1 and the
// D65 white (0.95047, 1, 1.08883). It agrees with the library's to a few hundredths.
metrics::Lab reference_lab(double r, double g, double b) {
  auto lin = [](double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); };
  const double R = lin(r), G = lin(g), B = lin(b);
  const double X = 0.4124 * R + 0.3576 * G + 0.1805 * B;
  const double Y = 0.2126 * R + 0.7152 * G + 0.0722 * B;
  const double Z = 0.0193 * R + 0.1192 * G + 0.9505 * B;
  auto f = [](double t) { return t > 216.0 / 24389.0 ? std::cbrt(t) : (24389.0 / 27.0 * t + 16) / 116; };
  const double fx = f(X / 0.95047), fy = f(Y), fz = f(Z / 1.08883);
  return {116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)};
}

TEST(MetricsColor, PublishedReferencePairs) {
  struct Pair {
    metrics::Rgb rgb;
    double L, a, b;
  };
  // Widely tabulated sRGB (D65) → CIELAB values, to two decimals.
  const Pair pairs[] = {{{1, 0, 0}, 53.24, 80.09, 67.20},   {{0, 1, 0}, 87.73, -86.18, 83.18},
                        {{0, 0, 1}, 32.30, 79.19, -107.86}, {{1, 1, 1}, 100.0, 0.0, 0.0},
                        {{0, 0, 0}, 0.0, 0.0, 0.0},         {{1, 1, 0}, 97.14, -21.55, 94.48}};
  for (const Pair& p : pairs) {
    const metrics::Lab lab = metrics::srgb_to_lab(p.rgb);
    EXPECT_NEAR(lab.L, p.L, 0.01) << p.rgb[0] << " " << p.rgb[1] << " " << p.rgb[2];
    EXPECT_NEAR(lab.a, p.a, 0.01);
    EXPECT_NEAR(lab.b, p.b, 0.01);
  }
  const metrics::Lab white = metrics::srgb_to_lab({1, 1, 1});
  EXPECT_NEAR(white.a, 0, 1e-9);
  EXPECT_NEAR(white.b, 0, 1e-9);
}

TEST(MetricsColor, AgreesWithSecondFormulaOnAGrid) {
  for (int r = 0; r <= 255; r += 15)
    for (int g = 0; g <= 255; g += 15)
      for (int b = 0; b <= 255; b += 15) {
        const metrics::Lab x = metrics::srgb_to_lab({r / 255.0, g / 255.0, b / 255.0});
        const metrics::Lab y = reference_lab(r / 255.0, g / 255.0, b / 255.0);
        ASSERT_LT(metrics::delta_e76(x, y), 0.05) << r << " " << g << " " << b;
      }
}

TEST(MetricsColor, VertexColorTypes) {
  Mesh m = plane(1, 0);
  paint(m, {255, 0, 51}, ScalarType::kUInt8);
  auto c = metrics::vertex_colors(m);
  ASSERT_TRUE(c.has_value());
  ASSERT_TRUE(c->has_value());
  EXPECT_DOUBLE_EQ((**c)[0][0], 1.0);
  EXPECT_DOUBLE_EQ((**c)[0][2], 0.2);

  Mesh f = plane(1, 0);
  paint(f, {1.5, -0.5, 0.25}, ScalarType::kFloat32);  // clamped to [0, 1]
  auto cf = metrics::vertex_colors(f);
  ASSERT_TRUE(cf.has_value() && cf->has_value());
  EXPECT_EQ((**cf)[0], (metrics::Rgb{1.0, 0.0, 0.25}));

  Mesh none = plane(1, 0);
  auto cn = metrics::vertex_colors(none);
  ASSERT_TRUE(cn.has_value());
  EXPECT_FALSE(cn->has_value());

  Mesh bad = plane(1, 0);
  paint(bad, {1, 2, 3}, ScalarType::kInt32);
  auto cb = metrics::vertex_colors(bad);
  ASSERT_FALSE(cb.has_value());
  EXPECT_EQ(cb.status().code(), StatusCode::kInvalidArgument);
}

// --- point–triangle distance

TEST(MetricsDistance, ClosestOnTriangleRegions) {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  struct Case {
    Vec3 p;
    double distance;
    std::array<double, 3> weights;
  };
  const Case cases[] = {
      {{0.25, 0.25, 2}, 2.0, {0.5, 0.25, 0.25}},        // face
      {{-1, -1, 0}, std::sqrt(2.0), {1, 0, 0}},         // corner a
      {{3, -1, 1}, std::sqrt(4.0 + 1 + 1), {0, 1, 0}},  // corner b
      {{-0.5, 2, 0}, std::sqrt(0.25 + 1), {0, 0, 1}},   // corner c
      {{0.5, -1, 3}, std::sqrt(10.0), {0.5, 0.5, 0}},   // edge ab
      {{-2, 0.75, 0}, 2.0, {0.25, 0, 0.75}},            // edge ac
      {{1, 1, 0}, std::sqrt(0.5), {0, 0.5, 0.5}},       // edge bc
  };
  for (const Case& k : cases) {
    const metrics::TrianglePoint tp = metrics::closest_on_triangle(k.p, a, b, c);
    EXPECT_NEAR(std::sqrt(tp.distance2), k.distance, 1e-12) << k.p[0] << " " << k.p[1] << " " << k.p[2];
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(tp.weights[i], k.weights[i], 1e-12);
  }
  // Degenerate: a segment from (0,0,0) to (2,0,0) given as a triangle, and a single point.
  EXPECT_NEAR(metrics::closest_on_triangle({1, 1, 0}, {0, 0, 0}, {1, 0, 0}, {2, 0, 0}).distance2, 1.0, 1e-12);
  EXPECT_NEAR(metrics::closest_on_triangle({3, 0, 4}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}).distance2, 25.0, 1e-12);
}

TEST(MetricsDistance, ClosestOnTriangleMatchesDenseSearch) {
  // The exact distance is at most the distance to any point of the triangle, and within the
  // grid spacing of the best point of a dense barycentric grid.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2, 2);
  constexpr int kGrid = 200;
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)}, c{u(rng), u(rng), u(rng)};
    const Vec3 p{u(rng), u(rng), u(rng)};
    const double exact = std::sqrt(metrics::closest_on_triangle(p, a, b, c).distance2);
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= kGrid; ++i)
      for (int j = 0; i + j <= kGrid; ++j) {
        const double wb = double(i) / kGrid, wc = double(j) / kGrid;
        const Vec3 q = metrics::barycentric_point(a, b, c, {1 - wb - wc, wb, wc});
        best = std::min(best, metrics::norm(p - q));
      }
    const double longest = std::max({metrics::norm(b - a), metrics::norm(c - a), metrics::norm(c - b)});
    EXPECT_LE(exact, best + 1e-12);
    EXPECT_GE(exact, best - longest / kGrid);
  }
}

// --- sampling

TEST(MetricsSampling, AreaWeightedAndDeterministic) {
  // Two triangles of areas 0.5 and 1.5.
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {10, 0, 0}, {13, 0, 0}, {10, 1, 0}};
  m.triangles = {{0, 1, 2}, {3, 4, 5}};
  const metrics::SurfaceSamples s = metrics::sample_surface(m, 40000, 3);
  ASSERT_EQ(s.area_count, 40000u);
  EXPECT_EQ(s.points.size(), 40000u + 6u);  // then every used vertex once
  size_t first = 0;
  for (size_t i = 0; i < s.area_count; ++i) {
    const Triangle& t = m.triangles[s.where[i].primitive];
    const Vec3 q =
        metrics::barycentric_point(m.positions[t[0]], m.positions[t[1]], m.positions[t[2]], s.where[i].weights);
    ASSERT_NEAR(metrics::norm(q - s.points[i]), 0, 1e-12);
    for (double w : s.where[i].weights) ASSERT_GE(w, 0);
    if (s.where[i].primitive == 0) ++first;
  }
  // Binomial(40000, 0.25): standard deviation about 87; allow five.
  EXPECT_NEAR(double(first), 10000.0, 435.0);
  // Uniform inside a triangle: the mean of the samples of triangle 1 is its centroid (11, 1/3).
  double mx = 0, my = 0, n = 0;
  for (size_t i = 0; i < s.area_count; ++i)
    if (s.where[i].primitive == 1) {
      mx += s.points[i][0];
      my += s.points[i][1];
      ++n;
    }
  EXPECT_NEAR(mx / n, 11.0, 0.02);
  EXPECT_NEAR(my / n, 1.0 / 3.0, 0.01);

  const metrics::SurfaceSamples again = metrics::sample_surface(m, 40000, 3);
  EXPECT_EQ(again.points, s.points);
  const metrics::SurfaceSamples other = metrics::sample_surface(m, 40000, 4);
  EXPECT_NE(other.points, s.points);
}

TEST(MetricsSampling, PointCloudUsesVertices) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 2, 3}, {4, 5, 6}};
  const metrics::SurfaceSamples s = metrics::sample_surface(m, 1000, 1);
  EXPECT_FALSE(s.on_triangles);
  EXPECT_EQ(s.area_count, 3u);
  EXPECT_EQ(s.points, m.positions);
}

// --- evaluate: geometry

TEST(MetricsEval, IdenticalMeshes) {
  const Mesh m = make_sample(SampleKind::kPainted, 3000);
  const EvalResult r = eval_ok(m, m);
  EXPECT_NEAR(r.hausdorff, 0, 1e-12);
  EXPECT_NEAR(r.rms, 0, 1e-12);
  EXPECT_NEAR(r.color_dE, 0, 1e-9);
  EXPECT_EQ(r.psnr, std::numeric_limits<double>::infinity());
  EXPECT_EQ(r.ssim, 1.0);
  EXPECT_EQ(r.views_rendered, 10);
}

TEST(MetricsEval, DarkTrianglesAreThoseWoundAgainstTheSurfaceAroundThem) {
  Mesh m = make_sample(SampleKind::kSphere, 1000);
  EvalOptions o = fast_options();
  o.views = 0;
  EXPECT_EQ(eval_ok(m, m, o).dark_triangles, 0u) << "a closed, consistently wound sphere";
  const Mesh original = m;
  std::swap(m.triangles[10][1], m.triangles[10][2]);
  std::swap(m.triangles[500][1], m.triangles[500][2]);
  const EvalResult r = eval_ok(original, m, o);
  EXPECT_EQ(r.dark_triangles, 2u);
  double area = 0, reversed = 0;
  for (size_t f = 0; f < m.triangles.size(); ++f) {
    const Triangle& t = m.triangles[f];
    const double a = metrics::norm(metrics::cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]));
    area += a;
    if (f == 10 || f == 500) reversed += a;
  }
  EXPECT_NEAR(r.dark_area, reversed / area, 1e-12);
  EXPECT_EQ(eval_ok(m, original, o).dark_triangles, 0u) << "only the compared mesh is counted";
}

TEST(MetricsEval, ShiftedPlaneGivesTheShift) {
  const double d = 0.05;
  const Mesh a = plane(10, 0);
  for (const Mesh& b : {plane(10, d), plane(3, d)}) {  // same and different triangulation
    const EvalResult r = eval_ok(a, b);
    const double diagonal = std::sqrt(2.0);  // a's box is the unit square, flat in z
    EXPECT_NEAR(r.diagonal, diagonal, 1e-15);
    EXPECT_NEAR(r.hausdorff_abs, d, 1e-6 * d);
    EXPECT_NEAR(r.hausdorff, d / diagonal, 1e-6 * d / diagonal);
    EXPECT_NEAR(r.hausdorff_forward, d / diagonal, 1e-6 * d / diagonal);
    EXPECT_NEAR(r.hausdorff_backward, d / diagonal, 1e-6 * d / diagonal);
    EXPECT_NEAR(r.rms_abs, d, 1e-6 * d);
    EXPECT_NEAR(r.rms, d / diagonal, 1e-6 * d / diagonal);
    EXPECT_TRUE(std::isnan(r.color_dE));  // no colours
    EXPECT_EQ(r.samples_forward, 20000u);
  }
}

TEST(MetricsEval, LargeOffsetKeepsDoublePrecision) {
  // Far from the origin float coordinates are coarse (ulp(1e6) = 0.0625); distances must stay
  // exact because they are computed in double and the scenes are centred.
  Mesh a = plane(8, 0), b = plane(5, 1e-4);
  for (Mesh* m : {&a, &b})
    for (Position& p : m->positions) p[0] += 1e6;
  const EvalResult r = eval_ok(a, b);
  EXPECT_NEAR(r.hausdorff_abs, 1e-4, 1e-9);
  EXPECT_NEAR(r.rms_abs, 1e-4, 1e-9);
}

TEST(MetricsEval, SphereAgainstCoarserSphere) {
  const Mesh fine = make_sample(SampleKind::kSphere, 2000);
  const Mesh coarse = make_sample(SampleKind::kSphere, 250);
  // Both are inscribed in the unit sphere (checked), so both lie in the shell between the unit
  // sphere and the smaller of their inscribed radii r (the least distance from the centre to a
  // face plane). Along any ray from the centre the two surfaces are then at most 1 - r apart.
  auto inscribed = [](const Mesh& m) {
    double r = 1;
    for (const Triangle& t : m.triangles) {
      const Vec3 n = metrics::normalized(
          metrics::cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]));
      r = std::min(r, std::abs(metrics::dot(n, m.positions[t[0]])));
    }
    return r;
  };
  for (const Mesh* m : {&fine, &coarse})
    for (const Position& p : m->positions) ASSERT_NEAR(metrics::norm(p), 1.0, 1e-12);
  const double upper = 1 - std::min(inscribed(fine), inscribed(coarse));
  // Lower bound: outside a convex polytope, the distance to it is at least the height above any
  // of its face planes; every fine vertex is a sample.
  double lower = 0;
  for (const Position& p : fine.positions)
    for (const Triangle& t : coarse.triangles) {
      const Vec3 n = metrics::normalized(metrics::cross(coarse.positions[t[1]] - coarse.positions[t[0]],
                                                        coarse.positions[t[2]] - coarse.positions[t[0]]));
      lower = std::max(lower, metrics::dot(n, p) - metrics::dot(n, coarse.positions[t[0]]));
    }
  ASSERT_GT(lower, 0);
  const EvalResult r = eval_ok(fine, coarse);
  EXPECT_GE(r.hausdorff_forward * r.diagonal, lower * (1 - 1e-9));
  EXPECT_LE(r.hausdorff_abs, upper);
  EXPECT_GT(r.rms_abs, 0);
  EXPECT_LT(r.rms_abs, r.hausdorff_abs);
  EXPECT_NEAR(r.diagonal, 2 * std::sqrt(3.0), 0.2);  // the box of a unit sphere, nearly
  EXPECT_LT(r.psnr, std::numeric_limits<double>::infinity());
  EXPECT_GT(r.ssim, 0.5);
  EXPECT_LT(r.ssim, 1.0);
}

TEST(MetricsEval, PointClouds) {
  Mesh a, b;
  a.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 1}};
  b.positions = {{0, 0, 0.1}, {1, 0, 0.1}, {0, 1, 0.1}, {1, 1, 1.3}};
  const EvalResult r = eval_ok(a, b);
  EXPECT_EQ(r.samples_forward, 4u);
  EXPECT_NEAR(r.hausdorff_abs, 0.3, 1e-12);
  EXPECT_NEAR(r.rms_abs, std::sqrt((3 * 0.01 + 0.09) / 4), 1e-12);  // both directions alike
  EXPECT_TRUE(std::isnan(r.psnr));                                  // nothing to render
  EXPECT_EQ(r.views_rendered, 0);

  // Points 0.2 above the interior of a plane: forward distance exactly 0.2.
  Mesh pts;
  pts.positions = {{0.3, 0.3, 0.2}, {0.7, 0.2, 0.2}, {0.5, 0.9, 0.2}};
  const EvalResult m = eval_ok(pts, plane(4, 0));
  EXPECT_NEAR(m.hausdorff_forward * m.diagonal, 0.2, 1e-12);
}

// --- evaluate: colour

TEST(MetricsEval, UniformColourShift) {
  Mesh a = plane(6, 0), b = plane(4, 0);
  paint(a, {255, 0, 0}, ScalarType::kUInt8);
  paint(b, {0, 0, 255}, ScalarType::kUInt8);
  // ΔE between the published Lab values of red (53.24, 80.09, 67.20) and blue (32.30, 79.19, -107.86).
  const double expected =
      std::sqrt(std::pow(53.24 - 32.30, 2) + std::pow(80.09 - 79.19, 2) + std::pow(67.20 + 107.86, 2));
  const EvalResult r = eval_ok(a, b);
  EXPECT_NEAR(r.color_dE, expected, 0.02);
  EXPECT_NEAR(r.color_dE_forward, expected, 0.02);
  EXPECT_NEAR(r.color_dE_backward, expected, 0.02);
  EXPECT_NEAR(r.hausdorff, 0, 1e-12);
  EXPECT_LT(r.psnr, 30);  // the plane fills part of the +z and -z views in different colours
  EXPECT_LT(r.ssim, 1.0);
  EvalOptions grey = fast_options();
  grey.render_colors = false;  // same shape, both grey: identical views
  EXPECT_EQ(eval_ok(a, b, grey).psnr, std::numeric_limits<double>::infinity());

  // Greys: a = b = 0 and L = 116 cbrt(Y) - 16 with Y the linearised grey (Y > 0.008856 here).
  Mesh g1 = plane(3, 0), g2 = plane(3, 0);
  paint(g1, {128, 128, 128}, ScalarType::kUInt8);
  paint(g2, {150 / 255.0, 150 / 255.0, 150 / 255.0}, ScalarType::kFloat64);
  auto grey_l = [](double c) { return 116 * std::cbrt(std::pow((c / 255.0 + 0.055) / 1.055, 2.4)) - 16; };
  EXPECT_NEAR(eval_ok(g1, g2).color_dE, grey_l(150) - grey_l(128), 1e-4);

  // The same colour as uchar and as float: no difference.
  Mesh f = plane(3, 0);
  paint(f, {1.0, 0.0, 0.0}, ScalarType::kFloat32);
  EXPECT_NEAR(eval_ok(a, f).color_dE, 0, 1e-9);
}

TEST(MetricsEval, ColourInterpolatedAtClosestPoint) {
  // Colours linear in x are reproduced exactly by any triangulation, so a shifted, differently
  // triangulated copy has ΔE 0 only if each closest point's barycentric weights are right.
  auto gradient = [](Mesh m) {
    std::vector<double> red, green, blue;
    for (const Position& p : m.positions) {
      red.push_back(p[0]);
      green.push_back(0.2 + 0.5 * p[1]);
      blue.push_back(1 - p[0]);
    }
    m.attributes = {{"red", ScalarType::kFloat64, red},
                    {"green", ScalarType::kFloat64, green},
                    {"blue", ScalarType::kFloat64, blue}};
    return m;
  };
  const EvalResult r = eval_ok(gradient(plane(9, 0)), gradient(plane(4, 0.01)));
  EXPECT_NEAR(r.color_dE, 0, 1e-6);
  EXPECT_NEAR(r.hausdorff_abs, 0.01, 1e-9);
}

TEST(MetricsEval, ScalarErrorIsTheMeanDifferenceOverTheRange) {
  // A field linear in x is interpolated exactly by any triangulation: b's field is a's plus 0.3
  // everywhere, over a's range 2, so the error is 0.15 at every sample.
  auto field = [](Mesh m, double offset) {
    std::vector<double> t;
    for (const Position& p : m.positions) t.push_back(2 * p[0] + offset);
    m.attributes = {{"temperature", ScalarType::kFloat32, t}};
    return m;
  };
  const Mesh a = field(plane(9, 0), 0), b = field(plane(4, 0), 0.3);
  EvalOptions o = fast_options();
  EXPECT_TRUE(std::isnan(eval_ok(a, b, o).scalar_err)) << "no scalar asked for";
  o.scalar = "temperature";
  EXPECT_NEAR(eval_ok(a, b, o).scalar_err, 0.15, 1e-9);
  EXPECT_NEAR(eval_ok(a, field(plane(4, 0), 0), o).scalar_err, 0, 1e-9);
  EXPECT_TRUE(std::isnan(eval_ok(a, plane(4, 0), o).scalar_err)) << "b lacks the attribute";
  o.scalar = "pressure";
  EXPECT_TRUE(std::isnan(eval_ok(a, b, o).scalar_err));
}

// --- rendering and image metrics

TEST(MetricsRender, SquareSeenFromAbove) {
  // The square [-1, 1]² at z = 0 framed by its bounding sphere (radius √2) covers half of the
  // image, facing the camera: shade 1, so pixels are exactly its colour.
  Mesh m;
  m.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  auto device = metrics::EmbreeDevice::create();
  ASSERT_TRUE(device.has_value());
  auto scene = metrics::MeshScene::build(**device, m, {0, 0, 0}, 1.0);
  ASSERT_TRUE(scene.has_value());
  const std::vector<metrics::Rgb> colors(4, metrics::Rgb{1, 0, 0});
  metrics::Framing framing;
  framing.radius = std::sqrt(2.0);
  framing.distance = 10;
  constexpr int kSize = 128;
  for (int view : {4, 5}) {  // +z and -z: both sides lit
    const RgbImage img = metrics::render_view(**scene, &colors, framing, view, kSize);
    int red = 0, black = 0;
    for (size_t i = 0; i < img.rgb.size(); i += 3) {
      if (img.rgb[i] == 255 && img.rgb[i + 1] == 0 && img.rgb[i + 2] == 0) ++red;
      if (img.rgb[i] == 0 && img.rgb[i + 1] == 0 && img.rgb[i + 2] == 0) ++black;
    }
    EXPECT_EQ(red + black, kSize * kSize);
    EXPECT_NEAR(red, kSize * kSize / 2, 4 * kSize);  // up to a row or column per edge
  }
  // Edge-on from +x: a flat square covers (almost) nothing.
  const RgbImage side = metrics::render_view(**scene, &colors, framing, 0, kSize);
  int lit = 0;
  for (uint8_t v : side.rgb) lit += v != 0;
  EXPECT_LE(lit, 3 * kSize);
  // Grey without colours: 0.7 × 255 rounded.
  const RgbImage grey = metrics::render_view(**scene, nullptr, framing, 4, kSize);
  const size_t centre = (size_t(kSize / 2) * kSize + kSize / 2) * 3;
  EXPECT_EQ(grey.rgb[centre], 179);
}

RgbImage constant_image(int size, uint8_t value) {
  RgbImage img;
  img.width = img.height = size;
  img.rgb.assign(size_t(size) * size * 3, value);
  return img;
}

TEST(MetricsRender, PsnrAndSsimKnownAnswers) {
  const RgbImage a = constant_image(32, 100), b = constant_image(32, 110);
  EXPECT_NEAR(metrics::images_psnr({a}, {b}), 10 * std::log10(255.0 * 255.0 / 100.0), 1e-12);
  EXPECT_EQ(metrics::images_psnr({a, a}, {a, a}), std::numeric_limits<double>::infinity());
  // Constant images: no variance, so SSIM = (2 x y + C1) / (x² + y² + C1), C1 = (0.01 × 255)².
  const double c1 = 2.55 * 2.55;
  EXPECT_NEAR(metrics::image_ssim(a, b), (2 * 100.0 * 110 + c1) / (100.0 * 100 + 110.0 * 110 + c1), 1e-12);

  std::mt19937 rng(5);
  RgbImage noise = constant_image(48, 0), other = constant_image(48, 0);
  for (uint8_t& v : noise.rgb) v = static_cast<uint8_t>(rng() % 256);
  for (uint8_t& v : other.rgb) v = static_cast<uint8_t>(rng() % 256);
  EXPECT_EQ(metrics::image_ssim(noise, noise), 1.0);
  const double s = metrics::image_ssim(noise, other);
  EXPECT_NEAR(s, metrics::image_ssim(other, noise), 1e-12);
  EXPECT_LT(std::abs(s), 0.1);  // independent noise is structurally unrelated
}

TEST(MetricsRender, PngRoundTrip) {
  RgbImage img = constant_image(17, 0);
  for (size_t i = 0; i < img.rgb.size(); ++i) img.rgb[i] = static_cast<uint8_t>(i * 7);
  Expected<std::vector<uint8_t>> png = encode_png(img);
  ASSERT_TRUE(png.has_value());
  int w = 0, h = 0, channels = 0;
  uint8_t* pixels = stbi_load_from_memory(png->data(), static_cast<int>(png->size()), &w, &h, &channels, 3);
  ASSERT_NE(pixels, nullptr);
  EXPECT_EQ(w, 17);
  EXPECT_EQ(h, 17);
  EXPECT_EQ(std::vector<uint8_t>(pixels, pixels + img.rgb.size()), img.rgb);
  stbi_image_free(pixels);
  img.rgb.pop_back();
  EXPECT_FALSE(encode_png(img).has_value());
}

// --- options, errors, determinism

TEST(MetricsEval, RejectsBadInput) {
  const Mesh m = plane(2, 0);
  EvalOptions o;
  o.samples = 0;
  EXPECT_EQ(evaluate(m, m, o).status().code(), StatusCode::kInvalidArgument);
  o = EvalOptions{};
  o.views = 11;
  EXPECT_EQ(evaluate(m, m, o).status().code(), StatusCode::kInvalidArgument);
  o = EvalOptions{};
  o.image_size = 8;
  EXPECT_EQ(evaluate(m, m, o).status().code(), StatusCode::kInvalidArgument);

  EXPECT_EQ(evaluate(Mesh{}, m).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(evaluate(m, Mesh{}).status().code(), StatusCode::kInvalidArgument);
  Mesh point;
  point.positions = {{1, 2, 3}};
  EXPECT_EQ(evaluate(point, m).status().code(), StatusCode::kInvalidArgument);  // zero diagonal
  Mesh broken = m;
  broken.triangles.push_back({0, 1, 99});
  EXPECT_EQ(evaluate(m, broken).status().code(), StatusCode::kInvalidArgument);
  Mesh int_colours = m;
  paint(int_colours, {1, 2, 3}, ScalarType::kInt16);
  EXPECT_EQ(evaluate(m, int_colours).status().code(), StatusCode::kInvalidArgument);
}

TEST(MetricsEval, DeterministicAcrossRunsAndThreadCounts) {
  const Mesh a = make_sample(SampleKind::kPainted, 3000), b = make_sample(SampleKind::kPainted, 800);
  EvalOptions o = fast_options();
  o.keep_images = true;
  const EvalResult many = eval_ok(a, b, o);
  EvalResult one;
  {
    tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    one = eval_ok(a, b, o);
  }
  EXPECT_EQ(many.hausdorff, one.hausdorff);
  EXPECT_EQ(many.rms, one.rms);
  EXPECT_EQ(many.color_dE, one.color_dE);
  EXPECT_EQ(many.psnr, one.psnr);
  EXPECT_EQ(many.ssim, one.ssim);
  ASSERT_EQ(many.views_a.size(), 10u);
  for (size_t v = 0; v < many.views_a.size(); ++v) EXPECT_EQ(many.views_b[v].rgb, one.views_b[v].rgb);
  EXPECT_GT(many.hausdorff, 0);
  EXPECT_GT(many.color_dE, 0);

  o.seed = 2;
  const EvalResult reseeded = eval_ok(a, b, o);
  EXPECT_NE(reseeded.rms, many.rms);
  EXPECT_NEAR(reseeded.rms, many.rms, 0.1 * many.rms);  // another estimate of the same value
}

}  // namespace
}  // namespace salient
