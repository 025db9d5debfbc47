// Legacy VTK (.vtk) and VTK XML PolyData (.vtp) readers: hand-written files for each layout and
// encoding, hostile inputs, and the four shared ParaView meshes with their documented counts.
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <string>
#include <type_traits>
#include <vector>

#include "io_test_util.h"
#include "salient/io.h"

namespace salient::test {
namespace {

Status vtk_error(const std::string& text) {
  auto m = read_vtk(bytes_of(text));
  return m ? Status::ok() : m.status();
}
Status vtp_error(const std::string& text) {
  auto m = read_vtp(bytes_of(text));
  return m ? Status::ok() : m.status();
}
bool message_has(const Status& s, const std::string& part) { return s.message().find(part) != std::string::npos; }

const VertexAttribute& attr(const Mesh& m, const std::string& name) {
  static const VertexAttribute kNone{};
  const VertexAttribute* a = m.find_attribute(name);
  EXPECT_NE(a, nullptr) << "no attribute " << name;
  return a ? *a : kNone;
}

// The mesh every small file below describes: a unit square (a quad) and a roof triangle on it.
const std::vector<Triangle> kRoofTriangles = {{0, 1, 2}, {0, 2, 3}, {3, 2, 4}};
const float kRoofZ = 0.1f;  // not exact in binary: ASCII and binary readings must still agree

void expect_roof(const Mesh& m) {
  ASSERT_EQ(m.positions.size(), 5u);
  EXPECT_EQ(m.positions[1], (Position{1, 0, 0}));
  EXPECT_EQ(m.positions[4], (Position{0.5, 2, static_cast<double>(kRoofZ)}));
  EXPECT_EQ(m.triangles, kRoofTriangles);
  EXPECT_TRUE(validate(m));
}

// ============================ legacy VTK, ASCII ==================================================

const char* kPolydataAscii =
    "# vtk DataFile Version 3.0\n"
    "a roof on a square\n"
    "ASCII\n"
    "DATASET POLYDATA\n"
    "POINTS 5 float\n"
    "0 0 0  1 0 0  1 1 0\n0 1 0  0.5 2 0.1\n"
    "POLYGONS 2 9\n"
    "4 0 1 2 3\n"
    "3 3 2 4\n"
    "POINT_DATA 5\n"
    "SCALARS temp double 1\n"
    "LOOKUP_TABLE default\n"
    "1.5 2.5 3.5 4.5 5.5\n"
    "VECTORS V float\n"
    "1 0 0  0 1 0  0 0 1  1 1 1  2 2 0.1\n"
    "METADATA\n"
    "INFORMATION 1\n"
    "NAME L2_NORM_RANGE LOCATION vtkDataArray\n"
    "DATA 2 0 1.73205\n"
    "\n"
    "FIELD FieldData 2\n"
    "id 1 5 int\n"
    "-2 0 7 100000 2147483647\n"
    "my%20uv 2 5 float\n"
    "0 0 1 0 1 1 0 1 0.5 0.5\n";

TEST(VtkLegacy, PolydataPolygonsWithScalarsVectorsAndField) {
  ReadReport report;
  auto m = read_vtk(bytes_of(kPolydataAscii), &report);
  ASSERT_TRUE(m) << m.status().to_string();
  expect_roof(*m);
  ASSERT_EQ(m->attributes.size(), 7u);
  EXPECT_EQ(attr(*m, "temp").type, ScalarType::kFloat64);
  EXPECT_EQ(attr(*m, "temp").values, (std::vector<double>{1.5, 2.5, 3.5, 4.5, 5.5}));
  EXPECT_EQ(attr(*m, "V_x").type, ScalarType::kFloat32);
  EXPECT_EQ(attr(*m, "V_y").values, (std::vector<double>{0, 1, 0, 1, 2}));
  EXPECT_EQ(attr(*m, "V_z").values[4], static_cast<double>(0.1f));  // rounded to float
  EXPECT_EQ(attr(*m, "id").type, ScalarType::kInt32);
  EXPECT_EQ(attr(*m, "id").values, (std::vector<double>{-2, 0, 7, 100000, 2147483647}));
  EXPECT_EQ(attr(*m, "my uv_1").values, (std::vector<double>{0, 0, 1, 1, 0.5}));  // %20 decoded
  EXPECT_TRUE(has_note(report, "triangulated 1 quads into 2 triangles"));
}

const char* kMixedGrid =
    "# vtk DataFile Version 2.0\n"
    "mixed cells\n"
    "ASCII\n"
    "\n"
    "DATASET UNSTRUCTURED_GRID\n"
    "POINTS 6 double\n"
    "0 0 0 1 0 0 1 1 0 0 1 0 0.5 2 0 0.5 0.5 1\n"
    "CELLS 8 36\n"
    "3 0 1 2\n"      // triangle
    "4 0 1 2 3\n"    // quad
    "2 0 1\n"        // line: skipped
    "4 0 1 2 5\n"    // tetra: skipped
    "5 0 1 2 3 4\n"  // triangle strip: 3 triangles
    "5 0 1 2 3 4\n"  // polygon: 3 triangles
    "4 0 1 2 3\n"    // pixel: corners in grid order
    "1 5\n"          // vertex: skipped
    "CELL_TYPES 8\n"
    "5 9 3 10 6 7 8 1\n"
    "CELL_DATA 8\n"
    "SCALARS cellval int 1\n"
    "LOOKUP_TABLE default\n"
    "1 2 3 4 5 6 7 8\n"
    "FIELD FieldData 1\n"
    "names 1 8 string\n"
    "a\nb\nc%20d\n\ne\nf\ng\nh\n"
    "POINT_DATA 6\n"
    "SCALARS h float\n"
    "LOOKUP_TABLE default\n"
    "0 1 2 3 4 5\n";

TEST(VtkLegacy, WindowsLineEndings) {
  std::string crlf;
  for (char c : std::string(kPolydataAscii)) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  auto m = read_vtk(bytes_of(crlf));
  ASSERT_TRUE(m) << m.status().to_string();
  expect_roof(*m);
  EXPECT_EQ(m->attributes.size(), 7u);
}

TEST(VtkLegacy, UnstructuredGridMixedCellsSkipsLineTetraAndVertex) {
  ReadReport report;
  auto m = read_vtk(bytes_of(kMixedGrid), &report);
  ASSERT_TRUE(m) << m.status().to_string();
  EXPECT_EQ(m->positions.size(), 6u);
  const std::vector<Triangle> want = {
      {0, 1, 2},                        // triangle
      {0, 1, 2}, {0, 2, 3},             // quad
      {0, 1, 2}, {2, 1, 3}, {2, 3, 4},  // strip, alternating
      {0, 1, 2}, {0, 2, 3}, {0, 3, 4},  // polygon, fan
      {0, 1, 3}, {0, 3, 2},             // pixel as the quad 0 1 3 2
  };
  EXPECT_EQ(m->triangles, want);
  EXPECT_TRUE(has_note(report, "skipped cells that are not linear surface cells: 1 vertex, 1 line, 1 tetra"));
  EXPECT_TRUE(has_note(report, "triangulated 1 triangle strips into 3 triangles"));
  EXPECT_TRUE(has_note(report, "triangulated 1 polygons of 5 or more corners into 3 triangles"));
  EXPECT_TRUE(has_note(report, "triangulated 2 quads into 4 triangles"));
  EXPECT_TRUE(has_note(report, "read 1 pixel cells as quads"));
  EXPECT_TRUE(has_note(report, "ignored cell data: cellval, names"));
  ASSERT_EQ(m->attributes.size(), 1u);
  EXPECT_EQ(attr(*m, "h").values, (std::vector<double>{0, 1, 2, 3, 4, 5}));
  EXPECT_TRUE(validate(*m));
}

TEST(VtkLegacy, Version5OffsetsAndConnectivity) {
  const std::string text =
      "# vtk DataFile Version 5.1\nvtk output\nASCII\nDATASET UNSTRUCTURED_GRID\n"
      "POINTS 5 float\n0 0 0 1 0 0 1 1 0 0 1 0 0.5 2 0.1\n"
      "CELLS 3 7\nOFFSETS vtktypeint64\n0 4 7\nCONNECTIVITY vtktypeint64\n0 1 2 3 3 2 4\n"
      "CELL_TYPES 2\n9\n5\n";
  auto m = read_vtk(bytes_of(text));
  ASSERT_TRUE(m) << m.status().to_string();
  expect_roof(*m);
  // The same layout in POLYDATA.
  const std::string poly =
      "# vtk DataFile Version 5.1\nvtk output\nASCII\nDATASET POLYDATA\n"
      "POINTS 5 float\n0 0 0 1 0 0 1 1 0 0 1 0 0.5 2 0.1\n"
      "POLYGONS 3 7\nOFFSETS vtktypeint64\n0 4 7\nCONNECTIVITY vtktypeint64\n0 1 2 3 3 2 4\n";
  auto p = read_vtk(bytes_of(poly));
  ASSERT_TRUE(p) << p.status().to_string();
  expect_roof(*p);
}

TEST(VtkLegacy, PolydataStripsVertsAndLines) {
  ReadReport report;
  auto m = read_vtk(bytes_of("# vtk DataFile Version 3.0\nstrips\nASCII\nDATASET POLYDATA\n"
                             "POINTS 4 float\n0 0 0 1 0 0 0 1 0 1 1 0\n"
                             "VERTICES 1 2\n1 0\nLINES 1 3\n2 0 1\n"
                             "TRIANGLE_STRIPS 1 5\n4 0 1 2 3\n"),
                    &report);
  ASSERT_TRUE(m) << m.status().to_string();
  EXPECT_EQ(m->triangles, (std::vector<Triangle>{{0, 1, 2}, {2, 1, 3}}));
  EXPECT_TRUE(has_note(report, "skipped 1 vertex and 1 line cells"));
  EXPECT_TRUE(has_note(report, "triangulated 1 triangle strips into 2 triangles"));
}

TEST(VtkLegacy, PointCloudAndNameClashes) {
  ReadReport report;
  auto m = read_vtk(bytes_of("# vtk DataFile Version 3.0\ncloud\nASCII\nDATASET POLYDATA\n"
                             "POINTS 2 double\n0 0 0 1 2 3\nPOINT_DATA 2\n"
                             "SCALARS x int\n1 2\nSCALARS x int\n3 4\n"
                             "SCALARS big vtktypeint64\n0 9007199254740992\n"
                             "COLOR_SCALARS rgb 3\n0 0.5 1 1 1 1\n"
                             "TEXTURE_COORDINATES tc 2 float\n0 1 1 0\n"),
                    &report);
  ASSERT_TRUE(m) << m.status().to_string();
  EXPECT_TRUE(m->triangles.empty());
  EXPECT_EQ(attr(*m, "x_2").values, (std::vector<double>{1, 2}));  // x is taken by positions
  EXPECT_EQ(attr(*m, "x_3").values, (std::vector<double>{3, 4}));
  EXPECT_TRUE(has_note(report, "renamed 'x_2'"));
  EXPECT_EQ(attr(*m, "big").type, ScalarType::kFloat64);
  EXPECT_TRUE(has_note(report, "beyond 32 bits"));
  EXPECT_EQ(attr(*m, "rgb_y").values, (std::vector<double>{0.5, 1}));
  EXPECT_EQ(attr(*m, "tc_1").values, (std::vector<double>{1, 0}));
}

// ============================ legacy VTK, binary (big-endian) ===================================

std::vector<uint8_t> polydata_binary() {
  const std::string head = "# vtk DataFile Version 3.0\nbinary roof\nBINARY\nDATASET POLYDATA\nPOINTS 5 float\n";
  BinBody b;
  b.big_endian = true;
  for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 1.f, 1.f, 0.f, 0.f, 1.f, 0.f, 0.5f, 2.f, kRoofZ}) b.put(v);
  std::vector<uint8_t> out = concat(head, b.bytes);
  auto text = [&out](const std::string& s) { out.insert(out.end(), s.begin(), s.end()); };
  auto body = [&out](const BinBody& bb) { out.insert(out.end(), bb.bytes.begin(), bb.bytes.end()); };
  text("\nPOLYGONS 2 9\n");
  BinBody c;
  c.big_endian = true;
  for (int32_t v : {4, 0, 1, 2, 3, 3, 3, 2, 4}) c.put(v);
  body(c);
  text("\nPOINT_DATA 5\nSCALARS temp double 1\nLOOKUP_TABLE default\n");
  BinBody s;
  s.big_endian = true;
  for (double v : {1.5, 2.5, 3.5, 4.5, 5.5}) s.put(v);
  body(s);
  text("\nVECTORS V float\n");
  BinBody vec;
  vec.big_endian = true;
  for (float v : {1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 1.f, 1.f, 1.f, 2.f, 2.f, 0.1f}) vec.put(v);
  body(vec);
  text("\nFIELD FieldData 2\nid 1 5 int\n");
  BinBody id;
  id.big_endian = true;
  for (int32_t v : {-2, 0, 7, 100000, 2147483647}) id.put(v);
  body(id);
  text("\nmy%20uv 2 5 float\n");
  BinBody uv;
  uv.big_endian = true;
  for (float v : {0.f, 0.f, 1.f, 0.f, 1.f, 1.f, 0.f, 1.f, 0.5f, 0.5f}) uv.put(v);
  body(uv);
  text("\n");
  return out;
}

