#include "geometry/generators.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "errors.h"
#include "geometry/generator_support.h"

namespace hairvk {
namespace {

constexpr float kTwoPi = 6.28318530718f;

void checkParams(const HairGeneratorParams& p) {
  auto fail = [](const std::string& what) { throw InputError("hair generator: " + what); };
  if (p.strandCount < 1) fail("strandCount is 0 (must be >= 1)");
  if (p.pointsPerStrand < 2) fail("pointsPerStrand is " + std::to_string(p.pointsPerStrand) + " (must be >= 2)");
  if (!(std::isfinite(p.length) && p.length > 0.0f)) fail("length is " + std::to_string(p.length) + " (must be > 0)");
  if (!(std::isfinite(p.rootRadius) && p.rootRadius >= 0.0f))
    fail("rootRadius is " + std::to_string(p.rootRadius) + " (must be >= 0)");
  if (!(std::isfinite(p.tipRadius) && p.tipRadius >= 0.0f))
    fail("tipRadius is " + std::to_string(p.tipRadius) + " (must be >= 0)");
  if (!(p.randomness >= 0.0f && p.randomness <= 1.0f))
    fail("randomness is " + std::to_string(p.randomness) + " (must be in [0, 1])");
  if (uint64_t(p.strandCount) * p.pointsPerStrand > 0xFFFFFFFFull) fail("strandCount * pointsPerStrand exceeds 2^32 - 1");
}

// Shared skeleton: strand s gets its points from shape(random, s, position
// along the strand in [0, 1]); radii fall linearly from root to tip.
template <typename Shape>
HairModel generate(const HairGeneratorParams& p, Shape shape) {
  checkParams(p);
  HairModel model;
  const std::size_t pointCount = std::size_t(p.strandCount) * p.pointsPerStrand;
  model.points.resize(pointCount);
  model.radii.resize(pointCount);
  model.strandFirstPoint.resize(std::size_t(p.strandCount) + 1);
  const float step = 1.0f / float(p.pointsPerStrand - 1);
  for (uint32_t s = 0; s < p.strandCount; ++s) {
    const uint32_t first = s * p.pointsPerStrand;
    model.strandFirstPoint[s] = first;
    StrandRandom random(p.seed, s);
    shape(random, &model.points[first]);
    for (uint32_t k = 0; k < p.pointsPerStrand; ++k) {
      model.radii[first + k] = p.rootRadius + (p.tipRadius - p.rootRadius) * (float(k) * step);
    }
  }
  model.strandFirstPoint[p.strandCount] = uint32_t(pointCount);
  return model;
}

}  // namespace

HairGeneratorParams peerFurBallParams() {
  HairGeneratorParams params;
  params.strandCount = 20000;
  params.pointsPerStrand = 8;
  params.length = 0.3f;
  params.rootRadius = 0.003f;
  params.tipRadius = 0.0015f;
  return params;
}

HairModel generateFurBall(const HairGeneratorParams& p) {
  const float segmentLength = p.length / float(p.pointsPerStrand - 1);
  return generate(p, [&](StrandRandom& random, glm::vec3* points) {
    // Uniform root on the sphere.
    const float z = random.symmetric();
    const float phi = kTwoPi * random.uniform();
    const float ring = std::sqrt(std::max(0.0f, 1.0f - z * z));
    const glm::vec3 normal(ring * std::cos(phi), ring * std::sin(phi), z);
    glm::vec3 b1, b2;
    perpendiculars(normal, b1, b2);
    // The direction leans away from the normal by up to ~30 degrees and
    // turns about it: curl.
    const float lean = 0.6f * p.randomness * random.uniform();
    const float curlPhase = kTwoPi * random.uniform();
    const float curlTurns = 1.5f * p.randomness * random.symmetric();
    glm::vec3 point = normal;
    points[0] = point;
    for (uint32_t k = 1; k < p.pointsPerStrand; ++k) {
      const float angle = curlPhase + kTwoPi * curlTurns * float(k) / float(p.pointsPerStrand - 1);
      const glm::vec3 dir = glm::normalize(normal + lean * (std::cos(angle) * b1 + std::sin(angle) * b2));
      point += segmentLength * dir;
      points[k] = point;
    }
  });
}

HairModel generateStraightHair(const HairGeneratorParams& p) {
  const float segmentLength = p.length / float(p.pointsPerStrand - 1);
  return generate(p, [&](StrandRandom& random, glm::vec3* points) {
    const float x = random.uniform() - 0.5f;
    const float z = 0.02f * p.randomness * random.symmetric();
    const float swayAmplitude = 0.15f * p.randomness * random.uniform();
    const float swayPhase = kTwoPi * random.uniform();
    glm::vec3 point(x, 0.0f, z);
    points[0] = point;
    for (uint32_t k = 1; k < p.pointsPerStrand; ++k) {
      const float along = float(k) / float(p.pointsPerStrand - 1);
      const float sway = swayAmplitude * std::sin(swayPhase + 3.0f * along);
      point += segmentLength * glm::normalize(glm::vec3(0.0f, -1.0f, sway));
      points[k] = point;
    }
  });
}

HairModel generateCurlyHair(const HairGeneratorParams& p) {
  return generate(p, [&](StrandRandom& random, glm::vec3* points) {
    const float rootR = std::sqrt(random.uniform());
    const float rootPhi = kTwoPi * random.uniform();
    const glm::vec3 root(rootR * std::cos(rootPhi), 0.0f, rootR * std::sin(rootPhi));
    // Helix of radius helixR, pitch chosen so its arc length is p.length
    // (radius and turns keep the distance travelled around below the length).
    const float turns = 3.0f * (1.0f + 0.5f * p.randomness * random.symmetric());
    const float helixR = 0.02f * p.length * (1.0f + 0.5f * p.randomness * random.symmetric());
    const float phase = kTwoPi * random.uniform();
    const float around = kTwoPi * turns * helixR;
    const float drop = std::sqrt(std::max(p.length * p.length - around * around, 0.0f));
    for (uint32_t k = 0; k < p.pointsPerStrand; ++k) {
      const float along = float(k) / float(p.pointsPerStrand - 1);
      const float angle = phase + kTwoPi * turns * along;
      points[k] = root + glm::vec3(helixR * (std::cos(angle) - std::cos(phase)), -drop * along,
                                   helixR * (std::sin(angle) - std::sin(phase)));
    }
  });
}

}  // namespace hairvk
