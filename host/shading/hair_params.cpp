#include "shading/hair_params.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "errors.h"
#include "math/shader_math.h"

namespace hairvk {

namespace {

[[noreturn]] void outOfRange(const std::string& where, const std::string& field, double value,
                             const std::string& range) {
  std::ostringstream message;
  message << where << ": " << field << " = " << value << " is outside " << range;
  throw InputError(message.str());
}

void checkClosed(const std::string& where, const std::string& field, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi)) {
    std::ostringstream range;
    range << "[" << lo << ", " << hi << "]";
    outOfRange(where, field, value, range.str());
  }
}

void checkNonNegativeFinite(const std::string& where, const std::string& field, double value) {
  if (!(std::isfinite(value) && value >= 0)) outOfRange(where, field, value, "[0, inf) (finite)");
}

}  // namespace

void checkHairParams(const HairParamInput& p, const std::string& where) {
  checkClosed(where, "h", p.h, -1, 1);
  checkClosed(where, "beta_m", p.betaM, 0.01, 1);
  checkClosed(where, "beta_n", p.betaN, 0.01, 1);
  checkClosed(where, "alpha_deg", p.alphaDeg, -10, 10);
  if (!(p.eta > 1 && p.eta <= 3)) outOfRange(where, "eta", p.eta, "(1, 3]");
  checkNonNegativeFinite(where, "sigma_a_r", p.sigmaA.x);
  checkNonNegativeFinite(where, "sigma_a_g", p.sigmaA.y);
  checkNonNegativeFinite(where, "sigma_a_b", p.sigmaA.z);
}

glm::dvec3 sigmaAFromSource(AbsorptionSource source, glm::dvec3 values, double betaN, const std::string& where) {
  switch (source) {
    case AbsorptionSource::SigmaA:
      checkNonNegativeFinite(where, "sigma_a_r", values.x);
      checkNonNegativeFinite(where, "sigma_a_g", values.y);
      checkNonNegativeFinite(where, "sigma_a_b", values.z);
      return values;
    case AbsorptionSource::Melanin:
      checkNonNegativeFinite(where, "eumelanin", values.x);
      checkNonNegativeFinite(where, "pheomelanin", values.y);
      return f64::sigmaAFromMelanin(values.x, values.y);
    case AbsorptionSource::Color: {
      const char* names[3] = {"color_r", "color_g", "color_b"};
      for (int i = 0; i < 3; ++i)
        if (!(values[i] > 0 && values[i] <= 1)) outOfRange(where, names[i], values[i], "(0, 1]");
      checkClosed(where, "beta_n", betaN, 0.01, 1);
      return f64::sigmaAFromReflectance(values, betaN);
    }
  }
  return values;
}

namespace {

// The shared BSDF's roughness floor: Mp is verified from beta = 0.01
// (docs/bsdf.md); Cycles clamps at 0.001 instead.
constexpr double kMinRoughness = 0.01;
// sigma_a past which T underflows in float: what a colour or tint of 0
// (Cycles: log 0 = -inf, sigma = inf) becomes.
constexpr double kMaxSigmaA = 1e4;

double clampedRoughness(double beta) { return std::clamp(beta, kMinRoughness, 1.0); }

// Chiang et al. 2016 eq. 4's fit, as Cycles writes it (no range check: a
// component of 0 gives infinity, capped by the caller).
glm::dvec3 cyclesSigmaAFromReflectance(glm::dvec3 color, double radialRoughness) {
  return glm::min(f64::sigmaAFromReflectance(color, radialRoughness), glm::dvec3(kMaxSigmaA));
}

uint32_t rotateLeft(uint32_t x, int k) { return (x << k) | (x >> (32 - k)); }

}  // namespace

