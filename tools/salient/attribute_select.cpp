#include "attribute_select.h"

#include <algorithm>
#include <string>
#include <vector>

namespace salient::cli {
namespace {

enum class Group { kNormal, kColor, kGeneric };

Group group_of(const std::string& name) {
  for (const char* n : {"nx", "ny", "nz", "normal_x", "normal_y", "normal_z"})
    if (name == n) return Group::kNormal;
  for (const char* c : {"red", "green", "blue", "alpha", "r", "g", "b", "a", "diffuse_red", "diffuse_green",
                        "diffuse_blue", "diffuse_alpha"})
    if (name == c) return Group::kColor;
  return Group::kGeneric;
}

// Whether `spec` (an attribute name or a Draco group) names the attribute `name`.
bool names(const std::string& spec, const std::string& name) {
  if (spec == "NORMAL") return group_of(name) == Group::kNormal;
  if (spec == "COLOR") return group_of(name) == Group::kColor;
  if (spec == "GENERIC") return group_of(name) == Group::kGeneric;
  return spec == name;
}

}  // namespace

Expected<std::vector<std::string>> select_attributes(Mesh& mesh, const std::vector<std::string>& skip,
                                                     const std::vector<std::string>& keep) {
  if (!skip.empty() && !keep.empty())
    return Status(StatusCode::kInvalidArgument, "--skip and --keep exclude each other");
  const std::vector<std::string>& specs = skip.empty() ? keep : skip;
  for (const std::string& s : specs) {
    const bool matched = std::any_of(mesh.attributes.begin(), mesh.attributes.end(),
                                     [&](const VertexAttribute& a) { return names(s, a.name); });
    if (!matched)
      return Status(StatusCode::kInvalidArgument,
                    "--" + std::string(skip.empty() ? "keep" : "skip") + " " + s + ": the input has no such attribute");
  }
  std::vector<std::string> removed;
  std::vector<VertexAttribute> kept;
  for (VertexAttribute& a : mesh.attributes) {
    const bool listed = std::any_of(specs.begin(), specs.end(), [&](const std::string& s) { return names(s, a.name); });
    const bool remove = !specs.empty() && (skip.empty() ? !listed : listed);
    if (remove) {
      removed.push_back(a.name);
    } else {
      kept.push_back(std::move(a));
    }
  }
  mesh.attributes = std::move(kept);
  return removed;
}

}  // namespace salient::cli
