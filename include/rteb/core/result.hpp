#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace rteb {

/// The outcome of an operation that can fail for reasons outside the caller's control (a bad
/// file, bad input data): either a value or a human-readable error message. Failures are values,
/// never exceptions; reading `value()` of a failed result is a programmer error and throws
/// `std::logic_error`.
template <typename T>
class Result {
 public:
  /// A successful result holding `value`.
  static Result Ok(T value) { return Result(std::move(value), std::string()); }
  /// A failed result; `message` says what went wrong (it should name the input and the problem).
  static Result Error(std::string message) { return Result(std::nullopt, std::move(message)); }

  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }

  const T& value() const& { return Checked(); }
  T& value() & { return Checked(); }
  T&& value() && { return std::move(Checked()); }
  /// Empty when ok().
  const std::string& error() const { return error_; }

 private:
  Result(std::optional<T> value, std::string error) : value_(std::move(value)), error_(std::move(error)) {}
  T& Checked() const {
    if (!value_) throw std::logic_error("rteb::Result::value() called on an error: " + error_);
    return const_cast<T&>(*value_);
  }

  std::optional<T> value_;
  std::string error_;
};

/// A success/failure outcome without a value.
class Status {
 public:
  static Status Ok() { return Status(std::string(), true); }
  static Status Error(std::string message) { return Status(std::move(message), false); }

  bool ok() const { return ok_; }
  explicit operator bool() const { return ok_; }
  /// Empty when ok().
  const std::string& message() const { return message_; }

 private:
  Status(std::string message, bool ok) : message_(std::move(message)), ok_(ok) {}
  std::string message_;
  bool ok_;
};

}  // namespace rteb