void checkPrincipledHair(const PrincipledHair& p, const std::string& where) {
  const char* channel[3] = {"_r", "_g", "_b"};
  for (int i = 0; i < 3; ++i) {
    checkClosed(where, std::string("color") + channel[i], p.color[i], 0, 1);
    checkClosed(where, std::string("tint") + channel[i], p.tint[i], 0, 1);
    checkClosed(where, std::string("absorption_coefficient") + channel[i], p.absorptionCoefficient[i], 0, 1000);
  }
  checkClosed(where, "melanin", p.melanin, 0, 1);
  checkClosed(where, "melanin_redness", p.melaninRedness, 0, 1);
  checkClosed(where, "roughness", p.roughness, 0, 1);
  checkClosed(where, "radial_roughness", p.radialRoughness, 0, 1);
  checkClosed(where, "coat", p.coat, 0, 1);
  // Blender allows [0, 1000]; the BSDF needs eta > 1 (no total internal
  // reflection on entry) and is verified to 3.
  if (!(p.ior > 1 && p.ior <= 3)) outOfRange(where, "ior", p.ior, "(1, 3]");
  checkClosed(where, "offset_deg", p.offsetDeg, -90, 90);
  checkClosed(where, "random_color", p.randomColor, 0, 1);
  checkClosed(where, "random_roughness", p.randomRoughness, 0, 1);
  if (p.random) checkClosed(where, "random", *p.random, 0, 1);
}

glm::dvec3 cyclesSigmaAFromMelanin(double eumelanin, double pheomelanin) {
  return eumelanin * glm::dvec3(0.506, 0.841, 1.653) + pheomelanin * glm::dvec3(0.343, 0.733, 1.924);
}

ChiangHair chiangFromPrincipled(const PrincipledHair& p, double random) {
  // Both random factors spread over [1 - amount, 1 + amount] about 1.
  const double roughnessFactor = 1 + 2 * (random - 0.5) * p.randomRoughness;
  const double roughness = p.roughness * roughnessFactor;
  const double radialRoughness = p.radialRoughness * roughnessFactor;
  ChiangHair c;
  switch (p.parametrization) {
    case HairParametrization::Absorption:
      c.sigmaA = p.absorptionCoefficient;
      break;
    case HairParametrization::Melanin: {
      const double melanin = p.melanin * (1 + 2 * (random - 0.5) * p.randomColor);
      // Cycles' perceptual mapping of [0, 1] to a concentration in [0, ~9.2].
      const double concentration = -std::log(std::max(1 - melanin, 1e-4));
      c.sigmaA = cyclesSigmaAFromMelanin(concentration * (1 - p.melaninRedness), concentration * p.melaninRedness) +
                 cyclesSigmaAFromReflectance(p.tint, radialRoughness);
      break;
    }
    case HairParametrization::Color:
      c.sigmaA = cyclesSigmaAFromReflectance(p.color, radialRoughness);
      break;
  }
  c.betaM = clampedRoughness(roughness);
  c.betaN = clampedRoughness(radialRoughness);
  // Cycles clamps the roughness before scaling it by 1 - coat for R alone.
  c.betaR = clampedRoughness((1 - p.coat) * std::clamp(roughness, 0.001, 1.0));
  // Cycles tilts theta_i of lobe R by +2 offset where pbrt-v3 since 2019
  // (the shared BSDF) tilts theta_o by -2 alpha: the same lobes for alpha = -offset.
  c.alphaDeg = -p.offsetDeg;
  c.eta = p.ior;
  return c;
}

double curveRandom(uint32_t index) {
  uint32_t a = 0xdeadbeefu + (2u << 2) + 13u;
  uint32_t b = a, c = a;
  a += index;
  c ^= b; c -= rotateLeft(b, 14);
  a ^= c; a -= rotateLeft(c, 11);
  b ^= a; b -= rotateLeft(a, 25);
  c ^= b; c -= rotateLeft(b, 16);
  a ^= c; a -= rotateLeft(c, 4);
  b ^= a; b -= rotateLeft(a, 14);
  c ^= b; c -= rotateLeft(b, 24);
  return double(float(c) / float(0xFFFFFFFFu));
}

}  // namespace hairvk
