// Helpers for the io tests: byte buffers from text, a binary PLY body builder, temp files.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "salient/io.h"

namespace salient::test {

inline std::vector<uint8_t> bytes_of(const std::string& s) { return {s.begin(), s.end()}; }

/// Appends values in a chosen byte order, to write binary PLY bodies by hand.
struct BinBody {
  bool big_endian = false;
  std::vector<uint8_t> bytes;
  template <typename T>
  BinBody& put(T v) {
    uint8_t b[sizeof(T)];
    std::memcpy(b, &v, sizeof v);
    if (big_endian != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof b);
    bytes.insert(bytes.end(), b, b + sizeof b);
    return *this;
  }
};

inline std::vector<uint8_t> concat(const std::string& header, const std::vector<uint8_t>& body) {
  std::vector<uint8_t> out = bytes_of(header);
  out.insert(out.end(), body.begin(), body.end());
  return out;
}

/// A file under gtest's temp folder, removed when the test ends.
class TempFile {
 public:
  TempFile(const std::string& name, const std::string& content) {
    path_ = ::testing::TempDir() + "salient_io_" + std::to_string(::getpid()) + "_" + name;
    std::ofstream(path_, std::ios::binary) << content;
  }
  ~TempFile() { std::filesystem::remove(path_); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

inline bool has_note(const ReadReport& r, const std::string& part) {
  for (const auto& n : r.notes)
    if (n.find(part) != std::string::npos) return true;
  return false;
}

}  // namespace salient::test
