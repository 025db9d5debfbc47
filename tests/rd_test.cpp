// Tests of the rate–distortion sweep and its report (include/salient/rd.h, src/rd), and of
// metrics::render_mesh_view, which draws its pictures.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

#include "metrics/render.h"
#include "rd/reference.h"
#include "salient/decoder.h"
#include "salient/encoder.h"
#include "salient/metrics.h"
#include "salient/rd.h"
#include "salient/io.h"
#include "salient/samples.h"

namespace salient {
namespace {

namespace fs = std::filesystem;

constexpr int kPicture = 64;

// Every split mode the library knows today (a mode added later is swept too).
std::vector<SplitMode> known_splits() {
  std::vector<SplitMode> modes;
  for (const char* name : {"middle", "data"}) {
    Expected<SplitMode> m = parse_split_mode(name);
    if (m) modes.push_back(*m);
  }
  return modes;
}

RdOptions small_options() {
  RdOptions o;
  o.splits = known_splits();
  o.rates = {4, 1, 2, 8, 2};  // unsorted, with a repeat: the sweep sorts and deduplicates
  o.eval.samples = 4000;
  o.eval.image_size = 64;
  o.picture_size = kPicture;
  return o;
}

const Mesh& painted() {
  static const Mesh mesh = make_sample(SampleKind::kPainted, 1500);
  return mesh;
}

const RdResult& sweep() {
  static const RdResult result = [] {
    Expected<RdResult> r = rd_sweep(painted(), small_options());
    EXPECT_TRUE(r) << r.status().to_string();
    return r ? std::move(*r) : RdResult{};
  }();
  return result;
}

std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::string field;
    std::istringstream ls(line);
    while (std::getline(ls, field, ',')) fields.push_back(field);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    rows.push_back(fields);
  }
  return rows;
}

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

bool has_color(const RgbImage& img, uint8_t r, uint8_t g, uint8_t b) {
  for (size_t i = 0; i + 2 < img.rgb.size(); i += 3)
    if (img.rgb[i] == r && img.rgb[i + 1] == g && img.rgb[i + 2] == b) return true;
  return false;
}

TEST(RdTest, CsvHasOneRowPerSplitAndRate) {
  const RdResult& r = sweep();
  ASSERT_EQ(r.rates, (std::vector<double>{1, 2, 4, 8}));
  const auto rows = parse_csv(rd_csv(r));
  ASSERT_EQ(rows.size(), 1 + r.splits.size() * (5 + 4)) << "levels at 4 rates and full, references at 4 rates";
  EXPECT_EQ(rows[0], (std::vector<std::string>{"split", "rate_bpv", "bytes", "vertices", "faces", "hausdorff", "rms",
                                                "color_dE", "psnr", "ssim", "scalar_err", "reference_of",
                                                "dark_triangles"}));
  const char* labels[] = {"1", "2", "4", "8", "full"};
  for (size_t s = 0; s < r.splits.size(); ++s)
    for (size_t i = 0; i < 5; ++i) {
      const auto& row = rows[1 + s * 5 + i];
      ASSERT_EQ(row.size(), 13u);
      EXPECT_EQ(row[0], split_mode_name(r.splits[s]));
      EXPECT_EQ(row[1], labels[i]);
      for (size_t k = 5; k < 10; ++k) EXPECT_FALSE(row[k].empty()) << "column " << rows[0][k] << " of a coloured mesh";
      EXPECT_EQ(row[10], "") << "no scalar measured";
      EXPECT_EQ(row[11], "") << "a level, not a reference";
      if (i == 4) {
        EXPECT_EQ(row[12], "0") << "the full decode has the input's own, consistently wound triangles";
      }
    }
}

