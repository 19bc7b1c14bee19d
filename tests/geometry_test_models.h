// Generator parameters shared by the geometry tests: small models with
// thick, tapered, fairly random strands, so rays meet joints, silhouettes
// and tight packings often.
#pragma once

#include <cstdint>

#include "geometry/generators.h"

namespace hairvk::test {

inline HairGeneratorParams testModelParams(uint32_t strands, uint32_t pointsPerStrand) {
  HairGeneratorParams p;
  p.strandCount = strands;
  p.pointsPerStrand = pointsPerStrand;
  p.length = 0.6f;
  p.rootRadius = 0.01f;
  p.tipRadius = 0.003f;
  p.randomness = 0.5f;
  p.seed = 42;
  return p;
}

}  // namespace hairvk::test
