#include "geometry/lbvh.h"

#include <algorithm>
#include <optional>

#include "math/shader_math.h"

namespace hairvk {
namespace {

using f32::Aabb;

constexpr uint32_t kNoNode = 0xFFFFFFFFu;
// Elements per radix-sort block: one workgroup's tile in the GPU passes.
constexpr std::size_t kRadixBlockSize = 4096;

// Whether a box holds primitive i's solid: for a linear segment both end
// balls; for a cubic curve every control point's ball of the largest
// control radius (their hull holds the curve).
bool boxHoldsPrimitive(const Aabb& box, const BvhView& curves, uint32_t i) {
  auto holdsBall = [&](glm::vec3 centre, float r) {
    return glm::all(glm::lessThanEqual(box.lo, centre - r)) && glm::all(glm::lessThanEqual(centre + r, box.hi));
  };
  if (curves.curveMode == f32::BVH_CURVE_CUBIC) {
    const f32::CubicCurve curve = f32::bvhCubicCurveAt(curves, i);
    const float r = f32::cubicMaxRadius(curve);
    bool holds = true;
    for (const glm::vec4& c : curve.control) holds = holds && holdsBall(glm::vec3(c), r);
    return holds;
  }
  const f32::CurveSegment s = f32::bvhSegmentAt(curves, i);
  return holdsBall(s.p0, s.r0) && holdsBall(s.p1, s.r1);
}

void radixScanPass(std::vector<uint32_t>& counts);

// The leaves' references: a box and the primitive it names.
struct References {
  std::vector<Aabb> boxes;
  std::vector<uint32_t> segment;
};

}  // namespace

uint64_t bvhReferenceCount(const BvhView& curves, uint32_t maxLeafPieces) {
  uint64_t references = 0;
  for (uint32_t i = 0; i < curves.segmentCount; ++i) references += f32::bvhSegmentPieces(curves, i, maxLeafPieces);
  return references;
}

namespace {

// Pass 1: each primitive's pieces (bvhSegmentPieces), numbered by an
// exclusive scan of their counts, and each piece's box.
References referencesPass(const BvhView& curves, uint32_t maxLeafPieces) {
  std::vector<uint32_t> first(curves.segmentCount + 1);
  for (uint32_t i = 0; i < curves.segmentCount; ++i) first[i] = f32::bvhSegmentPieces(curves, i, maxLeafPieces);
  radixScanPass(first);
  References references;
  references.boxes.resize(first.back());
  references.segment.resize(first.back());
  for (uint32_t i = 0; i < curves.segmentCount; ++i) {
    const uint32_t pieces = first[i + 1] - first[i];
    for (uint32_t piece = 0; piece < pieces; ++piece) {
      references.boxes[first[i] + piece] = f32::bvhPieceBounds(curves, i, piece, pieces);
      references.segment[first[i] + piece] = i;
    }
  }
  return references;
}

// Pass 1b (a reduction on the GPU): the box of the boxes' centres.
Aabb centroidBoundsPass(const std::vector<Aabb>& boxes) {
  Aabb bounds = f32::aabbEmpty();
  for (const Aabb& box : boxes) {
    const glm::vec3 centre = 0.5f * (box.lo + box.hi);
    bounds.lo = glm::min(bounds.lo, centre);
    bounds.hi = glm::max(bounds.hi, centre);
  }
  return bounds;
}

// Sort pass a: per block, how many keys have each digit. Digit-major layout
// (counts[digit * blocks + block]) so one exclusive scan yields stable
// destinations.
std::vector<uint32_t> radixHistogramPass(const std::vector<uint32_t>& keys, uint32_t pass) {
  const std::size_t blocks = (keys.size() + kRadixBlockSize - 1) / kRadixBlockSize;
  std::vector<uint32_t> counts(f32::RADIX_BUCKETS * blocks, 0);
  for (std::size_t i = 0; i < keys.size(); ++i) {
    ++counts[f32::radixDigit(keys[i], pass) * blocks + i / kRadixBlockSize];
  }
  return counts;
}

// Sort pass b: exclusive prefix sum, in place.
void radixScanPass(std::vector<uint32_t>& counts) {
  uint32_t sum = 0;
  for (uint32_t& count : counts) {
    const uint32_t c = count;
    count = sum;
    sum += c;
  }
}

// Sort pass c: each block writes its elements, in order, from its offset
// for their digit (on the GPU: ranks within the block from shared memory).
void radixScatterPass(const std::vector<uint32_t>& keys, const std::vector<uint32_t>& values, uint32_t pass,
                      std::vector<uint32_t> offsets, std::vector<uint32_t>& keysOut, std::vector<uint32_t>& valuesOut) {
  const std::size_t blocks = (keys.size() + kRadixBlockSize - 1) / kRadixBlockSize;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const uint32_t destination = offsets[f32::radixDigit(keys[i], pass) * blocks + i / kRadixBlockSize]++;
    keysOut[destination] = keys[i];
    valuesOut[destination] = values[i];
  }
}

// The box of a child as its parent stores it.
Aabb childBox(const std::vector<BvhBinaryNodeRecord>& nodes, const std::vector<Aabb>& segmentBoxes, uint32_t child) {
  if (child & f32::BVH_LEAF_BIT) return segmentBoxes[child & ~f32::BVH_LEAF_BIT];
  const BvhBinaryNodeRecord& n = nodes[child];
  Aabb a{n.lo0, n.hi0};
  Aabb b{n.lo1, n.hi1};
  return f32::aabbUnion(a, b);
}

void setChild(BvhBinaryNodeRecord& node, int side, uint32_t child, const Aabb& box) {
  (side == 0 ? node.child0 : node.child1) = child;
  (side == 0 ? node.lo0 : node.lo1) = box.lo;
  (side == 0 ? node.hi0 : node.hi1) = box.hi;
}

}  // namespace

