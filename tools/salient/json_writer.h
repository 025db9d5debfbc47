// A flat JSON object printer for the CLI's --json output: one "key": value pair per line, in
// insertion order, so that shell scripts can read a field with sed as well as with jq.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>

namespace salient::cli {

class JsonObject {
 public:
  void add(std::string_view key, std::string_view value) { add_raw(key, quote(value)); }
  void add(std::string_view key, const char* value) { add_raw(key, quote(value)); }
  void add(std::string_view key, bool value) { add_raw(key, value ? "true" : "false"); }
  void add(std::string_view key, uint64_t value) { add_raw(key, fmt::format("{}", value)); }
  void add(std::string_view key, int64_t value) { add_raw(key, fmt::format("{}", value)); }
  void add(std::string_view key, int value) { add_raw(key, fmt::format("{}", value)); }
  void add(std::string_view key, unsigned value) { add_raw(key, fmt::format("{}", value)); }
  // Non-finite numbers have no JSON spelling; they become null.
  void add(std::string_view key, double value) { add_raw(key, number(value)); }
  void add_array(std::string_view key, const std::vector<double>& values) {
    std::string s = "[";
    for (size_t i = 0; i < values.size(); ++i) s += (i ? ", " : "") + number(values[i]);
    add_raw(key, s + "]");
  }

  std::string str() const {
    std::string s = "{\n";
    for (size_t i = 0; i < fields_.size(); ++i) {
      s += fmt::format("  {}: {}{}\n", quote(fields_[i].first), fields_[i].second,
                       i + 1 < fields_.size() ? "," : "");
    }
    return s + "}\n";
  }

 private:
  void add_raw(std::string_view key, std::string value) { fields_.emplace_back(std::string(key), std::move(value)); }

  static std::string number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "null"; }

  static std::string quote(std::string_view s) {
    std::string out = "\"";
    for (char c : s) {
      switch (c) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\n': out += "\\n"; break;
        case '\r': out += "\\r"; break;
        case '\t': out += "\\t"; break;
        default:
          if (static_cast<unsigned char>(c) < 0x20) {
            out += fmt::format("\\u{:04x}", static_cast<unsigned>(c));
          } else {
            out += c;
          }
      }
    }
    return out + "\"";
  }

  std::vector<std::pair<std::string, std::string>> fields_;
};

}  // namespace salient::cli
