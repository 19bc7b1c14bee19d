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

// splitLongSegments: a segment of length 10 at radius 1 cut at 4 radii
// gives 3 equal pieces with the radius interpolated; a short one stays; a
// tapering segment is measured against its larger end radius; strands and
// their colours stay as they were.
TEST(SplitLongSegments, CutsIntoTheFewestEqualPiecesAndKeepsStrands) {
  HairModel model;
  model.points = {{0, 0, 0}, {10, 0, 0}, {11, 0, 0}, {0, 0, 0}, {0, 8, 0}};
  model.radii = {1, 1, 1, 2, 0.5f};
  model.strandFirstPoint = {0, 3, 5};
  model.strandColor = {{1, 0, 0}, {0, 1, 0}};
  const HairModel split = splitLongSegments(model, 4);
  ASSERT_EQ(split.strandCount(), 2u);
  EXPECT_EQ(split.strandColor, model.strandColor);
  // Strand 0: 10 long -> 3 pieces, then the 1-long segment; strand 1: 8 long
  // against radius 2 -> exactly 4 radii, one piece.
  ASSERT_EQ(split.strandFirstPoint, (std::vector<uint32_t>{0, 5, 7}));
  EXPECT_NEAR(split.points[1].x, 10.0f / 3, 1e-5);
  EXPECT_NEAR(split.points[2].x, 20.0f / 3, 1e-5);
  EXPECT_EQ(split.points[3], glm::vec3(10, 0, 0));
  EXPECT_EQ(split.points[4], glm::vec3(11, 0, 0));
  EXPECT_EQ(split.radii[1], 1.0f);
  EXPECT_EQ(split.points[6], glm::vec3(0, 8, 0));
  EXPECT_EQ(split.radii[6], 0.5f);
  const HairModel finer = splitLongSegments(model, 1);
  EXPECT_EQ(finer.strandFirstPoint[1], 12u);  // 10 + 1 segments and the root
  EXPECT_NEAR(finer.radii[finer.strandFirstPoint[1] + 1], 2 - 1.5f / 4, 1e-6);  // 8 / (1 x 2) = 4 pieces
}

}  // namespace
}  // namespace hairvk
