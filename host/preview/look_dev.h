// Look development: the hair-material and light parameters the preview's
// panel edits, and the one path that applies them to a scene and to the GPU
// renderer, callable without a window (the tests take the same path).
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

#include "shading/hair_params.h"
#include "render/gpu_renderer.h"
#include "render/render_scene.h"
#include "io/scene.h"

namespace hairvk {

struct LookDev {
  uint32_t material = 0;  // index into Scene::materials, a hair material
  AbsorptionSource absorption = AbsorptionSource::SigmaA;
  // sigma_a; (eumelanin, pheomelanin, unused); or a colour, as in a scene file.
  glm::dvec3 absorptionValues{0};
  double betaM = 0.3;
  double betaN = 0.3;
  double alphaDeg = 2;
  double eta = 1.55;

  uint32_t light = 0;  // index into Scene::lights
  // The largest channel of the light's radiance (irradiance for a
  // directional light); its colour, the ratio of the channels, is kept.
  double lightIntensity = 1;
  // Unit. Directional: towards the light. Sphere: from the world origin to
  // its centre, at the same distance. An environment light has none.
  glm::dvec3 lightDirection{0, 1, 0};
};

bool lightHasDirection(const LightDesc& light);

// The parameters of `scene`'s hair material `material` and light `light`,
// absorption as sigma_a (the scene keeps no other form). Throws InputError
// when that material is not hair or either index is out of range.
LookDev lookDevOf(const Scene& scene, uint32_t material, uint32_t light);
// The first hair material and the first light with a direction (else light 0).
LookDev lookDevOf(const Scene& scene);

// `scene` with `lookDev` in its material and light, checked like a scene
// file's fields (InputError naming the parameter and its range).
Scene sceneWithLookDev(const Scene& scene, const LookDev& lookDev);

// What a change in the panel does: `scene` becomes sceneWithLookDev, the
// shading of `render` (made from `scene`, the geometry `renderer` was made
// with) is rebuilt from it and replaces the renderer's, and accumulation
// restarts at 0 samples. The geometry is left alone: no file is read, no
// curve or BVH built. On InputError nothing changes.
void applyLookDev(Scene& scene, RenderScene& render, const LookDev& lookDev, GpuRenderer& renderer);

}  // namespace hairvk
