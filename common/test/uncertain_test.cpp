#include "hexnav/common/uncertain.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

using namespace hexnav;

namespace {

UncertainDistribution make(DistKind k, std::vector<double> p) {
  auto r = UncertainDistribution::make(k, p);
  REQUIRE(r.ok());
  return r.value();
}

// E = integral_0^1 Phi^-1(alpha) d alpha, numerically. The lognormal's Phi^-1 has an
// integrable singularity at alpha -> 1, so substitute alpha = s(t) with the degree-7 smoothstep
// (s'(t) = 140 t^3 (1-t)^3), which flattens both ends, then use the midpoint rule.
double integrate_inverse(const UncertainDistribution& d, int n = 400'000) {
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t = (i + 0.5) / n;
    const double a = t * t * t * t * (35.0 - 84.0 * t + 70.0 * t * t - 20.0 * t * t * t);
    const double w = 140.0 * t * t * t * (1.0 - t) * (1.0 - t) * (1.0 - t);
    if (a <= 0.0 || a >= 1.0) continue;
    sum += d.inverse(a) * w;
  }
  return sum / n;
}

}  // namespace

TEST_CASE("closed-form expected values equal the integral of Phi^-1", "[uncertain]") {
  const std::vector<std::pair<DistKind, std::vector<double>>> cases = {
      {DistKind::linear, {0.5, 2.0}},      {DistKind::linear, {1.0, 1.0}},
      {DistKind::zigzag, {0.5, 1.0, 2.0}}, {DistKind::zigzag, {0.0, 3.0, 3.5}},
      {DistKind::normal, {1.2, 0.4}},      {DistKind::normal, {2.0, 1.5}},
      {DistKind::lognormal, {0.0, 0.5}},   {DistKind::lognormal, {0.3, 1.2}},
      {DistKind::constant, {0.8}},
  };
  for (const auto& [kind, params] : cases) {
    const auto d = make(kind, params);
    INFO(to_string(kind) << " " << params[0]);
    CHECK(d.expected_value() == Approx(integrate_inverse(d)).epsilon(3e-5));
  }
  CHECK(make(DistKind::linear, {0.5, 2.0}).expected_value() == Approx(1.25));
  CHECK(make(DistKind::zigzag, {0.5, 1.0, 2.0}).expected_value() == Approx(1.125));
  CHECK(make(DistKind::normal, {1.2, 0.4}).expected_value() == Approx(1.2));
  CHECK(make(DistKind::lognormal, {0.0, 0.5}).expected_value() ==
        Approx(std::sqrt(3.0) * 0.5 / std::sin(std::sqrt(3.0) * 0.5)));
}

TEST_CASE("Phi and Phi^-1 are inverse and Phi is a distribution", "[uncertain]") {
  for (const auto& d : {make(DistKind::linear, {0.5, 2.0}), make(DistKind::zigzag, {0.5, 1.0, 2.0}),
                        make(DistKind::normal, {1.0, 0.7}), make(DistKind::lognormal, {0.2, 0.9})}) {
    double prev = -1e300;
    for (double a = 0.01; a < 1.0; a += 0.01) {
      const double x = d.inverse(a);
      CHECK(d.cdf(x) == Approx(a).margin(1e-12));
      CHECK(x >= prev);
      prev = x;
    }
    CHECK(d.cdf(-1e9) == 0.0);
    CHECK(d.cdf(1e9) == Approx(1.0));
  }
  // Liu's zigzag: Phi(b) = 1/2, and it is piecewise linear.
  const auto z = make(DistKind::zigzag, {1.0, 2.0, 4.0});
  CHECK(z.cdf(2.0) == Approx(0.5));
  CHECK(z.cdf(1.5) == Approx(0.25));
  CHECK(z.cdf(3.0) == Approx(0.75));
  // Liu's normal: Phi(e) = 1/2.
  CHECK(make(DistKind::normal, {3.0, 2.0}).cdf(3.0) == Approx(0.5));
}

TEST_CASE("bad distribution parameters are rejected with a reason", "[uncertain]") {
  auto msg = [](DistKind k, std::vector<double> p) {
    auto r = UncertainDistribution::make(k, p);
    REQUIRE_FALSE(r.ok());
    return r.error().what;
  };
  CHECK_THAT(msg(DistKind::linear, {2.0, 1.0}), Catch::Contains("a <= b"));
  CHECK_THAT(msg(DistKind::linear, {1.0}), Catch::Contains("takes 2 parameters, got 1"));
  CHECK_THAT(msg(DistKind::zigzag, {1.0, 0.5, 2.0}), Catch::Contains("a <= b <= c"));
  CHECK_THAT(msg(DistKind::normal, {1.0, 0.0}), Catch::Contains("sigma > 0"));
  CHECK_THAT(msg(DistKind::normal, {-1.0, 0.5}), Catch::Contains(">= 0 in expectation"));
  CHECK_THAT(msg(DistKind::lognormal, {0.0, 1.9}), Catch::Contains("pi/sqrt(3)"));
  CHECK_THAT(msg(DistKind::constant, {std::nan("")}), Catch::Contains("not finite"));
  CHECK(dist_kind_from_string("zigzag") == DistKind::zigzag);
  CHECK_FALSE(dist_kind_from_string("gaussian"));
}