TEST(VtkLegacy, BinaryMatchesAscii) {
  auto ascii = read_vtk(bytes_of(kPolydataAscii));
  auto binary = read_vtk(polydata_binary());
  ASSERT_TRUE(ascii);
  ASSERT_TRUE(binary) << binary.status().to_string();
  expect_roof(*binary);
  EXPECT_EQ(binary->positions, ascii->positions);
  ASSERT_EQ(binary->attributes.size(), ascii->attributes.size());
  for (size_t i = 0; i < ascii->attributes.size(); ++i) {
    EXPECT_EQ(binary->attributes[i].name, ascii->attributes[i].name);
    EXPECT_EQ(binary->attributes[i].type, ascii->attributes[i].type);
    EXPECT_EQ(binary->attributes[i].values, ascii->attributes[i].values) << ascii->attributes[i].name;
  }
}

TEST(VtkLegacy, BinaryVersion5With64BitOffsets) {
  const std::string head = "# vtk DataFile Version 5.1\nb\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 5 double\n";
  BinBody p;
  p.big_endian = true;
  for (double v : {0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.5, 2.0, double(kRoofZ)}) p.put(v);
  std::vector<uint8_t> f = concat(head, p.bytes);
  auto text = [&f](const std::string& s) { f.insert(f.end(), s.begin(), s.end()); };
  text("\nCELLS 3 7\nOFFSETS vtktypeint64\n");
  BinBody o;
  o.big_endian = true;
  for (int64_t v : {0, 4, 7}) o.put(v);
  f.insert(f.end(), o.bytes.begin(), o.bytes.end());
  text("\nCONNECTIVITY vtktypeint64\n");
  BinBody c;
  c.big_endian = true;
  for (int64_t v : {0, 1, 2, 3, 3, 2, 4}) c.put(v);
  f.insert(f.end(), c.bytes.begin(), c.bytes.end());
  text("\nCELL_TYPES 2\n");
  BinBody t;
  t.big_endian = true;
  for (int32_t v : {9, 5}) t.put(v);
  f.insert(f.end(), t.bytes.begin(), t.bytes.end());
  text("\n");
  auto m = read_vtk(f);
  ASSERT_TRUE(m) << m.status().to_string();
  expect_roof(*m);
}

// ============================ legacy VTK, hostile ===============================================

