#pragma once
// Status: the result of an operation that can fail for reasons outside the
// programmer's control (bad file, bad config, numerical failure). Programmer
// errors use CHECK instead. Messages name the file, key, line or byte offset.
#include <stdexcept>
#include <string>
#include <utility>

namespace evtrack {

class Status {
 public:
  Status() = default;  // OK
  static Status Ok() { return Status(); }
  static Status Error(std::string message) { return Status(std::move(message)); }
  bool ok() const { return ok_; }
  const std::string& message() const { return message_; }
  explicit operator bool() const { return ok_; }

 private:
  explicit Status(std::string message) : ok_(false), message_(std::move(message)) {}
  bool ok_ = true;
  std::string message_;
};

// Thrown only at boundaries (file/config parsing); apps catch it, print
// what() and exit non-zero.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

// Converts a failed Status into an Error (for code paths that throw).
inline void ThrowIfError(const Status& s) {
  if (!s.ok()) throw Error(s.message());
}

}  // namespace evtrack

#define EVTRACK_RETURN_IF_ERROR(expr) \
  do {                                \
    ::evtrack::Status _st = (expr);   \
    if (!_st.ok()) return _st;        \
  } while (0)
