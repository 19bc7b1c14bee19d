// Per-element steps of the LBVH build (shared GLSL/C++ math, see
// docs/conventions.md). The passes that call them, in order:
//   1. references: bvhSegmentPieces per segment (bvh_traverse.glsl: 1, or
//      with split references up to a maximum, a power of two), an exclusive
//      scan of them numbering each segment's references (the leaves), then
//      bvhPieceBounds per reference (the linear segment's or cubic curve's
//      box, or its piece's) and its segment; reduce the box of the
//      references' centroids.
//   2. keys: mortonCodeOfBox per reference; value = reference index.
//   Passes 3-5 run over references; pass 5 names each leaf by its
//   reference's segment as it writes the boxes.
//   3. sort: LSD radix sort of (key, index), RADIX_PASSES passes of
//      RADIX_DIGIT_BITS bits; each pass is a per-block histogram, a prefix
//      sum over (digit, block), and a stable scatter, so no pass waits for
//      another workgroup.
//   4. hierarchy: karrasInternalNode per internal node (Karras 2012).
//   5. bounds bottom-up: every node's child boxes once its children's are
//      done. The CPU climbs from each leaf, the second arrival at a node
//      writing it; the GPU lists the internal nodes by depth, one dispatch
//      per level from the root (lbvh_node_levels.comp), then writes the
//      boxes one dispatch per level from the deepest (lbvh_node_boxes.comp),
//      so only the barriers between dispatches order the writes.
//   6. collapse into the wide tree (bvh_node.glsl): bvhWideChildren picks
//      each wide node's children by opening, while fewer than BVH_WIDTH,
//      the internal child of largest surface area (the usual greedy
//      collapse). The root is a wide node, and so is every internal child
//      a wide node keeps: marked top-down, one binary level at a time.
//      Wide nodes are numbered in binary-node order (an exclusive scan of
//      the marks), so both builds number them alike, and encoded by
//      bvhEncodeWideNode.
//
// Buffer access. Karras reads sorted keys at indices it computes, so the
// shared code reads them through an accessor the includer defines:
//   before including: struct SortedKeysView { uint count; ... };
//   after including:  uint sortedKeyAt(SortedKeysView keys, uint index);
// In a kernel the view carries only the count and the accessor reads the
// bound buffer; in C++ (host/math/shader_math.h) the view also holds
// the array. The collapse reads binary nodes likewise:
//   before including: struct BinaryBvhView { uint nodeCount; ... };
//   after including:  BvhBinaryNode bvhBinaryNodeAt(BinaryBvhView view, uint nodeIndex);

const uint MORTON_BITS_PER_AXIS = 10u;
const uint MORTON_KEY_BITS = 30u;
const uint RADIX_DIGIT_BITS = 8u;
const uint RADIX_BUCKETS = 256u;
const uint RADIX_PASSES = 4u;  // ceil(MORTON_KEY_BITS / RADIX_DIGIT_BITS)
// Each internal level lengthens the extended-key common prefix (at most
// MORTON_KEY_BITS + 31, karrasCommonPrefix), so a tree has at most this many.
const uint BVH_MAX_INTERNAL_LEVELS = MORTON_KEY_BITS + 32u;

SHARED_FN uint sortedKeyAt(SortedKeysView keys, uint index);
SHARED_FN BvhBinaryNode bvhBinaryNodeAt(BinaryBvhView view, uint nodeIndex);

SHARED_FN uint radixDigit(uint key, uint pass) {
  return (key >> (pass * RADIX_DIGIT_BITS)) & (RADIX_BUCKETS - 1u);
}

// Spreads the low 10 bits of x to every third bit (bit i -> bit 3i).
SHARED_FN uint mortonSpreadBits(uint x) {
  x &= 0x3FFu;
  x = (x | (x << 16u)) & 0x030000FFu;
  x = (x | (x << 8u)) & 0x0300F00Fu;
  x = (x | (x << 4u)) & 0x030C30C3u;
  x = (x | (x << 2u)) & 0x09249249u;
  return x;
}

// 30-bit Morton code of a point with coordinates in [0, 1]; x is the most
// significant axis.
SHARED_FN uint mortonCode(Real3 unitPoint) {
  Real cells = Real(1u << MORTON_BITS_PER_AXIS);
  Real3 cell = clamp(unitPoint * cells, Real3(Real(0)), Real3(cells - Real(1)));
  return (mortonSpreadBits(uint(cell.x)) << 2u) | (mortonSpreadBits(uint(cell.y)) << 1u) |
         mortonSpreadBits(uint(cell.z));
}

// Morton code of a box's centre, normalised to the box of all centres.
// Flat axes of that box (all centres in one plane) map to 0.
SHARED_FN uint mortonCodeOfBox(Aabb box, Aabb centroidBounds) {
  Real3 extent = centroidBounds.hi - centroidBounds.lo;
  Real3 centre = Real(0.5) * (box.lo + box.hi);
  Real3 unitPoint = Real3(Real(0));
  if (extent.x > Real(0)) unitPoint.x = (centre.x - centroidBounds.lo.x) / extent.x;
  if (extent.y > Real(0)) unitPoint.y = (centre.y - centroidBounds.lo.y) / extent.y;
  if (extent.z > Real(0)) unitPoint.z = (centre.z - centroidBounds.lo.z) / extent.z;
  return mortonCode(unitPoint);
}

