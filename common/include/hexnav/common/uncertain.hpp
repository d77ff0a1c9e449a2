#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "hexnav/common/result.hpp"

namespace hexnav {

// Uncertain distributions of Liu's uncertainty theory, used for the threat cost per km of a
// threat zone. The paper (eq. 5-6) takes the expected value E = integral_0^1 Phi^-1(a) da.
enum class DistKind : std::uint8_t { linear, zigzag, normal, lognormal, constant };

std::string_view to_string(DistKind kind);
// Parses "linear" | "zigzag" | "normal" | "lognormal" | "constant".
std::optional<DistKind> dist_kind_from_string(std::string_view name);

class UncertainDistribution {
 public:
  // Validates the parameters (docs/scenarios.md):
  //   linear [a, b] a <= b; zigzag [a, b, c] a <= b <= c; normal [e, sigma] sigma > 0;
  //   lognormal [e, sigma] 0 < sigma < pi/sqrt(3); constant [x]; all finite, E >= 0.
  static Result<UncertainDistribution> make(DistKind kind, std::span<const double> params);
  static UncertainDistribution constant(double x);

  DistKind kind() const { return kind_; }
  std::span<const double> params() const { return {params_.data(), static_cast<std::size_t>(count_)}; }

  // Phi(x): the uncertainty distribution, in [0, 1], non-decreasing.
  double cdf(double x) const;
  // Phi^-1(alpha) for alpha in (0, 1); the inverse of cdf where it is strictly increasing.
  double inverse(double alpha) const;
  // E = integral_0^1 Phi^-1(alpha) d alpha, in closed form (docs/model.md).
  double expected_value() const { return expected_; }

 private:
  UncertainDistribution(DistKind kind, std::array<double, 3> params, int count);
  DistKind kind_;
  std::array<double, 3> params_;
  int count_;
  double expected_;
};

}  // namespace hexnav
