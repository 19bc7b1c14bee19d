// The renderer's scene as the shared path-tracing math reads it
// (shaders/render/scene_intersect.glsl): flat records in std430 layout, so the GPU
// renderer can upload the same arrays, and the non-owning view the C++
// accessors (render/scene_access.h) read them through.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

#include "math/bvh_records.h"

namespace hairvk {

struct MaterialRecord {
  int32_t type;  // MATERIAL_HAIR or MATERIAL_DIFFUSE
  float eta;
  float betaM;
  float betaN;
  glm::vec3 color;  // hair: sigma_a per unit radius; diffuse: reflectance
  float alpha;      // hair: cuticle tilt, radians
  float betaR;      // hair: lobe R's longitudinal roughness (Cycles' coat; betaM otherwise)
  float reserved[3];
};
static_assert(sizeof(MaterialRecord) == 48);

struct HairShadingRecord {
  glm::vec3 sigmaA;
  uint32_t material;
};
static_assert(sizeof(HairShadingRecord) == 16);

struct SphereRecord {
  glm::vec3 center;
  float radius;
  uint32_t material;
  uint32_t light;  // NO_LIGHT, or the sphere light this sphere is
  uint32_t reserved[2];
};
static_assert(sizeof(SphereRecord) == 32);

struct TriangleRecord {
  glm::vec3 p0;
  uint32_t material;
  glm::vec3 p1;
  float reserved0;
  glm::vec3 p2;
  float reserved1;
};
static_assert(sizeof(TriangleRecord) == 48);

struct LightRecord {
  glm::vec3 radiance;
  int32_t type;  // LIGHT_DIRECTIONAL, LIGHT_SPHERE, LIGHT_ENVIRONMENT, LIGHT_ENVIRONMENT_MAP (radiance = scale)
  glm::vec3 direction;
  float oneMinusCosMax;
  glm::vec3 center;
  float radius;
  float selectionProbability;  // next-event estimation's choice (shaders/render/lights.glsl)
  float selectionCdf;
  float reserved[2];
};
static_assert(sizeof(LightRecord) == 64);

struct RenderSceneView {
  BvhView hair;
  const HairShadingRecord* hairShading;  // one per segment
  uint32_t sphereCount;
  const SphereRecord* spheres;
  uint32_t triangleCount;
  const TriangleRecord* triangles;
  uint32_t lightCount;
  const LightRecord* lights;
  const MaterialRecord* materials;
  // The environment map (shaders/render/environment_map.glsl); width 0 without one.
  uint32_t environmentWidth;
  uint32_t environmentHeight;
  const glm::vec4* environmentTexels;        // row-major, top row first; w unused
  const float* environmentRowCdf;            // height + 1
  const float* environmentColumnCdf;         // height rows of width + 1
};

}  // namespace hairvk
