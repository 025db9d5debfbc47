// PLY reader and writer: hand-written inputs for each variant, hostile inputs, round trips.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>

#include "io_test_util.h"
#include "salient/io.h"

namespace salient::test {
namespace {

const char* kAsciiQuad =
    "ply\n"
    "format ascii 1.0\n"
    "comment a unit square split as one quad, plus a triangle\n"
    "obj_info made by hand\n"
    "element vertex 5\n"
    "property float x\nproperty float y\nproperty float z\n"
    "property uchar red\nproperty float quality\n"
    "element face 2\n"
    "property list uchar int vertex_indices\n"
    "end_header\n"
    "0 0 0 10 0.5\n1 0 0 20 1.5\n1 1 0 30 2.5\n0 1 0 40 3.5\n0.5 2 0 50 -1\n"
    "4 0 1 2 3\n"
    "3 3 2 4\n";

TEST(PlyReader, AsciiWithAttributesAndQuad) {
  ReadReport report;
  auto m = read_ply(bytes_of(kAsciiQuad), &report);
  ASSERT_TRUE(m) << m.status().to_string();
  ASSERT_EQ(m->positions.size(), 5u);
  EXPECT_EQ(m->positions[4], (Position{0.5, 2, 0}));
  ASSERT_EQ(m->triangles.size(), 3u);
  EXPECT_EQ(m->triangles[0], (Triangle{0, 1, 2}));  // fan from the first corner, order kept
  EXPECT_EQ(m->triangles[1], (Triangle{0, 2, 3}));
  EXPECT_EQ(m->triangles[2], (Triangle{3, 2, 4}));
  EXPECT_TRUE(has_note(report, "triangulated 1 polygons into 2 triangles"));
  ASSERT_EQ(m->attributes.size(), 2u);
  const VertexAttribute* red = m->find_attribute("red");
  const VertexAttribute* q = m->find_attribute("quality");
  ASSERT_TRUE(red && q);
  EXPECT_EQ(red->type, ScalarType::kUInt8);
  EXPECT_EQ(red->values, (std::vector<double>{10, 20, 30, 40, 50}));
  EXPECT_EQ(q->type, ScalarType::kFloat32);
  EXPECT_EQ(q->values, (std::vector<double>{0.5, 1.5, 2.5, 3.5, -1}));
  EXPECT_TRUE(validate(*m));
}

// One tetrahedron written in binary with a chosen byte order and face list types, plus an
// extra face property on each side of the list and an "edge" element with a list, all skipped.
template <typename Count, typename Index>
std::vector<uint8_t> binary_tetra(bool big, const char* count_t, const char* index_t, const char* list_name) {
  std::string h = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") + " 1.0\n";
  h += "element vertex 4\nproperty double x\nproperty double y\nproperty double z\nproperty short temp\n";
  h += std::string("element face 4\nproperty uchar flags\nproperty list ") + count_t + " " + index_t + " " +
       list_name + "\nproperty float area\n";
  h += "element edge 2\nproperty int a\nproperty list uchar ushort path\nend_header\n";
  BinBody b{big, {}};
  const double xyz[4][3] = {{0.1, 0.2, 0.3}, {1.0 / 3.0, 0, 0}, {0, 1e-300, 0}, {0, 0, -7.25}};
  for (int i = 0; i < 4; ++i) b.put(xyz[i][0]).put(xyz[i][1]).put(xyz[i][2]).put<int16_t>(int16_t(-100 * i));
  const Index f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (auto& t : f) {
    b.put<uint8_t>(7).put<Count>(3);
    for (Index v : t) b.put<Index>(v);
    b.put<float>(0.25f);
  }
  b.put<int32_t>(1).put<uint8_t>(2).put<uint16_t>(0).put<uint16_t>(1);
  b.put<int32_t>(2).put<uint8_t>(0);
  return concat(h, b.bytes);
}

void expect_tetra(const std::vector<uint8_t>& bytes) {
  ReadReport report;
  auto m = read_ply(bytes, &report);
  ASSERT_TRUE(m) << m.status().to_string();
  ASSERT_EQ(m->positions.size(), 4u);
  EXPECT_EQ(m->positions[1][0], 1.0 / 3.0);  // double coordinates kept exactly
  EXPECT_EQ(m->positions[2][1], 1e-300);
  EXPECT_EQ(m->positions[3][2], -7.25);
  ASSERT_EQ(m->triangles.size(), 4u);
  EXPECT_EQ(m->triangles[0], (Triangle{0, 2, 1}));
  EXPECT_EQ(m->triangles[3], (Triangle{1, 2, 3}));
  const VertexAttribute* t = m->find_attribute("temp");
  ASSERT_TRUE(t);
  EXPECT_EQ(t->type, ScalarType::kInt16);
  EXPECT_EQ(t->values, (std::vector<double>{0, -100, -200, -300}));
  EXPECT_TRUE(has_note(report, "skipped PLY element 'edge'"));
  EXPECT_TRUE(has_note(report, "skipped PLY face properties: flags, area"));
}

TEST(PlyReader, BinaryLittleEndianUcharCountIntIndex) {
  expect_tetra(binary_tetra<uint8_t, int32_t>(false, "uchar", "int", "vertex_indices"));
}
TEST(PlyReader, BinaryBigEndianIntCountUintIndex) {
  expect_tetra(binary_tetra<int32_t, uint32_t>(true, "int", "uint", "vertex_indices"));
}
TEST(PlyReader, VertexIndexNameAndSizedTypeNames) {
  expect_tetra(binary_tetra<uint16_t, uint16_t>(false, "uint16", "ushort", "vertex_index"));
}

TEST(PlyReader, PointCloudAndShortFaces) {
  ReadReport report;
  auto m = read_ply(bytes_of("ply\nformat ascii 1.0\nelement vertex 3\nproperty int x\nproperty int y\n"
                             "property int z\nelement face 2\nproperty list uchar uint vertex_indices\nend_header\n"
                             "1 2 3\n4 5 6\n7 8 9\n2 0 1\n3 0 1 1\n"),
                    &report);
  ASSERT_TRUE(m) << m.status().to_string();
  EXPECT_EQ(m->positions[2], (Position{7, 8, 9}));
  ASSERT_EQ(m->triangles.size(), 1u);
  EXPECT_EQ(m->triangles[0], (Triangle{0, 1, 1}));  // repeated index kept as read
  EXPECT_TRUE(has_note(report, "skipped 1 faces with fewer than 3 vertices"));
  auto cloud = read_ply(bytes_of("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                                 "property float z\nend_header\n1 2 3\n4 5 6\n"));
  ASSERT_TRUE(cloud);
  EXPECT_EQ(cloud->positions.size(), 2u);
  EXPECT_TRUE(cloud->triangles.empty());
}

Status ply_error(const std::string& text) {
  auto m = read_ply(bytes_of(text));
  return m ? Status::ok() : m.status();
}

const std::string kHead = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n";

TEST(PlyReader, RejectsBadHeadersWithDistinctMessages) {
  const std::vector<std::string> inputs = {
      "",                                                              // empty
      "pl",                                                            // inside the magic
      "solid ascii stl\n",                                             // not PLY
      "ply\nformat ascii 1.0\nelement vertex 3\n",                     // no end_header
      "ply\nformat utf8 1.0\nend_header\n",                            // bad format
      "ply\nelement vertex 1\nend_header\n",                           // no format
      kHead + "property quad w\nend_header\n",                         // unknown type
      kHead + "property list float int n\nend_header\n",               // float list count
      kHead + "property list uchar float nbrs\nend_header\n",          // list on vertices
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n",  // no z
      kHead + "property float x\nend_header\n",                        // duplicate property
      kHead + "element vertex 2\nend_header\n",                        // duplicate element
      "ply\nformat ascii 1.0\nproperty float x\nend_header\n",         // property before element
      "ply\nformat ascii 1.0\nelement vertex -1\nend_header\n",        // negative count
      "ply\nformat ascii 1.0\nbanana\nend_header\n",                   // unknown keyword
      "ply\nformat ascii 1.0\nelement edge 0\nend_header\n",           // no vertex element
  };
  std::vector<std::string> messages;
  for (const auto& in : inputs) {
    const Status s = ply_error(in);
    ASSERT_FALSE(s.is_ok()) << "accepted: " << in;
    EXPECT_EQ(s.to_string().find('\n'), std::string::npos);
    messages.push_back(s.message());
  }
  EXPECT_EQ(ply_error("").code(), StatusCode::kTruncated);
  EXPECT_EQ(ply_error("pl").code(), StatusCode::kTruncated);
  EXPECT_EQ(ply_error("solid ascii stl\n").code(), StatusCode::kCorruptData);
  EXPECT_NE(ply_error(kHead + "property list uchar float nbrs\nend_header\n").message().find("'nbrs'"),
            std::string::npos);
  // Each failure explains itself differently (except the two "unknown property type" lines).
  std::sort(messages.begin(), messages.end());
  EXPECT_GE(std::unique(messages.begin(), messages.end()) - messages.begin(), long(inputs.size()) - 1);
}

TEST(PlyReader, HeaderSizeIsLimited) {
  std::string h = "ply\nformat ascii 1.0\n";
  while (h.size() < (1u << 20) + 100) h += "comment this header never ends .........................\n";
  EXPECT_EQ(ply_error(h).code(), StatusCode::kLimitExceeded);
}

TEST(PlyReader, HugeCountsFailFastBeforeAllocating) {
  const std::string body = "0 0 0\n";
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(ply_error("ply\nformat binary_little_endian 1.0\nelement vertex 200000000\nproperty float x\n"
                      "property float y\nproperty float z\nend_header\n" + body).code(),
            StatusCode::kTruncated);
  EXPECT_EQ(ply_error("ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
                      "property float y\nproperty float z\nend_header\n" + body).code(),
            StatusCode::kLimitExceeded);
  EXPECT_EQ(ply_error("ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\nproperty float y\n"
                      "property float z\nend_header\n" + body).code(),
            StatusCode::kLimitExceeded);
  EXPECT_EQ(ply_error(kHead + "element face 18446744073709551615\nproperty list uchar int vertex_indices\n"
                      "end_header\n" + body + body + body).code(),
            StatusCode::kTruncated);
  EXPECT_EQ(ply_error("ply\nformat ascii 1.0\nelement vertex 18446744073709551616\nend_header\n").code(),
            StatusCode::kCorruptData);  // does not even fit in 64 bits
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
}

TEST(PlyReader, EveryTruncationOfABinaryFileIsReported) {
  const auto full = binary_tetra<uint8_t, int32_t>(false, "uchar", "int", "vertex_indices");
  ASSERT_TRUE(read_ply(full));
  for (size_t n = 0; n < full.size(); ++n) {
    const std::vector<uint8_t> cut(full.begin(), full.begin() + long(n));
    auto m = read_ply(cut);
    ASSERT_FALSE(m) << "accepted a file cut at " << n << " of " << full.size();
    EXPECT_EQ(m.status().code(), StatusCode::kTruncated) << n << ": " << m.status().to_string();
  }
}

TEST(PlyReader, FaceIndexOutOfRangeNamesTheFace) {
  const Status s = ply_error(kHead + "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
                             "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 3\n");
  EXPECT_EQ(s.code(), StatusCode::kCorruptData);
  EXPECT_NE(s.message().find("face 1 references vertex 3"), std::string::npos) << s.message();
  const Status neg = ply_error(kHead + "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                               "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n");
  EXPECT_EQ(neg.code(), StatusCode::kCorruptData);
  // Binary: an int index of 2^31-1 with only three vertices.
  BinBody b;
  for (int i = 0; i < 9; ++i) b.put<float>(float(i));
  b.put<uint8_t>(3).put<int32_t>(0).put<int32_t>(1).put<int32_t>(std::numeric_limits<int32_t>::max());
  auto m = read_ply(concat("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                           "property float y\nproperty float z\nelement face 1\n"
                           "property list uchar int vertex_indices\nend_header\n", b.bytes));
  ASSERT_FALSE(m);
  EXPECT_NE(m.status().message().find("face 0"), std::string::npos);
}

TEST(PlyReader, BadAsciiValuesAndGarbage) {
  EXPECT_EQ(ply_error(kHead + "end_header\n0 0 0\n1 zero 0\n0 1 0\n").code(), StatusCode::kCorruptData);
  EXPECT_EQ(ply_error(kHead + "property uchar red\nend_header\n0 0 0 1\n1 0 0 300\n0 1 0 2\n").code(),
            StatusCode::kCorruptData);  // 300 does not fit a uchar
  EXPECT_EQ(ply_error(kHead + "end_header\n0 0 0\n1 nan 0\n0 1 0\n").code(), StatusCode::kCorruptData);
  EXPECT_EQ(ply_error(kHead + "end_header\n0 0 0\n1 0 0\n").code(), StatusCode::kTruncated);
  std::vector<uint8_t> garbage(4096);
  for (size_t i = 0; i < garbage.size(); ++i) garbage[i] = uint8_t((i * 2654435761u) >> 13);
  auto m = read_ply(garbage);
  ASSERT_FALSE(m);
  EXPECT_EQ(m.status().code(), StatusCode::kCorruptData);
}

// A mesh using every attribute type, with values each type holds exactly.
Mesh typed_mesh() {
  Mesh m;
  m.positions = {{0.5, -1.25, 3}, {1e-3f, 2e5f, -0.1f}, {0, 0, 0}, {7, 8, 9}};
  m.triangles = {{0, 1, 2}, {2, 1, 3}, {3, 3, 0}};
  const std::pair<ScalarType, std::vector<double>> cols[] = {
      {ScalarType::kInt8, {-128, 127, 0, -1}},
      {ScalarType::kUInt8, {0, 255, 17, 1}},
      {ScalarType::kInt16, {-32768, 32767, 5, -5}},
      {ScalarType::kUInt16, {0, 65535, 9, 1000}},
      {ScalarType::kInt32, {-2147483648.0, 2147483647.0, 3, -3}},
      {ScalarType::kUInt32, {0, 4294967295.0, 12, 99}},
      {ScalarType::kFloat32, {0.1f, -3.4e38f, 1e-40f, 2}},
      {ScalarType::kFloat64, {0.1, 1.0 / 3.0, -1e300, 5e-324}},
  };
  for (const auto& [t, v] : cols) m.attributes.push_back({std::string("a_") + ply_type_name(t), t, v});
  return m;
}

void expect_same_mesh(const Mesh& a, const Mesh& b) {
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.triangles, b.triangles);
  ASSERT_EQ(a.attributes.size(), b.attributes.size());
  for (size_t i = 0; i < a.attributes.size(); ++i) {
    EXPECT_EQ(a.attributes[i].name, b.attributes[i].name);
    EXPECT_EQ(a.attributes[i].type, b.attributes[i].type) << a.attributes[i].name;
    EXPECT_EQ(a.attributes[i].values, b.attributes[i].values) << a.attributes[i].name;
  }
}

TEST(PlyWriter, RoundTripBinaryAndAscii) {
  const Mesh m = typed_mesh();
  for (PlyEncoding enc : {PlyEncoding::kBinaryLittleEndian, PlyEncoding::kAscii}) {
    auto back = read_ply(write_ply(m, enc));
    ASSERT_TRUE(back) << back.status().to_string();
    expect_same_mesh(m, *back);
  }
}

TEST(PlyWriter, DoublePositionsAndPointClouds) {
  Mesh m;
  m.positions = {{1.0 / 3.0, 1e-300, -2.718281828459045}};
  for (PlyEncoding enc : {PlyEncoding::kBinaryLittleEndian, PlyEncoding::kAscii}) {
    auto back = read_ply(write_ply(m, enc, /*double_positions=*/true));
    ASSERT_TRUE(back) << back.status().to_string();
    expect_same_mesh(m, *back);
    // Beyond float's normal range (1e-300 here) the writer takes double by itself.
    auto automatic = read_ply(write_ply(m, enc));
    ASSERT_TRUE(automatic);
    expect_same_mesh(m, *automatic);
    Mesh huge;
    huge.positions = {{1e300, 0, -1e300}};
    auto back_huge = read_ply(write_ply(huge, enc));
    ASSERT_TRUE(back_huge) << back_huge.status().to_string();
    expect_same_mesh(huge, *back_huge);
    Mesh plain;
    plain.positions = {{1.0 / 3.0, 1e-30, -2.718281828459045}};
    auto as_float = read_ply(write_ply(plain, enc));
    ASSERT_TRUE(as_float);
    EXPECT_EQ(as_float->positions[0][0], double(float(1.0 / 3.0)));
  }
}

TEST(PlyWriter, IntegersAreRoundedAndClamped) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  m.attributes.push_back({"red", ScalarType::kUInt8, {300.7, -5, 3.6, std::nan("")}});
  for (PlyEncoding enc : {PlyEncoding::kBinaryLittleEndian, PlyEncoding::kAscii}) {
    auto back = read_ply(write_ply(m, enc));
    ASSERT_TRUE(back) << back.status().to_string();
    EXPECT_EQ(back->attributes[0].values, (std::vector<double>{255, 0, 4, 0}));
  }
}

TEST(PlyWriter, HeaderListsAttributesByNameAndType) {
  const auto bytes = write_ply(typed_mesh(), PlyEncoding::kAscii);
  const std::string text(bytes.begin(), bytes.end());
  EXPECT_EQ(text.rfind("ply\nformat ascii 1.0\n", 0), 0u);
  EXPECT_NE(text.find("property float x\nproperty float y\nproperty float z\nproperty char a_char\n"), std::string::npos);
  EXPECT_NE(text.find("property double a_double\nelement face 3\nproperty list uchar uint vertex_indices\nend_header\n"),
            std::string::npos);
}

}  // namespace
}  // namespace salient::test
