// Valid ranges of the hair BSDF's parameters, checked where they enter
// (CSV rows, scene fields, flags). Messages name the field and the range.
#pragma once

#include <cstdint>
#include <optional>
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

// Blender's Principled Hair BSDF (Chiang model) inputs, with the node's
// defaults (Blender 3.4, node_shader_bsdf_hair_principled.cc); ranges are
// checked by checkPrincipledHair. docs/materials.md has the formulas.
enum class HairParametrization { Melanin, Absorption, Color };

struct PrincipledHair {
  HairParametrization parametrization = HairParametrization::Color;
  glm::dvec3 color{0.017513, 0.005763, 0.002059};
  double melanin = 0.8;
  double melaninRedness = 1.0;
  glm::dvec3 tint{1};
  glm::dvec3 absorptionCoefficient{0.245531, 0.52, 1.365};
  double roughness = 0.3;
  double radialRoughness = 0.3;
  double coat = 0;
  double ior = 1.55;
  double offsetDeg = 2;
  double randomColor = 0;
  double randomRoughness = 0;
  // Blender's Random input; empty: each strand's hash (curveRandom).
  std::optional<double> random;
};

// Throws InputError "<where>: <field> = <value> is outside <range>" for an
// input outside the range Blender's node allows.
void checkPrincipledHair(const PrincipledHair& hair, const std::string& where);

// What the shared BSDF takes: pbrt-v3's parameters plus the R lobe's own
// longitudinal roughness (Cycles' coat).
struct ChiangHair {
  glm::dvec3 sigmaA{0};
  double betaM = 0.3;
  double betaN = 0.3;
  double betaR = 0.3;
  double alphaDeg = 2;
  double eta = 1.55;
};

// Cycles' conversion of the Principled Hair inputs for one strand whose
// random value is `random` (in [0, 1]).
ChiangHair chiangFromPrincipled(const PrincipledHair& hair, double random);

// sigma_a of Cycles' melanin model: its own eumelanin and pheomelanin
// coefficients, not Chiang et al.'s.
glm::dvec3 cyclesSigmaAFromMelanin(double eumelanin, double pheomelanin);

// The random value Cycles gives curve `index` of a hair object (its
// hash_uint2_to_float(index, 0): Jenkins' lookup3 final mix), in [0, 1].
double curveRandom(uint32_t index);

}  // namespace hairvk
