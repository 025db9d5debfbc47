// A file written atomically, block by block: the bytes go to a temporary file in the target's
// folder, which replaces the target (rename) only when commit() succeeds. Until then, and on
// every failure, the target stays as it was and the temporary file is removed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "salient/status.h"

namespace salient {

class AtomicFile {
 public:
  AtomicFile() = default;
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  /// Removes the temporary file unless commit() succeeded.
  ~AtomicFile();

  /// Creates the temporary file for `path`.
  Status open(const std::string& path);
  /// Appends bytes; requires a successful open().
  Status write(std::span<const uint8_t> bytes);
  /// Flushes the bytes to the disk and renames the temporary file onto the target.
  Status commit();

 private:
  Status fail(const char* what);

  std::string path_, tmp_;
  int fd_ = -1;
  bool committed_ = false;
};

}  // namespace salient
