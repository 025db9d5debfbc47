// Levels of detail (docs/FORMAT.md §3.1, §6.1): where a level's vertices are drawn, and the
// data-driven refinement order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "codec/kd_encoder.h"
#include "codec/lod_mesh.h"
#include "codec/placement.h"
#include "kdtree/refinement_order.h"
#include "codec_checks.h"
#include "salient/decoder.h"
#include "salient/encoder.h"
#include "salient/metrics.h"
#include "salient/samples.h"

namespace salient {
namespace {

// A smooth, gently curved height field on a regular n × n grid: the surface is known, so a
// level's vertices can be measured against it.
double height(double x, double y) { return 0.35 * x + 0.2 * y + 0.15 * std::sin(2.0 * x) * std::cos(1.5 * y); }

Mesh height_field(int n) {
  Mesh m;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = 2.0 * i / (n - 1), y = 2.0 * j / (n - 1);
      m.positions.push_back({x, y, height(x, y)});
    }
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const auto v = static_cast<uint32_t>(j * n + i), w = static_cast<uint32_t>(n);
      m.triangles.push_back({v, v + 1, v + w + 1});
      m.triangles.push_back({v, v + w + 1, v + w});
    }
  return m;
}

// The encoder after a quarter of its events (a coarse level).
struct Level {
  codec::KdEncoder kd;
  explicit Level(const Mesh& mesh, StreamParams params = testing::bits_params(10), uint64_t events = 0,
                 const EncoderOptions& options = {}) {
    EXPECT_TRUE(kd.prepare(mesh, params, options));
    entropy::RangeEncoder sink;
    if (events == 0) {
      const uint64_t all = kd.run(sink, UINT64_MAX);
      EXPECT_TRUE(kd.prepare(mesh, params, options));
      events = all / 4;
    }
    kd.run(sink, events);
  }
};

TEST(Placement, KeepsEveryNodeOnTheGridPointsOfItsCell) {
  Level level(height_field(40));
  const complex::Complex& cx = level.kd.complex();
  const std::vector<int64_t> p = codec::place_nodes(cx, Placement::kTaubin, Outline::kKept, 10);
  ASSERT_EQ(p.size(), 3 * cx.node_count());
  size_t moved = 0;
  for (size_t i = 0; i < cx.node_count(); ++i) {
    const complex::Box& box = cx.cells()[i].box;
    for (int a = 0; a < 3; ++a) {
      const int64_t v = p[3 * i + a];
      EXPECT_GE(v, (2 * int64_t{box.lo[a]} + 1) * codec::kPlacementScale) << "node " << i;
      EXPECT_LE(v, (2 * int64_t{box.hi[a]} - 1) * codec::kPlacementScale) << "node " << i;
      moved += v != box.center2(a) * codec::kPlacementScale;
    }
  }
  EXPECT_GT(moved, cx.node_count() / 4);  // a coarse level of a sloped surface: most move
}

// Up to 22 bits placement keeps its coordinates in 32 bits (placement.cpp), above in 64: Taubin's
// steps read the bits only to choose, so a level at 22 bits, whose coordinates come near 2^31,
// must be drawn the same both ways.
TEST(Placement, ThirtyTwoBitCoordinatesDrawTheSameLevelAsSixtyFourBitOnes) {
  Level level(height_field(40), testing::bits_params(22));
  const complex::Complex& cx = level.kd.complex();
  const std::vector<int64_t> narrow = codec::place_nodes(cx, Placement::kTaubin, Outline::kKept, 22);
  ASSERT_EQ(narrow.size(), 3 * cx.node_count());
  EXPECT_EQ(narrow, codec::place_nodes(cx, Placement::kTaubin, Outline::kKept, 23));
  EXPECT_GT(*std::max_element(narrow.begin(), narrow.end()), int64_t{1} << 30);
}

// Large levels are placed with the nodes in the Morton order of their cells (node_layout.h), small
// ones in their own numbering; each pass is a Jacobi step in integers, so the two must draw the
// same level, in every mode: the thin plate, the outline's push and points, coded centroids.
TEST(Placement, TheSpatialOrderOfTheNodesDrawsTheSameLevel) {
  for (const bool centroids : {true, false}) {
    StreamParams params = testing::bits_params(10);
    if (!centroids) params.centroid_threshold = 0;
    params.outline = Outline::kPushed;  // the height field's border is an open outline
    Level level(height_field(48), params);
    const complex::Complex& cx = level.kd.complex();
    const codec::NodeLayout spatial = codec::node_layout(cx, 10, codec::NodeOrder::kSpatial);
    ASSERT_FALSE(spatial.numbered);
    ASSERT_EQ(spatial.count, cx.node_count());
    std::vector<uint32_t> sorted = spatial.node;
    std::sort(sorted.begin(), sorted.end());
    for (uint32_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], i) << "not a permutation";
    size_t moved = 0;
    for (uint32_t j = 0; j < spatial.node.size(); ++j) {
      EXPECT_EQ(spatial.slot[spatial.node[j]], j);
      moved += spatial.node[j] != j;
    }
    EXPECT_GT(moved, cx.node_count() / 2);
    for (const Placement mode : {Placement::kTaubin, Placement::kThinPlate})
      for (const Outline outline : {Outline::kKept, Outline::kPushed}) {
        std::vector<int64_t> taubin_numbered, taubin_spatial;
        const auto numbered =
            codec::place_nodes(cx, mode, outline, 10, &taubin_numbered, codec::NodeOrder::kAsNumbered);
        ASSERT_EQ(numbered.size(), 3 * cx.node_count());
        EXPECT_EQ(numbered, codec::place_nodes(cx, mode, outline, 10, &taubin_spatial, codec::NodeOrder::kSpatial))
            << "centroids " << centroids << ", mode " << static_cast<int>(mode) << ", outline "
            << static_cast<int>(outline);
        EXPECT_EQ(taubin_numbered, taubin_spatial);
      }
  }
}