TEST(VtkLegacyHostile, DistinctErrors) {
  const std::string h = "# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\n";
  const std::string pts = "POINTS 3 float\n0 0 0 1 0 0 0 1 0\n";
  struct Case {
    std::string text;
    StatusCode code;
    std::string part;
  };
  const std::vector<Case> cases = {
      {"", StatusCode::kTruncated, "empty"},
      {"ply\nformat ascii 1.0\n", StatusCode::kCorruptData, "does not start with '# vtk DataFile Version'"},
      {"# vtk DataFile Version x\nt\nASCII\n", StatusCode::kCorruptData, "no valid version"},
      {"# vtk DataFile Version 3.0\n", StatusCode::kTruncated, "ends after its first line"},
      {"# vtk DataFile Version 3.0\nt\nEBCDIC\n", StatusCode::kCorruptData, "neither ASCII nor BINARY"},
      {"# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\n", StatusCode::kCorruptData,
       "'STRUCTURED_POINTS' is not supported"},
      {h, StatusCode::kTruncated, "ends before its POINTS"},
      {h + "POINTS 3 float\n0 0 0 1 0", StatusCode::kTruncated, "POINTS declares 9 values but only 10 bytes remain"},
      {h + "POINTS 3 float\n0 0 0 1 0" + std::string(20, ' '), StatusCode::kTruncated,
       "POINTS ends after 5 of 9 values"},
      {h + "POINTS 100000000 float\n0 0 0\n", StatusCode::kTruncated, "POINTS declares 300000000 values"},
      {h + "POINTS 1000000000 float\n0 0 0\n", StatusCode::kLimitExceeded, "above the limit of 268435456"},
      {h + "POINTS 5000000000 float\n0 0 0\n", StatusCode::kLimitExceeded, "above the limit of 268435456"},
      {h + "POINTS 3 quaternion\n", StatusCode::kCorruptData, "unknown data type 'quaternion'"},
      {h + "POINTS 3 float\n0 0 0 1 0 0 0 1 abc\n", StatusCode::kCorruptData,
       "POINTS value 8 'abc' is not a valid Float32"},
      {h + "POINTS 3 float\n0 0 0 1 0 0 0 1 1e39\n", StatusCode::kCorruptData, "is not a valid Float32"},
      {h + "POINTS 3 double\n0 0 0 1 0 0 0 1 nan\n", StatusCode::kCorruptData, "non-finite coordinate"},
      {h + pts + "POINTS 3 float\n", StatusCode::kCorruptData, "second POINTS"},
      {h + pts + "POLYGONS 1 4\n3 0 1 9\n", StatusCode::kCorruptData,
       "polygon 0 references point 9 but there are 3 points"},
      {h + pts + "POLYGONS 1 4\n3 0 -1 2\n", StatusCode::kCorruptData, "references point -1"},
      {h + pts + "POLYGONS 1 4\n7 0 1 2\n", StatusCode::kCorruptData,
       "cell 0 claims 7 points but only 3 values are left"},
      {h + pts + "POLYGONS 2 4\n3 0 1 2\n", StatusCode::kCorruptData, "lists end after 1 of 2 cells"},
      {h + pts + "POLYGONS 1 5\n3 0 1 2 2\n", StatusCode::kCorruptData, "size 5 does not match"},
      {h + pts + "POLYGONS 5 4\n3 0 1 2\n", StatusCode::kCorruptData, "declares 5 cells in only 4 values"},
      {h + pts + "POLYGONS 1 4000000000\n3 0 1 2\n", StatusCode::kTruncated, "POLYGONS declares 4000000000 values"},
      {h + pts + "POLYGONS 1 4\n3 0 1 2.5\n", StatusCode::kCorruptData, "'2.5' is not an integer"},
      {h + pts + "POINT_DATA 4\n", StatusCode::kCorruptData, "POINT_DATA 4 does not match the 3 points"},
      {h + "POINT_DATA 3\n", StatusCode::kCorruptData, "POINT_DATA appears before POINTS"},
      {h + pts + "SCALARS s float\n1 2 3\n", StatusCode::kCorruptData, "SCALARS appears before POINT_DATA"},
      {h + pts + "POINT_DATA 3\nSCALARS s int\nLOOKUP_TABLE default\n1 2 3.5\n", StatusCode::kCorruptData,
       "'3.5' is not a valid Int32"},
      {h + pts + "POINT_DATA 3\nSCALARS s unsigned_char\n1 2 300\n", StatusCode::kCorruptData,
       "'300' is not a valid UInt8"},
      {h + pts + "POINT_DATA 3\nVECTORS v float\n1 2 3\n", StatusCode::kTruncated, "declares 9 values"},
      {h + pts + "POINT_DATA 3\nFIELD f 1\na 100000 3 float\n", StatusCode::kLimitExceeded, "100000 components"},
      {h + pts + "POINT_DATA 3\nFIELD f 1\na 0 3 float\n", StatusCode::kCorruptData, "has 0 components"},
      {h + pts + "POINT_DATA 3\nFIELD f 1\na 1 3 string\nx\n", StatusCode::kTruncated, "strings"},
      {h + pts + "POINT_DATA 3\nFIELD f 1\na 1\n", StatusCode::kTruncated, "file ends inside FIELD array 'a'"},
      {h + pts + "NONSENSE 3\n", StatusCode::kCorruptData, "keyword 'NONSENSE' is not known"},
      {h + pts + "CELLS 1 4\n3 0 1 2\n", StatusCode::kCorruptData, "keyword 'CELLS' is not known here (POLYDATA)"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const Status s = vtk_error(c.text);
    EXPECT_EQ(s.code(), c.code) << s.to_string();
    EXPECT_TRUE(message_has(s, c.part)) << s.to_string();
    EXPECT_EQ(s.message().find('\n'), std::string::npos) << "one line";
  }
}

TEST(VtkLegacyHostile, GridCellTypeErrors) {
  const std::string h =
      "# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n"
      "POINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1\n";
  Status s = vtk_error(h + "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n");
  EXPECT_EQ(s.code(), StatusCode::kCorruptData);
  EXPECT_TRUE(message_has(s, "no triangle, quad, polygon or strip cells (it has 1 tetra)")) << s.to_string();
  EXPECT_TRUE(message_has(s, "Extract Surface"));
  s = vtk_error(h + "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n5\n");
  EXPECT_TRUE(message_has(s, "cell 0 is a triangle with 4 points instead of 3")) << s.to_string();
  s = vtk_error(h + "CELLS 1 4\n3 0 1 2\nCELL_TYPES 1\n9\n");
  EXPECT_TRUE(message_has(s, "is a quad with 3 points instead of 4")) << s.to_string();
  s = vtk_error(h + "CELLS 2 8\n3 0 1 2\n3 0 1 3\nCELL_TYPES 1\n5\n");
  EXPECT_TRUE(message_has(s, "CELL_TYPES lists 1 types for 2 cells")) << s.to_string();
  s = vtk_error(h + "CELLS 1 4\n3 0 1 2\n");
  EXPECT_TRUE(message_has(s, "CELL_TYPES lists 0 types for 1 cells")) << s.to_string();
  s = vtk_error(
      "# vtk DataFile Version 5.1\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 3 float\n0 0 0 1 0 0 0 1 0\n"
      "CELLS 2 3\nOFFSETS vtktypeint64\n0 4\nCONNECTIVITY vtktypeint64\n0 1 2\nCELL_TYPES 1\n5\n");
  EXPECT_TRUE(message_has(s, "OFFSETS ends at 4 but CONNECTIVITY has 3 indices")) << s.to_string();
  s = vtk_error(
      "# vtk DataFile Version 5.1\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 3 float\n0 0 0 1 0 0 0 1 0\n"
      "CELLS 2 3\n0 3\n0 1 2\n");
  EXPECT_TRUE(message_has(s, "where OFFSETS belongs")) << s.to_string();
  // A grid of lines and vertices only is kept as a point cloud.
  ReadReport report;
  auto m = read_vtk(bytes_of(h + "CELLS 2 5\n2 0 1\n1 3\nCELL_TYPES 2\n3 1\n"), &report);
  ASSERT_TRUE(m) << m.status().to_string();
  EXPECT_TRUE(m->triangles.empty());
  EXPECT_TRUE(has_note(report, "1 vertex, 1 line"));
}

TEST(VtkLegacyHostile, BinaryErrors) {
  const std::string h = "# vtk DataFile Version 3.0\nt\nBINARY\nDATASET POLYDATA\n";
  Status s = vtk_error(h + "POINTS 3 float\n" + std::string(20, '\0'));
  EXPECT_EQ(s.code(), StatusCode::kTruncated);
  EXPECT_TRUE(message_has(s, "POINTS needs 36 bytes of binary data but only 20 remain")) << s.to_string();
  s = vtk_error(h + "POINTS 1 long\n" + std::string(24, '\0'));
  EXPECT_TRUE(message_has(s, "platform-dependent size")) << s.to_string();
  s = vtk_error(h + "POINTS 1 float junk\n" + std::string(12, '\0'));
  EXPECT_TRUE(message_has(s, "unexpected text before its binary data")) << s.to_string();
  // A polygon index far out of range, read from big-endian bytes.
  std::vector<uint8_t> f = bytes_of(h + "POINTS 3 float\n" + std::string(36, '\0') + "\nPOLYGONS 1 4\n");
  BinBody c;
  c.big_endian = true;
  for (int32_t v : {3, 0, 1, 0x01000000}) c.put(v);
  f.insert(f.end(), c.bytes.begin(), c.bytes.end());
  auto m = read_vtk(f);
  ASSERT_FALSE(m);
  EXPECT_TRUE(message_has(m.status(), "references point 16777216")) << m.status().to_string();
}

TEST(VtkLegacyHostile, HugeClaimsFailFast) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string h = "# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n0 0 0 1 0 0 0 1 0\n";
  for (const std::string& tail : {std::string("POLYGONS 1 18446744073709551615\n3 0 1 2\n"),
                                  std::string("POINT_DATA 3\nFIELD f 1\na 4096 4503599627370496 float\n"),
                                  std::string("POINT_DATA 3\nLOOKUP_TABLE t 4611686018427387904\n"),
                                  std::string("CELL_DATA 99999999999\nSCALARS s float\n1\n"),
                                  std::string("POINT_DATA 3\nFIELD f 18446744073709551615\n")}) {
    const Status s = vtk_error(h + tail);
    EXPECT_EQ(s.code(), StatusCode::kTruncated) << tail << s.to_string();
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
}

// Every prefix of a valid file, and single-byte corruptions of it, fail cleanly or read a valid mesh.
void sweep(const std::vector<uint8_t>& full, Expected<Mesh> (*reader)(const std::vector<uint8_t>&, ReadReport*),
           size_t* truncated_count) {
  for (size_t len = 0; len < full.size(); ++len) {
    const std::vector<uint8_t> cut(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(len));
    auto m = reader(cut, nullptr);
    if (m) {
      EXPECT_TRUE(validate(*m)) << "prefix " << len;
    } else {
      EXPECT_NE(m.status().code(), StatusCode::kOk);
      *truncated_count += m.status().code() == StatusCode::kTruncated;
    }
  }
  uint32_t state = 12345;
  auto next = [&state] {
    state = state * 1664525u + 1013904223u;
    return state >> 8;
  };
  for (int i = 0; i < 3000; ++i) {
    std::vector<uint8_t> bad = full;
    for (int k = 0; k < 1 + i % 3; ++k) bad[next() % bad.size()] = static_cast<uint8_t>(next());
    auto m = reader(bad, nullptr);
    if (m) {
      EXPECT_TRUE(validate(*m)) << "corruption " << i;
    }
  }
}

TEST(VtkLegacyHostile, EveryPrefixAndRandomCorruption) {
  size_t truncated = 0;
  sweep(bytes_of(kPolydataAscii), read_vtk, &truncated);
  sweep(bytes_of(kMixedGrid), read_vtk, &truncated);
  sweep(polydata_binary(), read_vtk, &truncated);
  EXPECT_GT(truncated, 300u);  // cuts inside the header and the values say "truncated"
  // A cut inside POINTS' values is reported as truncation, naming the section.
  const std::string text = kPolydataAscii;
  const Status s = vtk_error(text.substr(0, text.find("0.5 2")));
  EXPECT_EQ(s.code(), StatusCode::kTruncated);
  EXPECT_TRUE(message_has(s, "POINTS declares 15 values but only 28 bytes remain")) << s.to_string();
}

// ============================ VTK XML PolyData ===================================================

std::string base64(const std::vector<uint8_t>& b) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < b.size(); i += 3) {
    const uint32_t v = (uint32_t{b[i]} << 16) | (i + 1 < b.size() ? uint32_t{b[i + 1]} << 8 : 0u) |
                       (i + 2 < b.size() ? uint32_t{b[i + 2]} : 0u);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < b.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += i + 2 < b.size() ? kAlphabet[v & 63] : '=';
  }
  return out;
}