TEST(RdTest, BytesFollowTheRateAndVerticesDoNotDecrease) {
  const RdResult& r = sweep();
  ASSERT_EQ(r.vertex_count, painted().vertex_count());
  ASSERT_EQ(r.points.size(), r.splits.size() * 5);
  for (size_t s = 0; s < r.splits.size(); ++s) {
    for (size_t i = 0; i < 5; ++i) {
      const RdPoint& p = r.points[s * 5 + i];
      if (p.full) {
        EXPECT_EQ(i, 4u);
        EXPECT_EQ(p.bytes, r.stream_bytes[s]);
        EXPECT_EQ(p.vertices, r.vertex_count);  // the full stream restores every vertex
      } else {
        const uint64_t expected = static_cast<uint64_t>(std::floor(p.rate_bpv * r.vertex_count / 8.0));
        EXPECT_EQ(p.bytes, std::min(expected, r.stream_bytes[s])) << "rate " << p.rate_bpv;
      }
      if (i > 0) {
        EXPECT_GE(p.vertices, r.points[s * 5 + i - 1].vertices) << split_mode_name(p.split) << " at " << i;
        EXPECT_GE(p.bytes, r.points[s * 5 + i - 1].bytes);
      }
    }
    EXPECT_LT(r.points[s * 5].vertices, r.vertex_count) << "1 bpv is a coarse level";
  }
}

TEST(RdTest, FullStreamIsWithinHalfAGridStep) {
  const RdResult& r = sweep();
  // Bound: the full stream holds the input quantized to cells of side cube_size / 2^qp, each
  // vertex at its cell's centre, so no point moves farther than half a cell's diagonal.
  Expected<EncodeResult> e = encode(painted(), small_options().params);
  ASSERT_TRUE(e);
  Expected<StreamHeader> h = read_header(e->bytes);
  ASSERT_TRUE(h);
  const double step = h->cube_size / std::ldexp(1.0, h->params.position_bits);
  const double half_diagonal = 0.5 * step * std::sqrt(3.0);
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (const Position& p : painted().positions)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  const double diagonal = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                    (hi[2] - lo[2]) * (hi[2] - lo[2]));
  const double bound = half_diagonal / diagonal;
  for (const RdPoint& p : r.points) {
    if (!p.full) continue;
    EXPECT_LT(p.hausdorff, bound) << split_mode_name(p.split);
    EXPECT_GT(p.ssim, 0.9);
  }
  EXPECT_GT(r.points.front().hausdorff, bound) << "1 bpv should be visibly coarser than the full stream";
}

TEST(RdTest, RateBelowTheHeaderDecodesTheHeader) {
  RdOptions o = small_options();
  o.splits = {SplitMode::kMiddle};
  o.rates = {0.001};
  o.eval.views = 0;
  Expected<RdResult> r = rd_sweep(painted(), o);
  ASSERT_TRUE(r) << r.status().to_string();
  Expected<EncodeResult> e = encode(painted(), o.params);
  ASSERT_TRUE(e);
  EXPECT_EQ(r->points[0].bytes, read_header(e->bytes)->header_bytes);
  EXPECT_TRUE(std::isnan(r->points[0].ssim)) << "no views rendered";
  EXPECT_EQ(parse_csv(rd_csv(*r))[1][9], "") << "NaN is an empty field";
}

TEST(RdTest, InvalidOptionsAreRejected) {
  RdOptions o = small_options();
  o.rates = {};
  EXPECT_EQ(rd_sweep(painted(), o).status().code(), StatusCode::kInvalidArgument);
  o.rates = {1, -2};
  EXPECT_EQ(rd_sweep(painted(), o).status().code(), StatusCode::kInvalidArgument);
  o.rates = {1, std::nan("")};
  EXPECT_EQ(rd_sweep(painted(), o).status().code(), StatusCode::kInvalidArgument);
  o = small_options();
  o.splits = {SplitMode::kMiddle, SplitMode::kMiddle};
  EXPECT_EQ(rd_sweep(painted(), o).status().code(), StatusCode::kInvalidArgument);
  o = small_options();
  o.splits = {};
  EXPECT_EQ(rd_sweep(painted(), o).status().code(), StatusCode::kInvalidArgument);
  o = small_options();
  o.params.position_bits = 99;
  EXPECT_EQ(rd_sweep(painted(), o).status().code(), StatusCode::kInvalidArgument);
}