TEST(Placement, BringsACoarseLevelCloserToTheSurfaceThanTheCellCentres) {
  Level level(height_field(48));
  const complex::Complex& cx = level.kd.complex();
  const StreamHeader& h = level.kd.header();
  const Mesh placed = codec::lod_mesh(cx, h);
  double centres = 0, drawn = 0;
  for (size_t i = 0; i < cx.node_count(); ++i) {
    std::array<double, 3> c;
    for (int a = 0; a < 3; ++a) c[a] = codec::world_coordinate(h, a, static_cast<double>(cx.cells()[i].box.center2(a)));
    centres += std::fabs(c[2] - height(c[0], c[1]));
    const Position& q = placed.positions[i];
    drawn += std::fabs(q[2] - height(q[0], q[1]));
  }
  EXPECT_LT(drawn, 0.6 * centres) << "mean vertical distance, placed " << drawn / cx.node_count() << ", centres "
                                  << centres / cx.node_count();
}

// A low dome over a fine grid, like swirl_colorgradient: its flat top crosses the cells' layers
// seldom, and Taubin's smoothing leaves those crossings as terraces (docs/RESULTS.md §4).
double dome(double x, double y) { return 0.4 * (1.0 - 0.25 * ((x - 1) * (x - 1) + (y - 1) * (y - 1))); }

Mesh dome_field(int n) {
  Mesh m = height_field(n);
  for (Position& p : m.positions) p[2] = dome(p[0], p[1]);
  return m;
}

// Mean vertical distance of a level's placed nodes from the surface z = f(x, y).
double mean_height_error(const Level& level, const std::vector<int64_t>& p, double (*f)(double, double)) {
  const complex::Complex& cx = level.kd.complex();
  const StreamHeader& h = level.kd.header();
  double sum = 0;
  for (size_t i = 0; i < cx.node_count(); ++i) {
    std::array<double, 3> q;
    for (int a = 0; a < 3; ++a)
      q[a] = codec::world_coordinate(h, a, static_cast<double>(p[3 * i + a]) / codec::kPlacementScale);
    sum += std::fabs(q[2] - f(q[0], q[1]));
  }
  return sum / static_cast<double>(cx.node_count());
}

TEST(Placement, ThinPlateBendsTheTerracesOfALowDomeAway) {
  // In the plain largest-first order this test was written for: the pushed outline's order
  // (FORMAT §3.1.1) makes other levels of the same event counts, which docs/RESULTS.md §4 measures.
  StreamParams params = testing::bits_params(10);
  params.outline = Outline::kKept;
  for (uint64_t events : {300, 900, 2000}) {
    Level level(dome_field(64), params, events);
    const complex::Complex& cx = level.kd.complex();
    const std::vector<int64_t> taubin = codec::place_nodes(cx, Placement::kTaubin, Outline::kKept, 10);
    const std::vector<int64_t> bent = codec::place_nodes(cx, Placement::kThinPlate, Outline::kKept, 10);
    ASSERT_EQ(bent.size(), 3 * cx.node_count());
    for (size_t i = 0; i < cx.node_count(); ++i) {
      const complex::Box& box = cx.cells()[i].box;
      for (int a = 0; a < 3; ++a) {
        EXPECT_GE(bent[3 * i + a], (2 * int64_t{box.lo[a]} + 1) * codec::kPlacementScale) << "node " << i;
        EXPECT_LE(bent[3 * i + a], (2 * int64_t{box.hi[a]} - 1) * codec::kPlacementScale) << "node " << i;
        if (box.is_unit()) {
          EXPECT_EQ(bent[3 * i + a], taubin[3 * i + a]) << "unit cell " << i;
        }
      }
    }
    // At 300 events Taubin's damped steps (format 13) leave 0.0046 and the bend 0.0041 (whole
    // steps left 0.0048); at 900 and 2000 the bend takes off 36–42%.
    EXPECT_LT(mean_height_error(level, bent, dome), 0.95 * mean_height_error(level, taubin, dome))
        << "after " << events << " events";
  }
}