enum class Layout { kAscii, kInline, kAppendedRaw, kAppendedBase64 };

// Writes VTK XML PolyData by hand, one array at a time, in the layout and encoding asked for.
struct VtpWriter {
  Layout layout = Layout::kAscii;
  bool zlib = false;
  bool big_endian = false;
  bool header64 = false;
  size_t block_size = 16;  // small, so arrays span several zlib blocks
  std::string appended;

  void put_uint(std::vector<uint8_t>* out, uint64_t v) const {
    BinBody b;
    b.big_endian = big_endian;
    if (header64)
      b.put(v);
    else
      b.put(static_cast<uint32_t>(v));
    out->insert(out->end(), b.bytes.begin(), b.bytes.end());
  }

  // The binary form of an array: [size header + data] or [zlib header] + [blocks].
  std::pair<std::vector<uint8_t>, std::vector<uint8_t>> payload(const std::vector<uint8_t>& data) const {
    std::vector<uint8_t> header, body;
    if (!zlib) {
      put_uint(&header, data.size());
      return {header, data};
    }
    const size_t blocks = (data.size() + block_size - 1) / block_size;
    std::vector<uint64_t> sizes;
    for (size_t b = 0; b < blocks; ++b) {
      const size_t n = std::min(block_size, data.size() - b * block_size);
      uLongf len = compressBound(n);
      std::vector<uint8_t> packed(len);
      EXPECT_EQ(compress(packed.data(), &len, data.data() + b * block_size, n), Z_OK);
      body.insert(body.end(), packed.begin(), packed.begin() + static_cast<std::ptrdiff_t>(len));
      sizes.push_back(len);
    }
    put_uint(&header, blocks);
    put_uint(&header, block_size);
    put_uint(&header, data.size() % block_size);
    for (uint64_t s : sizes) put_uint(&header, s);
    return {header, body};
  }

  template <typename T>
  std::string array(const std::string& type, const std::string& name, int components, const std::vector<T>& v) {
    std::string head = "<DataArray type=\"" + type + "\" Name=\"" + name + "\" NumberOfComponents=\"" +
                       std::to_string(components) + "\" format=\"";
    if (layout == Layout::kAscii) {
      std::string text;
      for (const T& x : v) {
        if constexpr (sizeof(T) == 1) {
          text += std::to_string(static_cast<int>(x)) + " ";
        } else if constexpr (std::is_floating_point_v<T>) {
          char buf[64];
          const auto r = std::to_chars(buf, buf + sizeof buf, x);  // shortest round-trip form
          text += std::string(buf, r.ptr) + " ";
        } else {
          text += std::to_string(x) + " ";
        }
      }
      return head + "ascii\">\n" + text + "\n</DataArray>\n";
    }
    BinBody b;
    b.big_endian = big_endian;
    for (const T& x : v) b.put(x);
    const auto [header, body] = payload(b.bytes);
    // VTK encodes a compressed array's header and blocks as two base64 runs, an uncompressed one as one.
    std::vector<uint8_t> joined = header;
    joined.insert(joined.end(), body.begin(), body.end());
    const std::string text = zlib ? base64(header) + base64(body) : base64(joined);
    if (layout == Layout::kInline) return head + "binary\">\n  " + text + "\n</DataArray>\n";
    const size_t offset = appended.size();
    appended += layout == Layout::kAppendedRaw ? std::string(joined.begin(), joined.end()) : text;
    return head + "appended\" offset=\"" + std::to_string(offset) + "\"/>\n";
  }

