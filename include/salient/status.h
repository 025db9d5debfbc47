// One error model for the whole library (docs/style.md, "One error model").
// The decoder path never throws: every failure is a Status with a closed code.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <variant>

namespace salient {

enum class StatusCode : uint8_t {
  kOk = 0,
  kInvalidArgument,     // caller passed something meaningless (bad option, bad mesh)
  kCorruptData,         // input bytes contradict the format
  kTruncated,           // input ends before a required part (a header, a file body)
  kUnsupportedVersion,  // stream written by a newer, incompatible format version
  kLimitExceeded,       // a count or size above the limits we accept before allocating
  kIo,                  // the file system said no
  kInternal,            // a bug of ours (an encoder self-check failed); never caused by input
};

/// Exit code of the CLI for a status code: distinct and non-zero for every failure.
int exit_code_for(StatusCode code);
const char* status_code_name(StatusCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message, int64_t byte_offset = -1)
      : code_(code), message_(std::move(message)), byte_offset_(byte_offset) {}

  static Status ok() { return {}; }
  bool is_ok() const { return code_ == StatusCode::kOk; }
  explicit operator bool() const { return is_ok(); }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  /// For decode errors: the byte offset in the input where the problem was seen, else -1.
  int64_t byte_offset() const { return byte_offset_; }
  /// One line: "<code name>: <message>[ at byte N]".
  std::string to_string() const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
  int64_t byte_offset_ = -1;
};

/// A value or the Status that explains why there is none.
template <typename T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : v_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  Expected(Status status) : v_(std::move(status)) {}  // NOLINT(google-explicit-constructor)

  bool has_value() const { return v_.index() == 0; }
  explicit operator bool() const { return has_value(); }
  T& value() & { return std::get<0>(v_); }
  const T& value() const& { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  /// The error; only meaningful when !has_value().
  const Status& status() const { return std::get<1>(v_); }

 private:
  std::variant<T, Status> v_;
};

}  // namespace salient

/// Propagate a failed Status to the caller.
#define SALIENT_RETURN_IF_ERROR(expr)           \
  do {                                          \
    ::salient::Status salient_status_ = (expr); \
    if (!salient_status_.is_ok()) return salient_status_; \
  } while (0)
