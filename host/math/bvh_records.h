// The BVH's records as the GPU stores them (std430) and the non-owning views
// the shared geometry math reads them through in C++
// (math/geometry_access.h); kernel side: shaders/geometry/bvh_node.glsl and
// shaders/kernels/bvh_kernel_view.glsl.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

namespace hairvk {

// The build's binary node (std430, 64 bytes; shaders/geometry/bvh_node.glsl).
// child* carry BVH_LEAF_BIT for a segment.
struct BvhBinaryNodeRecord {
  glm::vec3 lo0;
  uint32_t child0;
  glm::vec3 hi0;
  uint32_t child1;
  glm::vec3 lo1;
  uint32_t parent;  // 0xFFFFFFFF for the root
  glm::vec3 hi1;
  uint32_t reserved;  // keeps the record 64 bytes
};
static_assert(sizeof(BvhBinaryNodeRecord) == 64, "BvhBinaryNodeRecord must match the std430 node");

// The traversal's wide node with quantised child boxes, as the GPU reads
// it (std430, 64 bytes; layout in shaders/geometry/bvh_node.glsl).
struct BvhNodeRecord {
  glm::vec3 origin;
  uint32_t scaleExponents;
  glm::uvec3 quantLo;
  uint32_t reserved0;
  glm::uvec3 quantHi;
  uint32_t reserved1;
  glm::uvec4 child;  // BVH_LEAF_BIT | segment, a node, or BVH_NO_CHILD
};
static_assert(sizeof(BvhNodeRecord) == 64, "BvhNodeRecord must match the std430 node");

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
