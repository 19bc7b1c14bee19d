// principled_hair: Blender's Principled Hair inputs turned into the shared
// BSDF's parameters as Cycles does it (docs/materials.md). Expected values
// are worked out by hand from the formulas quoted in each test.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "errors.h"
#include "shading/hair_params.h"
#include "render/render_scene.h"
#include "io/scene.h"

namespace hairvk {
namespace {

void expectNear3(glm::dvec3 actual, glm::dvec3 expected, double tolerance, const std::string& what) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(actual[i], expected[i], tolerance) << what << " channel " << i;
}

PrincipledHair melaninHair(double melanin, double redness) {
  PrincipledHair p;
  p.parametrization = HairParametrization::Melanin;
  p.melanin = melanin;
  p.melaninRedness = redness;
  return p;
}

TEST(PrincipledHair, DefaultsAreBlenders) {
  PrincipledHair p;
  EXPECT_EQ(p.parametrization, HairParametrization::Color);
  EXPECT_EQ(p.melanin, 0.8);
  EXPECT_EQ(p.melaninRedness, 1.0);
  EXPECT_EQ(p.roughness, 0.3);
  EXPECT_EQ(p.radialRoughness, 0.3);
  EXPECT_EQ(p.coat, 0.0);
  EXPECT_EQ(p.ior, 1.55);
  EXPECT_EQ(p.offsetDeg, 2.0);
  EXPECT_FALSE(p.random.has_value());
}

// Concentration c = -ln(max(1 - melanin, 1e-4)); melanin 0.5 gives c = ln 2
// = 0.693147. Eumelanin c (1 - redness), pheomelanin c redness, times
// Cycles' coefficients (0.506, 0.841, 1.653) and (0.343, 0.733, 1.924).
TEST(PrincipledHair, MelaninUsesCyclesCoefficientsAndMapping) {
  const glm::dvec3 eumelanin(0.3507324733633323, 0.582936778850914, 1.1457722894655895);
  const glm::dvec3 pheomelanin(0.23774948293206125, 0.5080768833504399, 1.3336151753973347);
  expectNear3(chiangFromPrincipled(melaninHair(0.5, 0), 0.5).sigmaA, eumelanin, 1e-12, "redness 0");
  expectNear3(chiangFromPrincipled(melaninHair(0.5, 1), 0.5).sigmaA, pheomelanin, 1e-12, "redness 1");
  expectNear3(chiangFromPrincipled(melaninHair(0.5, 0.5), 0.5).sigmaA, 0.5 * (eumelanin + pheomelanin), 1e-12,
              "redness 0.5");
  // melanin 1: 1 - melanin is clamped to 1e-4, c = ln 1e4 = 9.21034; 9.21034 * 0.506.
  EXPECT_NEAR(chiangFromPrincipled(melaninHair(1, 0), 0.5).sigmaA.x, 4.660432228219948, 1e-12);
  expectNear3(chiangFromPrincipled(melaninHair(0, 0.3), 0.5).sigmaA, glm::dvec3(0), 0, "melanin 0");
}

// Chiang et al. eq. 4 as Cycles writes it: sigma = (ln c / d(b))^2 with
// d(b) = 5.969 - 0.215 b + 2.532 b^2 - 10.73 b^3 + 5.574 b^4 + 0.245 b^5;
// d(0.3) = 5.88841475, so c = 0.5 gives (0.693147 / 5.888415)^2 = 0.0138565
// and c = 0.25 gives 0.0554261.
TEST(PrincipledHair, DirectColouringAndTintInvertTheAlbedoFit) {
  PrincipledHair color;
  color.color = glm::dvec3(0.5, 0.25, 1);
  expectNear3(chiangFromPrincipled(color, 0.5).sigmaA, glm::dvec3(0.013856518894076785, 0.05542607557630714, 0), 1e-12,
              "color");
  // The tint's sigma adds to melanin's.
  PrincipledHair tinted = melaninHair(0.5, 0);
  tinted.tint = glm::dvec3(0.5, 1, 1);
  expectNear3(chiangFromPrincipled(tinted, 0.5).sigmaA,
              glm::dvec3(0.3507324733633323 + 0.013856518894076785, 0.582936778850914, 1.1457722894655895), 1e-12,
              "tint");
  // A colour of 0 (sigma = inf in Cycles) is capped where T underflows.
  color.color = glm::dvec3(0, 1, 1);
  EXPECT_EQ(chiangFromPrincipled(color, 0.5).sigmaA.x, 1e4);
}

TEST(PrincipledHair, AbsorptionIsTakenAsItIs) {
  PrincipledHair p;
  p.parametrization = HairParametrization::Absorption;
  p.absorptionCoefficient = glm::dvec3(0.06, 0.1, 0.2);
  expectNear3(chiangFromPrincipled(p, 0.9).sigmaA, p.absorptionCoefficient, 0, "absorption");
}

// Roughness and radial roughness are beta_m and beta_n; coat scales lobe R's
// roughness alone by 1 - coat; offset is the tilt with pbrt-v3's sign flipped.
TEST(PrincipledHair, RoughnessCoatOffsetAndIor) {
  PrincipledHair p;
  p.roughness = 0.4;
  p.radialRoughness = 0.6;
  p.coat = 0.5;
  p.offsetDeg = 3;
  p.ior = 1.45;
  ChiangHair c = chiangFromPrincipled(p, 0.5);
  EXPECT_DOUBLE_EQ(c.betaM, 0.4);
  EXPECT_DOUBLE_EQ(c.betaN, 0.6);
  EXPECT_DOUBLE_EQ(c.betaR, 0.2);
  EXPECT_EQ(c.alphaDeg, -3);
  EXPECT_EQ(c.eta, 1.45);
  // The shared BSDF's floor of 0.01 (Cycles: 0.001).
  p.roughness = 0;
  p.coat = 1;
  c = chiangFromPrincipled(p, 0.5);
  EXPECT_EQ(c.betaM, 0.01);
  EXPECT_EQ(c.betaR, 0.01);
}

// factor = 1 + 2 (random - 0.5) amount: random 0.25 with amount 0.5 gives
// 0.75; random 1 with amount 1 gives 2.
TEST(PrincipledHair, RandomRoughnessAndColourScaleAboutTheMiddle) {
  PrincipledHair p = melaninHair(0.4, 0);
  p.roughness = 0.3;
  p.radialRoughness = 0.6;
  p.randomRoughness = 0.5;
  ChiangHair c = chiangFromPrincipled(p, 0.25);
  EXPECT_DOUBLE_EQ(c.betaM, 0.225);
  EXPECT_DOUBLE_EQ(c.betaN, 0.45);
  // The tint's inversion uses the varied radial roughness: d(0.45) = 5.6402985,
  // (ln 0.5 / 5.6402985)^2 = 0.0151024.
  p.tint = glm::dvec3(0.5, 1, 1);
  EXPECT_NEAR(chiangFromPrincipled(p, 0.25).sigmaA.x - chiangFromPrincipled(melaninHair(0.4, 0), 0.5).sigmaA.x,
              0.015102426844973081, 1e-12);
  p.randomRoughness = 1;
  c = chiangFromPrincipled(p, 1);
  EXPECT_DOUBLE_EQ(c.betaM, 0.6);
  EXPECT_EQ(c.betaN, 1);  // 1.2, clamped
  // melanin 0.4 x 1.25 (random 0.75, random_color 0.5) = 0.5: ln 2 x 0.506.
  PrincipledHair q = melaninHair(0.4, 0);
  q.randomColor = 0.5;
  EXPECT_NEAR(chiangFromPrincipled(q, 0.75).sigmaA.x, 0.3507324733633323, 1e-12);
  EXPECT_NEAR(chiangFromPrincipled(q, 0.5).sigmaA.x, -std::log(0.6) * 0.506, 1e-12);
}

TEST(PrincipledHair, CurveRandomIsAStableUniformHash) {
  double sum = 0, sumSquares = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double r = curveRandom(uint32_t(i));
    ASSERT_GE(r, 0);
    ASSERT_LE(r, 1);
    sum += r;
    sumSquares += r * r;
  }
  // Uniform: mean 1/2 (standard error 0.29 / sqrt(n) = 9e-4), variance 1/12.
  EXPECT_NEAR(sum / n, 0.5, 5e-3);
  EXPECT_NEAR(sumSquares / n - (sum / n) * (sum / n), 1.0 / 12, 5e-3);
  EXPECT_EQ(curveRandom(7), curveRandom(7));
  EXPECT_NE(curveRandom(7), curveRandom(8));
}