TEST(Placement, EveryLevelTakesAtLeast32ThinPlateSteps) {
  // Small levels take all 200 steps, larger ones share 2^21 node-steps, and none takes fewer
  // than 32: under the share alone a level of a million moving nodes took 2, and kept Taubin's
  // terraces (docs/RESULTS.md §4, format version 9).
  EXPECT_EQ(codec::thin_plate_steps(0), 0);
  EXPECT_EQ(codec::thin_plate_steps(1), 200);
  EXPECT_EQ(codec::thin_plate_steps(10485), 200);
  EXPECT_EQ(codec::thin_plate_steps(10486), 199);
  EXPECT_EQ(codec::thin_plate_steps(65536), 32);
  EXPECT_EQ(codec::thin_plate_steps(100000), 32);
  EXPECT_EQ(codec::thin_plate_steps(1000000), 32);
}

TEST(Placement, LargeLevelsShareTaubinsRoundsButTakeAtLeast8) {
  // 40 rounds up to 2^22 / 40 moving nodes, then a share of 2^22 node-rounds down to 8: a level
  // of the 1M sphere past a third of its stream took 40 rounds for nothing that SSIM sees
  // (docs/RESULTS.md §4, format version 11).
  EXPECT_EQ(codec::taubin_rounds(0), 0);
  EXPECT_EQ(codec::taubin_rounds(1), 40);
  EXPECT_EQ(codec::taubin_rounds(104857), 40);
  EXPECT_EQ(codec::taubin_rounds(104858), 39);
  EXPECT_EQ(codec::taubin_rounds(400000), 10);
  EXPECT_EQ(codec::taubin_rounds(524288), 8);
  EXPECT_EQ(codec::taubin_rounds(4000000), 8);
}

// Over the nodes of at least `min_count` vertices that are not on the outline, the mean
// distance along the surface between where `p` draws each node and the centroid of its input
// vertices, in units of its box's mean side.
double tangential_offset(const Level& level, const Mesh& mesh, const std::vector<int64_t>& p, uint32_t min_count) {
  const complex::Complex& cx = level.kd.complex();
  const StreamHeader& h = level.kd.header();
  std::vector<std::array<double, 3>> centroid(cx.node_count(), {0, 0, 0});
  for (uint32_t v = 0; v < mesh.positions.size(); ++v)
    for (int a = 0; a < 3; ++a) centroid[level.kd.vertex_node(v).value][a] += mesh.positions[v][a];
  auto world = [&](int a, double units2x) { return codec::world_coordinate(h, a, units2x); };
  double sum = 0;
  size_t nodes = 0;
  for (size_t i = 0; i < cx.node_count(); ++i) {
    const complex::Cell& cell = cx.cells()[i];
    const complex::Node& node = cx.node(complex::NodeId(static_cast<uint32_t>(i)));
    if (cell.count < min_count || node.tris.size() < node.nbrs.size()) continue;  // small, or on the outline
    std::array<double, 3> c, d;
    double side = 0;
    for (int a = 0; a < 3; ++a) {
      c[a] = centroid[i][a] / cell.count;
      d[a] = world(a, static_cast<double>(p[3 * i + a]) / codec::kPlacementScale) - c[a];
      side += (world(a, 2.0 * cell.box.hi[a]) - world(a, 2.0 * cell.box.lo[a])) / 3;
    }
    // The height field's normal at the centroid: (−∂z/∂x, −∂z/∂y, 1), by central differences.
    const double e = 1e-4;
    std::array<double, 3> n = {-(height(c[0] + e, c[1]) - height(c[0] - e, c[1])) / (2 * e),
                               -(height(c[0], c[1] + e) - height(c[0], c[1] - e)) / (2 * e), 1.0};
    const double nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    const double dn = (d[0] * n[0] + d[1] * n[1] + d[2] * n[2]) / nn;
    double t2 = 0;
    for (int a = 0; a < 3; ++a) t2 += (d[a] - dn * n[a]) * (d[a] - dn * n[a]);
    sum += std::sqrt(t2) / side;
    ++nodes;
  }
  return nodes == 0 ? 0 : sum / static_cast<double>(nodes);
}

TEST(Placement, TaubinsStepsKeepALargeNodeNearItsVerticesAlongTheSurface) {
  // Along the surface a node carries its vertices' colour or field value with it: Taubin's
  // steps keep 3/8 of their part along it for the nodes of 3 vertices or more (FORMAT §6.1,
  // format 13). On a grid whose spacing grows from nothing at one end to twice the mean at the
  // other, where the umbrella steps space the nodes out, whole steps left these nodes 0.109 of
  // their box's side from their vertices' centroid along the surface (mean of four levels),
  // damped ones 0.090.
  Mesh mesh = height_field(64);
  for (Position& q : mesh.positions) q[0] = q[0] * q[0] / 2, q[2] = height(q[0], q[1]);
  double offset = 0;
  for (uint64_t events : {100, 200, 600, 1200}) {
    Level level(mesh, testing::bits_params(10), events);
    const std::vector<int64_t> p = codec::place_nodes(level.kd.complex(), Placement::kTaubin, Outline::kKept, 10);
    offset += tangential_offset(level, mesh, p, 3) / 4;
  }
  EXPECT_LT(offset, 0.1);
}

