// Small helpers the subcommands share (commands.cpp, info.cpp, draco.cpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "salient/stream_info.h"

namespace salient::cli {

// Bits per vertex, always over the vertices of the full mesh (README, "Bits per vertex").
inline double bpv(double bits, uint64_t vertices) { return vertices ? bits / static_cast<double>(vertices) : 0.0; }

inline double part_bits(const CostReport& cost, CostPart part) { return cost.bits[static_cast<size_t>(part)]; }

inline void note(const std::string& text) { fmt::print(stderr, "note: {}\n", text); }

inline std::string join(const std::vector<std::string>& items, const char* separator = ", ") {
  std::string s;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i > 0) s += separator;
    s += items[i];
  }
  return s;
}

}  // namespace salient::cli