void radixSortPairs(std::vector<uint32_t>& keys, std::vector<uint32_t>& values) {
  std::vector<uint32_t> keysOut(keys.size());
  std::vector<uint32_t> valuesOut(values.size());
  for (uint32_t pass = 0; pass < f32::RADIX_PASSES; ++pass) {
    std::vector<uint32_t> offsets = radixHistogramPass(keys, pass);
    radixScanPass(offsets);
    radixScatterPass(keys, values, pass, std::move(offsets), keysOut, valuesOut);
    keys.swap(keysOut);
    values.swap(valuesOut);
  }
}

Bvh buildLbvh(const SegmentBuffers& segments) { return buildLbvh(curveView(segments)); }

Bvh buildLbvh(const BvhView& curves, uint32_t maxLeafPieces) {
  return collapseBvh(buildBinaryLbvh(curves, maxLeafPieces));
}

BinaryBvh buildBinaryLbvh(const BvhView& curves, uint32_t maxLeafPieces) {
  BinaryBvh bvh;
  if (curves.segmentCount == 0) return bvh;
  const References references = referencesPass(curves, maxLeafPieces);
  const std::vector<Aabb>& boxes = references.boxes;
  const std::size_t count = boxes.size();
  bvh.segmentParent.assign(count, 0);
  if (count == 1) {
    bvh.nodes.resize(1);
    setChild(bvh.nodes[0], 0, f32::BVH_LEAF_BIT, boxes[0]);
    setChild(bvh.nodes[0], 1, f32::BVH_NO_CHILD, f32::aabbEmpty());
    bvh.nodes[0].parent = kNoNode;
    return bvh;
  }

  // Pass 2: keys.
  const Aabb centroids = centroidBoundsPass(boxes);
  std::vector<uint32_t> keys(count);
  std::vector<uint32_t> order(count);
  for (std::size_t i = 0; i < count; ++i) {
    keys[i] = f32::mortonCodeOfBox(boxes[i], centroids);
    order[i] = uint32_t(i);
  }
  // Pass 3: sort.
  radixSortPairs(keys, order);

  // Pass 4: hierarchy; leaves name references, not sorted positions.
  bvh.nodes.assign(count - 1, BvhBinaryNodeRecord{});
  bvh.nodes[0].parent = kNoNode;
  const SortedKeysView keysView{uint32_t(count), keys.data()};
  for (uint32_t i = 0; i + 1 < count; ++i) {
    const f32::KarrasNode karras = f32::karrasInternalNode(keysView, i);
    for (int side = 0; side < 2; ++side) {
      uint32_t child = karras.child[side];
      if (child & f32::BVH_LEAF_BIT) {
        child = f32::BVH_LEAF_BIT | order[child & ~f32::BVH_LEAF_BIT];
        bvh.segmentParent[child & ~f32::BVH_LEAF_BIT] = i;
      } else {
        bvh.nodes[child].parent = i;
      }
      (side == 0 ? bvh.nodes[i].child0 : bvh.nodes[i].child1) = child;
    }
  }

  // Pass 5: boxes bottom-up. Each reference climbs; the first arrival at a
  // node stops, the second (its sibling is then complete) writes the node,
  // its leaves now naming the segments they reference.
  std::vector<uint32_t> arrivals(bvh.nodes.size(), 0);
  const auto named = [&](uint32_t child) {
    return child & f32::BVH_LEAF_BIT ? f32::BVH_LEAF_BIT | references.segment[child & ~f32::BVH_LEAF_BIT] : child;
  };
  for (std::size_t reference = 0; reference < count; ++reference) {
    for (uint32_t node = bvh.segmentParent[reference]; node != kNoNode; node = bvh.nodes[node].parent) {
      if (arrivals[node]++ == 0) break;
      BvhBinaryNodeRecord& record = bvh.nodes[node];
      setChild(record, 0, named(record.child0), childBox(bvh.nodes, boxes, record.child0));
      setChild(record, 1, named(record.child1), childBox(bvh.nodes, boxes, record.child1));
    }
  }
  return bvh;
}