// Each node's distance from the centroid of its input vertices, squared and weighted by their
// count, summed (placement units).
double centroid_error(const Level& level, const Mesh& mesh, const std::vector<int64_t>& p) {
  const complex::Complex& cx = level.kd.complex();
  const auto q = testing::input_grid(mesh, level.kd.header());
  std::vector<std::array<double, 3>> sum(cx.node_count(), {0, 0, 0});
  for (size_t v = 0; v < q.size(); ++v)
    for (int a = 0; a < 3; ++a)
      sum[level.kd.vertex_node(static_cast<uint32_t>(v)).value][a] +=
          static_cast<double>((2 * q[v][a] + 1) * codec::kPlacementScale);
  double error = 0;
  for (size_t i = 0; i < cx.node_count(); ++i) {
    const double count = cx.cells()[i].count;
    for (int a = 0; a < 3; ++a) {
      const double d = static_cast<double>(p[3 * i + a]) - sum[i][a] / count;
      error += count * d * d;
    }
  }
  return error;
}

TEST(Placement, CentroidGroupsDrawCoarseLevelsNearerTheirVertices) {
  // Taubin's steps draw a curved surface's coarse nodes off it; a group of nodes whose centroid
  // was coded before it split into cells below the threshold is moved back together (FORMAT
  // §6.1.3). On the lumpy painted sample, over four levels: held, the nodes lie nearer their
  // vertices' centroids than unheld.
  const Mesh mesh = make_sample(SampleKind::kPainted, 3000);
  double held = 0, free = 0;
  size_t groups = 0;
  for (uint64_t events : {150, 300, 600, 1000}) {
    Level level(mesh, testing::bits_params(12), events);
    const complex::Complex& cx = level.kd.complex();
    groups += cx.group_count();
    held += centroid_error(level, mesh, codec::place_nodes(cx, Placement::kTaubin, Outline::kKept, 12));
    free += centroid_error(level, mesh,
                           codec::place_nodes(cx, Placement::kTaubin, Outline::kKept, 12, nullptr,
                                              codec::NodeOrder::kAuto, false));
  }
  EXPECT_GT(groups, 0u);
  EXPECT_LT(held, 0.9 * free) << "held " << held << ", unheld " << free;
}

// The stream `mesh` encodes to, and the parameters its header carries (empty bytes on failure).
std::pair<std::vector<uint8_t>, StreamParams> encoded(const Mesh& mesh, const StreamParams& params) {
  Expected<EncodeResult> enc = encode(mesh, params);
  EXPECT_TRUE(enc);
  if (!enc) return {};
  Expected<StreamHeader> h = read_header(enc->bytes);
  EXPECT_TRUE(h);
  if (!h) return {};
  return {enc->bytes, h->params};
}

TEST(Placement, TheEncoderWritesItsChoiceInTheHeader) {
  const Mesh smooth = dome_field(64);
  StreamParams params = testing::bits_params(10);
  EXPECT_EQ(encoded(smooth, params).second.placement, Placement::kThinPlate);  // kAuto
  params.placement = Placement::kTaubin;
  const auto [bytes, written] = encoded(smooth, params);
  EXPECT_EQ(written.placement, Placement::kTaubin);
  // `placement` follows split, order, centroid_threshold (16, one byte) and centroid_bits.
  std::vector<uint8_t> bad = bytes;
  ASSERT_GT(bad.size(), 11u);
  ASSERT_EQ(bad[11], 0);
  bad[11] = 2;
  EXPECT_EQ(read_header(bad).status().code(), StatusCode::kUnsupportedVersion);
}

// The encoder keeps the placement whose levels shade nearer the input's (placement_choice.cpp). On
// the README's painted sample the distance from each node to its vertices' centroid, measured
// before, chose Taubin's smoothing, whose levels render further from the input's views than
// the thin plate's: the placement kept must render its 2 and 4 bpv levels at least as well.
TEST(Placement, TheChoiceRendersAtLeastAsWellAsTheOther) {
  const Mesh painted = make_sample(SampleKind::kPainted, 20000);
  StreamParams params;  // 14 bits, as scripts/demo.sh encodes it
  const auto [chosen_bytes, chosen] = encoded(painted, params);
  params.placement = chosen.placement == Placement::kTaubin ? Placement::kThinPlate : Placement::kTaubin;
  const auto [other_bytes, other] = encoded(painted, params);
  ASSERT_NE(chosen.placement, other.placement);
  EvalOptions eval;
  eval.samples = 2000;  // the views' SSIM is what is compared
  for (double bpv : {2.0, 4.0}) {
    DecodeOptions prefix;
    prefix.max_bytes = static_cast<uint64_t>(bpv * static_cast<double>(painted.vertex_count()) / 8);
    double ssim[2];
    for (int k = 0; k < 2; ++k) {
      Expected<DecodeResult> level = decode(k == 0 ? chosen_bytes : other_bytes, prefix);
      ASSERT_TRUE(level);
      Expected<EvalResult> r = evaluate(painted, level->mesh, eval);
      ASSERT_TRUE(r);
      ssim[k] = r->ssim;
    }
    EXPECT_GE(ssim[0], ssim[1]) << bpv << " bpv, kept " << static_cast<int>(chosen.placement);
  }
}

