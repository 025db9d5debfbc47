// `--json` output of the CLI: one object, keys in insertion order, each scalar on its own line
// (bench/common.sh reads them line by line). nlohmann-json does escaping and number formatting.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace salient::cli {

class JsonObject {
 public:
  template <typename T>
  void add(std::string_view key, const T& value) {
    json_[std::string(key)] = value;
  }
  void add_array(std::string_view key, const std::vector<double>& values) { json_[std::string(key)] = values; }
  std::string str() const { return json_.dump(2) + "\n"; }

 private:
  nlohmann::ordered_json json_ = nlohmann::ordered_json::object();
};

}  // namespace salient::cli
