// read_mesh: picks the reader by extension, and by content when the extension is unknown or
// contradicted by an unmistakable signature (a 'ply' first line, an OFF keyword, a VTK header).
#include <algorithm>
#include <cctype>
#include <string>
#include <string_view>

#include "io/text_util.h"
#include "salient/io.h"

namespace salient {
namespace {

enum class Format : uint8_t { kUnknown, kPly, kOff, kObj, kVtk, kVtp };

const char* format_name(Format f) {
  switch (f) {
    case Format::kPly: return "PLY";
    case Format::kOff: return "OFF";
    case Format::kObj: return "OBJ";
    case Format::kVtk: return "VTK";
    case Format::kVtp: return "VTP";
    case Format::kUnknown: break;
  }
  return "unknown";
}

Format from_extension(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return Format::kUnknown;
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == "ply") return Format::kPly;
  if (ext == "off") return Format::kOff;
  if (ext == "obj") return Format::kObj;
  if (ext == "vtk") return Format::kVtk;
  if (ext == "vtp") return Format::kVtp;
  return Format::kUnknown;
}

// Looks at the first non-comment lines only (at most 64 KiB), so sniffing stays cheap.
Format from_content(const std::vector<uint8_t>& bytes) {
  const std::string_view all(reinterpret_cast<const char*>(bytes.data()), std::min<size_t>(bytes.size(), 1 << 16));
  if (all.substr(0, 4) == "ply\n" || all.substr(0, 4) == "ply\r") return Format::kPly;
  // Legacy VTK's first line is fixed; XML VTK's root element comes after at most a declaration
  // and comments, so its tag near the start is evidence enough.
  if (all.substr(0, 15) == "# vtk DataFile ") return Format::kVtk;
  if (all.substr(0, 1) == "<" && all.substr(0, 4096).find("<VTKFile") != std::string_view::npos) return Format::kVtp;
  io_detail::LineCursor lines(all);
  std::string_view line;
  bool first = true;
  while (lines.next(&line)) {
    line = line.substr(0, line.find('#'));
    const auto tok = io_detail::split_blanks(line);
    if (tok.empty()) continue;
    if (first && tok[0].size() >= 3 && tok[0].substr(tok[0].size() - 3) == "OFF") return Format::kOff;
    first = false;
    // OBJ has no signature: a vertex or face statement is the best evidence.
    if ((tok[0] == "v" || tok[0] == "f") && tok.size() >= 4) return Format::kObj;
  }
  return Format::kUnknown;
}

}  // namespace

Expected<Mesh> read_mesh(const std::string& path, ReadReport* report) {
  auto bytes = read_file(path);
  if (!bytes) return bytes.status();
  if (bytes->empty()) return Status(StatusCode::kTruncated, "'" + path + "' is empty");

  const Format by_ext = from_extension(path);
  const Format by_content = from_content(*bytes);
  Format f = by_ext;
  if (by_ext == Format::kUnknown) {
    f = by_content;
  } else if (by_content != Format::kUnknown && by_content != Format::kObj && by_content != by_ext) {
    f = by_content;
    if (report)
      report->notes.push_back(std::string("'") + path + "' has a " + format_name(by_ext) + " extension but " +
                              format_name(by_content) + " content; read as " + format_name(by_content));
  }

  Expected<Mesh> mesh = Status(StatusCode::kCorruptData, "'" + path + "' is not a PLY, OFF, OBJ, VTK or VTP file");
  switch (f) {
    case Format::kPly: mesh = read_ply(*bytes, report); break;
    case Format::kOff: mesh = read_off(*bytes, report); break;
    case Format::kObj: mesh = read_obj_bytes(*bytes, report); break;
    case Format::kVtk: mesh = read_vtk(*bytes, report); break;
    case Format::kVtp: mesh = read_vtp(*bytes, report); break;
    case Format::kUnknown: return mesh.status();
  }
  if (!mesh) {
    const Status& s = mesh.status();
    return Status(s.code(), "'" + path + "': " + s.message(), s.byte_offset());
  }
  return mesh;
}

}  // namespace salient
