// Issue 15: every input becomes a stream that decodes, or gets a clear error. The one mesh
// validation (check_mesh), the encoder's self-check on extreme inputs, and a corpus of odd files
// in every format, each through read_mesh, encode (verify on) and decode.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "io_test_util.h"
#include "salient/decoder.h"
#include "salient/encoder.h"
#include "salient/io.h"
#include "salient/mesh.h"

namespace salient {
namespace {

using test::bytes_of;
using test::has_note;
using test::TempFile;

Mesh triangle(Position a, Position b, Position c) {
  Mesh m;
  m.positions = {a, b, c};
  m.triangles = {{0, 1, 2}};
  return m;
}

MeshDefect defect_of(const Mesh& m) { return check_mesh(m).defect; }

TEST(CheckMesh, EachDefectHasItsOwnValueCodeAndMessage) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(defect_of(triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0})), MeshDefect::kNone);
  EXPECT_EQ(defect_of(Mesh{}), MeshDefect::kNone);

  Mesh m = triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  MeshLimits few;
  few.max_vertices = 2;
  EXPECT_EQ(check_mesh(m, few).defect, MeshDefect::kTooManyVertices);
  few = {};
  few.max_triangles = 0;
  EXPECT_EQ(check_mesh(m, few).defect, MeshDefect::kTooManyTriangles);

  Mesh long_name = m;
  long_name.attributes.push_back({std::string(256, 'a'), ScalarType::kFloat32, {1, 2, 3}});
  EXPECT_EQ(defect_of(long_name), MeshDefect::kAttributeName);
  long_name.attributes.back().name.resize(255);
  EXPECT_EQ(defect_of(long_name), MeshDefect::kNone);
  Mesh short_attr = m;
  short_attr.attributes.push_back({"q", ScalarType::kFloat32, {1, 2}});
  EXPECT_EQ(defect_of(short_attr), MeshDefect::kAttributeLength);
  EXPECT_EQ(defect_of(triangle({0, std::nan(""), 0}, {1, 0, 0}, {0, 1, 0})), MeshDefect::kNonFinitePosition);
  EXPECT_EQ(defect_of(triangle({0, 0, inf}, {1, 0, 0}, {0, 1, 0})), MeshDefect::kNonFinitePosition);
  Mesh nan_attr = m;
  nan_attr.attributes.push_back({"q", ScalarType::kFloat64, {1, std::nan(""), 2}});
  EXPECT_EQ(defect_of(nan_attr), MeshDefect::kNonFiniteAttribute);
  Mesh float_overflow = m;
  float_overflow.attributes.push_back({"q", ScalarType::kFloat32, {1, 1e39, 2}});
  EXPECT_EQ(defect_of(float_overflow), MeshDefect::kAttributeOutOfType);
  Mesh fractional = m;
  fractional.attributes.push_back({"label", ScalarType::kInt32, {1, 2.5, 2}});
  EXPECT_EQ(defect_of(fractional), MeshDefect::kAttributeOutOfType);
  EXPECT_EQ(defect_of(triangle({-1e308, 0, 0}, {1e308, 0, 0}, {0, 1, 0})), MeshDefect::kPositionSpanTooLarge);
  Mesh wide_attr = m;
  wide_attr.attributes.push_back({"q", ScalarType::kFloat64, {-1e308, 0, 1e308}});
  EXPECT_EQ(defect_of(wide_attr), MeshDefect::kAttributeSpanTooLarge);
  Mesh bad_index = m;
  bad_index.triangles.push_back({0, 1, 3});
  EXPECT_EQ(defect_of(bad_index), MeshDefect::kIndexOutOfRange);

  // Limits are kLimitExceeded, the rest kInvalidArgument; every message is its own.
  EXPECT_EQ(check_mesh(m, few).status.code(), StatusCode::kLimitExceeded);
  EXPECT_EQ(validate(bad_index).code(), StatusCode::kInvalidArgument);
  std::vector<std::string> messages;
  for (const Mesh* x : {&short_attr, &nan_attr, &float_overflow, &wide_attr, &bad_index})
    messages.push_back(validate(*x).message());
  for (size_t i = 0; i < messages.size(); ++i)
    for (size_t j = i + 1; j < messages.size(); ++j) EXPECT_NE(messages[i], messages[j]);
  EXPECT_NE(validate(nan_attr).message().find("'q'"), std::string::npos);
}

