// Valid ranges of the hair BSDF's parameters, checked where they enter
// (CSV rows, scene fields, flags). Messages name the field and the range.
#pragma once

#include <string>

#include <glm/glm.hpp>

namespace hairvk {

struct HairParamInput {
  double h = 0;
  double betaM = 0.3;
  double betaN = 0.3;
  double alphaDeg = 2;
  double eta = 1.55;
  glm::dvec3 sigmaA{0};
};

// How the absorption was given; all end up as sigma_a.
enum class AbsorptionSource { SigmaA, Melanin, Color };

// Throws InputError "<where>: <field> = <value> is outside <range>".
void checkHairParams(const HairParamInput& params, const std::string& where);

// sigma_a from (eumelanin, pheomelanin, unused) or a colour in (0, 1]^3,
// validated; Messages name the field.
glm::dvec3 sigmaAFromSource(AbsorptionSource source, glm::dvec3 values, double betaN,
                            const std::string& where);

}  // namespace hairvk
