// Linear BVH over hair segments (Karras 2012), built on the CPU by the same
// passes the GPU build runs (shaders/geometry/bvh_build.glsl), over the
// records and views of math/bvh_records.h. The leaves are round linear
// segments or round cubic curves (the view's curve mode,
// shaders/geometry/bvh_traverse.glsl "Curve modes"); the build needs only
// their boxes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/hair_model.h"
#include "math/bvh_records.h"

namespace hairvk {

// The binary Karras tree the build makes first (passes 1-5).
struct BinaryBvh {
  std::vector<BvhBinaryNodeRecord> nodes;  // root = nodes[0]; empty without segments
  std::vector<uint32_t> segmentParent;     // node whose child is reference i (segment i without splitting)
};

// The tree the traversal reads: wide nodes, root = nodes[0]; empty
// without segments.
struct Bvh {
  std::vector<BvhNodeRecord> nodes;
};

// How finely the traversal flattens cubic curves (shaders/geometry/curve_cubic.glsl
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

// Linear segments without a tree (for buildLbvh, checkBvh, brute force);
// cubic curves: curveView in host/geometry/cubic_curves.h.
BvhView curveView(const SegmentBuffers& segments);

// The tree over `curves` for traversal.
BvhView makeBvhView(const Bvh& bvh, const BvhView& curves);
BvhView makeBvhView(const Bvh& bvh, const SegmentBuffers& segments);

// Over the curves of `curves` (a view without nodes: curveView), boxed by
// bvhPrimitiveBounds of its curve mode: the binary tree, then collapsed.
// maxLeafPieces > 1 (a power of two) splits references
// (shaders/geometry/bvh_traverse.glsl bvhPieceBounds): a long thin
// primitive is named by up to that many leaves, each boxed by its piece
// (bvhSegmentPieces decides how many); the tree's leaves then name the
// primitive in each. The device build (buildLbvhOnGpu) takes the same
// argument and builds the same bytes.
Bvh buildLbvh(const BvhView& curves, uint32_t maxLeafPieces = 1);

// The renderers' maxLeafPieces for hair (CPU reference and GPU): up to 4
// leaves a segment traced 1.1x-1.3x faster than one on straight.hair, and 4
// faster than 2; segments too short to gain (the fur ball's) stay whole,
// so such trees are the unsplit LBVH's (docs/performance.md).
inline constexpr uint32_t kSplitLeafPieces = 4;
Bvh buildLbvh(const SegmentBuffers& segments);  // linear segments
BinaryBvh buildBinaryLbvh(const BvhView& curves, uint32_t maxLeafPieces = 1);
Bvh collapseBvh(const BinaryBvh& binary);

// The tree's leaf slots: its references (one a segment without splitting).
uint32_t bvhLeafCount(const Bvh& bvh);

// The references buildLbvh(curves, maxLeafPieces) will make (the sum of
// bvhSegmentPieces), counted without building: what the host memory plan
// adds for the split before the tree is built.
uint64_t bvhReferenceCount(const BvhView& curves, uint32_t maxLeafPieces);

// Stable LSD radix sort of (key, value) pairs by keys of MORTON_KEY_BITS
// bits, as per-block histogram, prefix-sum and scatter passes.
void radixSortPairs(std::vector<uint32_t>& keys, std::vector<uint32_t>& values);

struct BvhCheck {
  std::string error;  // empty when the tree is valid
  uint32_t maxDepth = 0;  // wide levels on the longest root-to-leaf path
  // The most stack entries a traversal can need (shaders/geometry/bvh_traverse.glsl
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

// Checks the structure: every segment in one leaf slot, or with split
// references in a power of two p of them, every node
// but the root in exactly one slot, used slots before unused ones, every
// slot's decoded box (in the precision of either traversal) holding the
// boxes of the primitives below it (bvhPrimitiveBounds) and, for a leaf,
// its segment's solid (linear: both end balls; cubic: every control
// point's ball of the largest control radius, which hold the curve by the
// convex hull property); a segment in p > 1 leaves: each of its leaves'
// boxes holding a different one of its p pieces' boxes (bvhPieceBounds, in
// either precision); and a stack need the traversal's stack holds.
BvhCheck checkBvh(const Bvh& bvh, const BvhView& curves);

}  // namespace hairvk
