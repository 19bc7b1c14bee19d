// Procedural generators (host/geometry/generators.cpp).
#include <chrono>
#include <cmath>

#include <gtest/gtest.h>

#include "errors.h"
#include "geometry/generators.h"

namespace hairvk {
namespace {

using Generator = HairModel (*)(const HairGeneratorParams&);
const Generator kGenerators[] = {generateFurBall, generateStraightHair, generateCurlyHair};

HairGeneratorParams params(uint32_t strands, uint32_t points, uint32_t seed) {
  HairGeneratorParams p;
  p.strandCount = strands;
  p.pointsPerStrand = points;
  p.seed = seed;
  return p;
}

TEST(Generators, CountsAsRequestedAndFinite) {
  for (Generator generate : kGenerators) {
    const HairModel m = generate(params(123, 7, 1));
    EXPECT_EQ(m.strandCount(), 123u);
    EXPECT_EQ(m.points.size(), 123u * 7);
    EXPECT_EQ(m.segmentCount(), 123u * 6);
    EXPECT_EQ(m.radii.size(), m.points.size());
    EXPECT_EQ(m.strandFirstPoint.back(), m.points.size());
    for (const glm::vec3& p : m.points) ASSERT_TRUE(std::isfinite(p.x + p.y + p.z));
    // Radii fall from root to tip.
    EXPECT_FLOAT_EQ(m.radii[0], 0.004f);
    EXPECT_FLOAT_EQ(m.radii[6], 0.001f);
    // Segment length = length / (points - 1) for the stepped shapes; the
    // helix's chords are a little shorter than its arc.
    const float segment = glm::length(m.points[1] - m.points[0]);
    EXPECT_GT(segment, 0.5f / 6 * 0.8f);
    EXPECT_LE(segment, 0.5f / 6 * 1.0001f);
  }
}

TEST(Generators, DeterministicForASeed) {
  for (Generator generate : kGenerators) {
    const HairModel a = generate(params(50, 9, 7));
    const HairModel b = generate(params(50, 9, 7));
    const HairModel c = generate(params(50, 9, 8));
    EXPECT_EQ(a.points, b.points);
    EXPECT_EQ(a.radii, b.radii);
    EXPECT_NE(a.points, c.points);
  }
}

// Fur ball roots lie on the unit sphere and strands grow outwards.
TEST(Generators, FurBallGrowsOutOfTheUnitSphere) {
  const HairModel m = generateFurBall(params(500, 5, 3));
  for (std::size_t s = 0; s < m.strandCount(); ++s) {
    const glm::vec3 root = m.points[m.strandFirstPoint[s]];
    EXPECT_NEAR(glm::length(root), 1.0f, 1e-5f);
    EXPECT_GT(glm::length(m.points[m.strandFirstPoint[s + 1] - 1]), 1.2f);
  }
}

// 1,000,000 segments from each generator in under a second (RelWithDebInfo;
// 62,500 strands x 17 points).
TEST(Generators, MillionSegmentsQuickly) {
  for (Generator generate : kGenerators) {
    const auto start = std::chrono::steady_clock::now();
    const HairModel m = generate(params(62500, 17, 5));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(m.segmentCount(), 1000000u);
    EXPECT_LT(seconds, 1.0);
  }
}

TEST(Generators, BadParamsThrow) {
  HairGeneratorParams p;
  p.pointsPerStrand = 1;
  EXPECT_THROW(generateFurBall(p), InputError);
  p = HairGeneratorParams();
  p.strandCount = 0;
  EXPECT_THROW(generateStraightHair(p), InputError);
  p = HairGeneratorParams();
  p.randomness = 1.5f;
  EXPECT_THROW(generateCurlyHair(p), InputError);
  p = HairGeneratorParams();
  p.tipRadius = -1.0f;
  EXPECT_THROW(generateCurlyHair(p), InputError);
  p = HairGeneratorParams();
  p.length = std::nanf("");
  EXPECT_THROW(generateFurBall(p), InputError);
}

}  // namespace
}  // namespace hairvk