// Encodes with the self-check on, decodes, and checks the decoded positions lie within a grid
// step of the input's (as a multiset: each input vertex has a decoded vertex that close).
void expect_round_trip(const Mesh& input, int position_bits = 14) {
  StreamParams params;
  params.position_bits = position_bits;
  EncoderOptions options;
  options.verify = true;
  Expected<EncodeResult> enc = encode(input, params, options);
  ASSERT_TRUE(enc) << enc.status().to_string();
  Expected<DecodeResult> dec = decode(enc->bytes);
  ASSERT_TRUE(dec) << dec.status().to_string();
  ASSERT_TRUE(dec->complete);
  ASSERT_TRUE(validate(dec->mesh));
  ASSERT_EQ(dec->mesh.positions.size(), input.positions.size());
  const double step = dec->header.cube_size / std::ldexp(1.0, position_bits);
  for (const Position& p : input.positions) {
    bool found = false;
    for (const Position& q : dec->mesh.positions) {
      bool near = true;
      for (int a = 0; a < 3; ++a)
        near = near && std::fabs(p[a] - q[a]) <= step + 4 * std::numeric_limits<double>::epsilon() * std::fabs(p[a]);
      found = found || near;
    }
    EXPECT_TRUE(found) << "input vertex " << p[0] << " " << p[1] << " " << p[2] << " lost";
  }
}

TEST(ExtremeInputs, EachGivesADecodableStreamOrAClearError) {
  expect_round_trip(Mesh{});  // empty
  Mesh one;
  one.positions = {{3, -4, 5}};
  expect_round_trip(one);
  Mesh equal;
  equal.positions.assign(50, Position{1e300, -7, 0.25});
  equal.triangles = {{0, 1, 2}, {3, 4, 5}};
  expect_round_trip(equal);
  for (double span : {1e-30, 1e-200, 1e-310, 4.9e-324, 1.0, 1e30, 1e200, 1e308}) {
    SCOPED_TRACE(span);
    expect_round_trip(triangle({0, 0, 0}, {span, 0, 0}, {0, span, span}));
    expect_round_trip(triangle({-span / 2, 0, 0}, {span / 2, 0, 0}, {0, span / 2, 0}), 30);
  }
  // Near the largest double on one axis, a long span on another: the cube must end finite.
  expect_round_trip(triangle({1.7e308, 0, 0}, {1.7e308, 1e308, 0}, {1.7e308, 0, 1}));
  expect_round_trip(triangle({-1.7e308, 0, 0}, {-1.7e308, -1e308, 0}, {-1.7e308, 0, 1}));
  // A tiny span far from zero: doubles there are coarser than the grid.
  expect_round_trip(triangle({1e10, 1e10, 1e10}, {1e10 + 1e-5, 1e10, 1e10}, {1e10, 1e10 + 2e-6, 1e10}));
  // Scalars of extreme spans.
  Mesh scalars = triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  scalars.attributes.push_back({"tiny", ScalarType::kFloat64, {0, 5e-324, 1e-323}});
  scalars.attributes.push_back({"huge", ScalarType::kFloat64, {0, 1e308, std::numeric_limits<double>::max()}});
  expect_round_trip(scalars);

  // What no stream can hold is refused, with the reason and nothing written.
  Expected<EncodeResult> wide = encode(triangle({-1e308, 0, 0}, {1e308, 0, 0}, {0, 1, 0}), StreamParams{});
  ASSERT_FALSE(wide);
  EXPECT_EQ(wide.status().code(), StatusCode::kLimitExceeded);
  EXPECT_NE(wide.status().message().find("span more than the largest double"), std::string::npos);
}

