#include "draco.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli_util.h"
#include "salient/io.h"

namespace salient::cli {

// What `convert --draco-compatible` does, and what `rd` feeds draco_encoder: Draco's PLY reader
// takes nx ny nz and red green blue alpha (uchar); it drops the rest.
void make_draco_compatible(Mesh& mesh) {
  std::vector<VertexAttribute> kept;
  for (VertexAttribute& a : mesh.attributes) {
    const bool normal = a.name == "nx" || a.name == "ny" || a.name == "nz";
    const bool colour = a.name == "red" || a.name == "green" || a.name == "blue" || a.name == "alpha";
    if (!normal && !colour) continue;
    if (colour && a.type != ScalarType::kUInt8) {
      for (double& v : a.values) v = std::round(std::clamp(v, 0.0, 1.0) * 255.0);
      a.type = ScalarType::kUInt8;
    }
    kept.push_back(std::move(a));
  }
  mesh.attributes = std::move(kept);
}

namespace {
std::vector<uint32_t> referenced(const Mesh& mesh) {  // 1 for a vertex some face uses, else 0
  std::vector<uint32_t> marks(mesh.vertex_count(), 0);
  for (const Triangle& t : mesh.triangles)
    for (uint32_t v : t) marks[v] = 1;
  return marks;
}
}  // namespace

size_t drop_unreferenced(Mesh& mesh) {
  const size_t n = mesh.vertex_count();
  std::vector<uint32_t> remap = referenced(mesh);
  uint32_t kept = 0;
  for (size_t v = 0; v < n; ++v) {
    if (!remap[v]) continue;
    remap[v] = kept + 1;  // 1-based while compacting: 0 marks a dropped vertex
    mesh.positions[kept] = mesh.positions[v];
    for (VertexAttribute& a : mesh.attributes) a.values[kept] = a.values[v];
    ++kept;
  }
  mesh.positions.resize(kept);
  for (VertexAttribute& a : mesh.attributes) a.values.resize(kept);
  for (Triangle& t : mesh.triangles)
    for (uint32_t& v : t) v = remap[v] - 1;
  return n - kept;
}

std::optional<DracoReference> run_draco(const Mesh& mesh, int position_bits, uint64_t vertex_count, bool quiet) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::string tmpl = (fs::temp_directory_path(ec) / "salient_rd_XXXXXX").string();
  if (ec || ::mkdtemp(tmpl.data()) == nullptr) {
    if (!quiet) note("no Draco reference: cannot create a temporary folder");
    return std::nullopt;
  }
  const fs::path dir = tmpl;
  const std::string in = (dir / "in.ply").string(), out = (dir / "out.drc").string();
  std::optional<DracoReference> reference;
  Mesh converted = mesh;
  make_draco_compatible(converted);
  if (write_file_atomic(in, write_ply(converted)).is_ok()) {
    const std::string qp = std::to_string(position_bits), cl = std::to_string(kDracoLevel);
    std::vector<std::string> argv_s = {"draco_encoder", "-i", in, "-o", out, "-qp", qp, "-cl", cl};
    std::vector<char*> argv;
    for (std::string& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
    pid_t pid = 0;
    const int spawned = posix_spawnp(&pid, "draco_encoder", &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    int wstatus = 0;
    if (spawned != 0) {
      if (!quiet) note("no Draco reference: draco_encoder is not on PATH");
    } else if (waitpid(pid, &wstatus, 0) != pid || !WIFEXITED(wstatus) || WEXITSTATUS(wstatus) != 0) {
      if (!quiet) note("no Draco reference: draco_encoder failed");
    } else {
      const uintmax_t size = fs::file_size(out, ec);
      if (!ec && size > 0) {
        reference =
            DracoReference{size, bpv(8.0 * static_cast<double>(size), vertex_count), position_bits, kDracoLevel};
      } else if (!quiet) {
        note("no Draco reference: draco_encoder wrote nothing");
      }
    }
  } else if (!quiet) {
    note("no Draco reference: cannot write its input");
  }
  fs::remove_all(dir, ec);
  return reference;
}

}  // namespace salient::cli
