#include "geometry/sah_bvh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

#include "math/shader_math.h"

namespace hairvk {
namespace {

using f32::Aabb;

// Bins of the centres per axis and node: Wald (2007) found 16-32 as good as
// a sweep over every sorted centre, at a fraction of its cost.
constexpr uint32_t kSahBins = 32;
constexpr uint32_t kNoNode = 0xFFFFFFFFu;

glm::vec3 centreOf(const Aabb& box) { return 0.5f * (box.lo + box.hi); }

// A plane between bins of the centres along an axis: primitives whose
// centre lies in a bin up to `lastLeftBin` go left.
struct BinPlane {
  int axis;
  float lo;     // the centres' lowest coordinate on the axis
  float scale;  // bins per unit
  uint32_t lastLeftBin;

  uint32_t binOf(const Aabb& box) const {
    return std::min(kSahBins - 1, uint32_t((centreOf(box)[axis] - lo) * scale));
  }
};

struct Split {
  uint32_t middle;  // [begin, middle) left, [middle, end) right
  Aabb left, right;
};

Aabb boxOfRange(const std::vector<Aabb>& boxes, const uint32_t* first, const uint32_t* last) {
  Aabb box = f32::aabbEmpty();
  for (const uint32_t* p = first; p != last; ++p) box = f32::aabbUnion(box, boxes[*p]);
  return box;
}

// The least-cost plane over all axes, with its sides' boxes; none (axis -1)
// when the centres coincide.
BinPlane bestPlane(const std::vector<Aabb>& boxes, const uint32_t* first, const uint32_t* last, Split& sides) {
  Aabb centres = f32::aabbEmpty();
  for (const uint32_t* p = first; p != last; ++p) {
    const glm::vec3 c = centreOf(boxes[*p]);
    centres = f32::aabbUnion(centres, Aabb{c, c});
  }
  BinPlane best{-1, 0.0f, 0.0f, 0};
  double bestCost = std::numeric_limits<double>::max();
  for (int axis = 0; axis < 3; ++axis) {
    const float scale = float(kSahBins) / (centres.hi[axis] - centres.lo[axis]);
    if (!std::isfinite(scale)) continue;  // no extent: no plane separates them
    const BinPlane plane{axis, centres.lo[axis], scale, 0};
    std::array<Aabb, kSahBins> binBox;
    binBox.fill(f32::aabbEmpty());
    std::array<uint32_t, kSahBins> binCount{};
    for (const uint32_t* p = first; p != last; ++p) {
      const uint32_t bin = plane.binOf(boxes[*p]);
      binBox[bin] = f32::aabbUnion(binBox[bin], boxes[*p]);
      ++binCount[bin];
    }
    // What lies right of each plane, swept from the right.
    std::array<Aabb, kSahBins> rightBox;
    std::array<uint32_t, kSahBins> rightCount{};
    Aabb right = f32::aabbEmpty();
    uint32_t rightN = 0;
    for (uint32_t bin = kSahBins - 1; bin > 0; --bin) {
      right = f32::aabbUnion(right, binBox[bin]);
      rightN += binCount[bin];
      rightBox[bin] = right;
      rightCount[bin] = rightN;
    }
    Aabb left = f32::aabbEmpty();
    uint32_t leftN = 0;
    for (uint32_t bin = 0; bin + 1 < kSahBins; ++bin) {
      left = f32::aabbUnion(left, binBox[bin]);
      leftN += binCount[bin];
      if (leftN == 0 || rightCount[bin + 1] == 0) continue;
      const double cost = double(f32::aabbHalfArea(left)) * leftN +
                          double(f32::aabbHalfArea(rightBox[bin + 1])) * rightCount[bin + 1];
      if (cost < bestCost) {
        bestCost = cost;
        best = BinPlane{axis, plane.lo, scale, bin};
        sides.left = left;
        sides.right = rightBox[bin + 1];
      }
    }
  }
  return best;
}

// Partitions order[begin, end) at the best plane; coincident centres are
// halved, as no plane can tell them apart.
Split splitRange(const std::vector<Aabb>& boxes, std::vector<uint32_t>& order, uint32_t begin, uint32_t end) {
  uint32_t* first = order.data() + begin;
  uint32_t* last = order.data() + end;
  Split split;
  const BinPlane plane = bestPlane(boxes, first, last, split);
  if (plane.axis < 0) {
    split.middle = begin + (end - begin) / 2;
    split.left = boxOfRange(boxes, first, order.data() + split.middle);
    split.right = boxOfRange(boxes, order.data() + split.middle, last);
    return split;
  }
  const uint32_t* middle =
      std::partition(first, last, [&](uint32_t i) { return plane.binOf(boxes[i]) <= plane.lastLeftBin; });
  split.middle = uint32_t(middle - order.data());
  return split;
}

void setChild(BvhBinaryNodeRecord& node, int side, uint32_t child, const Aabb& box) {
  (side == 0 ? node.child0 : node.child1) = child;
  (side == 0 ? node.lo0 : node.lo1) = box.lo;
  (side == 0 ? node.hi0 : node.hi1) = box.hi;
}

}  // namespace

BinaryBvh buildBinarySahBvh(const BvhView& curves) {
  const uint32_t count = curves.segmentCount;
  if (count < 2) return buildBinaryLbvh(curves);  // one tree of at most one leaf
  std::vector<Aabb> boxes(count);
  for (uint32_t i = 0; i < count; ++i) boxes[i] = f32::bvhPrimitiveBounds(curves, i);
  std::vector<uint32_t> order(count);
  std::iota(order.begin(), order.end(), 0u);

  BinaryBvh bvh;
  bvh.nodes.assign(count - 1, BvhBinaryNodeRecord{});
  bvh.segmentParent.assign(count, 0);
  bvh.nodes[0].parent = kNoNode;
  struct Range {
    uint32_t node, begin, end;
  };
  std::vector<Range> pending{{0, 0, count}};
  uint32_t nextNode = 1;
  while (!pending.empty()) {
    const Range range = pending.back();
    pending.pop_back();
    const Split split = splitRange(boxes, order, range.begin, range.end);
    const uint32_t bounds[3] = {range.begin, split.middle, range.end};
    for (int side = 0; side < 2; ++side) {
      uint32_t child;
      if (bounds[side + 1] - bounds[side] == 1) {
        const uint32_t segment = order[bounds[side]];
        child = f32::BVH_LEAF_BIT | segment;
        bvh.segmentParent[segment] = range.node;
      } else {
        child = nextNode++;
        bvh.nodes[child].parent = range.node;
        pending.push_back({child, bounds[side], bounds[side + 1]});
      }
      setChild(bvh.nodes[range.node], side, child, side == 0 ? split.left : split.right);
    }
  }
  return bvh;
}

Bvh buildSahBvh(const BvhView& curves) { return collapseBvh(buildBinarySahBvh(curves)); }

}  // namespace hairvk
