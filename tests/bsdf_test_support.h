// Helpers shared by the BSDF tests: building a BSDF from parameters,
// directions from angles, and breakpoints that lead adaptive quadrature to
// each lobe (an adaptive rule can step over a lobe much narrower than its
// first pieces).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "math/shader_math.h"

namespace hairvk::test {

using namespace f64;

const double kPi = 3.14159265358979323846;
const double kDegree = kPi / 180;

inline SinCos sinCosOf(double theta) {
  SinCos t;
  t.s = std::sin(theta);
  t.c = std::cos(theta);
  return t;
}

inline Real3 directionFrom(double theta, double phi) {
  return Real3(std::sin(theta), std::cos(theta) * std::cos(phi), std::cos(theta) * std::sin(phi));
}

// A lobe's centre and the points 1, 2, 4, ... widths to either side of it.
inline void addLobeBreakpoints(std::vector<double>& points, double centre, double width) {
  points.push_back(centre);
  for (double k = 1; k < 1e4; k *= 2) {
    points.push_back(centre - k * width);
    points.push_back(centre + k * width);
  }
}

// The lobe of Mp about theta_i = -theta_o', or its mirror image when the
// axis has been tilted past the pole.
inline std::vector<double> longitudinalBreakpoints(SinCos axis, double v) {
  std::vector<double> points;
  double centre = -std::atan2(axis.s, axis.c);
  addLobeBreakpoints(points, centre, std::sqrt(v));
  return points;
}

// betaR < 0: lobe R has betaM, as in pbrt-v3.
inline HairBsdf makeBsdf(double h, double betaM, double betaN, double alpha, double eta, Real3 sigmaA,
                         int explicitLobes = HAIR_DEFAULT_EXPLICIT_LOBES, double betaR = -1) {
  HairParams p;
  p.h = h;
  p.eta = eta;
  p.betaM = betaM;
  p.betaN = betaN;
  p.betaR = betaR < 0 ? betaM : betaR;
  p.alpha = alpha;
  p.sigmaA = sigmaA;
  p.explicitLobes = explicitLobes;
  return hairBsdfCreate(p);
}

// Np wraps around the circle: a lobe centred near -pi has its tail near
// +pi, and the wrapped logistic has a kink opposite its centre.
inline std::vector<double> azimuthalBreakpoints(const HairBsdf& b, int p, double gammaT) {
  std::vector<double> points;
  double centre = wrapAngle(azimuthalShift(p, b.gammaO, gammaT));
  for (double copy : {centre - 2 * kPi, centre, centre + 2 * kPi}) addLobeBreakpoints(points, copy, b.s);
  points.push_back(wrapAngle(centre + kPi));
  return points;
}

}  // namespace hairvk::test
