// Generator parameters shared by the geometry tests: small models with
// thick, tapered, fairly random strands, so rays meet joints, silhouettes
// and tight packings often.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include "geometry/generators.h"
#include "geometry/hair_model.h"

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

// 900 segments at one place (300 strands of 3 along x): every Morton key
// equal, so a tree comes from tie-breaks alone.
inline HairModel identicalSegmentsModel() {
  HairModel model;
  for (uint32_t s = 0; s < 300; ++s) {
    model.strandFirstPoint.push_back(uint32_t(model.points.size()));
    for (int k = 0; k < 4; ++k) {
      model.points.push_back(glm::vec3(0.1f * float(k), 0.0f, 0.0f));
      model.radii.push_back(0.02f);
    }
  }
  model.strandFirstPoint.push_back(uint32_t(model.points.size()));
  return model;
}

// One straight strand of `points` points along x, 1 apart, radius 0.1:
// 0, 1, 2... segments for the tiny trees.
inline HairModel lineModel(uint32_t points) {
  HairModel model;
  for (uint32_t k = 0; k < points; ++k) {
    model.points.push_back(glm::vec3(float(k), 0.0f, 0.0f));
    model.radii.push_back(0.1f);
  }
  model.strandFirstPoint = {0u, points};
  return model;
}

// A uniformly random unit vector.
inline glm::vec3 randomDirection(std::mt19937& rng) {
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  const float z = unit(rng), phi = 3.14159265f * unit(rng);
  const float ring = std::sqrt(std::max(0.0f, 1.0f - z * z));
  return glm::vec3(ring * std::cos(phi), ring * std::sin(phi), z);
}

// Long thin strands in random directions (segments of length 0.25 to 0.5,
// radius 0.002): what split references are for. 300 strands of 3 segments,
// seed 71.
inline HairModel longThinStrands() {
  std::mt19937 rng(71);
  std::uniform_real_distribution<float> unit01(0.0f, 1.0f);
  HairModel model;
  for (uint32_t strand = 0; strand < 300; ++strand) {
    model.strandFirstPoint.push_back(uint32_t(model.points.size()));
    glm::vec3 p(unit01(rng), unit01(rng), unit01(rng));
    for (uint32_t point = 0; point < 4; ++point) {
      model.points.push_back(p);
      model.radii.push_back(0.002f);
      p += (0.25f + 0.25f * unit01(rng)) * randomDirection(rng);
    }
  }
  return model;
}

}  // namespace hairvk::test
