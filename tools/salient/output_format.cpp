#include "output_format.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <fmt/format.h>

namespace salient::cli {
namespace {

// Standard input as a path read_file can read in chunks (it reads pipes without a size).
constexpr const char* kStdinPath = "/dev/stdin";

void print_notes(const std::string& where, const std::vector<std::string>& notes) {
  for (const std::string& n : notes) fmt::print(stderr, "note: {}: {}\n", where, n);
}

}  // namespace

Expected<std::vector<uint8_t>> read_input_bytes(const std::string& path) {
  return read_file(is_stdio(path) ? kStdinPath : path);
}

Expected<Mesh> read_input_mesh(const std::string& path, bool quiet) {
  ReadReport report;
  Expected<Mesh> mesh = read_mesh(is_stdio(path) ? kStdinPath : path, &report);
  if (!mesh) return mesh;
  if (!quiet) print_notes(is_stdio(path) ? "standard input" : path, report.notes);
  return mesh;
}

Expected<WriteOptions> mesh_output_options(const std::string& output, const std::string& format, bool ascii,
                                           bool colors_as_uchar, MeshFormat fallback) {
  WriteOptions options;
  options.ascii = ascii;
  options.colors_as_uchar = colors_as_uchar;
  Expected<MeshFormat> f = !format.empty()   ? parse_mesh_format(format)
                           : is_stdio(output) ? Expected<MeshFormat>(fallback)
                                              : mesh_format_for_path(output);
  if (!f) return f.status();
  options.format = *f;
  return options;
}

Status write_bytes_output(const std::string& output, const std::vector<uint8_t>& bytes) {
  if (!is_stdio(output)) return write_file_atomic(output, bytes);
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(STDOUT_FILENO, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return {StatusCode::kIo, std::string("cannot write to standard output: ") + std::strerror(errno)};
    done += static_cast<size_t>(n);
  }
  return Status::ok();
}

Status write_mesh_output(const std::string& output, const MeshSource& mesh, const WriteOptions& options, bool quiet) {
  WriteReport report;
  if (is_stdio(output)) {
    Expected<std::vector<uint8_t>> bytes = write_mesh_bytes(mesh, options, &report);
    if (!bytes) return bytes.status();
    SALIENT_RETURN_IF_ERROR(write_bytes_output(output, *bytes));
  } else {
    SALIENT_RETURN_IF_ERROR(write_mesh_file(output, mesh, options, &report));
  }
  if (!quiet) print_notes(is_stdio(output) ? "standard output" : output, report.notes);
  return Status::ok();
}

FILE* summary_stream(const std::string& output) { return is_stdio(output) ? stderr : stdout; }

}  // namespace salient::cli
