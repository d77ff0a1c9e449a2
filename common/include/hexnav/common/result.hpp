#pragma once

#include <cassert>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace hexnav {

// hexnav's one error style (docs/architecture.md#errors): an expected failure -- bad input, a
// missing or unreadable file, credentials that do not check, a request that does not fit the
// state -- is returned as a Result carrying an Error: its kind, where and what. Exceptions are
// left to the process edges (a main's one catch) and to bugs (asserts).

// What kind of failure an Error is, for the code that handles it (the message is for people).
enum class ErrorKind : std::uint8_t {
  invalid_argument,  // a value, field or option that is not acceptable (the default)
  out_of_range,      // a number outside its parameter's range
  parse,             // text that is not in its format (YAML, JSON, a plan file)
  not_found,         // a file, directory, name or table that does not exist
  io,                // reading, writing, creating or starting failed
  security,          // credentials missing, malformed, expired, open to others or refused
  precondition,      // the request does not fit the current state (the flight has ended)
  unavailable,       // a DDS entity or a network endpoint could not be made
  internal,          // a library failed in a way no input explains
};

constexpr const char* kind_name(ErrorKind k) {
  switch (k) {
    case ErrorKind::invalid_argument: return "invalid_argument";
    case ErrorKind::out_of_range: return "out_of_range";
    case ErrorKind::parse: return "parse";
    case ErrorKind::not_found: return "not_found";
    case ErrorKind::io: return "io";
    case ErrorKind::security: return "security";
    case ErrorKind::precondition: return "precondition";
    case ErrorKind::unavailable: return "unavailable";
    case ErrorKind::internal: return "internal";
  }
  return "?";
}

// What went wrong, for a person: `where` names the place (a file and line, a field, a flag),
// `what` says what is wrong with it. Formatted "where: what" (the kind is not printed: it is
// for the code). Error{where, what} is an invalid_argument.
struct Error {
  std::string where;
  std::string what;
  ErrorKind kind = ErrorKind::invalid_argument;

  std::string to_string() const { return where.empty() ? what : where + ": " + what; }
  // The same error one level out: `outer` is prefixed to the message, "outer: where: what".
  Error within(std::string_view outer) const {
    return Error{std::string(outer), to_string(), kind};
  }
};

// An Error for code that must not allocate (the executive's loop once running): the message
// is a static string. to_error() makes it an Error outside the loop.
struct StaticError {
  ErrorKind kind = ErrorKind::invalid_argument;
  const char* what = "";

  Error to_error(std::string where = {}) const { return Error{std::move(where), what, kind}; }
};

// A value or the Error that prevented it (C++20 has no std::expected). Used at input
// boundaries: parsing, validation, requests. Bugs are asserts, not Results.
template <typename T, typename E = Error>
class Result {
 public:
  Result(T value) : v_(std::move(value)) {}          // NOLINT(google-explicit-constructor)
  Result(E error) : v_(std::move(error)) {}          // NOLINT(google-explicit-constructor)

  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }

  T& value() & { return std::get<0>(v_); }
  const T& value() const& { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  const E& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, E> v_;
};

// An operation that returns nothing: ok, or the Error. `return {};` is success. Read with
// ok() only: there is deliberately no operator bool, so code written for the old
// optional-message style (`if (auto bad = validate())`, true meaning failure) cannot compile
// with the opposite meaning.
template <typename E>
class [[nodiscard]] Result<void, E> {
 public:
  Result() = default;
  Result(E error) : error_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return !error_.has_value(); }
  const E& error() const {
    assert(!ok());
    return *error_;
  }

 private:
  std::optional<E> error_;
};

// The message of a failed Result, "" when it succeeded (for logs and tests).
template <typename T>
std::string error_text(const Result<T>& r) {
  return r.ok() ? std::string() : r.error().to_string();
}

}  // namespace hexnav
