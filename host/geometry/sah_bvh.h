// A binary BVH by a binned surface area heuristic, built on the CPU over
// the same primitive boxes as the LBVH and in its layout (lbvh.h
// BinaryBvh), so collapseBvh makes the same kind of wide nodes from it:
// the yardstick for what tree quality buys the traversal (`hairvk bench
// trace --tree sah`, docs/performance.md), not a build the renderer uses.
#pragma once

#include "geometry/lbvh.h"

namespace hairvk {

// Top-down: each node's primitives split where, over kSahBins bins of
// their box centres on each axis, the sum of the two sides' box areas
// times their primitive counts is least; one segment per leaf. Node 0 is
// the root; internal nodes are numbered as they are made (siblings next
// to each other).
BinaryBvh buildBinarySahBvh(const BvhView& curves);
Bvh buildSahBvh(const BvhView& curves);  // collapsed

}  // namespace hairvk
