// Linear BVH over hair segments (Karras 2012), built on the CPU by the same
// passes the GPU build will run (shaders/bvh_build.glsl), and the views the
// shared traversal reads it through (host/host/shader_math.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/hair_model.h"

namespace hairvk {

// One node as the GPU reads it (std430, 64 bytes; layout described in
// shaders/bvh_node.glsl). child* carry BVH_LEAF_BIT for a segment.
struct BvhNodeRecord {
  glm::vec3 lo0;
  uint32_t child0;
  glm::vec3 hi0;
  uint32_t child1;
  glm::vec3 lo1;
  uint32_t parent;  // 0xFFFFFFFF for the root
  glm::vec3 hi1;
  uint32_t reserved;  // keeps the record 64 bytes
};
static_assert(sizeof(BvhNodeRecord) == 64, "BvhNodeRecord must match the std430 node");

struct Bvh {
  std::vector<BvhNodeRecord> nodes;     // root = nodes[0]; empty without segments
  std::vector<uint32_t> segmentParent;  // node whose child is segment i
};

Bvh buildLbvh(const SegmentBuffers& segments);

// Stable LSD radix sort of (key, value) pairs by keys of MORTON_KEY_BITS
// bits, as per-block histogram, prefix-sum and scatter passes.
void radixSortPairs(std::vector<uint32_t>& keys, std::vector<uint32_t>& values);

struct BvhCheck {
  std::string error;  // empty when the tree is valid
  uint32_t maxDepth = 0;  // internal levels on the longest root-to-leaf path
};

// Checks the structure: every segment in exactly one leaf, every internal
// node but the root the child of exactly one node, parents consistent,
// every child box inside its parent's box, leaf boxes containing their
// segment's solid, and a depth the traversal stack holds.
BvhCheck checkBvh(const Bvh& bvh, const SegmentBuffers& segments);

// What the shared code reads buffers through (see bvh_build.glsl and
// bvh_traverse.glsl). Non-owning, like a bound descriptor.
struct SortedKeysView {
  uint32_t count;
  const uint32_t* keys;
};

struct BvhView {
  uint32_t nodeCount;
  uint32_t segmentCount;
  const BvhNodeRecord* nodes;
  const glm::vec4* pointRadius;
  const uint32_t* segmentFirstPoint;
};

BvhView makeBvhView(const Bvh& bvh, const SegmentBuffers& segments);

}  // namespace hairvk
