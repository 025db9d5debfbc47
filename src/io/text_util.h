// Small helpers shared by the text-format readers (ASCII PLY, OFF, OBJ) and the mesh builders.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "salient/io.h"
#include "salient/mesh.h"

namespace salient::io_detail {

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

/// Parses the whole token as a double. std::from_chars is locale-independent and never reads past
/// the token; it rejects a leading '+', which text formats do write, so that is skipped first.
inline bool parse_double(std::string_view s, double* out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

/// Parses the whole token as a signed 64-bit integer (no overflow: from_chars reports it).
inline bool parse_int64(std::string_view s, int64_t* out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

inline bool parse_uint64(std::string_view s, uint64_t* out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

/// Splits a line on blanks into `out` (reused across lines to avoid an allocation per line);
/// views point into `line`.
inline void split_blanks_into(std::string_view line, std::vector<std::string_view>* out) {
  out->clear();
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    size_t j = i;
    while (j < line.size() && !is_space(line[j])) ++j;
    if (j > i) out->push_back(line.substr(i, j - i));
    i = j;
  }
}
inline std::vector<std::string_view> split_blanks(std::string_view line) {
  std::vector<std::string_view> out;
  split_blanks_into(line, &out);
  return out;
}

/// a * b, saturating at UINT64_MAX, for "is this count plausible for the bytes left" checks.
inline uint64_t mul_sat(uint64_t a, uint64_t b) {
  if (a != 0 && b > UINT64_MAX / a) return UINT64_MAX;
  return a * b;
}
inline uint64_t add_sat(uint64_t a, uint64_t b) { return b > UINT64_MAX - a ? UINT64_MAX : a + b; }

/// Fan triangulation shared by every reader: polygons are split as (v0, vi, vi+1), which keeps the
/// orientation as read; faces with fewer than three corners are dropped. Counts feed the notes.
struct FaceBuilder {
  explicit FaceBuilder(std::vector<Triangle>* triangles) : out(triangles) {}
  std::vector<Triangle>* out;
  uint64_t polygons = 0;          // faces with more than three corners
  uint64_t polygon_triangles = 0; // triangles made from them
  uint64_t skipped_small = 0;     // faces with fewer than three corners

  /// Streamed use: begin(n), then corner(i) n times. No per-face buffer, so a face claiming a
  /// huge corner count costs nothing until its indices are actually read.
  void begin(uint64_t n) {
    n_ = n;
    k_ = 0;
    if (n < 3) ++skipped_small;
    if (n > 3) ++polygons;
  }
  void corner(uint32_t v) {
    if (n_ >= 3) {
      if (k_ == 0) first_ = v;
      if (k_ >= 2) {
        out->push_back({first_, prev_, v});
        if (n_ > 3) ++polygon_triangles;
      }
      prev_ = v;
    }
    ++k_;
  }

  void add_notes(ReadReport* report) const {
    if (!report) return;
    if (polygons > 0)
      report->notes.push_back("triangulated " + std::to_string(polygons) + " polygons into " +
                              std::to_string(polygon_triangles) + " triangles");
    if (skipped_small > 0)
      report->notes.push_back("skipped " + std::to_string(skipped_small) + " faces with fewer than 3 vertices");
  }

 private:
  uint64_t n_ = 0, k_ = 0;
  uint32_t first_ = 0, prev_ = 0;
};

/// The one validation (check_mesh in src/mesh) on what a reader built: a defect found in a
/// file is corrupt data (limits stay kLimitExceeded), and the message names the format.
inline Status check_read_mesh(const Mesh& mesh, const char* format) {
  const MeshCheck c = check_mesh(mesh);
  if (c.status) return Status::ok();
  const StatusCode code =
      c.status.code() == StatusCode::kInvalidArgument ? StatusCode::kCorruptData : c.status.code();
  return {code, std::string(format) + " " + c.status.message()};
}

/// A header's vertex count against the limit every mesh is held to (MeshLimits), before the
/// reader allocates or reads anything for it.
inline Status check_claimed_vertices(uint64_t count, const char* format) {
  const uint64_t limit = MeshLimits{}.max_vertices;
  if (count <= limit) return Status::ok();
  return {StatusCode::kLimitExceeded, std::string(format) + " declares " + std::to_string(count) +
                                          " vertices, above the limit of " + std::to_string(limit)};
}

/// Text lines ended by LF, CRLF or a lone CR (old Mac and some CAD exporters): next() gives each
/// line without its end, and counts them for messages.
class LineCursor {
 public:
  explicit LineCursor(std::string_view all) : all_(all) {}
  bool next(std::string_view* line) {
    if (pos_ >= all_.size()) return false;
    const size_t end = all_.find_first_of("\r\n", pos_);
    const size_t stop = end == std::string_view::npos ? all_.size() : end;
    *line = all_.substr(pos_, stop - pos_);
    pos_ = stop == all_.size() ? stop : stop + (all_.substr(stop, 2) == "\r\n" ? 2 : 1);
    ++line_no_;
    return true;
  }
  size_t line_no() const { return line_no_; }
  size_t position() const { return pos_; }

 private:
  std::string_view all_;
  size_t pos_ = 0;
  size_t line_no_ = 0;
};

}  // namespace salient::io_detail