TEST(ExtremeInputs, TwoToThe31VerticesClaimedFailFast) {
  const std::string n = std::to_string(uint64_t{1} << 31);
  const auto start = std::chrono::steady_clock::now();
  struct Case {
    std::vector<uint8_t> bytes;
    Expected<Mesh> (*read)(const std::vector<uint8_t>&, ReadReport*);
  };
  const Case cases[] = {
      {bytes_of("ply\nformat binary_little_endian 1.0\nelement vertex " + n +
                "\nproperty float x\nproperty float y\nproperty float z\nend_header\n"),
       read_ply},
      {bytes_of("OFF\n" + n + " 0 0\n0 0 0\n"), read_off},
      {bytes_of("# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\nPOINTS " + n + " float\n0 0 0\n"), read_vtk},
      {bytes_of("<VTKFile type=\"PolyData\"><PolyData><Piece NumberOfPoints=\"" + n +
                "\"><Points><DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0"
                "</DataArray></Points></Piece></PolyData></VTKFile>"),
       read_vtp},
  };
  for (const Case& c : cases) {
    Expected<Mesh> m = c.read(c.bytes, nullptr);
    ASSERT_FALSE(m);
    EXPECT_EQ(m.status().code(), StatusCode::kLimitExceeded) << m.status().to_string();
    EXPECT_NE(m.status().message().find("above the limit of 268435456"), std::string::npos) << m.status().to_string();
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
}

TEST(LineEnds, LfCrlfAndCrInEveryTextFormat) {
  const std::string ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                          "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                          "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const std::string off = "OFF\n# comment\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const std::string obj = "# comment\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  auto with_ends = [](std::string s, const std::string& eol) {
    std::string out;
    for (char c : s) out += c == '\n' ? eol : std::string(1, c);
    return out;
  };
  for (const std::string eol : {"\n", "\r\n", "\r"}) {
    SCOPED_TRACE(eol == "\r" ? "CR" : eol == "\n" ? "LF" : "CRLF");
    using Reader = Expected<Mesh> (*)(const std::vector<uint8_t>&, ReadReport*);
    const std::pair<std::string, Reader> formats[] = {{ply, read_ply}, {off, read_off}, {obj, read_obj_bytes}};
    for (const auto& [text, read] : formats) {
      Expected<Mesh> m = read(bytes_of(with_ends(text, eol)), nullptr);
      ASSERT_TRUE(m) << m.status().to_string();
      EXPECT_EQ(m->positions.size(), 3u);
      EXPECT_EQ(m->triangles, (std::vector<Triangle>{{0, 1, 2}}));
      EXPECT_EQ(m->positions[1], (Position{1, 0, 0}));
    }
  }
  // A binary body after a CR header may start with 0x0A: it is not a second line end.
  const uint8_t lf_first[4] = {0x0A, 0, 0, 0};  // x, a float whose first byte is LF
  float x = 0;
  std::memcpy(&x, lf_first, 4);
  test::BinBody body;
  body.put<float>(x).put<float>(2).put<float>(3);
  const auto bin = test::concat(
      "ply\rformat binary_little_endian 1.0\relement vertex 1\rproperty float x\rproperty float y\r"
      "property float z\rend_header\r",
      body.bytes);
  Expected<Mesh> m = read_ply(bin);
  ASSERT_TRUE(m) << m.status().to_string();
  EXPECT_EQ(m->positions[0], (Position{x, 2, 3}));
}

