#include "progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include <fmt/format.h>

namespace salient::cli {

void draw_progress_bar(const std::string& label, uint64_t done, uint64_t total, const std::string& detail) {
  constexpr uint64_t kWidth = 30;
  const uint64_t filled = total ? std::min(kWidth, kWidth * done / total) : kWidth;
  fmt::print(stderr, "\r{} [{}{}] {:<28}", label, std::string(filled, '#'), std::string(kWidth - filled, '.'), detail);
  if (done >= total) fmt::print(stderr, "\n");
  std::fflush(stderr);
}

bool progress_wanted(bool quiet) { return !quiet && ::isatty(STDERR_FILENO) == 1; }

}  // namespace salient::cli
