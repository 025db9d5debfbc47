// Mesh file readers and writers. Every reader treats its input as hostile: checked reads,
// counts checked against the file size before allocating, a Status naming the problem.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "salient/mesh.h"
#include "salient/status.h"

namespace salient {

/// What a reader noticed and changed; the CLI prints each note on stderr.
struct ReadReport {
  std::vector<std::string> notes;  // e.g. "triangulated 129 quads into 258 triangles"
};

/// Reads PLY, OFF/COFF or OBJ, chosen by extension (case-insensitive), then by content.
Expected<Mesh> read_mesh(const std::string& path, ReadReport* report = nullptr);

Expected<Mesh> read_ply(const std::vector<uint8_t>& bytes, ReadReport* report = nullptr);
Expected<Mesh> read_off(const std::vector<uint8_t>& bytes, ReadReport* report = nullptr);
Expected<Mesh> read_obj(const std::string& path, ReadReport* report = nullptr);
/// OBJ from bytes already in memory (read_obj and read_mesh use it after read_file).
Expected<Mesh> read_obj_bytes(const std::vector<uint8_t>& bytes, ReadReport* report = nullptr);

enum class PlyEncoding : uint8_t { kBinaryLittleEndian, kAscii };

/// PLY bytes for a mesh: x y z as float (double if `double_positions`), then every attribute
/// with its own name and type, then faces as "uchar uint vertex_indices".
std::vector<uint8_t> write_ply(const Mesh& mesh, PlyEncoding encoding = PlyEncoding::kBinaryLittleEndian,
                               bool double_positions = false);

/// Writes `bytes` to `path` atomically: a temporary file in the same folder, then rename, so a
/// failure never leaves a partial output file behind.
Status write_file_atomic(const std::string& path, const std::vector<uint8_t>& bytes);
Expected<std::vector<uint8_t>> read_file(const std::string& path, uint64_t max_bytes = (1ull << 32));

}  // namespace salient