TEST(RdTest, ReportFilesExistAndDecode) {
  const RdResult& r = sweep();
  const fs::path dir = fs::temp_directory_path() / ("salient_rd_test_" + std::to_string(::getpid())) / "nested";
  ASSERT_TRUE(write_rd_report(r, dir.string()).is_ok());

  struct Expect {
    std::string name;
    int w, h;
  };
  std::vector<Expect> pngs = {{"rd_hausdorff.png", kRdPlotWidth, kRdPlotHeight},
                              {"rd_color_dE.png", kRdPlotWidth, kRdPlotHeight},
                              {"rd_ssim.png", kRdPlotWidth, kRdPlotHeight}};
  for (const char* label : {"1", "2", "4", "8", "full"}) {
    // The original, each split mode's level and, below the full stream, the reference.
    const int panels = 1 + static_cast<int>(r.splits.size()) + (std::string(label) == "full" ? 0 : 1);
    pngs.push_back({std::string("side_by_side_") + label + ".png", panels * kPicture + (panels - 1) * kRdPictureGap,
                    kRdCaptionHeight + kPicture});
  }
  for (const Expect& e : pngs) {
    int w = 0, h = 0, n = 0;
    unsigned char* data = stbi_load((dir / e.name).c_str(), &w, &h, &n, 3);
    ASSERT_NE(data, nullptr) << e.name << ": " << stbi_failure_reason();
    stbi_image_free(data);
    EXPECT_EQ(w, e.w) << e.name;
    EXPECT_EQ(h, e.h) << e.name;
  }
  size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, pngs.size() + 2) << "csv, json and the PNGs, no temporary files";

  EXPECT_EQ(read_text(dir / "rd.csv"), rd_csv(r));
  const nlohmann::json j = nlohmann::json::parse(read_text(dir / "rd.json"));
  EXPECT_EQ(j["vertices"], r.vertex_count);
  ASSERT_EQ(j["points"].size(), r.points.size());
  EXPECT_EQ(j["points"][4]["rate_bpv"], "full");
  EXPECT_EQ(j["points"][0]["rate_bpv"], 1.0);
  EXPECT_TRUE(j["draco"].is_null());
  fs::remove_all(dir.parent_path());
}

TEST(RdTest, ReportIntoAFileFailsAndWritesNothing) {
  const fs::path file = fs::temp_directory_path() / ("salient_rd_test_file_" + std::to_string(::getpid()));
  { std::ofstream(file) << "x"; }
  const Status s = write_rd_report(sweep(), (file / "dir").string());
  EXPECT_EQ(s.code(), StatusCode::kIo) << s.to_string();
  EXPECT_EQ(read_text(file), "x");
  fs::remove(file);
}

TEST(RdTest, PlotsShowSeriesAndTheDracoLine) {
  RdResult r = sweep();
  const RgbImage without = rd_plot(r, RdMetric::kHausdorff);
  EXPECT_TRUE(has_color(without, 31, 119, 180)) << "the first split mode's line";
  EXPECT_FALSE(has_color(without, 200, 30, 30));
  r.draco = DracoReference{1000, 5.0, 14, 10};
  const RgbImage with = rd_plot(r, RdMetric::kHausdorff);
  EXPECT_TRUE(has_color(with, 200, 30, 30)) << "Draco's dashed line";
  EXPECT_NE(nlohmann::json::parse(rd_json(r))["draco"]["bpv"], nullptr);
  // Without colours the ΔE plot says so instead of plotting nothing silently.
  for (RdPoint& p : r.points) p.color_dE = EvalResult::kNaN;
  EXPECT_TRUE(has_color(rd_plot(r, RdMetric::kColorDeltaE), 31, 119, 180)) << "the references' line is left";
  for (RdPoint& p : r.references) p.color_dE = EvalResult::kNaN;
  EXPECT_FALSE(has_color(rd_plot(r, RdMetric::kColorDeltaE), 31, 119, 180));
}

