#pragma once

#include <string>
#include <utility>
#include <variant>

namespace hexnav {

// What went wrong with an input, for a person: `where` names the place (a file and line, a
// field), `what` says what is wrong with it. Formatted "where: what".
struct Error {
  std::string where;
  std::string what;

  std::string to_string() const { return where.empty() ? what : where + ": " + what; }
};

// A value or the Error that prevented it (C++20 has no std::expected). Used at input
// boundaries: parsing, validation, requests. Bugs are asserts, not Results.
template <typename T>
class Result {
 public:
  Result(T value) : v_(std::move(value)) {}          // NOLINT(google-explicit-constructor)
  Result(Error error) : v_(std::move(error)) {}      // NOLINT(google-explicit-constructor)

  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }

  T& value() & { return std::get<0>(v_); }
  const T& value() const& { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  const Error& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

}  // namespace hexnav
