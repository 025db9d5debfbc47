// OFF and OBJ readers, read_mesh dispatch, file I/O, and every shared public mesh.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <map>

#include "io_test_util.h"
#include "salient/io.h"

namespace salient::test {
namespace {

Status off_error(const std::string& text) {
  auto m = read_off(bytes_of(text));
  return m ? Status::ok() : m.status();
}

TEST(OffReader, PlainOffWithCommentsAndQuad) {
  ReadReport report;
  auto m = read_off(bytes_of("OFF # a square and a roof\n# counts follow\n\n5 2 0\n"
                             "0 0 0\n1 0 0 # comment after values\n1 1 0\n0 1 0\n0.5 2 0\n"
                             "# faces\n4 0 1 2 3\n3 3 2 4 255 0 0\n"),
                    &report);
  ASSERT_TRUE(m) << m.status().to_string();
  EXPECT_EQ(m->positions.size(), 5u);
  EXPECT_EQ(m->triangles, (std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}, {3, 2, 4}}));
  EXPECT_TRUE(m->attributes.empty());
  EXPECT_TRUE(has_note(report, "triangulated 1 polygons into 2 triangles"));
  EXPECT_TRUE(has_note(report, "ignored per-face values"));
}

TEST(OffReader, CountsOnTheKeywordLine) {
  auto m = read_off(bytes_of("OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
  ASSERT_TRUE(m) << m.status().to_string();
  EXPECT_EQ(m->triangles.size(), 1u);
}

TEST(OffReader, CoffIntegerColoursAreUchar) {
  auto m = read_off(bytes_of("COFF\n3 1 3\n0 0 0 255 0 10\n1 0 0 0 128 20\n0 1 0 1 1 1\n3 0 1 2\n"));
  ASSERT_TRUE(m) << m.status().to_string();
  ASSERT_EQ(m->attributes.size(), 3u);
  EXPECT_EQ(m->attributes[0].name, "red");
  EXPECT_EQ(m->attributes[2].name, "blue");
  EXPECT_EQ(m->attributes[0].type, ScalarType::kUInt8);
  EXPECT_EQ(m->attributes[1].values, (std::vector<double>{0, 128, 1}));
  EXPECT_TRUE(validate(*m));
}

TEST(OffReader, CoffFloatColoursWithAlphaAreFloat) {
  // Mixed "0", "1" and "0.25" tokens: one fractional value makes the whole file float [0,1].
  auto m = read_off(bytes_of("COFF\n3 1 0\n0 0 0 0 1 0.25 1\n1 0 0 0.5 0 1 0.75\n0 1 0 1 1 1 0\n3 0 1 2\n"));
  ASSERT_TRUE(m) << m.status().to_string();
  ASSERT_EQ(m->attributes.size(), 4u);
  EXPECT_EQ(m->attributes[3].name, "alpha");
  for (const auto& a : m->attributes) EXPECT_EQ(a.type, ScalarType::kFloat32);
  EXPECT_EQ(m->attributes[0].values, (std::vector<double>{0, 0.5, 1}));
  EXPECT_EQ(m->attributes[3].values, (std::vector<double>{1, 0.75, 0}));
  // Integer tokens that are all 0 or 1 are read as float too.
  auto ones = read_off(bytes_of("COFF\n1 0 0\n0 0 0 1 0 1\n"));
  ASSERT_TRUE(ones);
  EXPECT_EQ(ones->attributes[0].type, ScalarType::kFloat32);
}

TEST(OffReader, NoffNormalsBecomeAttributes) {
  auto m = read_off(bytes_of("NOFF\n1 0 0\n1 2 3 0 0 1\n"));
  ASSERT_TRUE(m) << m.status().to_string();
  ASSERT_NE(m->find_attribute("nz"), nullptr);
  EXPECT_EQ(m->find_attribute("nz")->values, (std::vector<double>{1}));
}

TEST(OffReader, HostileInputs) {
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(off_error("").code(), StatusCode::kTruncated);
  EXPECT_EQ(off_error("# only a comment\n").code(), StatusCode::kTruncated);
  EXPECT_EQ(off_error("\x7f" "ELF\x02\x01\x01 garbage").code(), StatusCode::kCorruptData);
  EXPECT_EQ(off_error("OFF\n").code(), StatusCode::kTruncated);
  EXPECT_EQ(off_error("OFF\nthree 1 0\n").code(), StatusCode::kCorruptData);
  EXPECT_EQ(off_error("OFF BINARY\n3 1 0\n").code(), StatusCode::kCorruptData);
  EXPECT_EQ(off_error("4OFF\n3 1 0\n").code(), StatusCode::kCorruptData);
  EXPECT_EQ(off_error("OFF\n3 1 0\n0 0 0\n1 0 0\n").code(), StatusCode::kTruncated);
  EXPECT_EQ(off_error("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n").code(), StatusCode::kTruncated);
  EXPECT_EQ(off_error("OFF\n200000000 2000000000 0\n0 0 0\n").code(), StatusCode::kTruncated);
  EXPECT_EQ(off_error("OFF\n2000000000 2000000000 0\n0 0 0\n").code(), StatusCode::kLimitExceeded);
  EXPECT_EQ(off_error("OFF\n99999999999 0 0\n0 0 0\n").code(), StatusCode::kLimitExceeded);
  EXPECT_EQ(off_error("OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n").code(), StatusCode::kCorruptData);
  EXPECT_EQ(off_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n").code(), StatusCode::kCorruptData);
  EXPECT_EQ(off_error("COFF\n2 0 0\n0 0 0 300 0 0\n1 0 0 0 0 0\n").code(), StatusCode::kCorruptData);
  EXPECT_EQ(off_error("COFF\n2 0 0\n0 0 0 1 0 0\n1 0 0 0 0 0 1\n").code(), StatusCode::kCorruptData);
  EXPECT_EQ(off_error("OFF\n1 0 0\ninf 0 0\n").code(), StatusCode::kCorruptData);
  const Status s = off_error("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 7\n");
  EXPECT_EQ(s.code(), StatusCode::kCorruptData);
  EXPECT_NE(s.message().find("face 1 references vertex 7"), std::string::npos) << s.message();
  EXPECT_NE(off_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n").message().find("face 0"), std::string::npos);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
}

TEST(ObjReader, ColoursSlashFormsAndNegativeIndices) {
  TempFile f("colours.obj",
             "# a square with colours\r\nmtllib missing.mtl\no square\n"
             "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 1 1 0 0 0 1\nv 0 1 0 0.5 0.5 0.5\n"
             "vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n"
             "usemtl red\nf 1/1/1 2/2/1 3/3/1\ng second\nusemtl blue\nf -4//1 -2//1 -1//1\n"
             "f 1/1 2/2 3/3 4/1\nl 1 2 3\np 4\nf 1 2\n");
  ReadReport report;
  auto m = read_obj(f.path(), &report);
  ASSERT_TRUE(m) << m.status().to_string();
  ASSERT_EQ(m->positions.size(), 4u);
  EXPECT_EQ(m->positions[2], (Position{1, 1, 0}));  // the file's vertex order
  EXPECT_EQ(m->triangles, (std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}, {0, 1, 2}, {0, 2, 3}}));
  ASSERT_EQ(m->attributes.size(), 3u);
  EXPECT_EQ(m->attributes[0].name, "red");
  EXPECT_EQ(m->attributes[0].type, ScalarType::kFloat32);
  EXPECT_EQ(m->attributes[0].values, (std::vector<double>{1, 0, 0, 0.5}));
  EXPECT_EQ(m->attributes[2].values, (std::vector<double>{0, 0, 1, 0.5}));
  EXPECT_TRUE(has_note(report, "triangulated 1 polygons into 2 triangles"));
  EXPECT_TRUE(has_note(report, "skipped 1 faces with fewer than 3 vertices"));
  EXPECT_TRUE(has_note(report, "skipped 2 OBJ line and point statements"));
}

TEST(ObjReader, NoColoursUnlessEveryVertexHasThem) {
  auto plain = read_obj_bytes(bytes_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
  ASSERT_TRUE(plain) << plain.status().to_string();
  EXPECT_TRUE(plain->attributes.empty());
  ReadReport report;
  auto partial = read_obj_bytes(bytes_of("v 0 0 0 1 1 1\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), &report);
  ASSERT_TRUE(partial);
  EXPECT_TRUE(partial->attributes.empty());
  EXPECT_TRUE(has_note(report, "only 1 of 3 vertices"));
  auto points = read_obj_bytes(bytes_of("v 0 0 0\nv 1 0 0\n"));
  ASSERT_TRUE(points);
  EXPECT_EQ(points->positions.size(), 2u);
}

TEST(ObjReader, HostileInputs) {
  auto err = [](const std::string& text) {
    auto m = read_obj_bytes(bytes_of(text));
    return m ? Status::ok() : m.status();
  };
  EXPECT_EQ(err("").code(), StatusCode::kTruncated);
  EXPECT_EQ(err("hello world\n").code(), StatusCode::kCorruptData);
  EXPECT_EQ(err("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n").code(), StatusCode::kCorruptData);
  EXPECT_EQ(err("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n").code(), StatusCode::kCorruptData);
  EXPECT_EQ(err("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n").code(), StatusCode::kCorruptData);
  EXPECT_EQ(err("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999\n").code(), StatusCode::kCorruptData);
  EXPECT_EQ(err("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/2/3/4 2 3\n").code(), StatusCode::kCorruptData);
  EXPECT_EQ(err("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 x 3\n").code(), StatusCode::kCorruptData);
  std::string big = "v 0 0 0\nf";
  for (int i = 0; i < 300; ++i) big += " 1";
  EXPECT_EQ(err(big + "\n").code(), StatusCode::kLimitExceeded);
  const Status s = err("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 5\n");
  EXPECT_NE(s.message().find("face 1"), std::string::npos) << s.message();
}

TEST(ReadMesh, DispatchesByExtensionThenContent) {
  const std::string tri = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  TempFile upper("upper.OFF", tri), txt("mesh.txt", tri), wrong("wrong.ply", tri);
  TempFile obj("noext", "# obj\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  for (const TempFile* f : {&upper, &txt, &wrong, &obj}) {
    ReadReport report;
    auto m = read_mesh(f->path(), &report);
    ASSERT_TRUE(m) << f->path() << ": " << m.status().to_string();
    EXPECT_EQ(m->triangles.size(), 1u);
    if (f == &wrong) {
      EXPECT_TRUE(has_note(report, "PLY extension but OFF content"));
    }
  }
  TempFile junk("junk.bin", "\x01\x02\x03 nothing here");
  EXPECT_EQ(read_mesh(junk.path()).status().code(), StatusCode::kCorruptData);
  TempFile empty("empty.ply", "");
  EXPECT_EQ(read_mesh(empty.path()).status().code(), StatusCode::kTruncated);
  auto missing = read_mesh(::testing::TempDir() + "salient_no_such_file.ply");
  EXPECT_EQ(missing.status().code(), StatusCode::kIo);
  EXPECT_EQ(read_mesh(::testing::TempDir()).status().code(), StatusCode::kIo);  // a directory
  // The path leads the message, so the CLI's one line says which file failed.
  TempFile bad("bad.off", "OFF\n3 1 0\n0 0 0\n");
  EXPECT_EQ(read_mesh(bad.path()).status().message().rfind("'" + bad.path() + "'", 0), 0u);
}

TEST(FileIo, ReadLimitAndAtomicWrite) {
  const std::string dir = ::testing::TempDir() + "salient_atomic_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/out.ply";
  ASSERT_TRUE(write_file_atomic(path, bytes_of("first")));
  ASSERT_TRUE(write_file_atomic(path, bytes_of("second version")));
  auto back = read_file(path);
  ASSERT_TRUE(back);
  EXPECT_EQ(std::string(back->begin(), back->end()), "second version");
  EXPECT_EQ(read_file(path, 5).status().code(), StatusCode::kLimitExceeded);
  EXPECT_TRUE(read_file(path, 14));
  // A failed write leaves neither the target nor a temporary file behind.
  const Status s = write_file_atomic(dir + "/no/such/folder/x.ply", bytes_of("x"));
  EXPECT_EQ(s.code(), StatusCode::kIo);
  const Status into_dir = write_file_atomic(dir, bytes_of("x"));  // rename onto a directory fails
  EXPECT_EQ(into_dir.code(), StatusCode::kIo);
  EXPECT_FALSE(std::filesystem::exists(dir + ".tmp." + std::to_string(::getpid())));
  size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);
  std::filesystem::remove_all(dir);
}

// Counts from /work/shared/data/meshes/SOURCES.md, and attributes each file must carry.
struct Expect {
  size_t vertices, faces;
  std::vector<std::string> attributes;
};
const std::map<std::string, Expect>& shared_expectations() {
  static const std::map<std::string, Expect> kExpect = {
      {"frag_115.ply", {64365, 127229, {"red", "green", "blue", "nx", "ny", "nz"}}},
      {"color.ply", {3017, 5537, {"red", "green", "blue", "alpha", "nx"}}},
      {"swirl_colorgradient.off", {9216, 18050, {"red", "green", "blue"}}},
      {"monkey2.obj", {2002, 4000, {"red", "green", "blue"}}},
      {"colored_airplane.ply", {7017, 10796, {"red", "green", "blue", "alpha", "quality"}}},
      {"reference.obj", {845, 1610, {"red", "green", "blue"}}},
      {"fandisk.off", {6475, 12946, {}}},
      {"triceratops.off", {2832, 5660, {}}},
      {"armadillo.off", {26002, 52000, {}}},
      {"ChineseDragon-10kv.off", {10000, 19994, {}}},
      {"bun_zipper.ply", {35947, 69451, {"confidence", "intensity"}}},
      {"horse.off", {19851, 39698, {}}},
      {"mannequin.off", {11703, 23402, {}}},
      {"monkey_points_with_color_and_normal.ply", {50503, 0, {"red", "green", "blue", "alpha", "nx"}}},
      {"b9_training.ply", {22300, 0, {"red", "green", "blue", "label"}}},
  };
  return kExpect;
}

TEST(SharedMeshes, EveryFileLoadsWithTheDocumentedCounts) {
  const std::filesystem::path dir = SALIENT_SHARED_MESHES;
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << "no shared meshes at " << dir;
  size_t checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    std::string ext = entry.path().extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".ply" && ext != ".off" && ext != ".obj") continue;
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    auto m = read_mesh(entry.path().string());
    ASSERT_TRUE(m) << m.status().to_string();
    EXPECT_TRUE(validate(*m));
    const auto it = shared_expectations().find(name);
    if (it == shared_expectations().end()) continue;  // a newer file: loading is all we know
    ++checked;
    EXPECT_EQ(m->vertex_count(), it->second.vertices);
    EXPECT_EQ(m->triangles.size(), it->second.faces);
    for (const auto& a : it->second.attributes) EXPECT_NE(m->find_attribute(a), nullptr) << a;
  }
  EXPECT_EQ(checked, shared_expectations().size()) << "a documented mesh is missing from " << dir;
}

TEST(SharedMeshes, AttributeTypesAndRanges) {
  const std::string dir = SALIENT_SHARED_MESHES;
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << "no shared meshes at " << dir;
  auto swirl = read_mesh(dir + "/swirl_colorgradient.off");
  ASSERT_TRUE(swirl);
  EXPECT_EQ(swirl->find_attribute("red")->type, ScalarType::kFloat32);
  auto b9 = read_mesh(dir + "/b9_training.ply");
  ASSERT_TRUE(b9);
  const VertexAttribute* label = b9->find_attribute("label");
  EXPECT_EQ(label->type, ScalarType::kInt32);
  EXPECT_EQ(*std::min_element(label->values.begin(), label->values.end()), -1);
  EXPECT_EQ(*std::max_element(label->values.begin(), label->values.end()), 2);
  auto plane = read_mesh(dir + "/colored_airplane.ply");
  ASSERT_TRUE(plane);
  EXPECT_EQ(plane->find_attribute("quality")->type, ScalarType::kFloat64);
  EXPECT_EQ(plane->find_attribute("red")->type, ScalarType::kUInt8);
  // Round trip of a real file through the writer, binary and ASCII.
  for (PlyEncoding enc : {PlyEncoding::kBinaryLittleEndian, PlyEncoding::kAscii}) {
    auto back = read_ply(write_ply(*plane, enc, /*double_positions=*/true));
    ASSERT_TRUE(back);
    EXPECT_EQ(back->positions, plane->positions);
    EXPECT_EQ(back->triangles, plane->triangles);
    EXPECT_EQ(back->find_attribute("quality")->values, plane->find_attribute("quality")->values);
  }
}

}  // namespace
}  // namespace salient::test
