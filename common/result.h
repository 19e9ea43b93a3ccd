#pragma once

#include <string>
#include <utility>
#include <variant>

#include "common/check.h"

namespace odori {

/// A diagnostic about untrusted input (a file, a frame, a row read back from disk): `where`
/// names the offending place (file, field path, line) and `message` says what is wrong with it.
struct Error {
  std::string where;
  std::string message;

  /// "where: message", or just the message when no place is known.
  [[nodiscard]] std::string ToString() const {
    return where.empty() ? message : where + ": " + message;
  }
};

/// Either a value or an Error. Used wherever input from outside the process is checked, so that
/// bad input never crosses a module boundary as an exception.
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : state_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
  Result(Error error) : state_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  [[nodiscard]] bool ok() const { return state_.index() == 0; }
  explicit operator bool() const { return ok(); }

  /// The value; a bug to call on an error.
  T& value() & {
    ODORI_CHECK_MSG(ok(), error_unchecked().ToString());
    return std::get<0>(state_);
  }
  const T& value() const& {
    ODORI_CHECK_MSG(ok(), error_unchecked().ToString());
    return std::get<0>(state_);
  }
  T&& value() && {
    ODORI_CHECK_MSG(ok(), error_unchecked().ToString());
    return std::get<0>(std::move(state_));
  }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  /// The error; a bug to call on a value.
  [[nodiscard]] const Error& error() const {
    ODORI_CHECK(!ok());
    return std::get<1>(state_);
  }

 private:
  [[nodiscard]] const Error& error_unchecked() const {
    static const Error kNone{};
    return ok() ? kNone : std::get<1>(state_);
  }
  std::variant<T, Error> state_;
};

/// Result of an operation that yields nothing but may fail.
template <>
class [[nodiscard]] Result<void> {
 public:
  Result() = default;
  Result(Error error)
      : error_(std::move(error)), failed_(true) {}  // NOLINT(google-explicit-constructor)

  [[nodiscard]] bool ok() const { return !failed_; }
  explicit operator bool() const { return ok(); }
  [[nodiscard]] const Error& error() const {
    ODORI_CHECK(failed_);
    return error_;
  }

 private:
  Error error_;
  bool failed_ = false;
};

/// Shorthand for returning an error: `return Fail(path, "bad value");`.
inline Error Fail(std::string where, std::string message) {
  return Error{std::move(where), std::move(message)};
}

}  // namespace odori

/// Evaluates a Result<...> expression and returns its Error from the enclosing function if it
/// failed.
#define ODORI_TRY(expr)                                           \
  do {                                                            \
    if (auto odori_try_result_ = (expr); !odori_try_result_.ok()) \
      return odori_try_result_.error();                           \
  } while (false)

/// Declares `lhs` as the value of a Result<...> expression, or returns its Error from the
/// enclosing function: `ODORI_ASSIGN_OR_RETURN(name, reader.String(doc, "name"));`.
// NOLINTBEGIN(bugprone-macro-parentheses): lhs is a name, pasted and declared.
#define ODORI_ASSIGN_OR_RETURN(lhs, expr)              \
  auto lhs##_result = (expr);                          \
  if (!lhs##_result.ok()) return lhs##_result.error(); \
  auto lhs = std::move(*lhs##_result)
// NOLINTEND(bugprone-macro-parentheses)