  std::string file(const std::string& piece_attrs, const std::string& body) const {
    std::string f = "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"" +
                    std::string(big_endian ? "BigEndian" : "LittleEndian") + "\" header_type=\"" +
                    (header64 ? "UInt64" : "UInt32") + "\"" + (zlib ? " compressor=\"vtkZLibDataCompressor\"" : "") +
                    ">\n<PolyData>\n<Piece " + piece_attrs + ">\n" + body + "</Piece>\n</PolyData>\n";
    if (layout == Layout::kAppendedRaw || layout == Layout::kAppendedBase64)
      f += std::string("<AppendedData encoding=\"") + (layout == Layout::kAppendedRaw ? "raw" : "base64") +
           "\">\n   _" + appended + "\n</AppendedData>\n";
    return f + "</VTKFile>\n";
  }

  // The roof, with point arrays of several types; flags holds '<', '&' and '_' bytes, which raw
  // appended data must carry through untouched.
  std::string roof() {
    std::string body = "<PointData Scalars=\"temp\">\n";
    body += array<double>("Float64", "temp", 1, {1.5, 2.5, 3.5, 4.5, 5.5});
    body += array<float>("Float32", "V", 3, {1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1, 2, 2, 0.1f});
    body += array<int32_t>("Int32", "id", 1, {-2, 0, 7, 100000, 2147483647});
    body += array<uint8_t>("UInt8", "flags", 1, {60, 38, 95, 0, 255});
    body += array<int64_t>("Int64", "gid", 1, {1, 2, 3, 4, 8499});
    body += array<int16_t>("Int16", "s", 2, {-1, 1, -2, 2, -3, 3, -4, 4, -5, 5});
    body += "</PointData>\n<CellData>\n";
    body += array<int32_t>("Int32", "cellid", 1, {7, 8});
    body += "</CellData>\n<Points>\n";
    body += array<float>("Float32", "Points", 3, {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5f, 2, kRoofZ});
    body += "</Points>\n<Polys>\n";
    body += array<int32_t>("Int32", "connectivity", 1, {0, 1, 2, 3, 3, 2, 4});
    body += array<int64_t>("Int64", "offsets", 1, {4, 7});
    body += "</Polys>\n";
    return file("NumberOfPoints=\"5\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"2\"",
                body);
  }
};

void expect_vtp_roof(const Mesh& m, const ReadReport& report) {
  expect_roof(m);
  ASSERT_EQ(m.attributes.size(), 9u);
  EXPECT_EQ(attr(m, "temp").type, ScalarType::kFloat64);
  EXPECT_EQ(attr(m, "temp").values, (std::vector<double>{1.5, 2.5, 3.5, 4.5, 5.5}));
  EXPECT_EQ(attr(m, "V_x").type, ScalarType::kFloat32);
  EXPECT_EQ(attr(m, "V_y").values, (std::vector<double>{0, 1, 0, 1, 2}));
  EXPECT_EQ(attr(m, "V_z").values[4], static_cast<double>(0.1f));
  EXPECT_EQ(attr(m, "id").type, ScalarType::kInt32);
  EXPECT_EQ(attr(m, "id").values, (std::vector<double>{-2, 0, 7, 100000, 2147483647}));
  EXPECT_EQ(attr(m, "flags").type, ScalarType::kUInt8);
  EXPECT_EQ(attr(m, "flags").values, (std::vector<double>{60, 38, 95, 0, 255}));
  EXPECT_EQ(attr(m, "gid").type, ScalarType::kInt32);  // Int64 whose values fit
  EXPECT_EQ(attr(m, "gid").values.back(), 8499);
  EXPECT_EQ(attr(m, "s_0").type, ScalarType::kInt16);
  EXPECT_EQ(attr(m, "s_1").values, (std::vector<double>{1, 2, 3, 4, 5}));
  EXPECT_TRUE(has_note(report, "triangulated 1 quads into 2 triangles"));
  EXPECT_TRUE(has_note(report, "ignored cell data: cellid"));
}

TEST(Vtp, EveryLayoutAndEncodingReadsTheSameMesh) {
  struct Variant {
    const char* name;
    Layout layout;
    bool zlib, big_endian, header64;
  };
  const Variant variants[] = {
      {"inline ascii", Layout::kAscii, false, false, false},
      {"inline base64", Layout::kInline, false, false, false},
      {"inline base64 zlib", Layout::kInline, true, false, false},
      {"appended raw", Layout::kAppendedRaw, false, false, false},
      {"appended base64", Layout::kAppendedBase64, false, false, false},
      {"appended base64 zlib", Layout::kAppendedBase64, true, false, false},
      {"appended raw zlib", Layout::kAppendedRaw, true, false, false},
      {"appended raw big-endian UInt64", Layout::kAppendedRaw, false, true, true},
      {"appended base64 zlib big-endian UInt64", Layout::kAppendedBase64, true, true, true},
  };
  for (const Variant& v : variants) {
    SCOPED_TRACE(v.name);
    VtpWriter w;
    w.layout = v.layout;
    w.zlib = v.zlib;
    w.big_endian = v.big_endian;
    w.header64 = v.header64;
    const std::string file = w.roof();
    ReadReport report;
    auto m = read_vtp(bytes_of(file), &report);
    ASSERT_TRUE(m) << m.status().to_string();
    expect_vtp_roof(*m, report);
  }
}

TEST(Vtp, StripsVertsLinesAndFieldData) {
  VtpWriter w;
  std::string body = "<Points>\n" + w.array<double>("Float64", "P", 3, {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}) +
                     "</Points>\n<Strips>\n" + w.array<int32_t>("Int32", "connectivity", 1, {0, 1, 2, 3}) +
                     w.array<int32_t>("Int32", "offsets", 1, {4}) + "</Strips>\n";
  std::string file = w.file("NumberOfPoints=\"4\" NumberOfVerts=\"2\" NumberOfLines=\"1\" NumberOfStrips=\"1\"", body);
  file.replace(
      file.find("<PolyData>\n") + 11, 0,
      "<FieldData>\n<DataArray type=\"Int8\" Name=\"QA_Records\" format=\"ascii\">1 2</DataArray>\n</FieldData>\n");
  ReadReport report;
  auto m = read_vtp(bytes_of(file), &report);
  ASSERT_TRUE(m) << m.status().to_string();
  EXPECT_EQ(m->triangles, (std::vector<Triangle>{{0, 1, 2}, {2, 1, 3}}));
  EXPECT_TRUE(has_note(report, "triangulated 1 triangle strips into 2 triangles"));
  EXPECT_TRUE(has_note(report, "skipped 2 vertex and 1 line cells"));
  EXPECT_TRUE(has_note(report, "ignored field data: QA_Records"));
}

TEST(Vtp, StringArraysAreSkippedWithANote) {
  VtpWriter w;
  std::string body = "<PointData>\n<Array type=\"String\" Name=\"labels\" format=\"ascii\">97 0 98 0</Array>\n" +
                     std::string("<DataArray type=\"String\" Name=\"tags\" format=\"ascii\">97 0 98 0</DataArray>\n") +
                     "</PointData>\n<Points>\n" + w.array<float>("Float32", "P", 3, {0, 0, 0, 1, 0, 0}) + "</Points>\n";
  ReadReport report;
  auto m = read_vtp(bytes_of(w.file("NumberOfPoints=\"2\"", body)), &report);
  ASSERT_TRUE(m) << m.status().to_string();
  EXPECT_TRUE(m->attributes.empty());
  EXPECT_TRUE(has_note(report, "skipped point <Array> 'labels'"));
  EXPECT_TRUE(has_note(report, "skipped point array 'tags' of type 'String'"));
}

