// What the procedural generators share: counter-based random numbers and
// frames. The random numbers: a 32-bit integer hash (a
// PCG output permutation) of (seed, strand, draw), so every strand is
// independent of the order it is generated in.
#pragma once

#include <cmath>
#include <cstdint>

#include <glm/glm.hpp>

namespace hairvk {

class StrandRandom {
 public:
  StrandRandom(uint32_t seed, uint32_t strand) : state_(hash(seed ^ hash(strand + 0x9E3779B9u))) {}

  float uniform() {  // [0, 1)
    state_ = hash(state_ + 0x6D2B79F5u);
    return float(state_ >> 8) * (1.0f / 16777216.0f);
  }
  float symmetric() { return 2.0f * uniform() - 1.0f; }  // [-1, 1)

 private:
  static uint32_t hash(uint32_t x) {
    uint32_t state = x * 747796405u + 2891336453u;
    uint32_t word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
  }
  uint32_t state_;
};

// Unit vectors completing n to an orthonormal frame (Duff et al. 2017).
inline void perpendiculars(glm::vec3 n, glm::vec3& b1, glm::vec3& b2) {
  const float sign = std::copysign(1.0f, n.z);
  const float a = -1.0f / (sign + n.z);
  const float b = n.x * n.y * a;
  b1 = glm::vec3(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
  b2 = glm::vec3(b, sign + n.y * n.y * a, -n.y);
}

}  // namespace hairvk
