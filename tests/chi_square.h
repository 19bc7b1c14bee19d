// Pearson's chi-square goodness of fit of a histogram against expected
// counts, with cells of expected count below 5 pooled (as Mitsuba's
// sampling tests do), and the p-value from the regularized upper
// incomplete gamma function.
#pragma once

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace hairvk::test {

// Q(a, x) = Gamma(a, x) / Gamma(a): the series for x < a + 1, else the
// continued fraction (modified Lentz), both to double precision.
inline double upperIncompleteGammaRatio(double a, double x) {
  if (x <= 0) return 1;
  double logPrefix = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1) {
    double term = 1 / a, sum = term;
    for (int n = 1; n < 10000 && term > sum * 1e-17; ++n) {
      term *= x / (a + n);
      sum += term;
    }
    return std::max(0.0, 1 - std::exp(logPrefix) * sum);
  }
  const double tiny = 1e-300;
  double b = x + 1 - a, c = 1 / tiny, d = 1 / b, h = d;
  for (int n = 1; n < 10000; ++n) {
    double an = -n * (n - a);
    b += 2;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1 / d;
    double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1) < 1e-16) break;
  }
  return std::exp(logPrefix) * h;
}

struct ChiSquareResult {
  double statistic = 0;
  int degreesOfFreedom = 0;
  double pValue = 1;
};

inline ChiSquareResult chiSquareTest(const std::vector<double>& observed, const std::vector<double>& expected) {
  std::vector<size_t> order(observed.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t i, size_t j) { return expected[i] < expected[j]; });
  // Pool cells from the smallest expectation up until the pool expects at
  // least 5 and every cell left out of it does too.
  double pooledObserved = 0, pooledExpected = 0;
  size_t next = 0;
  while (next < order.size() && (expected[order[next]] < 5 || pooledExpected < 5)) {
    pooledObserved += observed[order[next]];
    pooledExpected += expected[order[next]];
    ++next;
  }
  ChiSquareResult r;
  int cells = 0;
  auto add = [&](double o, double e) {
    r.statistic += (o - e) * (o - e) / e;
    ++cells;
  };
  if (pooledExpected > 0) add(pooledObserved, pooledExpected);
  for (; next < order.size(); ++next) add(observed[order[next]], expected[order[next]]);
  r.degreesOfFreedom = cells - 1;
  r.pValue = r.degreesOfFreedom > 0 ? upperIncompleteGammaRatio(0.5 * r.degreesOfFreedom, 0.5 * r.statistic) : 1;
  return r;
}

}  // namespace hairvk::test