TEST(ObjCorners, NormalsAndTexcoordsKeptOrPositionsSplit) {
  // One value per position: kept as attributes, no split.
  ReadReport report;
  Expected<Mesh> same = read_obj_bytes(bytes_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvt 0 0\nvt 1 0\nvt 0 1\n"
                                                "f 1/1/1 2/2/1 3/3/1\n"),
                                       &report);
  ASSERT_TRUE(same) << same.status().to_string();
  EXPECT_EQ(same->positions.size(), 3u);
  ASSERT_NE(same->find_attribute("nz"), nullptr);
  EXPECT_EQ(same->find_attribute("nz")->values, (std::vector<double>{1, 1, 1}));
  EXPECT_EQ(same->find_attribute("texture_u")->values, (std::vector<double>{0, 1, 0}));
  EXPECT_EQ(same->find_attribute("texture_v")->values, (std::vector<double>{0, 0, 1}));
  EXPECT_TRUE(report.notes.empty());

  // A cube with a normal per face: each corner position carries three normals, so 8 positions
  // become 24 vertices, each with its face's normal, and the split is noted.
  std::string cube = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                     "vn 0 0 -1\nvn 0 0 1\nvn 0 -1 0\nvn 1 0 0\nvn 0 1 0\nvn -1 0 0\n"
                     "f 1//1 4//1 3//1 2//1\nf 5//2 6//2 7//2 8//2\nf 1//3 2//3 6//3 5//3\n"
                     "f 2//4 3//4 7//4 6//4\nf 3//5 4//5 8//5 7//5\nf 4//6 1//6 5//6 8//6\n";
  report = {};
  Expected<Mesh> split = read_obj_bytes(bytes_of(cube), &report);
  ASSERT_TRUE(split) << split.status().to_string();
  EXPECT_EQ(split->positions.size(), 24u);
  EXPECT_EQ(split->triangles.size(), 12u);
  EXPECT_TRUE(has_note(report, "split 8 OBJ positions")) << report.notes.size();
  const VertexAttribute *nx = split->find_attribute("nx"), *ny = split->find_attribute("ny"),
                        *nz = split->find_attribute("nz");
  ASSERT_TRUE(nx && ny && nz);
  for (const Triangle& t : split->triangles)
    for (uint32_t v : t) {  // every corner of a face has that face's normal
      EXPECT_EQ(nx->values[v], nx->values[t[0]]);
      EXPECT_EQ(nz->values[v], nz->values[t[0]]);
    }
  for (size_t v = 8; v < 24; ++v) EXPECT_NE(split->positions[v], (Position{0.5, 0.5, 0.5}));
  expect_round_trip(*split);

  // Normals on some corners only: dropped, with a note naming them.
  report = {};
  Expected<Mesh> partial = read_obj_bytes(bytes_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2 3\n"), &report);
  ASSERT_TRUE(partial) << partial.status().to_string();
  EXPECT_EQ(partial->find_attribute("nx"), nullptr);
  EXPECT_TRUE(has_note(report, "dropped OBJ normals (vn): 1 of 3 face corners"));
  // Unreferenced vt statements are dropped with a note too.
  report = {};
  ASSERT_TRUE(read_obj_bytes(bytes_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1 2 3\n"), &report));
  EXPECT_TRUE(has_note(report, "dropped OBJ texture coordinates (vt): 0 of 3"));
  // A corner naming a normal that does not exist.
  Expected<Mesh> bad = read_obj_bytes(bytes_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//2\n"));
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.status().message().find("references a normal outside 1..1"), std::string::npos);
}

// The odd-file corpus: one file per quirk, its format given by its extension; `refusal` is the
// part of the message expected when it must be refused, empty when it must encode.
struct OddFile {
  const char* name;
  std::string text;
  const char* refusal;
};

std::vector<OddFile> odd_files() {
  const std::string ply_head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                               "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string vtk_head = "# vtk DataFile Version 3.0\nodd\nASCII\nDATASET POLYDATA\n";
  auto vtp = [](const std::string& points, const std::string& polys) {
    return "<VTKFile type=\"PolyData\"><PolyData><Piece NumberOfPoints=\"3\" NumberOfPolys=\"" +
           std::string(polys.empty() ? "0" : "1") +
           "\"><Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">" + points +
           "</DataArray></Points>" +
           (polys.empty() ? std::string()
                          : "<Polys><DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">" + polys +
                                "</DataArray><DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">3"
                                "</DataArray></Polys>") +
           "</Piece></PolyData></VTKFile>";
  };
  return {
      // Empty files, in every format.
      {"empty.ply", "", "is empty"},
      {"empty.off", "", "is empty"},
      {"empty.obj", "", "is empty"},
      {"empty.vtk", "", "is empty"},
      {"blank.obj", "\n\r\n# nothing\n", "no vertices"},
      // Line ends.
      {"cr.ply", "ply\rformat ascii 1.0\relement vertex 3\rproperty float x\rproperty float y\rproperty float z\r"
                 "element face 1\rproperty list uchar int vertex_indices\rend_header\r0 0 0\r1 0 0\r0 1 0\r3 0 1 2\r",
       ""},
      {"crlf.off", "OFF\r\n3 1 0\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n3 0 1 2\r\n", ""},
      {"cr.off", "OFF\r3 1 0\r0 0 0\r1 0 0\r0 1 0\r3 0 1 2\r", ""},
      {"cr.obj", "v 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 3\r", ""},
      // Non-finite values in every format.
      {"nan.ply", ply_head + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", "non-finite coordinate"},
      {"inf.off", "OFF\n3 1 0\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n", "non-finite coordinate"},
      {"inf.obj", "v inf nan +inf\nv 0 0 0\nv 1 0 0\nf 1 2 3\n", "non-finite value 'inf'"},
      {"nan_normal.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn nan 0 1\nf 1//1 2//1 3//1\n", "non-finite value 'nan'"},
      {"nan.vtk", vtk_head + "POINTS 3 double\n0 0 0 1 0 0 0 1 nan\nPOLYGONS 1 4\n3 0 1 2\n", "non-finite coordinate"},
      {"nan.vtp", vtp("0 0 0 1 0 0 0 1 nan", "0 1 2"), "non-finite coordinate"},
      {"nan_scalar.vtk",
       vtk_head + "POINTS 3 float\n0 0 0 1 0 0 0 1 0\nPOINT_DATA 3\nSCALARS t double 1\nLOOKUP_TABLE default\n1 nan 2\n",
       "non-finite value of attribute 't'"},
      // Overflow: beyond float in a float property; beyond any double span; a huge index.
      {"float_overflow.ply", ply_head + "0 0 0\n1e39 0 0\n0 1 0\n3 0 1 2\n", "PLY vertex 1"},
      {"span_overflow.obj", "v -1e308 0 0\nv 1e308 0 0\nv 0 1 0\nf 1 2 3\n", "span more than the largest double"},
      {"beyond_float.obj", "v 0 0 0\nv 1e39 0 0\nv 0 1e300 0\nf 1 2 3\n", ""},
      {"tiny_span.obj", "v 1 1 1\nv 1 1 1.0000000000000002\nv 1 1.0000000000000002 1\nf 1 2 3\n", ""},
      {"subnormal_span.obj", "v 0 0 0\nv 1e-320 0 0\nv 0 1e-320 0\nf 1 2 3\n", ""},
      {"huge_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999\n", "bad face corner"},
      {"index_past_end.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "references vertex 3"},
      // An integer colour beyond any integer type (read_fuzzer's find: its message cast it to int64).
      {"huge_colour.off", "COFF\n3 1 0\n0 0 0 255 0 0" + std::string(90, '7') + "\n1 0 0 0 255 0\n0 1 0 0 0 255\n3 0 1 2\n",
       "is above 255"},
      {"claims_2e31.ply", "ply\nformat ascii 1.0\nelement vertex 2147483648\nproperty float x\nend_header\n",
       "above the limit"},
      // Degenerate and duplicate faces, negative OBJ indices, lines and points among faces.
      {"degenerate.off", "OFF\n3 3 0\n0 0 0\n1 0 0\n0 1 0\n3 0 0 1\n3 0 1 2\n3 2 2 2\n", ""},
      {"duplicate.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                        "property float z\nelement face 3\nproperty list uchar int vertex_indices\nend_header\n"
                        "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 1 2 0\n3 0 2 1\n",
       ""},
      {"negative.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 1 1 0\nf -3 -1 -2\n", ""},
      {"negative_past_start.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 -2 -1\n", "references a vertex outside"},
      {"lines_points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nl 1 2\np 3\nf 1 2 3\nl 2 3 4\nf 2 4 3\n", ""},
      {"lines.vtk", vtk_head + "POINTS 3 float\n0 0 0 1 0 0 0 1 0\nLINES 1 3\n2 0 1\nVERTICES 1 2\n1 2\n", ""},
      // Quads and polygons.
      {"quads.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nf 1 2 3 4\nf 2 5 3\n", ""},
      {"polygon.off", "OFF\n6 1 0\n0 0 0\n1 0 0\n2 1 0\n1 2 0\n0 2 0\n-1 1 0\n6 0 1 2 3 4 5\n", ""},
      {"polygon.vtp", vtp("0 0 0 1 0 0 0 1 0", "0 1 2"), ""},
      // Extreme but valid: one point, all points equal, a point cloud.
      {"one_point.off", "OFF\n1 0 0\n5 5 5\n", ""},
      {"all_equal.obj", "v 2 2 2\nv 2 2 2\nv 2 2 2\nf 1 2 3\n", ""},
      {"points.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\nproperty double y\n"
                     "property double z\nend_header\n1e300 0 0\n-1e300 0 0\n",
       ""},
  };
}

TEST(OddFiles, EachEncodesAndDecodesOrIsRefusedWithItsReason) {
  for (const OddFile& f : odd_files()) {
    SCOPED_TRACE(f.name);
    TempFile file(f.name, f.text);
    ReadReport report;
    Expected<Mesh> mesh = read_mesh(file.path(), &report);
    if (*f.refusal) {
      ASSERT_FALSE(mesh) << "accepted";
      EXPECT_NE(mesh.status().code(), StatusCode::kInternal);
      EXPECT_NE(mesh.status().message().find(f.refusal), std::string::npos) << mesh.status().to_string();
      continue;
    }
    ASSERT_TRUE(mesh) << mesh.status().to_string();
    expect_round_trip(*mesh);
  }
}

}  // namespace
}  // namespace salient
