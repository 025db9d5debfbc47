// The CLI's progress bar on stderr, redrawn in place: "encode [#######.......]  45%".
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace salient::cli {

/// Draws `label [####....] detail`, ending the line once done >= total.
void draw_progress_bar(const std::string& label, uint64_t done, uint64_t total, const std::string& detail);

/// Whether long work should show a bar: not with --quiet, and only when stderr is a terminal
/// (a log file or a pipe would fill with redrawn lines).
bool progress_wanted(bool quiet);

}  // namespace salient::cli