// Mean distance, in grid units, of a level's boundary nodes (ends of edges of one triangle
// record) from the outline of height_field's square, placed by `outline`.
double outline_gap(const complex::Complex& cx, Outline outline, int bits) {
  const std::vector<int64_t> p = codec::place_nodes(cx, Placement::kTaubin, outline, bits);
  std::vector<std::pair<uint32_t, uint32_t>> edges;
  for (size_t t = 0; t < cx.tri_count(); ++t) {
    const auto& v = cx.tri(complex::TriId(static_cast<uint32_t>(t))).v;
    for (int k = 0; k < 3; ++k) edges.push_back(std::minmax(v[k].value, v[(k + 1) % 3].value));
  }
  std::sort(edges.begin(), edges.end());
  std::vector<uint8_t> on(cx.node_count(), 0);
  for (size_t i = 0; i < edges.size(); ++i)
    if ((i == 0 || edges[i - 1] != edges[i]) && (i + 1 == edges.size() || edges[i + 1] != edges[i]))
      on[edges[i].first] = on[edges[i].second] = 1;
  // The square's outline: grid points 0 and 2^bits − 1 on x and y, at (2g + 1) × kPlacementScale.
  const double lo = codec::kPlacementScale, hi = double((int64_t{2} << bits) - 1) * codec::kPlacementScale;
  double sum = 0;
  size_t count = 0;
  for (size_t i = 0; i < cx.node_count(); ++i) {
    if (!on[i] || p.empty()) continue;
    const double x = double(p[3 * i]), y = double(p[3 * i + 1]);
    sum += std::min({x - lo, hi - x, y - lo, hi - y}) / (2.0 * codec::kPlacementScale);
    ++count;
  }
  EXPECT_GT(count, 8u);
  return sum / double(count);
}

/// A stream whose open outline is pushed (§6.1.2), without outline points (§5.8).
StreamParams pushed_params() {
  StreamParams p = testing::bits_params(10);
  p.outline_bits = 0;
  return p;
}

TEST(Placement, PushedOutlinesReachTheBoundaryOfAnOpenSurface) {
  // A boundary node's centroid lies half a patch inside the outline its vertices reach
  // (docs/FORMAT.md §6.1.2); the push takes a third of that gap away at these levels (0.62–0.77
  // of it left), and never moves a node past the grid.
  for (uint64_t events : {300, 600, 1200}) {
    Level level(height_field(40), pushed_params(), events);
    const double kept = outline_gap(level.kd.complex(), Outline::kKept, 10);
    const double pushed = outline_gap(level.kd.complex(), Outline::kPushed, 10);
    EXPECT_LT(pushed, 0.8 * kept) << "after " << events << " events: " << pushed << " against " << kept;
    EXPECT_GE(pushed, 0) << "after " << events << " events";
  }
}

TEST(Placement, OutlinePointsDrawTheOutlineNearerThanThePush) {
  // With outline points (§5.8) a boundary node is drawn in the slot of its outline vertices'
  // mean, where the push only guesses: at the same events (the same cells) the outline's nodes
  // lie nearer the square's outline. Measured here: 0.22–0.28 of the pushed gap left.
  for (uint64_t events : {300, 600, 1200}) {
    Level pushed(height_field(40), pushed_params(), events), coded(height_field(40), testing::bits_params(10), events);
    ASSERT_TRUE(coded.kd.complex().outline_points().enabled());
    const double push = outline_gap(pushed.kd.complex(), Outline::kPushed, 10);
    const double point = outline_gap(coded.kd.complex(), Outline::kPushed, 10);
    EXPECT_LT(point, 0.5 * push) << "after " << events << " events: " << point << " against " << push;
    EXPECT_GE(point, 0) << "after " << events << " events";
  }
}

TEST(Placement, APushedNodeLeavesItsCentroidsIntervalButNotItsBox) {
  // The outline lies at the edge of a boundary node's patch, outside the slot its coded
  // centroid narrows it to (docs/FORMAT.md §5.7): the push is held by the box alone (§6.1.2).
  Level level(height_field(40), pushed_params(), 300);
  const complex::Complex& cx = level.kd.complex();
  ASSERT_TRUE(cx.has_centroids());
  const std::vector<int64_t> p = codec::place_nodes(cx, Placement::kTaubin, Outline::kPushed, 10);
  ASSERT_EQ(p.size(), 3 * cx.node_count());
  size_t outside = 0;
  for (size_t i = 0; i < cx.node_count(); ++i) {
    const complex::Box& box = cx.cells()[i].box;
    const complex::CentroidBox c = cx.centroid(complex::NodeId(static_cast<uint32_t>(i)));
    bool out = false;
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(p[3 * i + a], (2 * int64_t{box.lo[a]} + 1) * codec::kPlacementScale) << "node " << i;
      EXPECT_LE(p[3 * i + a], (2 * int64_t{box.hi[a]} - 1) * codec::kPlacementScale) << "node " << i;
      out = out || p[3 * i + a] < c.lo[a] || p[3 * i + a] > c.hi[a];
    }
    outside += out;
  }
  EXPECT_GT(outside, 0u);
}

