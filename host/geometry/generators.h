// Procedural hair models, deterministic for a seed.
#pragma once

#include <cstdint>

#include "geometry/hair_model.h"

namespace hairvk {

struct HairGeneratorParams {
  uint32_t strandCount = 1000;     // >= 1
  uint32_t pointsPerStrand = 16;   // >= 2
  float length = 0.5f;             // of each strand along its path, > 0
  float rootRadius = 0.004f;       // >= 0; radius falls linearly to tipRadius
  float tipRadius = 0.001f;        // >= 0
  float randomness = 0.3f;         // [0, 1]: 0 = perfectly regular
  uint32_t seed = 1;
};

// Strands growing out of the unit sphere along its normal, curling about it.
HairModel generateFurBall(const HairGeneratorParams& params);
// The fur ball the performance issue's Embree and Cycles figures were
// measured on (docs/performance.md): 20,000 strands of 7 segments, length
// 0.3, radius 0.003 at the root to 0.0015 at the tip (other fields default).
HairGeneratorParams peerFurBallParams();
// A hanging sheet: roots on a line along x (in [-0.5, 0.5]), strands falling
// along -y, swaying in z.
HairModel generateStraightHair(const HairGeneratorParams& params);
// Helical strands falling along -y from roots in the unit disc y = 0.
HairModel generateCurlyHair(const HairGeneratorParams& params);

}  // namespace hairvk