TEST(RdTest, SideBySideShowsTheLevelsFromOneViewpoint) {
  const RdResult& r = sweep();
  const RgbImage img = rd_side_by_side(r, 0);
  // The original's panel is the original picture, pixel for pixel.
  for (int y = 0; y < kPicture; ++y)
    for (int x = 0; x < kPicture; ++x)
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(img.rgb[(static_cast<size_t>(y + kRdCaptionHeight) * img.width + x) * 3 + c],
                  r.original_picture.rgb[(static_cast<size_t>(y) * kPicture + x) * 3 + c]);
  EXPECT_NE(r.points[0].picture.rgb, r.original_picture.rgb) << "1 bpv looks different from the input";
}

// A measured scalar on a mesh without colours is drawn on a colour ramp, so the pictures show
// the field: its lowest values blue, its highest red.
TEST(RdTest, AFieldIsPaintedInThePictures) {
  const Mesh field = make_sample(SampleKind::kScalar, 1500);
  RdOptions o = small_options();
  o.splits = {SplitMode::kMiddle};
  o.rates = {4};
  o.reference = false;
  o.eval.views = 0;
  auto tinted = [](const RgbImage& img) {
    size_t blue = 0, red = 0;
    for (size_t i = 0; i + 2 < img.rgb.size(); i += 3) {
      const int r = img.rgb[i], b = img.rgb[i + 2];
      blue += b > r + 40;
      red += r > b + 40;
    }
    return std::pair{blue, red};
  };
  Expected<RdResult> grey = rd_sweep(field, o);
  ASSERT_TRUE(grey) << grey.status().to_string();
  EXPECT_EQ(tinted(grey->original_picture), (std::pair<size_t, size_t>{0, 0})) << "no field measured: grey";
  o.eval.scalar = "temperature";
  Expected<RdResult> painted = rd_sweep(field, o);
  ASSERT_TRUE(painted) << painted.status().to_string();
  for (const RgbImage* img : {&painted->original_picture, &painted->points[0].picture}) {
    const auto [blue, red] = tinted(*img);
    EXPECT_GT(blue, 0u);
    EXPECT_GT(red, 0u);
  }
}

// --- the simplifier's reference line

TEST(RdReferenceTest, ReachesAboutTheRequestedVertexCount) {
  for (uint64_t target : {40, 150, 420, 900}) {
    Expected<rd::SimplifiedMesh> s = rd::simplify_to_vertex_count(painted(), target);
    ASSERT_TRUE(s) << s.status().to_string();
    const double tolerance = std::max(2.0, rd::kReferenceTolerance * static_cast<double>(target));
    EXPECT_LE(std::abs(static_cast<double>(s->mesh.vertex_count()) - static_cast<double>(target)), tolerance)
        << "target " << target << " after " << s->attempts << " attempts";
    EXPECT_GT(s->mesh.triangles.size(), s->mesh.vertex_count()) << "a closed surface, not scattered triangles";
  }
  // At or above the input's count: the input itself.
  Expected<rd::SimplifiedMesh> all = rd::simplify_to_vertex_count(painted(), painted().vertex_count() + 10);
  ASSERT_TRUE(all);
  EXPECT_EQ(all->mesh.positions, painted().positions);
  EXPECT_EQ(all->mesh.triangles.size(), painted().triangles.size());
}

