#include "shading/hair_params.h"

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

}  // namespace hairvk
