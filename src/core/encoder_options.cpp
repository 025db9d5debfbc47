// The encoder-only option types of include/salient/params.h: linked into salient::encoder,
// never into the decoder (docs/style.md, "Encoder / decoder / shared").
#include "salient/params.h"

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

namespace salient {

Expected<std::vector<DriveTerm>> parse_drive(const std::string& spec) {
  std::vector<DriveTerm> out;
  size_t start = 0;
  while (start <= spec.size()) {
    const size_t comma = spec.find(',', start);
    std::string item = spec.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    start = comma == std::string::npos ? spec.size() + 1 : comma + 1;
    if (item.empty()) continue;
    DriveTerm t;
    if (const size_t eq = item.find('='); eq != std::string::npos) {
      char* end = nullptr;
      t.weight = std::strtod(item.c_str() + eq + 1, &end);
      if (end == item.c_str() + eq + 1 || *end != 0 || !(t.weight > 0) || !std::isfinite(t.weight))
        return Status(StatusCode::kInvalidArgument, "drive weight must be a positive finite number in '" + item + "'");
      item.resize(eq);
    }
    if (item == "color" || item == "colour") {
      t.kind = DriveTerm::Kind::kColor;
    } else if (item == "normal") {
      t.kind = DriveTerm::Kind::kNormal;
    } else if (item.rfind("scalar:", 0) == 0 && item.size() > 7) {
      t.kind = DriveTerm::Kind::kScalar;
      t.name = item.substr(7);
    } else if (item == "curvature") {
      t.kind = DriveTerm::Kind::kCurvature;
    } else {
      return Status(StatusCode::kInvalidArgument, "unknown drive '" + item +
                                                      "' (known: color, normal, scalar:NAME, curvature, each with an "
                                                      "optional =WEIGHT)");
    }
    out.push_back(t);
  }
  return out;
}

Status EncoderOptions::validate() const {
  if (!(saliency_threshold >= 0)) return {StatusCode::kInvalidArgument, "the saliency threshold must be >= 0"};
  return Status::ok();
}

}  // namespace salient