TEST(RdReferenceTest, KeepsOriginalVerticesWithTheirProperties) {
  const Mesh& in = painted();
  ASSERT_FALSE(in.attributes.empty());
  Expected<rd::SimplifiedMesh> s = rd::simplify_to_vertex_count(in, 300);
  ASSERT_TRUE(s) << s.status().to_string();
  const Mesh& out = s->mesh;
  ASSERT_TRUE(validate(out).is_ok());
  ASSERT_EQ(s->original_vertex.size(), out.vertex_count());
  ASSERT_EQ(out.attributes.size(), in.attributes.size());
  // Looked up by position in the input, independently of original_vertex.
  std::map<Position, size_t> where;
  for (size_t v = 0; v < in.vertex_count(); ++v) where.emplace(in.positions[v], v);
  std::vector<bool> used(out.vertex_count(), false);
  for (const Triangle& t : out.triangles)
    for (uint32_t v : t) used[v] = true;
  for (size_t k = 0; k < out.vertex_count(); ++k) {
    EXPECT_TRUE(used[k]) << "vertex " << k << " is unreferenced";
    auto it = where.find(out.positions[k]);
    ASSERT_NE(it, where.end()) << "vertex " << k << " is not an input vertex";
    EXPECT_EQ(it->second, s->original_vertex[k]);
    if (k > 0) {
      EXPECT_LT(s->original_vertex[k - 1], s->original_vertex[k]) << "in the input's order, once each";
    }
    for (size_t a = 0; a < in.attributes.size(); ++a) {
      EXPECT_EQ(out.attributes[a].name, in.attributes[a].name);
      EXPECT_EQ(out.attributes[a].type, in.attributes[a].type);
      EXPECT_EQ(out.attributes[a].values[k], in.attributes[a].values[it->second]) << in.attributes[a].name;
    }
  }
}

TEST(RdReferenceTest, WhereEdgeCollapseStallsTheSloppySimplifierComesNearer) {
  // color.ply (a painted scan, 3,017 vertices): meshopt_simplify stops well above 30 vertices,
  // as it does at the 33 of color.ply's 2 bpv level in RESULTS §4.
  const std::string path = std::string(SALIENT_SHARED_MESHES) + "/color.ply";
  if (!fs::exists(path)) GTEST_SKIP() << path << " absent";
  Expected<Mesh> scan = read_mesh(path);
  ASSERT_TRUE(scan) << scan.status().to_string();
  Expected<rd::SimplifiedMesh> s = rd::simplify_to_vertex_count(*scan, 30);
  ASSERT_TRUE(s) << s.status().to_string();
  EXPECT_TRUE(s->sloppy);
  EXPECT_LE(s->mesh.vertex_count(), 36u) << "within a few vertices of the target";
  EXPECT_GE(s->mesh.vertex_count(), 24u);
  for (size_t k = 0; k < s->mesh.vertex_count(); ++k)
    ASSERT_EQ(s->mesh.positions[k], scan->positions[s->original_vertex[k]]) << "still the scan's own vertices";
}

