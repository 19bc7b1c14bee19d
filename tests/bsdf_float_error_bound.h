// The bound on the float hair BSDF's error against the double reference
// (the same shared math), derived below; test_bsdf_gpu.cpp compares 100,000
// random queries with it, test_stability.cpp the directions along the
// fibre.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "shading/bsdf_probe.h"
#include "math/shader_math.h"

namespace hairvk::test {

inline constexpr double kUlp = 0x1p-24;  // unit roundoff of float

// ---------------------------------------------------------------------------
// Float error analysis (written before the comparison was first run).
//
// The kernel and the reference run the same formulas on the same inputs
// (every input is exactly a float), so the difference is the kernel's float
// rounding. u = 2^-24; each arithmetic operation errs by at most u, and the
// analysis assumes lavapipe's elementary functions (exp, log, sqrt, asin,
// atan, sin, cos) err by a few u of their result for an exact argument
// (log: 2^-21 absolute near 1, as Vulkan allows). That assumption is part
// of what is tested: measured on lavapipe (Mesa), sin, cos and exp are
// within 2-33 u, but asin errs by up to 3.9e-4 absolute and atan2 by
// 3.4e-6, which this bound rightly rejects (the shared math must not lean
// on them; one Newton step brings both to ~5 u).
// f and pdf are sums of positive lobe terms Mp * Np * Ap (no cancellation
// between lobes), so the bound is the sum over lobes of each term's
// relative bound times the term, plus an absolute part for terms too far
// in a tail for their relative error to matter:
//
// Mp = exp(logMp). The angles enter as sin/cos computed from w and rotated
//   by the tilt, with absolute error d = 8u. logMp contains
//   -|(cos_i, sin_i) - (cos_o', -sin_o')|^2 / (2v) = -L; its error from d is
//   2 |distance| d / (2v) = 2 sqrt(L / v) d, i.e. 16 u sqrt(L / v) relative
//   in Mp: 1e-3 for v = v_TT(beta_m = 0.01) = 1.35e-5 at L = 30. Rounding
//   the terms of logMp (log I0 (cancels up to 20), L, log v (up to 12))
//   and exp's argument adds about (64 + 4 L) u.
// Np = logistic(x, s) with x = phi - Phi(p) wrapped. x has absolute error
//   dx = u (32 + 8 p kappa): 32 u for atan2, the shift (|Phi| up to ~6 pi)
//   and the wrap, and 2p times gamma_t's error, where
//   gamma_t = asin(X), X = h cos_o / sqrt(eta^2 - sin_o^2) rounded by ~4u,
//   is amplified by kappa = 1 / sqrt(1 - X^2) (capped at 1 / sqrt(8u),
//   asin's error at 1). d log Np / dx <= 1/s, so Np errs by dx / s
//   relative: s = 1.7e-3 at beta_n = 0.01 gives 1.1e-3 for p = 0.
// Ap: F = fresnel(cos_o cos_gamma_o, eta) loses 8 (1 + eta) / (eta - 1) u
//   (eta cos_i - cos_t and cos_i - eta cos_t cancel as eta -> 1; at
//   eta = 1.0001 that is 1e-2, but A0 = F is then 1e-9 of the other
//   lobes). 1 - F is computed directly (fresnelDielectricTransmittance),
//   not as 1 - F: about 16 u of its own rounding plus the 8 u of its
//   argument c (it is linear in c near grazing), 24 u, about 3 times for
//   the lobes with (1 - F)^2 and the residual. The
//   transmittance T = exp(-D) with D = 2 sigma_a cos(gamma_t) / cos_t
//   errs by 4 u D (2 + kappa^2) (the argument's rounding, and cos(gamma_t)
//   = sqrt(1 - X^2) amplifying X's error by kappa^2), to the powers 0, 1,
//   2, 4 in R, TT, TRT and the residual. The pdf's lobe weights are
//   luminances of Ap normalised by their sum, so they add the Ap error of
//   the lobe and the largest Ap error of any lobe (4u for the division).
//   Besides these relative errors, the caller may allow every Ap but A0 an
//   absolute error of `attenuationAbsoluteUlps` u (times Mp Np / |wi.z|;
//   in the pdf divided by the sum of the luminances). Until issue 16 the
//   shader formed 1 - F by subtraction, leaving a u-sized lobe where double
//   has 0 (h = +-1, sigma_a = 0), and the random comparison allowed 8 u:
//   near the fibre tangent, where the residual's Mp reaches 1e3-1e4 and
//   |wi.z| 1e-5, that allowance hid f = 2.84 for an exact 4.6e-12. The
//   near-tangent tests (test_stability.cpp) allow 0. The random comparison
//   (test_bsdf_gpu.cpp) still allows 8: without it about 20 of 100,000
//   queries, all with wo within 5e-4 rad of the tangent and beta_m near 1,
//   differ on lavapipe by up to 2e-5 relative in one channel (the CPU's
//   float build of the same math is within 5e-7 there), a GPU error not
//   yet explained.
// Negligible terms: relative errors are only claimed for terms within
//   e^-30 of their lobe's peak (L <= 30 above); a term further in a tail
//   differs by at most its own size, less than e^-30 of that peak, so the
//   absolute part is 1e-12 (> 4 lobes x e^-30) times the sum of the lobe
//   peaks, the scale of the query's f (and pdf). That also covers float
//   underflow (and flush to zero) of terms below 1e-38.
inline constexpr double kTailExponent = 30;
inline constexpr double kNegligible = 1e-12;

struct ErrorBound {
  glm::dvec3 f{0};           // allowed |f_gpu - f_cpu|, per channel
  glm::dvec3 fNegligible{0};  // the absolute part of f
  double pdf = 0;
  double pdfNegligible = 0;
};

inline double maxComponent(glm::dvec3 v) { return std::max({v.x, v.y, v.z}); }

// The bound above for the Evaluate query q, computed from the double
// reference's lobe terms (the lobes of f64::hairScatter one at a time).
inline ErrorBound floatErrorBound(const BsdfQuery& q, double attenuationAbsoluteUlps) {
  f64::HairParams params;
  params.h = q.h;
  params.eta = q.eta;
  params.betaM = q.betaM;
  params.betaN = q.betaN;
  params.betaR = q.betaR.value_or(q.betaM);
  params.alpha = q.alpha;
  params.sigmaA = q.sigmaA;
  params.explicitLobes = f64::HAIR_DEFAULT_EXPLICIT_LOBES;
  f64::HairBsdf b = f64::hairBsdfCreate(params);
  f64::HairOutgoing o = f64::hairOutgoing(b, q.wo);
  f64::SinCos thetaI = f64::fibreTheta(q.wi);
  double phi = f64::safeAtan2(q.wi.z, q.wi.y) - o.phiO;
  double inverseCosI = 1 / std::max(std::abs(q.wi.z), 1e-20);

  double x = q.h * o.thetaO.c / std::sqrt(q.eta * q.eta - o.thetaO.s * o.thetaO.s);
  double kappa = 1 / std::sqrt(std::max(1 - x * x, 8 * kUlp));
  double fresnelError = 8 * (1 + q.eta) / (q.eta - 1);
  const double oneMinusFresnelError = 3 * 24;
  double luminanceSum = 0;
  for (int p = 0; p < 4; ++p) luminanceSum += glm::dot(o.ap[p], glm::dvec3(0.212671, 0.715160, 0.072169));
  double sinT = o.thetaO.s / q.eta;
  glm::dvec3 depth = q.sigmaA * (2 * std::cos(o.gammaT) / std::sqrt((1 - sinT) * (1 + sinT)));
  const std::array<double, 4> transmittancePower = {0, 1, 2, 4};

  std::array<glm::dvec3, 4> attenuationError;  // relative, per channel
  double worstAttenuationError = 0;
  for (int p = 0; p < 4; ++p) {
    attenuationError[p] = p == 0 ? glm::dvec3(fresnelError * kUlp)
                                 : kUlp * (16 + oneMinusFresnelError +
                                           4 * transmittancePower[p] * depth * (2 + kappa * kappa));
    worstAttenuationError = std::max(worstAttenuationError, maxComponent(attenuationError[p]));
  }

  ErrorBound bound;
  glm::dvec3 fScale(0);
  double pdfScale = 0;
  for (int p = 0; p < 4; ++p) {
    f64::SinCos axis = f64::tiltedThetaO(b, p, o.thetaO);
    f64::SinCos peak;
    peak.s = -axis.s;
    peak.c = axis.c;
    double mp = f64::longitudinalScattering(thetaI, axis, b.v[p]);
    double mpPeak = f64::longitudinalScattering(peak, axis, b.v[p]);
    bool residual = p == 3;
    double np = residual ? f64::INV_TWO_PI : f64::azimuthalScattering(phi, p, b.s, b.gammaO, o.gammaT);
    double npPeak = residual ? f64::INV_TWO_PI : f64::trimmedLogistic(0, b.s);

    double azimuthError = residual ? 0 : kUlp * (32 + 8 * p * kappa) / b.s;
    double scatteringError =
        kUlp * (64 + 4 * kTailExponent + 16 * std::sqrt(kTailExponent / b.v[p])) + azimuthError;
    const double attenuationAbsolute = p == 0 ? 0 : attenuationAbsoluteUlps * kUlp;
    bound.f += (scatteringError + attenuationError[p]) * (mp * np * inverseCosI) * o.ap[p] +
               attenuationAbsolute * (mp * np * inverseCosI);
    bound.pdf += (scatteringError + maxComponent(attenuationError[p]) + worstAttenuationError + 4 * kUlp) *
                     o.lobePdf[p] * mp * np +
                 (luminanceSum > 0 ? attenuationAbsolute / luminanceSum * mp * np : 0);
    fScale += o.ap[p] * (mpPeak * npPeak * inverseCosI);
    pdfScale += o.lobePdf[p] * mpPeak * npPeak;
  }
  bound.fNegligible = kNegligible * fScale;
  bound.pdfNegligible = kNegligible * pdfScale;
  bound.f += bound.fNegligible;
  bound.pdf += bound.pdfNegligible;
  return bound;
}

}  // namespace hairvk::test
