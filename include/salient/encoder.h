// Encoding a mesh into a progressive .spm stream.
#pragma once

#include <cstdint>
#include <vector>

#include "salient/mesh.h"
#include "salient/params.h"
#include "salient/status.h"
#include "salient/stream_info.h"

namespace salient {

struct EncodeResult {
  std::vector<uint8_t> bytes;   // the whole stream, header included
  uint64_t event_count = 0;     // splits written
  CostReport cost;              // information content of each part
  uint64_t dropped_triangles = 0;  // faces with a repeated vertex index, or exact duplicates
  // SplitMode::kData: whether cells could take data-driven cuts (in cells of at least 1 /
  // data_share of the vertices, the header's), or the stream has the data order alone (an
  // infinite saliency threshold, which EncoderOptions::choose_data_cuts may have chosen).
  bool data_cuts = false;
  bool data_cuts_chosen = false;  // the encoder chose them (EncoderOptions::choose_data_cuts)
};

/// Encodes `mesh` (validated first). The full stream decodes to the quantized input exactly.
Expected<EncodeResult> encode(const Mesh& mesh, const StreamParams& params, const EncoderOptions& options = {});

}  // namespace salient
