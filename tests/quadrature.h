// Adaptive Gauss-Kronrod (7/15) quadrature in double, for tests that check
// integrals of the BSDF. Sharp lobes are found through breakpoints given by
// the caller (the lobe centres); every piece is bisected until the
// Kronrod-Gauss difference is below its share of the tolerance.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace hairvk::test {

struct Quadrature {
  double value = 0;
  double errorEstimate = 0;
  int unconvergedPieces = 0;  // pieces that hit the depth limit
};

namespace detail {

// Gauss-Kronrod 15-point nodes and weights, and the embedded 7-point Gauss weights.
constexpr double kKronrodNodes[8] = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.0};
constexpr double kKronrodWeights[8] = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
constexpr double kGaussWeights[4] = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                                     0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

template <class F>
void gaussKronrod(const F& f, double a, double b, double& kronrod, double& gauss) {
  double center = 0.5 * (a + b), half = 0.5 * (b - a);
  double fc = f(center);
  kronrod = fc * kKronrodWeights[7];
  gauss = fc * kGaussWeights[3];
  for (int i = 0; i < 7; ++i) {
    double dx = half * kKronrodNodes[i];
    double sum = f(center - dx) + f(center + dx);
    kronrod += kKronrodWeights[i] * sum;
    if (i % 2 == 1) gauss += kGaussWeights[i / 2] * sum;
  }
  kronrod *= half;
  gauss *= half;
}

template <class F>
void adaptive(const F& f, double a, double b, double tolerance, int depth, Quadrature& q) {
  double kronrod, gauss;
  gaussKronrod(f, a, b, kronrod, gauss);
  double error = std::abs(kronrod - gauss);
  if (error <= tolerance || depth == 0) {
    q.value += kronrod;
    q.errorEstimate += error;
    if (error > tolerance) ++q.unconvergedPieces;
    return;
  }
  double mid = 0.5 * (a + b);
  adaptive(f, a, mid, 0.5 * tolerance, depth - 1, q);
  adaptive(f, mid, b, 0.5 * tolerance, depth - 1, q);
}

}  // namespace detail

// Integral of f over [a, b], split first at `breakpoints` (those inside
// (a, b)) and at `initialPieces` equal parts; absolute tolerance. Pieces
// are bisected at most `maxDepth` times, which bounds the work when the
// integrand is noisier than the tolerance (float).
template <class F>
Quadrature integrate(const F& f, double a, double b, double tolerance, std::vector<double> breakpoints = {},
                     int initialPieces = 4, int maxDepth = 30) {
  for (int i = 1; i < initialPieces; ++i) breakpoints.push_back(a + (b - a) * i / initialPieces);
  breakpoints.push_back(a);
  breakpoints.push_back(b);
  std::sort(breakpoints.begin(), breakpoints.end());
  std::vector<double> cuts;
  for (double x : breakpoints)
    if (x >= a && x <= b && (cuts.empty() || x > cuts.back())) cuts.push_back(x);
  Quadrature q;
  for (size_t i = 0; i + 1 < cuts.size(); ++i)
    detail::adaptive(f, cuts[i], cuts[i + 1], tolerance * (cuts[i + 1] - cuts[i]) / (b - a), maxDepth, q);
  return q;
}

}  // namespace hairvk::test
