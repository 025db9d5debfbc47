#include "salient/status.h"

namespace salient {

int exit_code_for(StatusCode code) {
  // Exit code 1 is left to CLI11 for command-line usage errors.
  switch (code) {
    case StatusCode::kOk: return 0;
    case StatusCode::kInvalidArgument: return 2;
    case StatusCode::kCorruptData: return 3;
    case StatusCode::kTruncated: return 4;
    case StatusCode::kUnsupportedVersion: return 5;
    case StatusCode::kLimitExceeded: return 6;
    case StatusCode::kIo: return 7;
    case StatusCode::kInternal: return 8;
  }
  return 8;
}

const char* status_code_name(StatusCode code) {
  switch (code) {
    case StatusCode::kOk: return "ok";
    case StatusCode::kInvalidArgument: return "invalid argument";
    case StatusCode::kCorruptData: return "corrupt data";
    case StatusCode::kTruncated: return "truncated";
    case StatusCode::kUnsupportedVersion: return "unsupported version";
    case StatusCode::kLimitExceeded: return "limit exceeded";
    case StatusCode::kIo: return "i/o error";
    case StatusCode::kInternal: return "internal error";
  }
  return "unknown";
}

std::string Status::to_string() const {
  std::string s = status_code_name(code_);
  if (!message_.empty()) s += ": " + message_;
  if (byte_offset_ >= 0) s += " at byte " + std::to_string(byte_offset_);
  return s;
}

}  // namespace salient