Bvh collapseBvh(const BinaryBvh& binary) {
  Bvh bvh;
  if (binary.nodes.empty()) return bvh;
  const BinaryBvhView view{uint32_t(binary.nodes.size()), binary.nodes.data()};
  // Pass 6a: marks, parents before children (the GPU goes level by level).
  std::vector<uint32_t> wideIndex(binary.nodes.size() + 1, 0);
  wideIndex[0] = 1;
  std::vector<uint32_t> pending{0};
  while (!pending.empty()) {
    const uint32_t node = pending.back();
    pending.pop_back();
    const BvhBinaryNodeRecord& record = binary.nodes[node];
    for (const uint32_t child : {record.child0, record.child1}) {
      if (!(child & f32::BVH_LEAF_BIT)) pending.push_back(child);
    }
    if (!wideIndex[node]) continue;
    const f32::BvhWideChildren children = f32::bvhWideChildren(view, node);
    for (uint32_t slot = 0; slot < children.count; ++slot) {
      if (!(children.child[slot] & f32::BVH_LEAF_BIT)) wideIndex[children.child[slot]] = 1;
    }
  }
  // Pass 6b: numbering.
  radixScanPass(wideIndex);
  // Pass 6c: encoding.
  bvh.nodes.resize(wideIndex.back());
  for (uint32_t node = 0; node < binary.nodes.size(); ++node) {
    if (wideIndex[node + 1] == wideIndex[node]) continue;
    f32::BvhWideChildren children = f32::bvhWideChildren(view, node);
    for (uint32_t slot = 0; slot < children.count; ++slot) {
      if (!(children.child[slot] & f32::BVH_LEAF_BIT)) children.child[slot] = wideIndex[children.child[slot]];
    }
    const f32::BvhWideNode wide = f32::bvhEncodeWideNode(children);
    BvhNodeRecord& record = bvh.nodes[wideIndex[node]];
    record = BvhNodeRecord{};
    record.origin = wide.origin;
    record.scaleExponents = wide.scaleExponents;
    record.quantLo = wide.quantLo;
    record.quantHi = wide.quantHi;
    record.child = glm::uvec4(wide.child[0], wide.child[1], wide.child[2], wide.child[3]);
  }
  return bvh;
}

uint32_t bvhLeafCount(const Bvh& bvh) {
  uint32_t leaves = 0;
  for (const BvhNodeRecord& node : bvh.nodes)
    for (uint32_t slot = 0; slot < f32::BVH_WIDTH; ++slot)
      leaves += node.child[slot] != f32::BVH_NO_CHILD && (node.child[slot] & f32::BVH_LEAF_BIT) != 0;
  return leaves;
}

namespace {

// The box of primitive i's solid in double (the balls boxHoldsPrimitive
// tests), without bvhPrimitiveBounds' rounding pad.
f64::Aabb primitiveSolidBox(const BvhView& curves, uint32_t i) {
  f64::Aabb box = f64::aabbEmpty();
  auto addBall = [&](glm::dvec3 centre, double r) {
    box.lo = glm::min(box.lo, centre - r);
    box.hi = glm::max(box.hi, centre + r);
  };
  if (curves.curveMode == f32::BVH_CURVE_CUBIC) {
    const f64::CubicCurve curve = f64::bvhCubicCurveAt(curves, i);
    for (const glm::dvec4& c : curve.control) addBall(glm::dvec3(c), f64::cubicMaxRadius(curve));
  } else {
    const f64::CurveSegment s = f64::bvhSegmentAt(curves, i);
    addBall(s.p0, s.r0);
    addBall(s.p1, s.r1);
  }
  return box;
}

}  // namespace