// ============================ VTK XML PolyData, hostile ==========================================

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(VtpHostile, DistinctErrors) {
  VtpWriter ascii;
  const std::string a = ascii.roof();
  VtpWriter inl;
  inl.layout = Layout::kInline;
  const std::string b = inl.roof();
  VtpWriter zip;
  zip.layout = Layout::kAppendedBase64;
  zip.zlib = true;
  const std::string z = zip.roof();
  VtpWriter raw;
  raw.layout = Layout::kAppendedRaw;
  const std::string r = raw.roof();

  struct Case {
    std::string text;
    StatusCode code;
    std::string part;
  };
  // The inline text of the temp array (5 doubles after a 4-byte size header).
  BinBody tb;
  tb.put(uint32_t{40});
  for (double v : {1.5, 2.5, 3.5, 4.5, 5.5}) tb.put(v);
  const std::string temp_inline = base64(tb.bytes);
  // The zlib header of the temp array (5 doubles, 16-byte blocks): 3 blocks, 16, last 8.
  const std::string temp_b64 = base64(std::vector<uint8_t>{3, 0, 0, 0, 16, 0, 0, 0, 8, 0, 0, 0});
  auto with_temp_header = [&](const std::vector<uint8_t>& header) {
    std::string from = "_", to = "_";  // built with += : "_" + s trips a GCC 12 -Wrestrict false positive
    from += temp_b64;
    to += base64(header);
    return replaced(z, from, to);
  };
  const std::string offsets_tag = "Name=\"offsets\" NumberOfComponents=\"1\" format=\"appended\" offset=\"";
  const size_t offsets_at = z.find("   _") + 4 + std::stoul(z.substr(z.find(offsets_tag) + offsets_tag.size()));
  const std::vector<Case> cases = {
      {"", StatusCode::kTruncated, "empty"},
      {a.substr(0, a.size() / 2), StatusCode::kTruncated, "ends before </VTKFile>"},
      {replaced(a, "</Points>", "</Pts>"), StatusCode::kCorruptData, "XML is malformed (XML_ERROR_MISMATCHED_ELEMENT"},
      {replaced(a, "<VTKFile type=\"PolyData\"", "<VTKFile type=\"UnstructuredGrid\""), StatusCode::kCorruptData,
       "holds 'UnstructuredGrid' data; only PolyData"},
      {"<?xml version=\"1.0\"?><Mesh/>", StatusCode::kCorruptData, "root element is not <VTKFile>"},
      {replaced(a, "<Piece ", "<Piece NumberOfPoints=\"9\" "), StatusCode::kCorruptData, "XML is malformed"},
      {replaced(a, "NumberOfPoints=\"5\"", "NumberOfPoints=\"6\""), StatusCode::kTruncated,
       "Points array 'Points' has 15 ASCII values; its counts need 18"},
      {replaced(a, "NumberOfPoints=\"5\"", "NumberOfPoints=\"4\""), StatusCode::kCorruptData,
       "'Points' has more than the 12 values"},
      {replaced(a, "NumberOfPoints=\"5\"", "NumberOfPoints=\"100000000\""), StatusCode::kTruncated,
       "needs 300000000 ASCII values"},
      {replaced(a, "NumberOfPoints=\"5\"", "NumberOfPoints=\"5000000000\""), StatusCode::kLimitExceeded,
       "above the limit of 268435456"},
      {replaced(a, "NumberOfPoints=\"5\"", "NumberOfPoints=\"-5\""), StatusCode::kCorruptData,
       "NumberOfPoints=\"-5\" is not a count"},
      {replaced(a, "NumberOfPolys=\"2\"", "NumberOfPolys=\"3\""), StatusCode::kTruncated,
       "Polys array 'offsets' has 2 ASCII values; its counts need 3"},
      {replaced(a, "\n0 1 2 3 3 2 4 ", "\n0 1 2 3 3 2 5 "), StatusCode::kCorruptData,
       "polygon 1 references point 5 but there are 5 points"},
      {replaced(a, "\n4 7 ", "\n4 3 "), StatusCode::kCorruptData, "entry 1 (3) is below the previous offset"},
      {replaced(a, "\n4 7 ", "\n4 8 "), StatusCode::kTruncated, "'connectivity' has 7 ASCII values; its counts need 8"},
      {replaced(a, "\n-2 0 7", "\n-2 x 7"), StatusCode::kCorruptData, "'id' value 1 'x' is not a valid Int32"},
      {replaced(a, "NumberOfComponents=\"3\" format=\"ascii\">\n1 0 0",
                "NumberOfComponents=\"0\" format=\"ascii\">\n1 0 0"),
       StatusCode::kCorruptData, "'V' has 0 components"},
      {replaced(a, "Name=\"temp\" NumberOfComponents=\"1\" format=\"ascii\"",
                "Name=\"temp\" NumberOfComponents=\"1\" format=\"hex\""),
       StatusCode::kCorruptData, "format 'hex' is not ascii, binary or appended"},
      {replaced(a, "byte_order=\"LittleEndian\"", "byte_order=\"Middle\""), StatusCode::kCorruptData,
       "byte_order 'Middle'"},
      {replaced(a, "header_type=\"UInt32\"", "header_type=\"UInt16\""), StatusCode::kCorruptData,
       "header_type 'UInt16'"},
      {replaced(a, "header_type=\"UInt32\"", "header_type=\"UInt32\" compressor=\"vtkLZ4DataCompressor\""),
       StatusCode::kCorruptData, "compressor 'vtkLZ4DataCompressor' is not supported"},
      {replaced(a, "Name=\"Points\" NumberOfComponents=\"3\"", "Name=\"Points\" NumberOfComponents=\"2\""),
       StatusCode::kCorruptData, "Points array 'Points' has 2 components instead of 3"},
      {replaced(a, "type=\"Float32\" Name=\"Points\"", "type=\"Float16\" Name=\"Points\""), StatusCode::kCorruptData,
       "unsupported type 'Float16'"},
      {replaced(a, "type=\"Int32\" Name=\"connectivity\"", "type=\"Float32\" Name=\"connectivity\""),
       StatusCode::kCorruptData, "has type Float32; integers are needed"},
      {replaced(a, "Name=\"offsets\"", "Name=\"offs\""), StatusCode::kCorruptData, "<Polys> lacks its 'offsets' array"},
      {replaced(a, "<PolyData>", "<PolyData>\n<Piece NumberOfPoints=\"0\"></Piece>"), StatusCode::kCorruptData,
       "file has 2 pieces"},
      // base64 (inline)
      {replaced(b, ">\n  KAAA", ">\n  KA!A"), StatusCode::kCorruptData, "'temp' has bad base64 in its size header"},
      {replaced(b, ">\n  KAAA", ">\n  K=AA"), StatusCode::kCorruptData, "'temp' has bad base64"},
      {replaced(b, temp_inline, "KA"), StatusCode::kTruncated, "'temp' ends inside its size header"},
      {replaced(b, temp_inline, temp_inline.substr(0, 20)), StatusCode::kTruncated,
       "'temp' declares 40 bytes but at most 11 follow"},
      {replaced(b, temp_inline, temp_inline.substr(0, 10) + "*" + temp_inline.substr(11)), StatusCode::kCorruptData,
       "'temp' has bad base64 in its data"},
      {replaced(b, ">\n  KAAA", ">\n  MAAA"), StatusCode::kCorruptData, "'temp' holds 48 bytes but its counts need 40"},
      {replaced(b, "NumberOfPoints=\"5\"", "NumberOfPoints=\"6\""), StatusCode::kCorruptData,
       "'Points' holds 60 bytes but its counts need 72"},
      // appended
      {replaced(z, "offset=\"0\"", "offset=\"999999\""), StatusCode::kTruncated, "offset 999999 is past the end"},
      {replaced(z, "   _", "   x"), StatusCode::kCorruptData, "content does not start with '_'"},
      {replaced(z, "encoding=\"base64\"", "encoding=\"uuencode\""), StatusCode::kCorruptData,
       "encoding 'uuencode' is neither raw nor base64"},
      {replaced(z,
                "<DataArray type=\"Float64\" Name=\"temp\" NumberOfComponents=\"1\" format=\"appended\" offset=\"0\"/>",
                "<DataArray type=\"Float64\" Name=\"temp\" NumberOfComponents=\"1\" format=\"appended\" offset=\"0\"/>"
                "<DataArray type=\"Float64\" Name=\"t2\" format=\"appended\"/>"),
       StatusCode::kCorruptData, "<DataArray> has no offset"},
      {replaced(a, "format=\"ascii\">\n1.5", "format=\"appended\" offset=\"0\">\n1.5"), StatusCode::kCorruptData,
       "is appended but the file has no <AppendedData>"},
      {z.substr(0, z.find("<AppendedData") + 5), StatusCode::kTruncated, "ends before </VTKFile>"},
      {z.substr(0, z.find("encoding=\"base64\"")), StatusCode::kTruncated, "ends inside its <AppendedData> tag"},
      // zlib headers
      {with_temp_header(std::vector<uint8_t>{3, 0, 0, 0, 16, 0, 0, 0, 9, 0, 0, 0}), StatusCode::kCorruptData,
       "'temp' zlib header describes 41 bytes but its counts need 40"},
      {with_temp_header(std::vector<uint8_t>{3, 0, 0, 0, 8, 0, 0, 0, 16, 0, 0, 0}), StatusCode::kCorruptData,
       "last block of 16 bytes, larger than its block size 8"},
      {with_temp_header(std::vector<uint8_t>{255, 255, 255, 15, 16, 0, 0, 0, 8, 0, 0, 0}), StatusCode::kCorruptData,
       "zlib header describes"},
      // offsets (two Int64, one 16-byte block) is the last appended array: its header can grow.
      {z.substr(0, offsets_at) + base64(std::vector<uint8_t>{1, 0, 0, 0, 16, 0, 0, 0, 0, 0, 0, 0, 255, 255, 255, 127}) +
           z.substr(offsets_at + 24),
       StatusCode::kTruncated, "'offsets' zlib blocks need 2147483647 bytes"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text.substr(0, 2000));
    const Status s = vtp_error(c.text);
    EXPECT_EQ(s.code(), c.code) << s.to_string();
    EXPECT_TRUE(message_has(s, c.part)) << s.to_string();
    EXPECT_EQ(s.message().find('\n'), std::string::npos) << "one line";
  }
}