TEST(RdReferenceTest, RejectsWhatItCannotSimplify) {
  Mesh cloud = painted();
  cloud.triangles.clear();
  EXPECT_EQ(rd::simplify_to_vertex_count(cloud, 100).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(rd::simplify_to_vertex_count(painted(), 2).status().code(), StatusCode::kInvalidArgument);
}

TEST(RdReferenceTest, OneReferencePerLevelInCsvAndJson) {
  const RdResult& r = sweep();
  ASSERT_EQ(r.references.size(), r.splits.size() * r.rates.size());
  const auto rows = parse_csv(rd_csv(r));
  const size_t first = 1 + r.points.size();
  ASSERT_EQ(rows.size(), first + r.references.size());
  const nlohmann::json j = nlohmann::json::parse(rd_json(r));
  ASSERT_EQ(j["references"].size(), r.references.size());
  for (size_t s = 0; s < r.splits.size(); ++s)
    for (size_t i = 0; i < r.rates.size(); ++i) {
      const RdPoint& level = r.points[s * (r.rates.size() + 1) + i];
      const RdPoint& ref = r.references[s * r.rates.size() + i];
      const auto& row = rows[first + s * r.rates.size() + i];
      const auto& o = j["references"][s * r.rates.size() + i];
      EXPECT_EQ(row[0], "simplified");
      EXPECT_EQ(row[1], rd_rate_label(level));
      EXPECT_EQ(row[2], std::to_string(level.bytes)) << "drawn at the rate of the level it matches";
      EXPECT_EQ(row[11], split_mode_name(r.splits[s]));
      EXPECT_EQ(o["reference_of"], split_mode_name(r.splits[s]));
      EXPECT_EQ(o["target_vertices"], level.vertices);
      EXPECT_EQ(o["vertices"], ref.vertices);
      EXPECT_EQ(row[3], std::to_string(ref.vertices));
      const double tolerance = std::max(2.0, rd::kReferenceTolerance * static_cast<double>(level.vertices));
      EXPECT_LE(std::abs(static_cast<double>(ref.vertices) - static_cast<double>(level.vertices)), tolerance + 1);
      EXPECT_TRUE(std::isfinite(ref.color_dE) && std::isfinite(ref.ssim)) << "measured like the levels";
      EXPECT_GT(ref.hausdorff, 0);
    }
  // The finest level's reference is closer to the input than the coarsest's.
  EXPECT_LT(r.references[r.rates.size() - 1].hausdorff, r.references[0].hausdorff);
}

TEST(RdReferenceTest, NoReferenceSkipsIt) {
  RdOptions o = small_options();
  o.splits = {SplitMode::kMiddle};
  o.rates = {2};
  o.eval.views = 0;
  o.reference = false;
  Expected<RdResult> r = rd_sweep(painted(), o);
  ASSERT_TRUE(r) << r.status().to_string();
  EXPECT_TRUE(r->references.empty());
  EXPECT_EQ(parse_csv(rd_csv(*r)).size(), 3u) << "header, 2 bpv, full";
  EXPECT_EQ(rd_side_by_side(*r, 0).width, 2 * kPicture + kRdPictureGap);
}

TEST(RdTest, ScalarErrorOfADrivenField) {
  RdOptions o = small_options();
  o.splits = {SplitMode::kMiddle};
  o.rates = {1, 4};
  o.eval.views = 0;
  o.eval.scalar = "temperature";
  o.reference = false;
  const Mesh field = make_sample(SampleKind::kScalar, 1500);
  Expected<RdResult> r = rd_sweep(field, o);
  ASSERT_TRUE(r) << r.status().to_string();
  ASSERT_EQ(r->points.size(), 3u);
  EXPECT_GT(r->points[0].scalar_err, r->points[2].scalar_err) << "1 bpv is coarser than the full stream";
  EXPECT_LT(r->points[2].scalar_err, 0.01) << "the full stream keeps the field";
  const auto rows = parse_csv(rd_csv(*r));
  EXPECT_FALSE(rows[1][10].empty());
  EXPECT_EQ(nlohmann::json::parse(rd_json(*r))["scalar"], "temperature");
}

TEST(RenderMeshViewTest, MatchesEvaluateViews) {
  const Mesh& a = painted();
  Expected<EncodeResult> e = encode(a, StreamParams{});
  ASSERT_TRUE(e);
  DecodeOptions d;
  d.max_bytes = e->bytes.size() / 4;
  Expected<DecodeResult> lod = decode(e->bytes, d);
  ASSERT_TRUE(lod);
  EvalOptions o;
  o.samples = 1000;
  o.image_size = 48;
  o.keep_images = true;
  Expected<EvalResult> r = evaluate(a, lod->mesh, o);
  ASSERT_TRUE(r);
  for (int k : {0, 6}) {
    Expected<RgbImage> va = metrics::render_mesh_view(a, a, k, 48, true);
    Expected<RgbImage> vb = metrics::render_mesh_view(lod->mesh, a, k, 48, true);
    ASSERT_TRUE(va && vb);
    EXPECT_EQ(va->rgb, r->views_a[static_cast<size_t>(k)].rgb) << "view " << k;
    EXPECT_EQ(vb->rgb, r->views_b[static_cast<size_t>(k)].rgb) << "view " << k;
  }
  Expected<RgbImage> grey = metrics::render_mesh_view(a, a, 6, 48, false);
  ASSERT_TRUE(grey);
  EXPECT_NE(grey->rgb, r->views_a[6].rgb) << "grey differs from the painted colours";
  EXPECT_EQ(metrics::render_mesh_view(a, a, 10, 48, true).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(metrics::render_mesh_view(a, Mesh{}, 0, 48, true).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace salient
