#include "attribute_select.h"

#include <algorithm>
#include <string>
#include <vector>

#include "io/mesh_writers.h"

namespace salient::cli {
namespace {

// Whether `spec` (an attribute name or a Draco group) names attribute `index`. The groups are the
// writers' roles (io/mesh_writers.h): the colour and normal triples the property coder claims.
bool names(const std::string& spec, const std::vector<VertexAttribute>& attributes, const io::AttributeRoles& roles,
           int index) {
  auto in = [index](const auto& group) { return std::find(group.begin(), group.end(), index) != group.end(); };
  if (spec == "NORMAL") return in(roles.normal);
  if (spec == "COLOR") return in(roles.color);
  if (spec == "GENERIC") return in(roles.others);
  return spec == attributes[static_cast<size_t>(index)].name;
}

}  // namespace

Expected<std::vector<std::string>> select_attributes(Mesh& mesh, const std::vector<std::string>& skip,
                                                     const std::vector<std::string>& keep) {
  if (!skip.empty() && !keep.empty())
    return Status(StatusCode::kInvalidArgument, "--skip and --keep exclude each other");
  const std::vector<std::string>& specs = skip.empty() ? keep : skip;
  const io::AttributeRoles roles = io::attribute_roles(mesh.attributes);
  const int count = static_cast<int>(mesh.attributes.size());
  auto listed = [&](const std::string& s, int i) { return names(s, mesh.attributes, roles, i); };
  for (const std::string& s : specs) {
    bool matched = false;
    for (int i = 0; i < count; ++i) matched |= listed(s, i);
    if (!matched)
      return Status(StatusCode::kInvalidArgument,
                    "--" + std::string(skip.empty() ? "keep" : "skip") + " " + s + ": the input has no such attribute");
  }
  std::vector<std::string> removed;
  std::vector<VertexAttribute> kept;
  for (int i = 0; i < count; ++i) {
    const bool named = std::any_of(specs.begin(), specs.end(), [&](const std::string& s) { return listed(s, i); });
    VertexAttribute& a = mesh.attributes[static_cast<size_t>(i)];
    if (!specs.empty() && (skip.empty() ? !named : named)) {
      removed.push_back(a.name);
    } else {
      kept.push_back(std::move(a));
    }
  }
  mesh.attributes = std::move(kept);
  return removed;
}

}  // namespace salient::cli