const char* kSceneHead = R"({"camera": {"look_at": {"eye": [0, 0, 3], "target": [0, 0, 0], "up": [0, 1, 0]}},
  "lights": [{"type": "environment", "radiance": [1, 1, 1]}],)";

Scene sceneWith(const std::string& material) {
  return parseScene(std::string(kSceneHead) + R"("materials": {"h": )" + material + R"(},
    "objects": [{"type": "hair", "generator": {"type": "straight", "strands": 40, "points_per_strand": 3},
                 "material": "h"}]})",
                    "principled.json");
}

TEST(PrincipledHair, SceneMaterialConvertsPerStrand) {
  Scene scene = sceneWith(R"({"type": "principled_hair", "parametrization": "melanin", "melanin": 0.5,
    "melanin_redness": 0, "random_color": 1, "random_roughness": 0.5, "roughness": 0.4, "coat": 0.5})");
  ASSERT_TRUE(scene.materials[0].principled.has_value());
  RenderScene render = buildRenderScene(scene);
  const PrincipledHair& p = *scene.materials[0].principled;
  ASSERT_EQ(render.shading.hairShading.size(), 80u);  // 40 strands of 2 segments
  for (uint32_t strand = 0; strand < 40; ++strand) {
    const ChiangHair expected = chiangFromPrincipled(p, curveRandom(strand));
    for (int k = 0; k < 2; ++k) {
      const HairShadingRecord& s = render.shading.hairShading[2 * strand + k];
      // The records are float: the conversion's double rounded once.
      expectNear3(glm::dvec3(s.sigmaA), expected.sigmaA, 1e-6, "strand " + std::to_string(strand));
      const MaterialRecord& m = render.shading.materials[s.material];
      EXPECT_EQ(m.betaM, float(expected.betaM)) << "strand " << strand;
      EXPECT_EQ(m.betaN, float(expected.betaN)) << "strand " << strand;
      EXPECT_EQ(m.betaR, float(expected.betaR)) << "strand " << strand;
      EXPECT_EQ(m.alpha, float(glm::radians(-2.0)));
    }
  }
  // The hash spreads the strands: some darker, some lighter than the middle.
  EXPECT_GT(render.shading.materials.size(), 30u);

  // A fixed random value: one record for every strand.
  render = buildRenderScene(sceneWith(R"({"type": "principled_hair", "random": 0.9, "random_roughness": 1})"));
  EXPECT_EQ(render.shading.materials.size(), 2u);
  for (const HairShadingRecord& s : render.shading.hairShading) EXPECT_EQ(s.material, 1u);
  EXPECT_FLOAT_EQ(render.shading.materials[1].betaM, 0.3f * 1.8f);
}

