// The renderer's scene as the shared path-tracing math reads it
// (shaders/render/scene_intersect.glsl): the flat std430 records of
// shaders/render/scene_records.glsl, which the GPU renderer uploads as they
// are, and the non-owning view the C++ accessors (math/scene_access.h)
// read them through.
#pragma once

#include <cstddef>
#include <cstdint>

#include <glm/glm.hpp>

#include "math/bvh_records.h"
#include "math/glsl_prelude.h"

namespace hairvk {

// The records of shaders/render/scene_records.glsl, compiled once as C++
// (shared by both precisions of the math). Its include guard keeps the
// shared render math (render_math.h) from declaring them again inside
// hairvk::f32 / hairvk::f64.
namespace records {
using namespace ::hairvk::glsl;
#include "render/scene_records.glsl"
}  // namespace records
using records::HairShadingRecord;
using records::LightRecord;
using records::MaterialRecord;
using records::SphereRecord;
using records::TriangleRecord;

// The C++ layout is the std430 one the kernels read.
static_assert(sizeof(MaterialRecord) == 48 && offsetof(MaterialRecord, color) == 16 &&
              offsetof(MaterialRecord, betaR) == 32);
static_assert(sizeof(HairShadingRecord) == 16);
static_assert(sizeof(SphereRecord) == 32 && offsetof(SphereRecord, material) == 16);
static_assert(sizeof(TriangleRecord) == 48 && offsetof(TriangleRecord, p1) == 16 && offsetof(TriangleRecord, p2) == 32);
static_assert(sizeof(LightRecord) == 80 && offsetof(LightRecord, direction) == 16 &&
              offsetof(LightRecord, center) == 32 && offsetof(LightRecord, selectionProbability) == 48 &&
              offsetof(LightRecord, mapRotation) == 64);

struct RenderSceneView {
  BvhView hair{};
  const HairShadingRecord* hairShading = nullptr;  // one per segment
  uint32_t sphereCount = 0;
  const SphereRecord* spheres = nullptr;
  uint32_t triangleCount = 0;
  const TriangleRecord* triangles = nullptr;
  uint32_t lightCount = 0;
  const LightRecord* lights = nullptr;
  const MaterialRecord* materials = nullptr;
  // The environment map (shaders/render/environment_map.glsl); width 0 without one.
  uint32_t environmentWidth = 0;
  uint32_t environmentHeight = 0;
  const glm::vec4* environmentTexels = nullptr;        // row-major, top row first; w unused
  const float* environmentRowCdf = nullptr;            // height + 1
  const float* environmentColumnCdf = nullptr;         // height rows of width + 1
};

}  // namespace hairvk
