#include "salient/params.h"

#include <string>

#include "bitstream/header.h"
#include "salient/stream_info.h"

namespace salient {

const char* split_mode_name(SplitMode mode) {
  switch (mode) {
    case SplitMode::kMiddle: return "middle";
  }
  return "unknown";
}

Expected<SplitMode> parse_split_mode(const std::string& name) {
  if (name == "middle") return SplitMode::kMiddle;
  return Status(StatusCode::kInvalidArgument, "unknown split mode '" + name + "' (known: middle)");
}

Status StreamParams::validate() const {
  if (position_bits < 1 || position_bits > bitstream::kMaxPositionBits)
    return {StatusCode::kInvalidArgument,
            "position bits must be in [1, " + std::to_string(bitstream::kMaxPositionBits) + "], got " +
                std::to_string(position_bits)};
  return Status::ok();
}

const char* cost_part_name(CostPart part) {
  switch (part) {
    case CostPart::kGeometry: return "geometry";
    case CostPart::kConnectivity: return "connectivity";
    case CostPart::kOrientation: return "orientation";
    case CostPart::kCount: break;
  }
  return "unknown";
}

}  // namespace salient