TEST(PrincipledHair, PlainHairKeepsOneRoughness) {
  RenderScene render = buildRenderScene(sceneWith(R"({"type": "hair", "beta_m": 0.2, "sigma_a": [0.1, 0.2, 0.3]})"));
  ASSERT_EQ(render.shading.materials.size(), 1u);
  EXPECT_EQ(render.shading.materials[0].betaR, render.shading.materials[0].betaM);
}

TEST(PrincipledHair, BadInputNamesTheField) {
  auto message = [](const std::string& material) {
    try {
      sceneWith(material);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(R"({"type": "principled_hair", "melanin": 1.5})"),
            "principled.json: materials.h: melanin = 1.5 is outside [0, 1]");
  EXPECT_EQ(message(R"({"type": "principled_hair", "ior": 1})"), "principled.json: materials.h: ior = 1 is outside (1, 3]");
  EXPECT_EQ(message(R"({"type": "principled_hair", "tint": [1, 2, 1]})"),
            "principled.json: materials.h: tint_g = 2 is outside [0, 1]");
  EXPECT_EQ(message(R"({"type": "principled_hair", "parametrization": "pigment"})"),
            "principled.json: materials.h.parametrization: expected one of \"melanin\", \"absorption\", \"color\", got "
            "\"pigment\"");
  EXPECT_EQ(message(R"({"type": "principled_hair", "beta_m": 0.3})"), "principled.json: materials.h.beta_m: unknown field");
  EXPECT_EQ(message(R"({"type": "principled_hair", "offset_deg": 91})"),
            "principled.json: materials.h: offset_deg = 91 is outside [-90, 90]");
}

}  // namespace
}  // namespace hairvk