TEST(OutlineOrder, RefinesTheOutlineOfAnOpenSurfaceFirst) {
  // With the outline pushed, the cells on the outline go ahead in the order (docs/FORMAT.md
  // §3.1.1): at the same event counts, the pushed outline's nodes lie nearer to the square's
  // outline than in the plain largest-first order, with the same placement. Measured here:
  // 0.50–0.69 of the gap left.
  StreamParams plain = pushed_params();
  plain.outline = Outline::kKept;
  StreamParams ahead = plain;
  ahead.outline = Outline::kPushed;
  for (uint64_t events : {300, 600, 1200}) {
    Level a(height_field(40), plain, events), b(height_field(40), ahead, events);
    const double before = outline_gap(a.kd.complex(), Outline::kPushed, 10);
    const double after = outline_gap(b.kd.complex(), Outline::kPushed, 10);
    EXPECT_LT(after, 0.8 * before) << "after " << events << " events: " << after << " against " << before;
  }
}

TEST(OutlineOrder, AThinOutlineBoostsOnlyItsSingleVertices) {
  // docs/FORMAT.md §3.1.1: a node of an open fan gains 32 buckets if it holds one vertex, and 4
  // (Outline::kPushed) or 0 (Outline::kThin) if it holds more; nodes inside gain nothing.
  Level level(height_field(40), testing::bits_params(10), 3000);
  const complex::Complex& cx = level.kd.complex();
  StreamHeader header = level.kd.header();
  kdtree::RefinementPriority pushed, thin, kept;
  header.params.outline = Outline::kPushed;
  pushed.reset(header);
  header.params.outline = Outline::kThin;
  thin.reset(header);
  header.params.outline = Outline::kKept;
  kept.reset(header);
  size_t singles = 0, cells = 0, inside = 0;
  for (uint32_t i = 0; i < cx.node_count(); ++i) {
    const complex::NodeId c(i);
    const bool open = cx.node(c).tris.size() < cx.node(c).nbrs.size();
    const bool single = cx.cell(c).count == 1;
    SCOPED_TRACE(i);
    EXPECT_EQ(kept.boost(cx, c, 0), 0);
    EXPECT_EQ(pushed.boost(cx, c, 0), open ? (single ? 32 : 4) : 0);
    EXPECT_EQ(thin.boost(cx, c, 0), open && single ? 32 : 0);
    singles += open && single;
    cells += open && !single;
    inside += !open;
  }
  EXPECT_GT(singles, 0u);
  EXPECT_GT(cells, 0u);
  EXPECT_GT(inside, 0u);
}

TEST(Placement, TheEncoderPushesOutlinesOnlyWhereTheInputHasThem) {
  const StreamParams params = testing::bits_params(10);  // kAuto
  // A 40 × 40 grid has 156 of its 1,600 vertices on the outline (under an eighth): pushed.
  const auto [bytes, written] = encoded(height_field(40), params);
  EXPECT_EQ(written.outline, Outline::kPushed);
  // A 16 × 16 grid has 60 of 256 (more than an eighth): thin, its cells left in their order.
  EXPECT_EQ(encoded(height_field(16), params).second.outline, Outline::kThin);
  EXPECT_EQ(encoded(make_sample(SampleKind::kPainted, 400), params).second.outline, Outline::kKept);
  // `outline` follows `placement` (byte 11 of this header); another value is another version.
  std::vector<uint8_t> bad = bytes;
  ASSERT_GT(bad.size(), 12u);
  ASSERT_EQ(bad[12], 1);
  bad[12] = 3;
  EXPECT_EQ(read_header(bad).status().code(), StatusCode::kUnsupportedVersion);
}

TEST(Placement, MovesNothingOnceEveryCellIsAGridPoint) {
  const Mesh mesh = height_field(12);
  codec::KdEncoder kd;
  ASSERT_TRUE(kd.prepare(mesh, testing::bits_params(8)));
  entropy::RangeEncoder sink;
  kd.run(sink, UINT64_MAX);
  EXPECT_TRUE(codec::place_nodes(kd.complex(), Placement::kTaubin, Outline::kKept, 8).empty());
  EXPECT_TRUE(codec::place_nodes(kd.complex(), Placement::kThinPlate, Outline::kKept, 8).empty());
}

// Mean, over the input vertices, of the distance between a vertex's colour and its node's
// (the level's colour error where the input is), in 8-bit units.
double colour_error(const Mesh& input, const Level& level) {
  const Mesh lod = level.kd.image_mesh();
  const VertexAttribute* in_red = nullptr;
  const VertexAttribute* out_red = nullptr;
  for (const VertexAttribute& a : input.attributes)
    if (a.name == "red") in_red = &a;
  for (const VertexAttribute& a : lod.attributes)
    if (a.name == "red") out_red = &a;
  EXPECT_TRUE(in_red && out_red);
  if (!in_red || !out_red) return 0;
  const size_t r = in_red - input.attributes.data(), s = out_red - lod.attributes.data();
  double sum = 0;
  for (size_t v = 0; v < input.positions.size(); ++v) {
    const complex::NodeId node = level.kd.vertex_node(static_cast<uint32_t>(v));
    for (size_t k = 0; k < 3; ++k)
      sum += std::fabs(input.attributes[r + k].values[v] - lod.attributes[s + k].values[node.value]);
  }
  return sum / static_cast<double>(input.positions.size());
}

