// Error policy for the whole library (see docs/decisions.md, "Errors"):
//  - CHECK (glog) for broken invariants, i.e. programmer errors;
//  - Status / StatusOr for bad data and bad configuration. The message says what went
//    wrong, where (file, topic, key, frame) and what to do about it. Apps print it and exit 1.
#pragma once

#include <glog/logging.h>

#include <optional>
#include <string>
#include <utility>

namespace roughlabel {

class Status {
 public:
  Status() = default;  // OK
  static Status Ok() { return Status(); }
  static Status Error(std::string message) { return Status(std::move(message), true); }

  bool ok() const { return !is_error_; }
  const std::string& message() const { return message_; }

  // Prefixes context ("reading rig.yaml: ...") to an error; no-op on OK.
  Status WithContext(const std::string& context) const {
    if (ok()) return *this;
    return Error(context + ": " + message_);
  }

 private:
  Status(std::string message, bool is_error) : message_(std::move(message)), is_error_(is_error) {}
  std::string message_;
  bool is_error_ = false;
};

// A value or an error Status. Accessing value() of an error is a programmer error (CHECK).
template <typename T>
class StatusOr {
 public:
  StatusOr(T value) : value_(std::move(value)) {}         // NOLINT: implicit by design
  StatusOr(Status status) : status_(std::move(status)) {  // NOLINT
    CHECK(!status_.ok()) << "StatusOr constructed from an OK Status without a value";
  }

  bool ok() const { return status_.ok(); }
  const Status& status() const { return status_; }

  const T& value() const& {
    CHECK(ok()) << "value() of an error: " << status_.message();
    return *value_;
  }
  T& value() & {
    CHECK(ok()) << "value() of an error: " << status_.message();
    return *value_;
  }
  T&& value() && {
    CHECK(ok()) << "value() of an error: " << status_.message();
    return std::move(*value_);
  }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

 private:
  Status status_;
  std::optional<T> value_;
};

}  // namespace roughlabel

// Returns early from a function returning Status or StatusOr<T> when `expr` is an error.
#define ROUGHLABEL_RETURN_IF_ERROR(expr)            \
  do {                                              \
    const ::roughlabel::Status _rl_status = (expr); \
    if (!_rl_status.ok()) return _rl_status;        \
  } while (0)

#define ROUGHLABEL_CONCAT_INNER(a, b) a##b
#define ROUGHLABEL_CONCAT(a, b) ROUGHLABEL_CONCAT_INNER(a, b)
#define ROUGHLABEL_ASSIGN_OR_RETURN_IMPL(tmp, lhs, expr) \
  auto tmp = (expr);                                     \
  if (!tmp.ok()) return tmp.status();                    \
  lhs = std::move(tmp).value()
// `ROUGHLABEL_ASSIGN_OR_RETURN(auto x, MakeX());`
#define ROUGHLABEL_ASSIGN_OR_RETURN(lhs, expr) \
  ROUGHLABEL_ASSIGN_OR_RETURN_IMPL(ROUGHLABEL_CONCAT(_rl_statusor_, __LINE__), lhs, expr)
