// LBVH build (host/geometry/lbvh.cpp) and shared traversal
// (shaders/geometry/bvh_traverse.glsl), float build, against brute force, over
// linear segments and cubic curves.
// Random rays use std::mt19937 with the seed in each test.
#include <algorithm>
#include <cstddef>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "curve_brute_force.h"
#include "geometry_test_models.h"
#include "geometry/cubic_curves.h"
#include "geometry/generators.h"
#include "io/hair_file.h"
#include "geometry/sah_bvh.h"
#include "math/shader_math.h"

namespace hairvk {
namespace {

const std::string kRealModel = std::string(HAIRVK_SHARED_DIR) + "/data/straight.hair";

// A model's curves in one mode and their CPU-built tree.
struct Scene {
  HairCurves curves;
  Bvh bvh;
  BvhView curvesOnly() const { return curveView(curves); }
  BvhView view() const { return makeBvhView(bvh, curvesOnly()); }
  std::size_t segmentCount() const { return curves.segmentCount(); }
};

std::unique_ptr<Scene> makeScene(const HairModel& model, CurveMode mode = CurveMode::Linear) {
  auto scene = std::make_unique<Scene>();
  scene->curves = makeHairCurves(model, mode);
  scene->bvh = buildLbvh(scene->curvesOnly());
  return scene;
}

struct Bounds {
  glm::vec3 lo{std::numeric_limits<float>::max()}, hi{-std::numeric_limits<float>::max()};
};

Bounds modelBounds(const Scene& scene) {
  Bounds b;
  for (const glm::vec4& p : scene.curves.pointRadius) {
    b.lo = glm::min(b.lo, glm::vec3(p) - p.w);
    b.hi = glm::max(b.hi, glm::vec3(p) + p.w);
  }
  return b;
}

using test::randomDirection;

// Half camera-like rays (from a sphere twice the model's size, aimed at a
// random point of its box), half from random points of the box in random
// directions.
std::vector<f32::CurveRay> testRays(const Scene& scene, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit01(0.0f, 1.0f);
  const Bounds b = modelBounds(scene);
  const glm::vec3 centre = 0.5f * (b.lo + b.hi);
  const float size = glm::length(b.hi - b.lo);
  auto pointInBox = [&] { return b.lo + glm::vec3(unit01(rng), unit01(rng), unit01(rng)) * (b.hi - b.lo); };
  std::vector<f32::CurveRay> rays(count);
  for (int i = 0; i < count; ++i) {
    if (i % 2 == 0) {
      rays[i].origin = centre + size * randomDirection(rng);
      rays[i].dir = glm::normalize(pointInBox() - rays[i].origin);
    } else {
      rays[i].origin = pointInBox();
      rays[i].dir = randomDirection(rng);
    }
  }
  return rays;
}

// BVH closest hit == brute force: the same segment, or, where two segments
// tie (the joint ball shared by neighbours, touching strands), t equal
// within 1e-5 relative: both then solve the same ball from different local
// origins (for cubic curves, the end ball two curves share is the end of a
// piece of each). Any hit agrees with closest-hit existence.
void expectTraversalMatchesBruteForce(const Scene& scene, int rayCount, unsigned seed) {
  const BvhView view = scene.view();
  const test::CurveBruteForce bruteForce(scene.curvesOnly());
  int hits = 0, ties = 0;
  for (const f32::CurveRay& ray : testRays(scene, rayCount, seed)) {
    const f32::CurveHit bvh = f32::bvhClosestHit(view, ray, 0.0f, 3e38f, f32::CURVE_NO_SEGMENT);
    const f32::CurveHit brute = bruteForce.closest(ray, 0.0f, 3e38f);
    ASSERT_EQ(bvh.hit, brute.hit) << "ray from " << ray.origin.x << "," << ray.origin.y << "," << ray.origin.z;
    ASSERT_EQ(f32::bvhAnyHit(view, ray, 0.0f, 3e38f, f32::CURVE_NO_SEGMENT), bvh.hit);
    if (!bvh.hit) continue;
    ++hits;
    if (bvh.segment != brute.segment) {
      ++ties;
      ASSERT_NEAR(bvh.t, brute.t, 1e-5f * std::max(1.0f, brute.t)) << bvh.segment << " vs " << brute.segment;
    } else {
      ASSERT_EQ(bvh.t, brute.t);
    }
  }
  EXPECT_GT(hits, rayCount / 20) << "too few hits to mean anything";
  ::testing::Test::RecordProperty("hits", hits);
  ::testing::Test::RecordProperty("ties", ties);
}

void expectValid(const Scene& scene) {
  const BvhCheck check = checkBvh(scene.bvh, scene.curvesOnly());
  EXPECT_EQ(check.error, "");
  ::testing::Test::RecordProperty("maxDepth", int(check.maxDepth));
  ::testing::Test::RecordProperty("maxStackNeed", int(check.maxStackNeed));
}


TEST(RadixSort, MatchesStableSort) {
  // 10,001 keys (partial last block), many duplicates, seed 1.
  std::mt19937 rng(1);
  std::vector<uint32_t> keys(10001), values(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    keys[i] = rng() & ((1u << 30) - 1) & (i % 3 ? 0x3FFFFFFFu : 0x3F00000Fu);
    values[i] = uint32_t(i);
  }
  std::vector<std::pair<uint32_t, uint32_t>> expected;
  for (std::size_t i = 0; i < keys.size(); ++i) expected.emplace_back(keys[i], values[i]);
  std::stable_sort(expected.begin(), expected.end(), [](auto a, auto b) { return a.first < b.first; });
  radixSortPairs(keys, values);
  for (std::size_t i = 0; i < keys.size(); ++i) {
    ASSERT_EQ(keys[i], expected[i].first) << i;
    ASSERT_EQ(values[i], expected[i].second) << i;
  }
}

// Generators: 1,600 segments each; 100,000 rays each against brute force.
TEST(Bvh, FurBallValidAndMatchesBruteForce) {
  const auto scene = makeScene(generateFurBall(test::testModelParams(200, 9)));
  expectValid(*scene);
  expectTraversalMatchesBruteForce(*scene, 100000, 21);
}

TEST(Bvh, StraightHairValidAndMatchesBruteForce) {
  const auto scene = makeScene(generateStraightHair(test::testModelParams(100, 17)));
  expectValid(*scene);
  expectTraversalMatchesBruteForce(*scene, 100000, 22);
}

TEST(Bvh, CurlyHairValidAndMatchesBruteForce) {
  const auto scene = makeScene(generateCurlyHair(test::testModelParams(100, 17)));
  expectValid(*scene);
  expectTraversalMatchesBruteForce(*scene, 100000, 23);
}

// 1,000,000 segments (62,500 strands x 17 points): valid, built in well
// under a few seconds (the time is recorded, not asserted: shared CI cores).
TEST(Bvh, MillionSegmentsValid) {
  HairGeneratorParams p = test::testModelParams(62500, 17);
  const HairModel model = generateFurBall(p);
  ASSERT_EQ(model.segmentCount(), 1000000u);
  const auto start = std::chrono::steady_clock::now();
  const auto scene = makeScene(model);
  ::testing::Test::RecordProperty("buildMs", int(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count()));
  expectValid(*scene);
}

// Every segment at one place: all Morton keys equal, the tree comes from
// the index tie-break alone. 900 segments, 5,000 rays.
TEST(Bvh, IdenticalSegmentsValidAndMatchBruteForce) {
  const auto scene = makeScene(test::identicalSegmentsModel());
  expectValid(*scene);
  expectTraversalMatchesBruteForce(*scene, 5000, 24);
}

TEST(Bvh, TinyTrees) {
  for (uint32_t points : {1u, 2u, 3u}) {  // 0, 1 and 2 segments
    const auto scene = makeScene(test::lineModel(points));
    expectValid(*scene);
    f32::CurveRay ray;
    ray.origin = glm::vec3(0.5f, 0.0f, -3.0f);
    ray.dir = glm::vec3(0.0f, 0.0f, 1.0f);
    const f32::CurveHit hit = f32::bvhClosestHit(scene->view(), ray, 0.0f, 3e38f, f32::CURVE_NO_SEGMENT);
    EXPECT_EQ(hit.hit, points >= 2) << points;
    EXPECT_EQ(hit.hit, test::CurveBruteForce(scene->curvesOnly()).closest(ray, 0.0f, 3e38f).hit);
  }
}

// The real model: 10,000 strands, 150,000 segments. Brute force over all
// segments is slow, so 2,000 rays.
TEST(Bvh, RealModelValidAndMatchesBruteForce) {
  if (!std::filesystem::exists(kRealModel)) GTEST_SKIP() << kRealModel << " not present";
  const auto scene = makeScene(loadHairFile(kRealModel));
  ASSERT_EQ(scene->segmentCount(), 150000u);
  expectValid(*scene);
  expectTraversalMatchesBruteForce(*scene, 2000, 25);
}

// Signed distance from p to a segment's solid by sampling u (error ~1e-5
// for these sizes), the reference for the joint tests.
float sweptBallDistance(const f32::CurveSegment& s, glm::vec3 p) {
  float best = 3e38f;
  for (int i = 0; i <= 400; ++i) {
    const float u = float(i) / 400.0f;
    best = std::min(best, glm::length(p - glm::mix(s.p0, s.p1, u)) - glm::mix(s.r0, s.r1, u));
  }
  return best;
}

// Two segments in the xy plane meeting at the origin at a bend angle,
// radius 0.12 at the ends and 0.08 at the joint. Rays along +z and -z on a
// 200 x 200 grid across the joint: each ray hits exactly when its (x, y)
// lies inside the strand's cross-section (z = 0 is the widest section, all
// balls being centred there), except within 1e-3 r of the surface; a ray
// that hits, continued past its hit, hits nothing more (one entry: the
// joint's overlap has no inner surfaces). 160,000 rays per angle.
TEST(CurveJoint, NoCrackAndOneEntryAcrossBends) {
  for (float bendDeg : {0.0f, 30.0f, 90.0f, 150.0f}) {
    const float bend = glm::radians(bendDeg);
    HairModel model;
    model.points = {glm::vec3(-1, 0, 0), glm::vec3(0, 0, 0), glm::vec3(std::cos(bend), std::sin(bend), 0)};
    model.radii = {0.12f, 0.08f, 0.12f};
    model.strandFirstPoint = {0, 3};
    const auto scene = makeScene(model);
    const BvhView view = scene->view();
    int hits = 0;
    for (int iy = 0; iy < 200; ++iy) {
      for (int ix = 0; ix < 200; ++ix) {
        const glm::vec3 p(-0.3f + 0.6f * float(ix) / 199.0f, -0.3f + 0.6f * float(iy) / 199.0f, 0.0f);
        const float distance = std::min(sweptBallDistance(f32::bvhSegmentAt(view, 0), p),
                                        sweptBallDistance(f32::bvhSegmentAt(view, 1), p));
        if (std::abs(distance) < 1e-3f * 0.08f) continue;
        for (float zDir : {1.0f, -1.0f}) {
          f32::CurveRay ray;
          ray.origin = p - glm::vec3(0, 0, 2.0f * zDir);
          ray.dir = glm::vec3(0, 0, zDir);
          const f32::CurveHit hit = f32::bvhClosestHit(view, ray, 0.0f, 3e38f, f32::CURVE_NO_SEGMENT);
          ASSERT_EQ(hit.hit, distance < 0.0f) << "bend " << bendDeg << " at " << p.x << "," << p.y;
          if (!hit.hit) continue;
          ++hits;
          f32::CurveRay onward = ray;
          onward.origin = ray.origin + hit.t * ray.dir;
          EXPECT_FALSE(f32::bvhClosestHit(view, onward, 0.0f, 3e38f, hit.segment).hit)
              << "second entry, bend " << bendDeg << " at " << p.x << "," << p.y;
        }
      }
    }
    EXPECT_GT(hits, 10000);
  }
}

// No self-intersection acne: a straight strand of 8 collinear segments of
// uneven lengths, tapered linearly (so the strand is convex and nothing
// leaving its surface can legitimately hit it again). From 100,000 hits of
// random rays, rays continue from the float hit point in random directions
// (into and out of the fibre), ignoring the hit segment: none may hit.
// Seed 31.
TEST(CurveJoint, NoSelfIntersectionAcne) {
  const glm::vec3 axis = glm::normalize(glm::vec3(0.3f, 1.0f, -0.2f));
  const float stops[] = {0.0f, 0.05f, 0.21f, 0.3f, 0.31f, 0.5f, 0.62f, 0.9f, 1.0f};
  HairModel model;
  for (float s : stops) {
    model.points.push_back(glm::vec3(0.2f, -0.1f, 0.3f) + s * axis);
    model.radii.push_back(0.02f - 0.01f * s);
  }
  model.strandFirstPoint = {0, 9};
  const auto scene = makeScene(model);
  const BvhView view = scene->view();
  std::mt19937 rng(31);
  std::uniform_real_distribution<float> unit01(0.0f, 1.0f);
  int continued = 0, acne = 0;
  while (continued < 100000) {
    f32::CurveRay ray;
    const glm::vec3 target = glm::vec3(0.2f, -0.1f, 0.3f) + unit01(rng) * axis + 0.02f * randomDirection(rng);
    ray.origin = target + 2.0f * randomDirection(rng);
    ray.dir = glm::normalize(target - ray.origin);
    const f32::CurveHit hit = f32::bvhClosestHit(view, ray, 0.0f, 3e38f, f32::CURVE_NO_SEGMENT);
    if (!hit.hit) continue;
    f32::CurveRay onward;
    onward.origin = ray.origin + hit.t * ray.dir;
    onward.dir = randomDirection(rng);
    ++continued;
    if (f32::bvhClosestHit(view, onward, 0.0f, 3e38f, hit.segment).hit) ++acne;
  }
  EXPECT_EQ(acne, 0) << "of " << continued << " continued rays";
}

// -------------------------------------------------------------- cubic curves

// The generated models as round cubic curves: Catmull-Rom (and B-spline on
// the curly hair, the most bent), 1,600 curves each. Valid trees (leaf
// boxes hold every control ball) and closest / any hit against brute force
// over every curve, 100,000 rays each. Seeds 51-54.
TEST(CubicBvh, GeneratedModelsValidAndMatchBruteForce) {
  struct Case {
    HairModel model;
    CurveMode mode;
  };
  const Case cases[] = {{generateFurBall(test::testModelParams(200, 9)), CurveMode::CatmullRom},
                        {generateStraightHair(test::testModelParams(100, 17)), CurveMode::CatmullRom},
                        {generateCurlyHair(test::testModelParams(100, 17)), CurveMode::CatmullRom},
                        {generateCurlyHair(test::testModelParams(100, 17)), CurveMode::BSpline}};
  unsigned seed = 51;
  for (const Case& c : cases) {
    SCOPED_TRACE(::testing::Message() << "case seed " << seed << ", " << curveModeName(c.mode));
    const auto scene = makeScene(c.model, c.mode);
    expectValid(*scene);
    expectTraversalMatchesBruteForce(*scene, 100000, seed++);
  }
}

// The real model (150,000 Catmull-Rom curves): valid; 2,000 rays against
// brute force over every curve (slow).
TEST(CubicBvh, RealModelValidAndMatchesBruteForce) {
  if (!std::filesystem::exists(kRealModel)) GTEST_SKIP() << kRealModel << " not present";
  const auto scene = makeScene(loadHairFile(kRealModel), CurveMode::CatmullRom);
  expectValid(*scene);
  expectTraversalMatchesBruteForce(*scene, 2000, 55);
}

// Continuing rays through the BVH, which know only the curve they leave
// (ignoreSegment; the traversal starts from the piece nearest the origin):
// (a) a straight strand of 8 evenly spaced collinear points, tapered
// linearly, in both cubic modes: exactly straight and uniformly
// parameterised, so its solid is convex and no ray leaving its surface, in
// any direction, may hit it again; (b) transmission through a bent strand
// (7 points on a 120 degree arc), rays within 45 degrees of its plane's
// normal: straight on from the hit, the ray leaves the fibre and hits
// nothing more. 20,000 continued rays per case; without the exit, inner
// surfaces of the flattening are hit. Seed 56.
TEST(CubicBvh, ContinuingRaysHaveNoAcne) {
  const glm::vec3 base(0.2f, -0.1f, 0.3f);
  const glm::vec3 axis = glm::normalize(glm::vec3(0.3f, 1.0f, -0.2f));
  HairModel straight;
  for (int k = 0; k <= 8; ++k) {
    straight.points.push_back(base + (float(k) / 8.0f) * axis);
    straight.radii.push_back(0.02f - 0.01f * float(k) / 8.0f);
  }
  straight.strandFirstPoint = {0, 9};
  HairModel arc;
  for (int k = 0; k < 7; ++k) {
    const float a = glm::radians(120.0f) * float(k) / 6.0f;
    arc.points.push_back(glm::vec3(std::cos(a), std::sin(a), 0.0f));
    arc.radii.push_back(0.02f);
  }
  arc.strandFirstPoint = {0, 7};
  std::mt19937 rng(56);
  std::uniform_real_distribution<float> unit01(0.0f, 1.0f);
  for (CurveMode mode : {CurveMode::CatmullRom, CurveMode::BSpline}) {
    for (bool bent : {false, true}) {
      const auto scene = makeScene(bent ? arc : straight, mode);
      const BvhView view = scene->view();
      int continued = 0, acne = 0, naiveAcne = 0;
      while (continued < 20000) {
        const float s = unit01(rng);
        const float a = glm::radians(120.0f) * s;
        const glm::vec3 onAxis = bent ? glm::vec3(std::cos(a), std::sin(a), 0.0f) : base + s * axis;
        f32::CurveRay ray;
        glm::vec3 dir = randomDirection(rng);
        if (bent && std::abs(dir.z) < std::sqrt(0.5f)) continue;
        const glm::vec3 target = onAxis + 0.02f * randomDirection(rng);
        ray.origin = target - 2.0f * dir;
        ray.dir = dir;
        const f32::CurveHit hit = f32::bvhClosestHit(view, ray, 0.0f, 3e38f, f32::CURVE_NO_SEGMENT);
        if (!hit.hit) continue;
        f32::CurveRay onward;
        onward.origin = ray.origin + hit.t * ray.dir;
        onward.dir = bent ? ray.dir : randomDirection(rng);
        ++continued;
        if (f32::bvhClosestHit(view, onward, 0.0f, 3e38f, f32::CURVE_NO_SEGMENT).hit) ++naiveAcne;
        if (f32::bvhClosestHit(view, onward, 0.0f, 3e38f, hit.segment).hit) ++acne;
        ASSERT_EQ(f32::bvhAnyHit(view, onward, 0.0f, 3e38f, hit.segment), false) << "any hit, ray " << continued;
      }
      EXPECT_EQ(acne, 0) << curveModeName(mode) << (bent ? " bent" : " straight") << ", of " << continued;
      EXPECT_GT(naiveAcne, 1000) << curveModeName(mode) << (bent ? " bent" : " straight");
    }
  }
}

// ------------------------------------------------- the binned-SAH tree

// The same closest hit through two trees: the same segment at the same t
// (the same leaf test on the same ray), or, where two segments tie (the
// joint ball neighbours share, touching strands), t equal within 1e-5
// relative, as against brute force.
void expectSameHit(const f32::CurveHit& got, const f32::CurveHit& expected, int& ties) {
  ASSERT_EQ(got.hit, expected.hit);
  if (!got.hit) return;
  if (got.segment == expected.segment) {
    ASSERT_EQ(got.t, expected.t) << "segment " << got.segment;
  } else {
    ++ties;
    ASSERT_NEAR(got.t, expected.t, 1e-5f * std::max(1.0f, expected.t)) << got.segment << " vs " << expected.segment;
  }
}

// Another tree (bench trace --tree sah or split) over a model's curves
// passes checkBvh, and the traversal through it hits what it hits through
// the LBVH: `rayCount` rays of testRays, and from each hit one continuing
// ray in a random direction, leaving the hit segment (a bounce); and any
// hit (a shadow ray) over [0, a uniform fraction of the closest hit's t or
// of the model's size] agrees.
template <class BuildTree>
void expectTreeHitsAsLbvh(const HairModel& model, CurveMode mode, int rayCount, unsigned seed, BuildTree build) {
  const auto lbvh = makeScene(model, mode);
  const Scene sah{lbvh->curves, build(lbvh->curvesOnly())};
  ASSERT_EQ(checkBvh(sah.bvh, sah.curvesOnly()).error, "");
  const BvhView lbvhView = lbvh->view(), sahView = sah.view();
  const Bounds bounds = modelBounds(*lbvh);
  std::uniform_real_distribution<float> fraction(0.0f, 1.5f);
  std::mt19937 rng(seed);
  int hits = 0, ties = 0;
  for (const f32::CurveRay& ray : testRays(*lbvh, rayCount, seed)) {
    const f32::CurveHit expected = f32::bvhClosestHit(lbvhView, ray, 0.0f, 3e38f, f32::CURVE_NO_SEGMENT);
    ASSERT_NO_FATAL_FAILURE(expectSameHit(f32::bvhClosestHit(sahView, ray, 0.0f, 3e38f, f32::CURVE_NO_SEGMENT),
                                          expected, ties))
        << "ray from " << ray.origin.x << "," << ray.origin.y << "," << ray.origin.z;
    const float shadowEnd = fraction(rng) * (expected.hit ? expected.t : glm::length(bounds.hi - bounds.lo));
    ASSERT_EQ(f32::bvhAnyHit(sahView, ray, 0.0f, shadowEnd, f32::CURVE_NO_SEGMENT),
              f32::bvhAnyHit(lbvhView, ray, 0.0f, shadowEnd, f32::CURVE_NO_SEGMENT))
        << "shadow ray to " << shadowEnd << " from " << ray.origin.x << "," << ray.origin.y << "," << ray.origin.z;
    if (!expected.hit) continue;
    ++hits;
    f32::CurveRay onward;
    onward.origin = ray.origin + expected.t * ray.dir;
    onward.dir = randomDirection(rng);
    ASSERT_NO_FATAL_FAILURE(expectSameHit(f32::bvhClosestHit(sahView, onward, 0.0f, 3e38f, expected.segment),
                                          f32::bvhClosestHit(lbvhView, onward, 0.0f, 3e38f, expected.segment), ties))
        << "onward from the hit of the ray from " << ray.origin.x << "," << ray.origin.y << "," << ray.origin.z;
  }
  EXPECT_GT(hits, rayCount / 20) << "too few hits to mean anything";
  ::testing::Test::RecordProperty("hits", hits);
  ::testing::Test::RecordProperty("ties", ties);
}

// The generated models (1,600 segments each), linear and Catmull-Rom, and
// the one where every segment sits at one of three places (no plane
// separates most centres: the halving fallback). 4,000 rays each, seeds
// 61-67.
TEST(SahBvh, ValidAndHitsWhatTheLbvhHits) {
  const HairModel models[] = {generateFurBall(test::testModelParams(200, 9)),
                              generateStraightHair(test::testModelParams(100, 17)),
                              generateCurlyHair(test::testModelParams(100, 17)), test::identicalSegmentsModel()};
  unsigned seed = 61;
  for (const HairModel& model : models) {
    for (CurveMode mode : {CurveMode::Linear, CurveMode::CatmullRom}) {
      if (&model == &models[3] && mode != CurveMode::Linear) continue;
      SCOPED_TRACE(::testing::Message() << "seed " << seed << ", " << curveModeName(mode));
      expectTreeHitsAsLbvh(model, mode, 4000, seed++, [](const BvhView& curves) { return buildSahBvh(curves); });
    }
  }
}

// Trees of 0, 1 and 2 segments: the LBVH's.
TEST(SahBvh, TinyTreesAreTheLbvhs) {
  for (uint32_t points : {1u, 2u, 3u}) {
    const auto scene = makeScene(test::lineModel(points));
    const Bvh sah = buildSahBvh(scene->curvesOnly());
    ASSERT_EQ(sah.nodes.size(), scene->bvh.nodes.size()) << points;
    // Bytes compared by std::equal, which an empty tree's null data() does not trouble (memcmp's would be UB).
    const auto bytes = [](const Bvh& bvh) { return reinterpret_cast<const std::byte*>(bvh.nodes.data()); };
    EXPECT_TRUE(std::equal(bytes(sah), bytes(sah) + sah.nodes.size() * sizeof(BvhNodeRecord), bytes(scene->bvh)))
        << points;
  }
}

// sahCost of a root with two leaves: 1 node; the leaves' areas over the
// root's, within 10%: it weighs the quantised boxes, whose sides round
// outwards by up to a step of the root's extent (here 6% more area).
TEST(SahBvh, CostOfTwoLeaves) {
  HairModel model;
  for (glm::vec3 p : {glm::vec3(0.0f), glm::vec3(1.0f, 0.0f, 0.0f), glm::vec3(3.0f, 2.0f, 0.0f),
                      glm::vec3(3.0f, 2.0f, 1.0f)}) {
    model.points.push_back(p);
    model.radii.push_back(0.1f);
  }
  model.strandFirstPoint = {0u, 2u, 4u};
  const auto scene = makeScene(model);
  const SahCost cost = sahCost(scene->bvh, scene->curvesOnly());
  // Boxes of the solids: 1.2 x 0.2 x 0.2 and 0.2 x 0.2 x 1.2; the root's 3.2 x 2.2 x 1.2.
  auto halfArea = [](glm::vec3 d) { return double(d.x * d.y + d.y * d.z + d.z * d.x); };
  const double leaves = 2 * halfArea({1.2f, 0.2f, 0.2f}) / halfArea({3.2f, 2.2f, 1.2f});
  EXPECT_EQ(cost.nodes, 1.0);
  EXPECT_NEAR(cost.leaves, leaves, 0.1 * leaves);
}

// ------------------------------------------------- split references

// Leaf slots over segments: the references per segment of a tree.
double referencesPerSegment(const Bvh& bvh, uint32_t segments) { return double(bvhLeafCount(bvh)) / segments; }

using test::longThinStrands;

// The LBVH over split references (bench trace --tree split, up to 4 leaves a
// segment) passes checkBvh and hits what the unsplit LBVH hits: closest
// hits, bounces leaving the hit segment (all its leaves skipped or, for
// cubic curves, its exit walked) and shadow rays, so a segment met again
// from its other leaves changes nothing. On long thin strands most segments
// split (over 1.5 references a segment); on the fur ball (segments of 7-15
// radii) none do, and its tree is the unsplit one. 4,000 rays each, seeds
// 81-84.
TEST(SplitBvh, ValidAndHitsWhatTheLbvhHits) {
  const auto split = [](const BvhView& curves) { return buildLbvh(curves, 4); };
  unsigned seed = 81;
  for (CurveMode mode : {CurveMode::Linear, CurveMode::CatmullRom}) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed << ", " << curveModeName(mode));
    const HairCurves curves = makeHairCurves(longThinStrands(), mode);
    EXPECT_GT(referencesPerSegment(split(curveView(curves)), uint32_t(curves.segmentCount())), 1.5);
    expectTreeHitsAsLbvh(longThinStrands(), mode, 4000, seed++, split);
  }
  const HairModel straight = generateStraightHair(test::testModelParams(100, 17));
  for (CurveMode mode : {CurveMode::Linear, CurveMode::CatmullRom}) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed << ", straight, " << curveModeName(mode));
    expectTreeHitsAsLbvh(straight, mode, 4000, seed++, split);
  }
  const HairModel furBall = generateFurBall(test::testModelParams(200, 9));
  for (CurveMode mode : {CurveMode::Linear, CurveMode::CatmullRom}) {
    const HairCurves curves = makeHairCurves(furBall, mode);
    const Bvh unsplit = buildLbvh(curveView(curves));
    const Bvh splitTree = split(curveView(curves));
    ASSERT_EQ(splitTree.nodes.size(), unsplit.nodes.size()) << curveModeName(mode);
    EXPECT_EQ(std::memcmp(splitTree.nodes.data(), unsplit.nodes.data(), unsplit.nodes.size() * sizeof(BvhNodeRecord)), 0)
        << curveModeName(mode);
  }
}

