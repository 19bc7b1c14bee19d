#include "preview/look_dev.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "errors.h"
#include "render/render_scene.h"

namespace hairvk {

namespace {

glm::dvec3& lightColorOf(LightDesc& light) {
  return light.type == LightType::Directional ? light.irradiance : light.radiance;
}

double largestChannel(glm::dvec3 color) { return std::max({color.x, color.y, color.z}); }

}  // namespace

bool lightHasDirection(const LightDesc& light) { return light.type != LightType::Environment; }

LookDev lookDevOf(const Scene& scene, uint32_t material, uint32_t light) {
  if (material >= scene.materials.size() || scene.materials[material].type != MaterialType::Hair)
    throw InputError("look development: material " + std::to_string(material) + " is not a hair material");
  if (light >= scene.lights.size())
    throw InputError("look development: the scene has no light " + std::to_string(light));
  const MaterialDesc& m = scene.materials[material];
  LookDev lookDev;
  lookDev.material = material;
  lookDev.absorption = AbsorptionSource::SigmaA;
  lookDev.absorptionValues = m.sigmaA;
  lookDev.betaM = m.betaM;
  lookDev.betaN = m.betaN;
  lookDev.alphaDeg = m.alphaDeg;
  lookDev.eta = m.eta;
  lookDev.light = light;
  LightDesc l = scene.lights[light];
  lookDev.lightIntensity = largestChannel(lightColorOf(l));
  const glm::dvec3 direction = l.type == LightType::Directional ? l.direction : l.center;
  if (lightHasDirection(l) && glm::length(direction) > 0) lookDev.lightDirection = glm::normalize(direction);
  return lookDev;
}

LookDev lookDevOf(const Scene& scene) {
  const auto hair = std::find_if(scene.materials.begin(), scene.materials.end(),
                                 [](const MaterialDesc& m) { return m.type == MaterialType::Hair; });
  if (hair == scene.materials.end()) throw InputError(scene.path + ": no hair material to edit");
  const auto directed = std::find_if(scene.lights.begin(), scene.lights.end(), lightHasDirection);
  const uint32_t light = directed == scene.lights.end() ? 0 : uint32_t(directed - scene.lights.begin());
  return lookDevOf(scene, uint32_t(hair - scene.materials.begin()), light);
}

Scene sceneWithLookDev(const Scene& scene, const LookDev& lookDev) {
  lookDevOf(scene, lookDev.material, lookDev.light);  // checks the indices
  Scene out = scene;
  MaterialDesc& m = out.materials[lookDev.material];
  const std::string where = "look development: material \"" + m.name + "\"";
  m.sigmaA = sigmaAFromSource(lookDev.absorption, lookDev.absorptionValues, lookDev.betaN, where);
  m.betaM = lookDev.betaM;
  m.betaN = lookDev.betaN;
  m.alphaDeg = lookDev.alphaDeg;
  m.eta = lookDev.eta;
  m.principled.reset();  // the panel edits pbrt-v3's parameters, which now stand alone
  checkHairParams(HairParamInput{0, m.betaM, m.betaN, m.alphaDeg, m.eta, m.sigmaA}, where);

  LightDesc& light = out.lights[lookDev.light];
  const std::string lightWhere = "look development: light " + std::to_string(lookDev.light);
  if (!(std::isfinite(lookDev.lightIntensity) && lookDev.lightIntensity >= 0))
    throw InputError(lightWhere + ": intensity = " + std::to_string(lookDev.lightIntensity) +
                     " is outside [0, inf) (finite)");
  glm::dvec3& color = lightColorOf(light);
  const double largest = largestChannel(color);
  color = (largest > 0 ? color / largest : glm::dvec3(1)) * lookDev.lightIntensity;
  if (lightHasDirection(light)) {
    const double length = glm::length(lookDev.lightDirection);
    if (!(std::isfinite(length) && length > 0)) throw InputError(lightWhere + ": the direction must be a nonzero vector");
    const glm::dvec3 direction = lookDev.lightDirection / length;
    if (light.type == LightType::Directional)
      light.direction = direction;
    else
      light.center = direction * glm::length(light.center);
  }
  return out;
}

void applyLookDev(Scene& scene, RenderScene& render, const LookDev& lookDev, GpuRenderer& renderer) {
  Scene edited = sceneWithLookDev(scene, lookDev);
  RenderShading shading = buildRenderShading(edited, render.geometry, &render.shading);
  renderer.updateShading(shading);
  render.shading = std::move(shading);
  scene = std::move(edited);
}

}  // namespace hairvk