TEST(VtpHostile, DeepNestingAndJunk) {
  std::string deep = "<?xml version=\"1.0\"?><VTKFile type=\"PolyData\"><PolyData>";
  for (int i = 0; i < 20000; ++i) deep += "<a>";
  Status s = vtp_error(deep);  // no closing tags: cut short
  EXPECT_EQ(s.code(), StatusCode::kTruncated) << s.to_string();
  for (int i = 0; i < 20000; ++i) deep += "</a>";
  s = vtp_error(deep + "</PolyData></VTKFile>");
  EXPECT_EQ(s.code(), StatusCode::kCorruptData) << s.to_string();
  EXPECT_TRUE(message_has(s, "XML_ELEMENT_DEPTH_EXCEEDED")) << s.to_string();
  s = vtp_error(std::string("\0\x01\xff<VTKFile", 12));
  EXPECT_NE(s.code(), StatusCode::kOk);
}

TEST(VtpHostile, ZlibBlocksThatDoNotInflate) {
  VtpWriter w;
  w.layout = Layout::kAppendedRaw;
  w.zlib = true;
  const std::string good = w.roof();
  // temp's first block starts right after its 24-byte header (3 blocks); flip its zlib header byte.
  const size_t data = good.find("   _") + 4;
  std::string bad = good;
  bad[data + 24] = 0x00;
  Status s = vtp_error(bad);
  EXPECT_EQ(s.code(), StatusCode::kCorruptData);
  EXPECT_TRUE(message_has(s, "'temp' zlib block 0 does not inflate (zlib:")) << s.to_string();
  // A block size smaller than the block inflates to: the header's sizes are wrong.
  std::vector<uint8_t> data16(16, 7);
  uLongf len = compressBound(16);
  std::vector<uint8_t> packed(len);
  ASSERT_EQ(compress(packed.data(), &len, data16.data(), 16), Z_OK);
  VtpWriter one;
  one.layout = Layout::kAppendedRaw;
  std::string file = one.file("NumberOfPoints=\"1\"",
                              "<PointData><DataArray type=\"UInt8\" Name=\"q\" format=\"appended\" offset=\"0\"/>"
                              "</PointData><Points><DataArray type=\"Float32\" Name=\"P\" NumberOfComponents=\"3\" "
                              "format=\"ascii\">0 0 0</DataArray></Points>");
  file = replaced(file, "header_type=\"UInt32\"", "header_type=\"UInt32\" compressor=\"vtkZLibDataCompressor\"");
  std::vector<uint8_t> hdr = {1, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, static_cast<uint8_t>(len), 0, 0, 0};
  file =
      replaced(file, "   _\n",
               "   _" + std::string(hdr.begin(), hdr.end()) + std::string(packed.begin(), packed.begin() + len) + "\n");
  s = vtp_error(file);
  EXPECT_TRUE(message_has(s, "'q' zlib block 0 inflates to more than 1 bytes or is cut short")) << s.to_string();
}

TEST(VtpHostile, ZlibClaimsBeyondDeflateRatioFailBeforeAllocating) {
  // 10,000,000 points claimed (120 MB of Float32) from one 1-byte block.
  VtpWriter w;
  w.layout = Layout::kAppendedRaw;
  std::string file =
      w.file("NumberOfPoints=\"10000000\"",
             "<Points><DataArray type=\"Float32\" Name=\"P\" NumberOfComponents=\"3\" format=\"appended\" "
             "offset=\"0\"/></Points>");
  file = replaced(file, "header_type=\"UInt32\"", "header_type=\"UInt32\" compressor=\"vtkZLibDataCompressor\"");
  BinBody h;
  for (uint32_t v : {1u, 120000000u, 0u, 1u}) h.put(v);
  file = replaced(file, "   _\n", "   _" + std::string(h.bytes.begin(), h.bytes.end()) + "x\n");
  const auto t0 = std::chrono::steady_clock::now();
  const Status s = vtp_error(file);
  EXPECT_EQ(s.code(), StatusCode::kCorruptData);
  EXPECT_TRUE(
      message_has(s, "zlib header claims 120000000 bytes from 1 compressed bytes, more than deflate can expand to"))
      << s.to_string();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
}

TEST(VtpHostile, EveryPrefixAndRandomCorruption) {
  size_t truncated = 0;
  for (Layout layout : {Layout::kAscii, Layout::kInline, Layout::kAppendedRaw, Layout::kAppendedBase64})
    for (bool zlib : {false, true}) {
      if (layout == Layout::kAscii && zlib) continue;
      VtpWriter w;
      w.layout = layout;
      w.zlib = zlib;
      sweep(bytes_of(w.roof()), read_vtp, &truncated);
    }
  EXPECT_GT(truncated, 3000u);
  // A cut inside appended data is truncation of the array it falls in.
  VtpWriter w;
  w.layout = Layout::kAppendedRaw;
  const std::string f = w.roof();
  // The last array is offsets: a 4-byte size header and two Int64 values.
  const Status s = vtp_error(f.substr(0, f.size() - std::string("\n</AppendedData>\n</VTKFile>\n").size() - 3));
  EXPECT_EQ(s.code(), StatusCode::kTruncated);
  EXPECT_TRUE(message_has(s, "'offsets' declares 16 bytes but at most 13 follow")) << s.to_string();
  // Cut before an array's offset.
  const Status before = vtp_error(f.substr(0, f.find("   _") + 10));
  EXPECT_EQ(before.code(), StatusCode::kTruncated);
  EXPECT_TRUE(message_has(before, "is past the end of the 6 bytes of appended data")) << before.to_string();
}

// ============================ dispatch and the shared ParaView files ============================

