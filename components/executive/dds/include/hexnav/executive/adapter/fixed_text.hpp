#pragma once

// Text built in a fixed buffer, for messages composed inside the real-time loop (last_error):
// no allocation, no locale, no printf. Truncates silently at N - 1 characters.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace hexnav::executive::adapter {

template <std::size_t N>
class FixedText {
  static_assert(N >= 2);

 public:
  FixedText() { buf_[0] = '\0'; }

  void clear() noexcept {
    len_ = 0;
    buf_[0] = '\0';
  }
  FixedText& add(std::string_view s) noexcept {
    for (char c : s) put(c);
    return *this;
  }
  FixedText& add(const char* s) noexcept { return s != nullptr ? add(std::string_view(s)) : *this; }
  FixedText& add_uint(std::uint64_t v) noexcept {
    char digits[20];
    int n = 0;
    do {
      digits[n++] = static_cast<char>('0' + v % 10);
      v /= 10;
    } while (v != 0);
    while (n > 0) put(digits[--n]);
    return *this;
  }
  FixedText& add_int(std::int64_t v) noexcept {
    if (v < 0) {
      put('-');
      return add_uint(static_cast<std::uint64_t>(-(v + 1)) + 1U);
    }
    return add_uint(static_cast<std::uint64_t>(v));
  }
  // A number as a person reads it: up to `decimals` decimals, trailing zeros dropped; nan, inf,
  // -inf spelled out; magnitudes of 1e15 and more as "1e15+" (the value is wrong anyway).
  FixedText& add_number(double v, int decimals = 3) noexcept {
    if (std::isnan(v)) return add("nan");
    if (std::isinf(v)) return add(v > 0 ? "inf" : "-inf");
    if (v < 0) {
      put('-');
      v = -v;
    }
    if (v >= 1e15) return add("1e15+");
    std::uint64_t scale = 1;
    for (int i = 0; i < decimals; ++i) scale *= 10;
    const auto fixed = static_cast<std::uint64_t>(std::llround(v * static_cast<double>(scale)));
    add_uint(fixed / scale);
    std::uint64_t frac = fixed % scale;
    if (frac == 0) return *this;
    put('.');
    for (std::uint64_t d = scale / 10; d > 0 && frac > 0; d /= 10) {
      put(static_cast<char>('0' + frac / d));
      frac %= d;
    }
    return *this;
  }

  const char* c_str() const noexcept { return buf_; }
  std::string_view view() const noexcept { return {buf_, len_}; }
  std::size_t size() const noexcept { return len_; }
  bool empty() const noexcept { return len_ == 0; }

 private:
  void put(char c) noexcept {
    if (len_ + 1 >= N) return;
    buf_[len_++] = c;
    buf_[len_] = '\0';
  }

  char buf_[N];
  std::size_t len_ = 0;
};

// The service's error texts: fits ExecutiveStatus.last_error (string<255>).
using ErrorText = FixedText<256>;

}  // namespace hexnav::executive::adapter
