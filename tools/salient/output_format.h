// Where the CLI's inputs come from and its meshes go: a path, or `-` for standard input or
// output (README, "Pipes"); the output format by --format or the output's extension.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "salient/io.h"
#include "salient/mesh.h"
#include "salient/status.h"

namespace salient::cli {

/// `-` stands for standard input or output.
inline bool is_stdio(const std::string& path) { return path == "-"; }

/// The bytes of a file, or of standard input for `-`.
Expected<std::vector<uint8_t>> read_input_bytes(const std::string& path);
/// A mesh from a file, or from standard input for `-` (its format told by its content); the
/// readers' notes go to stderr unless quiet.
Expected<Mesh> read_input_mesh(const std::string& path, bool quiet);

/// The options of a mesh output: the format named by `format` (--format), else the one of the
/// extension of `output`, else for standard output `fallback`.
Expected<WriteOptions> mesh_output_options(const std::string& output, const std::string& format, bool ascii,
                                           bool colors_as_uchar, MeshFormat fallback = MeshFormat::kPly);
/// Writes `mesh` into `output` atomically, or to standard output for `-` (once it is all
/// written in memory, so an error writes nothing); notes on stderr unless quiet.
Status write_mesh_output(const std::string& output, const MeshSource& mesh, const WriteOptions& options, bool quiet);
/// Writes `bytes` into `output` atomically, or to standard output for `-`.
Status write_bytes_output(const std::string& output, const std::vector<uint8_t>& bytes);

/// Where the summary line goes: stdout, or stderr when stdout carries the output itself.
FILE* summary_stream(const std::string& output);

}  // namespace salient::cli
