#include "hexnav/common/uncertain.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <sstream>

namespace hexnav {
namespace {

constexpr double kSqrt3 = std::numbers::sqrt3;
constexpr double kPi = std::numbers::pi;

// Liu's normal uncertainty distribution has the logistic shape
// Phi(x) = 1 / (1 + exp(pi (e - x) / (sqrt(3) sigma))).
double logistic_cdf(double x, double e, double sigma) {
  return 1.0 / (1.0 + std::exp(kPi * (e - x) / (kSqrt3 * sigma)));
}
double logistic_inverse(double alpha, double e, double sigma) {
  return e + sigma * kSqrt3 / kPi * std::log(alpha / (1.0 - alpha));
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

int expected_param_count(DistKind kind) {
  switch (kind) {
    case DistKind::linear: return 2;
    case DistKind::zigzag: return 3;
    case DistKind::normal: return 2;
    case DistKind::lognormal: return 2;
    case DistKind::constant: return 1;
  }
  return 0;
}

}  // namespace

std::string_view to_string(DistKind kind) {
  switch (kind) {
    case DistKind::linear: return "linear";
    case DistKind::zigzag: return "zigzag";
    case DistKind::normal: return "normal";
    case DistKind::lognormal: return "lognormal";
    case DistKind::constant: return "constant";
  }
  return "?";
}

std::optional<DistKind> dist_kind_from_string(std::string_view name) {
  for (DistKind k : {DistKind::linear, DistKind::zigzag, DistKind::normal, DistKind::lognormal, DistKind::constant}) {
    if (name == to_string(k)) return k;
  }
  return std::nullopt;
}

Result<UncertainDistribution> UncertainDistribution::make(DistKind kind, std::span<const double> p) {
  const std::string name(to_string(kind));
  const int n = expected_param_count(kind);
  if (static_cast<int>(p.size()) != n) {
    return Error{"", name + " takes " + std::to_string(n) + " parameter" + (n == 1 ? "" : "s") + ", got " +
                         std::to_string(p.size())};
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!std::isfinite(p[i])) return Error{"", name + " parameter " + std::to_string(i + 1) + " is not finite"};
  }
  switch (kind) {
    case DistKind::linear:
      if (p[0] > p[1]) return Error{"", "linear [a, b] needs a <= b, got [" + fmt(p[0]) + ", " + fmt(p[1]) + "]"};
      break;
    case DistKind::zigzag:
      if (p[0] > p[1] || p[1] > p[2]) {
        return Error{"", "zigzag [a, b, c] needs a <= b <= c, got [" + fmt(p[0]) + ", " + fmt(p[1]) + ", " +
                             fmt(p[2]) + "]"};
      }
      break;
    case DistKind::normal:
      if (p[1] <= 0.0) return Error{"", "normal [e, sigma] needs sigma > 0, got " + fmt(p[1])};
      break;
    case DistKind::lognormal:
      if (p[1] <= 0.0 || p[1] >= kPi / kSqrt3) {
        return Error{"", "lognormal [e, sigma] needs 0 < sigma < pi/sqrt(3) (1.8138), else its expected value is "
                         "infinite; got " + fmt(p[1])};
      }
      break;
    case DistKind::constant: break;
  }
  std::array<double, 3> a{};
  std::copy(p.begin(), p.end(), a.begin());
  UncertainDistribution d(kind, a, n);
  if (!(d.expected_ >= 0.0)) {
    return Error{"", name + " has expected value " + fmt(d.expected_) + "; a threat cost must be >= 0 in expectation"};
  }
  return d;
}

UncertainDistribution UncertainDistribution::constant(double x) { return UncertainDistribution(DistKind::constant, {x, 0, 0}, 1); }

UncertainDistribution::UncertainDistribution(DistKind kind, std::array<double, 3> params, int count)
    : kind_(kind), params_(params), count_(count), expected_(0.0) {
  const auto& p = params_;
  switch (kind_) {
    case DistKind::linear: expected_ = (p[0] + p[1]) / 2.0; break;
    case DistKind::zigzag: expected_ = (p[0] + 2.0 * p[1] + p[2]) / 4.0; break;
    case DistKind::normal: expected_ = p[0]; break;
    case DistKind::lognormal:
      expected_ = kSqrt3 * p[1] * std::exp(p[0]) / std::sin(kSqrt3 * p[1]);
      break;
    case DistKind::constant: expected_ = p[0]; break;
  }
}

double UncertainDistribution::cdf(double x) const {
  const auto& p = params_;
  switch (kind_) {
    case DistKind::linear:
      if (x < p[0]) return 0.0;
      if (x >= p[1]) return 1.0;
      return (x - p[0]) / (p[1] - p[0]);
    case DistKind::zigzag:
      if (x < p[0]) return 0.0;
      if (x >= p[2]) return 1.0;
      if (x < p[1]) return (x - p[0]) / (2.0 * (p[1] - p[0]));
      if (p[2] == p[1]) return 1.0;
      return (x + p[2] - 2.0 * p[1]) / (2.0 * (p[2] - p[1]));
    case DistKind::normal: return logistic_cdf(x, p[0], p[1]);
    case DistKind::lognormal: return x <= 0.0 ? 0.0 : logistic_cdf(std::log(x), p[0], p[1]);
    case DistKind::constant: return x < p[0] ? 0.0 : 1.0;
  }
  return 0.0;
}

double UncertainDistribution::inverse(double alpha) const {
  assert(alpha > 0.0 && alpha < 1.0);
  const auto& p = params_;
  switch (kind_) {
    case DistKind::linear: return (1.0 - alpha) * p[0] + alpha * p[1];
    case DistKind::zigzag:
      return alpha < 0.5 ? (1.0 - 2.0 * alpha) * p[0] + 2.0 * alpha * p[1]
                         : (2.0 - 2.0 * alpha) * p[1] + (2.0 * alpha - 1.0) * p[2];
    case DistKind::normal: return logistic_inverse(alpha, p[0], p[1]);
    case DistKind::lognormal: return std::exp(logistic_inverse(alpha, p[0], p[1]));
    case DistKind::constant: return p[0];
  }
  return 0.0;
}

}  // namespace hexnav