TEST(DataOrder, GivesColourBordersTheirVerticesFirst) {
  const Mesh painted = make_sample(SampleKind::kPainted, 6000);
  StreamParams largest = testing::bits_params(12);
  largest.properties.color = ColorSpace::kRgb8;
  StreamParams data = largest;
  data.order = RefinementOrder::kData;
  // At the same number of vertices in the level, the data-driven order has put them where the
  // colours change, so the colour error over the input is lower.
  for (uint64_t events : {1500u, 3000u, 6000u}) {
    Level a(painted, largest, events), b(painted, data, events);
    SCOPED_TRACE(events);
    EXPECT_LT(colour_error(painted, b), 0.9 * colour_error(painted, a));
  }
}

TEST(DataOrder, RoundTripsAndEveryPrefixMatchesTheEncoder) {
  const Mesh painted = make_sample(SampleKind::kPainted, 800);
  StreamParams params = testing::bits_params(10);
  params.order = RefinementOrder::kData;
  testing::expect_lossless(painted, params);
  testing::expect_prefixes_valid(painted, params, 97);
  params.split = SplitMode::kData;
  testing::expect_lossless(painted, params);
  testing::expect_prefixes_valid(painted, params, 131);
}

TEST(DataOrder, HeaderCarriesItsFieldsAndRefusesUnknownOrders) {
  const Mesh painted = make_sample(SampleKind::kPainted, 300);
  StreamParams params = testing::bits_params(10);
  params.order = RefinementOrder::kData;
  params.order_gain = 5;
  params.order_step = 7;
  Expected<EncodeResult> enc = encode(painted, params);
  ASSERT_TRUE(enc);
  Expected<StreamHeader> h = read_header(enc->bytes);
  ASSERT_TRUE(h);
  EXPECT_EQ(h->params.order, RefinementOrder::kData);
  EXPECT_EQ(h->params.order_gain, 5);
  EXPECT_EQ(h->params.order_step, 7);
  ASSERT_FALSE(h->properties.empty());
  EXPECT_EQ(h->properties[0].order_weight, 16);  // the colour drives with weight 1 by default
  // `order` follows `split` (one byte, middle cuts: no nmax or data_share) at offset 8.
  std::vector<uint8_t> bad = enc->bytes;
  ASSERT_EQ(bad[8], 1);
  bad[8] = 2;
  EXPECT_EQ(read_header(bad).status().code(), StatusCode::kUnsupportedVersion);
  bad[8] = 1;
  bad[9] = 0;  // order_gain 0
  EXPECT_EQ(read_header(bad).status().code(), StatusCode::kCorruptData);
}

// The stream parameters in the header of `mesh` encoded as asked (defaults if it fails).
StreamParams encoded_header(const Mesh& mesh, const StreamParams& params, const EncoderOptions& options) {
  Expected<EncodeResult> enc = encode(mesh, params, options);
  EXPECT_TRUE(enc) << enc.status().to_string();
  if (!enc) return {};
  Expected<StreamHeader> h = read_header(enc->bytes);
  EXPECT_TRUE(h);
  return h ? h->params : StreamParams{};
}

// Mean, over the input vertices, of |T − T of its node| for the scalar attribute `name`.
double field_error(const Mesh& input, const Level& level, const std::string& name) {
  const Mesh lod = level.kd.image_mesh();
  auto find = [&](const Mesh& m) -> const VertexAttribute* {
    for (const VertexAttribute& a : m.attributes)
      if (a.name == name) return &a;
    return nullptr;
  };
  const VertexAttribute* in = find(input);
  const VertexAttribute* out = find(lod);
  EXPECT_TRUE(in && out);
  if (!in || !out) return 0;
  double sum = 0;
  for (size_t v = 0; v < input.positions.size(); ++v)
    sum += std::fabs(in->values[v] - out->values[level.kd.vertex_node(static_cast<uint32_t>(v)).value]);
  return sum / static_cast<double>(input.positions.size());
}

// docs/FORMAT.md §3.1, order_reach (format 10): a smooth field is refined where its contrast
// reaches further than the cell, and the encoder takes that when only scalar fields drive.
TEST(DataOrder, AReachRefinesASmoothFieldWhereItsErrorExceedsTheCellSize) {
  const Mesh field = make_sample(SampleKind::kScalar, 6000);
  StreamParams params = testing::bits_params(10);
  params.order = RefinementOrder::kData;
  EncoderOptions options;
  options.drive = {{DriveTerm::Kind::kScalar, "temperature", 1.0}};
  EXPECT_EQ(encoded_header(field, params, options).order_reach, StreamParams::kScalarOrderReach);  // auto
  StreamParams contrast = params;
  contrast.order_reach = 0;
  for (uint64_t events : {1500u, 3000u}) {
    Level a(field, contrast, events, options), b(field, params, events, options);
    SCOPED_TRACE(events);
    EXPECT_LT(field_error(field, b, "temperature"), 0.95 * field_error(field, a, "temperature"));
  }
  testing::expect_lossless(field, params, options);
  testing::expect_prefixes_valid(field, params, 173, options);
}