SHARED_FN int countLeadingZeros32(uint x) {
  return 31 - findMSB(x);  // findMSB(0) = -1
}

// Karras' delta: length of the common prefix of sorted keys i and j, keys
// extended by their sorted index to break ties (so equal keys still give a
// binary tree); -1 when j is out of range. At most MORTON_KEY_BITS + 31,
// which bounds the tree depth (bvh_traverse.glsl).
SHARED_FN int karrasCommonPrefix(SortedKeysView keys, int i, int j) {
  if (j < 0 || j >= int(keys.count)) {
    return -1;
  }
  uint keyI = sortedKeyAt(keys, uint(i));
  uint keyJ = sortedKeyAt(keys, uint(j));
  if (keyI != keyJ) {
    return countLeadingZeros32(keyI ^ keyJ) - int(32u - MORTON_KEY_BITS);
  }
  return int(MORTON_KEY_BITS) + countLeadingZeros32(uint(i) ^ uint(j));
}

struct KarrasNode {
  uint child[2];  // BVH_LEAF_BIT | sorted position, or an internal node
};

// Children of internal node i (0 <= i < count - 1, count >= 2): find the
// range of sorted keys the node covers (direction from the neighbour with
// the longer common prefix, length by exponential then binary search), then
// the split, the last position sharing more than the range's common prefix
// with its first key. Leaves are sorted positions, not segment indices.
SHARED_FN KarrasNode karrasInternalNode(SortedKeysView keys, uint nodeIndex) {
  int i = int(nodeIndex);
  int direction = karrasCommonPrefix(keys, i, i + 1) > karrasCommonPrefix(keys, i, i - 1) ? 1 : -1;
  int deltaMin = karrasCommonPrefix(keys, i, i - direction);
  int lengthMax = 2;
  while (karrasCommonPrefix(keys, i, i + lengthMax * direction) > deltaMin) {
    lengthMax *= 2;
  }
  int length = 0;
  for (int step = lengthMax / 2; step >= 1; step /= 2) {
    if (karrasCommonPrefix(keys, i, i + (length + step) * direction) > deltaMin) {
      length += step;
    }
  }
  int j = i + length * direction;
  int deltaNode = karrasCommonPrefix(keys, i, j);
  int split = 0;
  int step = length;
  do {
    step = (step + 1) / 2;
    if (karrasCommonPrefix(keys, i, i + (split + step) * direction) > deltaNode) {
      split += step;
    }
  } while (step > 1);
  int gamma = i + split * direction + min(direction, 0);
  KarrasNode node;
  node.child[0] = min(i, j) == gamma ? (BVH_LEAF_BIT | uint(gamma)) : uint(gamma);
  node.child[1] = max(i, j) == gamma + 1 ? (BVH_LEAF_BIT | uint(gamma + 1)) : uint(gamma + 1);
  return node;
}

// The children of the wide node at binary node `node` (pass 6), as binary
// references: opens internal children, largest surface area first (the
// first of equals), until BVH_WIDTH or only leaves remain. A one-segment
// tree's root has a single child.
SHARED_FN BvhWideChildren bvhWideChildren(BinaryBvhView view, uint nodeIndex) {
  BvhBinaryNode root = bvhBinaryNodeAt(view, nodeIndex);
  BvhWideChildren children;
  children.count = 0u;
  for (uint slot = 0u; slot < BVH_WIDTH; ++slot) {
    children.child[slot] = BVH_NO_CHILD;
    children.box[slot] = aabbEmpty();
  }
  // Only a one-segment tree's root lacks a second child.
  for (uint side = 0u; side < 2u; ++side) {
    children.child[side] = root.child[side];
    children.box[side] = root.child[side] != BVH_NO_CHILD ? root.box[side] : aabbEmpty();
  }
  children.count = root.child[1] != BVH_NO_CHILD ? 2u : 1u;
  while (children.count < BVH_WIDTH) {
    uint opened = BVH_WIDTH;
    Real largestArea = Real(-1);
    for (uint slot = 0u; slot < BVH_WIDTH; ++slot) {
      Real area = aabbHalfArea(children.box[slot]);
      if (slot < children.count && (children.child[slot] & BVH_LEAF_BIT) == 0u && area > largestArea) {
        opened = slot;
        largestArea = area;
      }
    }
    if (opened == BVH_WIDTH) {
      break;
    }
    // Slots by constant indices (selects, not indexed stores), so the
    // arrays stay in registers.
    uint openedChild = BVH_NO_CHILD;
    for (uint slot = 0u; slot < BVH_WIDTH; ++slot) {
      openedChild = slot == opened ? children.child[slot] : openedChild;
    }
    BvhBinaryNode inner = bvhBinaryNodeAt(view, openedChild);
    for (uint slot = 0u; slot < BVH_WIDTH; ++slot) {
      bool first = slot == opened;
      bool second = slot == children.count;
      children.child[slot] = first ? inner.child[0] : second ? inner.child[1] : children.child[slot];
      children.box[slot] = first ? inner.box[0] : second ? inner.box[1] : children.box[slot];
    }
    ++children.count;
  }
  return children;
}