// bvhReferenceCount, which the host memory plan counts before the tree is
// built, is the built tree's leaf slots, split or not, on both curve kinds.
TEST(SplitBvh, ReferenceCountIsTheBuiltTreesLeafCount) {
  for (CurveMode mode : {CurveMode::Linear, CurveMode::CatmullRom}) {
    for (const HairModel& model : {longThinStrands(), generateFurBall(test::testModelParams(200, 9))}) {
      const HairCurves curves = makeHairCurves(model, mode);
      for (uint32_t pieces : {1u, 2u, 4u}) {
        EXPECT_EQ(bvhReferenceCount(curveView(curves), pieces), bvhLeafCount(buildLbvh(curveView(curves), pieces)))
            << curveModeName(mode) << ", " << curves.segmentCount() << " segments, up to " << pieces << " pieces";
      }
    }
  }
}

// checkBvh fails a split tree that lost one of a segment's leaves (renamed
// to another segment), and one where a leaf's box no longer holds its piece
// (flattened in x, where every piece has extent).
TEST(SplitBvh, CheckFailsMissingPieces) {
  const HairCurves curves = makeHairCurves(longThinStrands(), CurveMode::Linear);
  const BvhView curvesOnly = curveView(curves);
  const Bvh good = buildLbvh(curvesOnly, 4);
  ASSERT_EQ(checkBvh(good, curvesOnly).error, "");
  Bvh renamed = good, shrunk = good;
  bool changed = false;
  for (BvhNodeRecord& node : renamed.nodes) {
    if (!changed && (node.child[0] & f32::BVH_LEAF_BIT) && node.child[0] != f32::BVH_NO_CHILD) {
      node.child[0] = f32::BVH_LEAF_BIT | ((node.child[0] & ~f32::BVH_LEAF_BIT) + 1) % curvesOnly.segmentCount;
      changed = true;
    }
  }
  ASSERT_TRUE(changed);
  EXPECT_NE(checkBvh(renamed, curvesOnly).error, "");
  changed = false;
  for (BvhNodeRecord& node : shrunk.nodes) {
    if (!changed && (node.child[0] & f32::BVH_LEAF_BIT) && node.child[0] != f32::BVH_NO_CHILD) {
      node.quantHi.x = (node.quantHi.x & ~0xFFu) | (node.quantLo.x & 0xFFu);  // slot 0 flat in x
      changed = true;
    }
  }
  ASSERT_TRUE(changed);
  EXPECT_NE(checkBvh(shrunk, curvesOnly).error, "");
}

}  // namespace
}  // namespace hairvk
