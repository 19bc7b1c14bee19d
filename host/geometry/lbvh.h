// Linear BVH over hair segments (Karras 2012), built on the CPU by the same
// passes the GPU build runs (shaders/bvh_build.glsl), and the views the
// shared traversal reads it through (host/host/shader_math.h). The leaves
// are round linear segments or round cubic curves (the view's curve mode,
// shaders/bvh_traverse.glsl "Curve modes"); the build needs only their
// boxes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/hair_model.h"

namespace hairvk {

// The build's binary node (std430, 64 bytes; shaders/bvh_node.glsl).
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
// it (std430, 64 bytes; layout in shaders/bvh_node.glsl).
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

// The binary Karras tree the build makes first (passes 1-5).
struct BinaryBvh {
  std::vector<BvhBinaryNodeRecord> nodes;  // root = nodes[0]; empty without segments
  std::vector<uint32_t> segmentParent;     // node whose child is segment i
};

// The tree the traversal reads: wide nodes, root = nodes[0]; empty
// without segments.
struct Bvh {
  std::vector<BvhNodeRecord> nodes;
};

// How finely the traversal flattens cubic curves (shaders/curve_cubic.glsl
// CubicFlattening), the speed/accuracy knob: a curve is flattened to the
// fewest pieces, at most 2^maxDepth, that keep its deviation (Wang's bound)
// under tolerance x its largest radius. Each extra level doubles the pieces
// (about two more piece visits per ray crossing a curve) and quarters the
// bound; the depth cap binds only for curves whose bound exceeds
// tolerance x 4^maxDepth radii (64 radii with the defaults). A call then
// makes at most 2^(maxDepth+1) - 1 = 63 piece visits.
struct CurveFlattening {
  uint32_t maxDepth = 5;
  float tolerance = 1.0f / 16;
};

// The GLSL views' C++ twins (kernel side: shaders/bvh_kernel_view.glsl).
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

// Linear segments without a tree (for buildLbvh, checkBvh, brute force);
// cubic curves: curveView in host/geometry/cubic_curves.h.
BvhView curveView(const SegmentBuffers& segments);

// The tree over `curves` for traversal.
BvhView makeBvhView(const Bvh& bvh, const BvhView& curves);
BvhView makeBvhView(const Bvh& bvh, const SegmentBuffers& segments);

// Over the curves of `curves` (a view without nodes: curveView), boxed by
// bvhPrimitiveBounds of its curve mode: the binary tree, then collapsed.
Bvh buildLbvh(const BvhView& curves);
Bvh buildLbvh(const SegmentBuffers& segments);  // linear segments
BinaryBvh buildBinaryLbvh(const BvhView& curves);
Bvh collapseBvh(const BinaryBvh& binary);

// Stable LSD radix sort of (key, value) pairs by keys of MORTON_KEY_BITS
// bits, as per-block histogram, prefix-sum and scatter passes.
void radixSortPairs(std::vector<uint32_t>& keys, std::vector<uint32_t>& values);

struct BvhCheck {
  std::string error;  // empty when the tree is valid
  uint32_t maxDepth = 0;  // wide levels on the longest root-to-leaf path
  // The most stack entries a traversal can need (shaders/bvh_traverse.glsl
  // "Stack"): over root-to-leaf paths, one plus the sum of each node's
  // internal children less one.
  uint32_t maxStackNeed = 0;
};

// The surface area heuristic's cost of a tree as the traversal reads it
// (the wide nodes' decoded child boxes), over the root's area: the
// expected wide nodes visited and leaves tested by a ray through the root's
// box in a uniformly random direction and place, if it visited everything
// it crosses. nodes = 1 (the root) + the internal slots' areas; leaves =
// the leaf slots' areas (one segment each).
struct SahCost {
  double nodes = 0;
  double leaves = 0;
};
SahCost sahCost(const Bvh& bvh, const BvhView& curves);

// Checks the structure: every segment in exactly one leaf slot, every node
// but the root in exactly one slot, used slots before unused ones, every
// slot's decoded box (in the precision of either traversal) holding the
// boxes of the primitives below it (bvhPrimitiveBounds) and, for a leaf,
// its segment's solid (linear: both end balls; cubic: every control
// point's ball of the largest control radius, which hold the curve by the
// convex hull property), and a stack need the traversal's stack holds.
BvhCheck checkBvh(const Bvh& bvh, const BvhView& curves);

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