TEST(VtkDispatch, ReadMeshByExtensionAndByContent) {
  TempFile vtk("roof.vtk", kPolydataAscii);
  auto a = read_mesh(vtk.path());
  ASSERT_TRUE(a) << a.status().to_string();
  expect_roof(*a);
  VtpWriter w;
  TempFile vtp("roof.VTP", w.roof());
  auto b = read_mesh(vtp.path());
  ASSERT_TRUE(b) << b.status().to_string();
  expect_roof(*b);
  TempFile unknown("roof.dat", kPolydataAscii);  // no known extension: the header decides
  auto c = read_mesh(unknown.path());
  ASSERT_TRUE(c) << c.status().to_string();
  ReadReport report;
  TempFile wrong("roof.ply", w.roof());  // a contradicting extension: the content wins, noted
  auto d = read_mesh(wrong.path(), &report);
  ASSERT_TRUE(d) << d.status().to_string();
  EXPECT_TRUE(has_note(report, "has a PLY extension but VTP content"));
  TempFile bad("bad.vtk", "# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n0 0\n");
  auto e = read_mesh(bad.path());
  ASSERT_FALSE(e);
  EXPECT_TRUE(message_has(e.status(), bad.path() + "': VTK POINTS declares 9 values")) << e.status().to_string();
}

std::string shared(const std::string& name) { return std::string(SALIENT_SHARED_MESHES) + "/" + name; }

// `tolerance`: half the last digit of the documented range, which is rounded.
void expect_range(const Mesh& m, const std::string& name, double lo, double hi, double tolerance) {
  const VertexAttribute& a = attr(m, name);
  ASSERT_EQ(a.values.size(), m.vertex_count()) << name;
  const auto [mn, mx] = std::minmax_element(a.values.begin(), a.values.end());
  EXPECT_NEAR(*mn, lo, tolerance) << name;
  EXPECT_NEAR(*mx, hi, tolerance) << name;
}

#define SKIP_WITHOUT_SHARED()                                \
  if (!std::filesystem::is_directory(SALIENT_SHARED_MESHES)) \
  GTEST_SKIP() << "no shared meshes at " << SALIENT_SHARED_MESHES

TEST(VtkSharedMeshes, SurfaceVectors) {
  SKIP_WITHOUT_SHARED();
  ReadReport report;
  auto m = read_mesh(shared("SurfaceVectors.vtk"), &report);
  ASSERT_TRUE(m) << m.status().to_string();
  EXPECT_TRUE(validate(*m));
  EXPECT_EQ(m->vertex_count(), 434u);
  EXPECT_EQ(m->triangles.size(), 756u);
  expect_range(*m, "Temp", 293.1, 791.7, 0.05);
  EXPECT_EQ(attr(*m, "Temp").type, ScalarType::kFloat64);
  for (const char* f : {"Pres", "AsH3", "GaMe3", "CH4", "H2", "V_x", "V_y", "V_z"})
    EXPECT_NE(m->find_attribute(f), nullptr) << f;
  EXPECT_EQ(m->attributes.size(), 9u);
  // First values, as printed in the file.
  EXPECT_EQ(m->positions[0], (Position{0, double(-3.60667f), double(10.16f)}));
  EXPECT_EQ(m->triangles[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(attr(*m, "Temp").values[1], 304.867);
  EXPECT_TRUE(has_note(report, "ignored cell data: PedigreeElementId, ObjectId, FileId"));
  EXPECT_TRUE(has_note(report, "ignored dataset field data: ElementBlockIds, QA_Records, Info_Records"));
}

TEST(VtkSharedMeshes, Blow) {
  SKIP_WITHOUT_SHARED();
  ReadReport report;
  auto m = read_mesh(shared("blow.vtk"), &report);
  ASSERT_TRUE(m) << m.status().to_string();
  EXPECT_TRUE(validate(*m));
  EXPECT_EQ(m->vertex_count(), 687u);
  EXPECT_EQ(m->triangles.size(), 928u + 2 * 129u);
  EXPECT_TRUE(has_note(report, "triangulated 129 quads into 258 triangles"));
  for (int i = 0; i < 10; ++i) {
    const std::string k = std::to_string(i);
    EXPECT_EQ(attr(*m, "thickness" + k).type, ScalarType::kFloat32);
    for (const char* c : {"_x", "_y", "_z"}) EXPECT_NE(m->find_attribute("displacement" + k + c), nullptr) << k << c;
  }
  EXPECT_EQ(m->attributes.size(), 40u);
  // Cell 0 is the quad 58 42 41 56; cell 129, the first triangle, is 269 270 271.
  EXPECT_EQ(m->positions[0], (Position{5, 7, 10}));
  EXPECT_EQ(m->triangles[0], (Triangle{58, 42, 41}));
  EXPECT_EQ(m->triangles[1], (Triangle{58, 41, 56}));
  EXPECT_EQ(m->triangles[258], (Triangle{269, 270, 271}));
  // The sheet thins as it is blown: the last thickness is below the first everywhere it changed.
  const auto& t0 = attr(*m, "thickness0").values;
  const auto& t9 = attr(*m, "thickness9").values;
  EXPECT_EQ(*std::max_element(t0.begin(), t0.end()), 1.0);
  EXPECT_LT(*std::min_element(t9.begin(), t9.end()), 1.0);
}

TEST(VtkSharedMeshes, DiskOutRefSurface) {
  SKIP_WITHOUT_SHARED();
  ReadReport report;
  auto m = read_mesh(shared("disk_out_ref_surface.vtp"), &report);
  ASSERT_TRUE(m) << m.status().to_string();
  EXPECT_TRUE(validate(*m));
  EXPECT_EQ(m->vertex_count(), 1990u);
  EXPECT_EQ(m->triangles.size(), 3976u);
  EXPECT_TRUE(has_note(report, "triangulated 1988 quads into 3976 triangles"));
  expect_range(*m, "Temp", 293.1, 913.2, 0.05);
  for (const char* f : {"Pres", "AsH3", "GaMe3", "CH4", "H2", "V_x", "V_y", "V_z", "GlobalNodeId"})
    EXPECT_NE(m->find_attribute(f), nullptr) << f;
  EXPECT_EQ(attr(*m, "GlobalNodeId").type, ScalarType::kInt32);
  expect_range(*m, "GlobalNodeId", 1, 8499, 0);
  // Values decoded independently (Python's base64 and zlib) from the file.
  EXPECT_EQ(m->positions[1], (Position{0, 5.75, double(-0.2879769802093506f)}));
  EXPECT_EQ(m->triangles[2], (Triangle{0, 3, 4}));  // second quad 0 3 4 5
  EXPECT_EQ(attr(*m, "Temp").values[0], 293.1499938964844);
  EXPECT_TRUE(has_note(report, "ignored cell data: GlobalElementId"));
  EXPECT_TRUE(has_note(report, "ignored field data: ElementBlockIds, QA_Records, Info_Records"));
}

TEST(VtkSharedMeshes, CowHead) {
  SKIP_WITHOUT_SHARED();
  ReadReport report;
  auto m = read_mesh(shared("cowHead.vtp"), &report);
  ASSERT_TRUE(m) << m.status().to_string();
  EXPECT_TRUE(validate(*m));
  EXPECT_EQ(m->vertex_count(), 4074u);
  EXPECT_EQ(m->triangles.size(), 7944u + 2 * 50u);
  EXPECT_TRUE(has_note(report, "triangulated 50 quads into 100 triangles"));
  expect_range(*m, "Gauss_Curvature", -220, 667, 0.5);
  EXPECT_EQ(attr(*m, "Gauss_Curvature").type, ScalarType::kFloat64);
  // Values decoded independently (Python's base64) from the file.
  EXPECT_EQ(m->positions[0],
            (Position{double(3.238943099975586f), double(2.0651047229766846f), double(-0.04427187517285347f)}));
  EXPECT_EQ(m->triangles[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(m->triangles[1], (Triangle{0, 2, 3}));
  EXPECT_EQ(attr(*m, "Gauss_Curvature").values[0], -0.8535541913109399);
  EXPECT_EQ(attr(*m, "Gauss_Curvature").values.back(), 72.99596859623286);
  EXPECT_EQ(m->attributes.size(), 1u);
}

}  // namespace
}  // namespace salient::test