TEST(DataOrder, TheReachIsInTheHeaderAndZeroWhenAColourDrives) {
  const Mesh painted = make_sample(SampleKind::kPainted, 300);
  StreamParams params = testing::bits_params(10);
  params.order = RefinementOrder::kData;
  Expected<EncodeResult> enc = encode(painted, params);  // auto: the colour drives
  ASSERT_TRUE(enc);
  Expected<StreamHeader> h = read_header(enc->bytes);
  ASSERT_TRUE(h);
  EXPECT_EQ(h->params.order_reach, 0);
  params.order_reach = 5;
  enc = encode(painted, params);
  ASSERT_TRUE(enc);
  h = read_header(enc->bytes);
  ASSERT_TRUE(h);
  EXPECT_EQ(h->params.order_reach, 5);
  // order_reach follows order_gain, order_step and order_bend (offsets 9 to 11).
  std::vector<uint8_t> bad = enc->bytes;
  ASSERT_EQ(bad[12], 5);
  bad[12] = 32;
  EXPECT_EQ(read_header(bad).status().code(), StatusCode::kCorruptData);
  EXPECT_EQ(parse_order_reach("auto").value(), StreamParams::kOrderReachAuto);
  EXPECT_EQ(parse_order_reach("31").value(), 31);
  EXPECT_FALSE(parse_order_reach("32"));
  EXPECT_FALSE(parse_order_reach("3x"));
}

TEST(DataOrder, CurvatureSteersItByTheBendOfTheDecodedSurface) {
  const Mesh field = height_field(24);
  StreamParams params = testing::bits_params(10);
  params.order = RefinementOrder::kData;
  EncoderOptions options;
  options.drive = {{DriveTerm::Kind::kCurvature, "", 2.0}};
  EXPECT_EQ(encoded_header(field, params, options).order_bend, 32);  // weight 2 in sixteenths: not curvature itself
  testing::expect_lossless(field, params, options);
  testing::expect_prefixes_valid(field, params, 211, options);
}

// docs/FORMAT.md §6.2: a coarse record with both orientations is drawn once, the way its
// neighbours run.
TEST(CleanLevels, APairIsDrawnTheWayItsNeighboursRun) {
  auto draw = [](Triangle pair, std::vector<Triangle> one_sided) {
    return codec::one_sided_pairs(std::span<const Triangle>(&pair, 1), 8, [&](auto&& visit) {
      for (const Triangle& t : one_sided) visit(t);
    })[0];
  };
  // Neighbours across 0-1 and 1-2 that run 1 -> 0 and 2 -> 1 agree with the cycle 0 -> 1 -> 2.
  EXPECT_EQ(draw({2, 1, 0}, {{1, 0, 3}, {2, 1, 4}}), (Triangle{0, 1, 2}));
  // Two of three neighbours run 0 -> 1 and 1 -> 2 themselves: the pair is drawn 0 -> 2 -> 1.
  EXPECT_EQ(draw({0, 1, 2}, {{0, 1, 3}, {1, 2, 4}, {0, 2, 5}}), (Triangle{0, 2, 1}));
  // Without neighbours, either way it is given: the smallest index first, then the smaller.
  EXPECT_EQ(draw({2, 0, 1}, {}), (Triangle{0, 1, 2}));
  EXPECT_EQ(draw({2, 1, 0}, {{5, 6, 7}}), (Triangle{0, 1, 2}));
}

size_t opposite_pairs(const Mesh& m) {
  std::vector<Triangle> faces;
  for (Triangle t : m.triangles) {
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    faces.push_back(t);
  }
  std::sort(faces.begin(), faces.end());
  size_t n = 0;
  for (const Triangle& t : faces)
    n += t[1] < t[2] && std::binary_search(faces.begin(), faces.end(), Triangle{t[0], t[2], t[1]});
  return n;
}

TEST(CleanLevels, NoCoarseFaceIsDrawnInBothOrientations) {
  // The painted sample is oriented and has no face twice: every pair in a level is a collapse.
  const Mesh painted = make_sample(SampleKind::kPainted, 20000);
  size_t coarse_both = 0;
  for (uint64_t events : {300u, 1000u, 3000u, 8000u, 20000u}) {
    Level level(painted, testing::bits_params(12), events);
    const complex::Complex& cx = level.kd.complex();
    for (const complex::Tri& t : cx.tris()) coarse_both += t.orient == complex::kBoth && codec::coarse_pair(cx, t.v);
    const Mesh decoded = codec::lod_mesh(cx, level.kd.header());
    EXPECT_EQ(opposite_pairs(decoded), 0u) << "after " << events << " events";
    EXPECT_EQ(opposite_pairs(level.kd.image_mesh()), 0u) << "after " << events << " events";
  }
  EXPECT_GT(coarse_both, 0u) << "no level has a record with both orientations: the test checks nothing";
}

}  // namespace
}  // namespace salient
