// The BVH's records as the GPU stores them (std430,
// shaders/geometry/bvh_records.glsl) and the non-owning views the shared
// geometry math reads them through in C++ (math/geometry_access.h; kernel
// side: shaders/kernels/bvh_kernel_view.glsl).
#pragma once

#include <cstddef>
#include <cstdint>

#include <glm/glm.hpp>

#include "math/glsl_prelude.h"

namespace hairvk {

// The records of shaders/geometry/bvh_records.glsl, compiled once as C++.
namespace records {
using namespace ::hairvk::glsl;
#include "geometry/bvh_records.glsl"
}  // namespace records
using records::BvhBinaryNodeRecord;
using records::BvhLevelRecord;
using records::BvhNodeRecord;
using records::ReferenceBoxRecord;

// The C++ layout is the std430 one the kernels read.
static_assert(sizeof(BvhBinaryNodeRecord) == 64 && offsetof(BvhBinaryNodeRecord, hi0) == 16 &&
              offsetof(BvhBinaryNodeRecord, lo1) == 32 && offsetof(BvhBinaryNodeRecord, hi1) == 48);
static_assert(sizeof(BvhNodeRecord) == 64 && offsetof(BvhNodeRecord, quantLo) == 16 &&
              offsetof(BvhNodeRecord, quantHi) == 32 && offsetof(BvhNodeRecord, child) == 48);
static_assert(sizeof(ReferenceBoxRecord) == 32);
static_assert(sizeof(BvhLevelRecord) == 20, "std430 array stride of a struct of 5 uints");

// The GLSL views' C++ twins (kernel side: shaders/kernels/bvh_kernel_view.glsl).
// curveMode is BVH_CURVE_LINEAR (0) or BVH_CURVE_CUBIC (1); pointRadius
// then holds one point per strand point or four Bezier control points per
// curve (xyz, w = radius). The cubic fields are unused for linear.
struct BvhView {
  uint32_t nodeCount;
  uint32_t segmentCount;
  const BvhNodeRecord* nodes;
  const glm::vec4* pointRadius;
  const uint32_t* segmentFirstPoint;
  uint32_t curveMode = 0;
  uint32_t cubicMaxDepth = 0;
  float cubicTolerance = 0.0f;
};

// What the shared build reads sorted keys and binary nodes through
// (bvh_build.glsl). Non-owning, like a bound descriptor.
struct SortedKeysView {
  uint32_t count;
  const uint32_t* keys;
};
struct BinaryBvhView {
  uint32_t nodeCount;
  const BvhBinaryNodeRecord* nodes;
};

}  // namespace hairvk