BvhCheck checkBvh(const Bvh& bvh, const BvhView& curves) {
  BvhCheck check;
  const std::size_t count = curves.segmentCount;
  if ((count == 0) != bvh.nodes.empty()) {
    check.error = std::to_string(bvh.nodes.size()) + " nodes over " + std::to_string(count) + " segments";
    return check;
  }
  if (count == 0) return check;
  const BvhView view = makeBvhView(bvh, curves);
  std::vector<uint32_t> leafSeen(count, 0);
  std::vector<bool> reached(bvh.nodes.size(), false);
  // Structure, depth-first from the root, with the stack need of the path
  // so far: entering a node with k internal children, a traversal holds up
  // to k - 1 more entries while it descends into one of them.
  struct Visit {
    uint32_t node, depth, stackNeed;
  };
  std::vector<Visit> pending{{0, 1, 1}};
  std::vector<uint32_t> preorder;
  reached[0] = true;
  auto fail = [&](uint32_t node, const std::string& what) { check.error = "node " + std::to_string(node) + ": " + what; };
  while (!pending.empty() && check.error.empty()) {
    const Visit visit = pending.back();
    pending.pop_back();
    preorder.push_back(visit.node);
    const BvhNodeRecord& record = bvh.nodes[visit.node];
    uint32_t internalChildren = 0;
    for (uint32_t slot = 0; slot < f32::BVH_WIDTH; ++slot) {
      const uint32_t child = record.child[slot];
      if (child != f32::BVH_NO_CHILD && !(child & f32::BVH_LEAF_BIT)) ++internalChildren;
    }
    bool unusedSeen = false;
    for (uint32_t slot = 0; slot < f32::BVH_WIDTH && check.error.empty(); ++slot) {
      const uint32_t child = record.child[slot];
      if (child == f32::BVH_NO_CHILD) {
        unusedSeen = true;
        if (slot == 0 || (slot == 1 && count > 1)) fail(visit.node, "fewer than two children");
      } else if (unusedSeen) {
        fail(visit.node, "a used slot after an unused one");
      } else if (child & f32::BVH_LEAF_BIT) {
        const uint32_t segment = child & ~f32::BVH_LEAF_BIT;
        if (segment >= count) {
          fail(visit.node, "leaf names segment " + std::to_string(segment) + " of " + std::to_string(count));
        } else {
          ++leafSeen[segment];
        }
      } else if (child >= bvh.nodes.size() || reached[child]) {
        fail(visit.node, "child " + std::to_string(child) + " out of range or reached twice");
      } else {
        reached[child] = true;
        pending.push_back({child, visit.depth + 1, visit.stackNeed + internalChildren - 1});
      }
    }
    check.maxDepth = std::max(check.maxDepth, visit.depth);
    check.maxStackNeed = std::max(check.maxStackNeed, visit.stackNeed);
  }
  if (check.error.empty() && preorder.size() != bvh.nodes.size()) {
    check.error = std::to_string(bvh.nodes.size() - preorder.size()) + " nodes unreachable from the root";
  }
  for (uint32_t segment = 0; segment < count && check.error.empty(); ++segment) {
    const uint32_t leaves = leafSeen[segment];
    if (leaves == 0) check.error = "segment " + std::to_string(segment) + " in no leaf";
    if (leaves & (leaves - 1)) check.error = "segment " + std::to_string(segment) + " in " + std::to_string(leaves) +
                                             " leaves, not a power of two";
  }
  // Boxes, children before parents. The float traversal's decoded boxes
  // must hold the padded primitive boxes below them (as the build rounds
  // them to); the double traversal's, exact sums of the same values, may
  // differ from those by the float rounding, so they must hold the solids.
  struct Below {
    Aabb padded = f32::aabbEmpty();
    f64::Aabb solid = f64::aabbEmpty();
  };
  std::vector<Below> subtree(bvh.nodes.size());
  // A split segment's pieces its leaves hold so far, a bit each.
  std::vector<uint32_t> piecesHeld(count, 0);
  const auto holdsPiece = [&](uint32_t node, uint32_t slot, const Aabb& boxFloat, const f64::Aabb& boxDouble,
                              uint32_t segment) -> std::optional<Below> {
    const uint32_t pieces = leafSeen[segment];
    for (uint32_t piece = 0; piece < pieces && piece < 32; ++piece) {
      const Aabb padded = f32::bvhPieceBounds(curves, segment, piece, pieces);
      const f64::Aabb solid = f64::bvhPieceBounds(curves, segment, piece, pieces);
      if (!(piecesHeld[segment] >> piece & 1u) && f32::aabbContains(boxFloat, padded) &&
          f64::aabbContains(boxDouble, solid)) {
        piecesHeld[segment] |= 1u << piece;
        return Below{padded, solid};
      }
    }
    fail(node, "box of slot " + std::to_string(slot) + " holds none of the pieces of segment " +
                   std::to_string(segment) + " its other leaves do not");
    return std::nullopt;
  };
  for (auto node = preorder.rbegin(); node != preorder.rend() && check.error.empty(); ++node) {
    const f32::BvhWideNode nodeFloat = f32::bvhNodeAt(view, *node);
    const f64::BvhWideNode nodeDouble = f64::bvhNodeAt(view, *node);
    for (uint32_t slot = 0; slot < f32::BVH_WIDTH && check.error.empty(); ++slot) {
      const uint32_t child = nodeFloat.child[slot];
      if (child == f32::BVH_NO_CHILD) continue;
      const bool leaf = child & f32::BVH_LEAF_BIT;
      const uint32_t segment = child & ~f32::BVH_LEAF_BIT;
      const f32::Aabb boxFloat = f32::bvhWideChildBox(nodeFloat, slot);
      const f64::Aabb boxDouble = f64::bvhWideChildBox(nodeDouble, slot);
      const bool piece = leaf && leafSeen[segment] > 1;
      Below below;
      if (piece) {
        const std::optional<Below> held = holdsPiece(*node, slot, boxFloat, boxDouble, segment);
        if (!held) break;
        below = *held;
      } else {
        below = leaf ? Below{f32::bvhPrimitiveBounds(curves, segment), primitiveSolidBox(curves, segment)}
                     : subtree[child];
      }
      if (!f32::aabbContains(boxFloat, below.padded) || !f64::aabbContains(boxDouble, below.solid) ||
          (leaf && !piece && !boxHoldsPrimitive(boxFloat, curves, segment))) {
        fail(*node, "box of slot " + std::to_string(slot) + " does not contain what lies below it");
      }
      subtree[*node].padded = f32::aabbUnion(subtree[*node].padded, below.padded);
      subtree[*node].solid = f64::aabbUnion(subtree[*node].solid, below.solid);
    }
  }
  if (check.error.empty() && check.maxStackNeed > f32::BVH_STACK_SIZE) {
    check.error = "a traversal may need " + std::to_string(check.maxStackNeed) + " stack entries, more than " +
                  std::to_string(f32::BVH_STACK_SIZE);
  }
  return check;
}

SahCost sahCost(const Bvh& bvh, const BvhView& curves) {
  if (bvh.nodes.empty()) return {};
  const BvhView view = makeBvhView(bvh, curves);
  double internalArea = 0, leafArea = 0, rootArea = 0;
  for (uint32_t node = 0; node < bvh.nodes.size(); ++node) {
    const f32::BvhWideNode wide = f32::bvhNodeAt(view, node);
    Aabb nodeBox = f32::aabbEmpty();
    for (uint32_t slot = 0; slot < f32::BVH_WIDTH; ++slot) {
      if (wide.child[slot] == f32::BVH_NO_CHILD) continue;
      const Aabb box = f32::bvhWideChildBox(wide, slot);
      nodeBox = f32::aabbUnion(nodeBox, box);
      (wide.child[slot] & f32::BVH_LEAF_BIT ? leafArea : internalArea) += f32::aabbHalfArea(box);
    }
    if (node == 0) rootArea = f32::aabbHalfArea(nodeBox);
  }
  if (rootArea == 0) return {1, 0};  // no ray crosses a box without area
  return {1 + internalArea / rootArea, leafArea / rootArea};
}

BvhView curveView(const SegmentBuffers& segments) {
  return BvhView{0, uint32_t(segments.segmentFirstPoint.size()), nullptr, segments.pointRadius.data(),
                 segments.segmentFirstPoint.data(), f32::BVH_CURVE_LINEAR};
}

BvhView makeBvhView(const Bvh& bvh, const BvhView& curves) {
  BvhView view = curves;
  view.nodeCount = uint32_t(bvh.nodes.size());
  view.nodes = bvh.nodes.data();
  return view;
}

BvhView makeBvhView(const Bvh& bvh, const SegmentBuffers& segments) {
  return makeBvhView(bvh, curveView(segments));
}

}  // namespace hairvk
