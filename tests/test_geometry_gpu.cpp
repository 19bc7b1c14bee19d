// The LBVH built on the device (host/geometry/gpu_lbvh.h) against the CPU
// build, and device traversal (host/geometry/trace.h) against the CPU
// traversal and brute force, over linear segments and cubic curves. Random
// data uses std::mt19937 with the seed in each test.
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <optional>
#include <random>

#include <gtest/gtest.h>
#define GLM_ENABLE_EXPERIMENTAL
#include <glm/gtx/string_cast.hpp>

#include "curve_brute_force.h"
#include "geometry_test_models.h"
#include "geometry/cubic_curves.h"
#include "geometry/generators.h"
#include "geometry/gpu_lbvh.h"
#include "io/hair_file.h"
#include "geometry/trace.h"
#include "math/shader_math.h"
#include "vk_test_fixture.h"

namespace hairvk {
namespace {

const std::string kRealModel = std::string(HAIRVK_SHARED_DIR) + "/data/straight.hair";

class GpuGeometryTest : public test::VulkanTest {
 protected:
  // The device tree is valid and the same bytes as the CPU tree: both run
  // the same float operations, none of which rounds differently (no FMA
  // contraction: the CPU build is ISO C++, lavapipe does not fuse).
  // `arrays` overrides how the build's kernels reach the model arrays;
  // `keep` gets the device tree for a caller that traces it; both build
  // with up to `maxLeafPieces` references a segment, and the device counts
  // the CPU tree's leaves.
  void expectSameAsCpuBuild(const HairCurves& curves, std::optional<vk::ModelArrays> arrays = std::nullopt,
                            std::optional<GpuBvh>* keep = nullptr, uint32_t maxLeafPieces = 1) {
    const Bvh cpu = buildLbvh(curveView(curves), maxLeafPieces);
    GpuBvh gpuBvh = buildLbvhOnGpu(ctx(), curves, nullptr, arrays, std::nullopt, maxLeafPieces);
    if (arrays) {
      EXPECT_EQ(gpuBvh.modelArrays, *arrays);
    }
    EXPECT_EQ(gpuBvh.referenceCount, bvhLeafCount(cpu));
    const Bvh gpu = gpuBvh.download();
    if (keep) keep->emplace(std::move(gpuBvh));
    EXPECT_EQ(checkBvh(gpu, curveView(curves)).error, "");
    ASSERT_EQ(gpu.nodes.size(), cpu.nodes.size());
    for (size_t i = 0; i < cpu.nodes.size(); ++i) {
      ASSERT_EQ(std::memcmp(&gpu.nodes[i], &cpu.nodes[i], sizeof(BvhNodeRecord)), 0)
          << "node " << i << " of " << cpu.nodes.size() << ": children " << glm::to_string(gpu.nodes[i].child)
          << " vs " << glm::to_string(cpu.nodes[i].child);
    }
  }
};

TEST_F(GpuGeometryTest, RadixSortMatchesCpu) {
  // Sizes around the 4,096-key block and the 256-key workgroup, empty and
  // single; random 32-bit keys, 30-bit keys with few distinct values, all
  // keys equal. Seed 3.
  std::mt19937 rng(3);
  for (uint32_t size : {0u, 1u, 2u, 255u, 257u, 4095u, 4096u, 4097u, 12289u, 70001u}) {
    for (int kind = 0; kind < 3; ++kind) {
      std::vector<uint32_t> keys(size), values(size);
      for (uint32_t i = 0; i < size; ++i) {
        keys[i] = kind == 0 ? uint32_t(rng()) : kind == 1 ? uint32_t(rng()) & 0x3F00000Fu : 0x2AAAAAAAu;
        values[i] = i;
      }
      std::vector<uint32_t> cpuKeys = keys, cpuValues = values;
      radixSortPairs(cpuKeys, cpuValues);
      radixSortPairsOnGpu(ctx(), keys, values);
      ASSERT_EQ(keys, cpuKeys) << "size " << size << ", kind " << kind;
      ASSERT_EQ(values, cpuValues) << "size " << size << ", kind " << kind;
    }
  }
}

// 16,000 segments each (2,000 strands x 8 segments), as linear segments
// and as Catmull-Rom curves; B-spline curves for the curly hair.
TEST_F(GpuGeometryTest, BuildMatchesCpuForGeneratedModels) {
  const HairGeneratorParams p = test::testModelParams(2000, 9);
  for (const HairModel& model : {generateFurBall(p), generateStraightHair(p), generateCurlyHair(p)}) {
    expectSameAsCpuBuild(makeHairCurves(model, CurveMode::Linear));
    expectSameAsCpuBuild(makeHairCurves(model, CurveMode::CatmullRom));
  }
  expectSameAsCpuBuild(makeHairCurves(generateCurlyHair(p), CurveMode::BSpline));
}

// The build's kernels that read the model arrays by address build the same
// tree as those that bind them (and as the CPU), tiny trees included.
TEST_F(GpuGeometryTest, BuildByAddressMatchesCpu) {
  if (!ctx().hasBufferDeviceAddress()) GTEST_SKIP() << "no bufferDeviceAddress on " << ctx().deviceInfo().name;
  const HairModel model = generateFurBall(test::testModelParams(2000, 9));
  for (CurveMode mode : {CurveMode::Linear, CurveMode::CatmullRom}) {
    expectSameAsCpuBuild(makeHairCurves(model, mode), vk::ModelArrays::ByAddress);
    for (uint32_t points : {1u, 2u, 3u})
      expectSameAsCpuBuild(makeHairCurves(test::lineModel(points), mode), vk::ModelArrays::ByAddress);
  }
}

TEST_F(GpuGeometryTest, BuildMatchesCpuForEqualKeysAndTinyTrees) {
  for (CurveMode mode : {CurveMode::Linear, CurveMode::CatmullRom}) {
    expectSameAsCpuBuild(makeHairCurves(test::identicalSegmentsModel(), mode));
    for (uint32_t points : {1u, 2u, 3u, 4u}) expectSameAsCpuBuild(makeHairCurves(test::lineModel(points), mode));
  }
}

// Split references (up to kSplitLeafPieces leaves a segment, the
// renderers' tree) over long thin strands, where most segments split (over
// 1.5 references a segment), linear and Catmull-Rom, bound and by address;
// and tiny models whose one or two long diagonal segments split, the one
// built on the CPU, the two on the device.
TEST_F(GpuGeometryTest, BuildMatchesCpuWithSplitReferences) {
  for (CurveMode mode : {CurveMode::Linear, CurveMode::CatmullRom}) {
    const HairCurves curves = makeHairCurves(test::longThinStrands(), mode);
    std::optional<GpuBvh> gpuBvh;
    expectSameAsCpuBuild(curves, std::nullopt, &gpuBvh, kSplitLeafPieces);
    EXPECT_GT(gpuBvh->referenceCount, 1.5 * double(curves.segmentCount())) << curveModeName(mode);
    if (ctx().hasBufferDeviceAddress())
      expectSameAsCpuBuild(curves, vk::ModelArrays::ByAddress, nullptr, kSplitLeafPieces);
    for (uint32_t points : {2u, 3u}) {
      HairModel diagonal;
      for (uint32_t k = 0; k < points; ++k) {
        diagonal.points.push_back(glm::vec3(float(k)));
        diagonal.radii.push_back(0.002f);
      }
      diagonal.strandFirstPoint = {0u, points};
      std::optional<GpuBvh> tiny;
      expectSameAsCpuBuild(makeHairCurves(diagonal, mode), std::nullopt, &tiny, kSplitLeafPieces);
      EXPECT_EQ(tiny->referenceCount, kSplitLeafPieces * (points - 1)) << curveModeName(mode) << ", " << points;
    }
  }
  EXPECT_THROW(buildLbvhOnGpu(ctx(), makeHairCurves(test::longThinStrands(), CurveMode::Linear), nullptr,
                              std::nullopt, std::nullopt, 3),
               std::invalid_argument);
}

// 150,000 segments, linear and Catmull-Rom, over split references (the
// renderers' tree; 1.7x and 1.3x the references on this model).
TEST_F(GpuGeometryTest, BuildMatchesCpuForRealModel) {
  if (!std::filesystem::exists(kRealModel)) GTEST_SKIP() << kRealModel << " not present";
  const HairModel model = loadHairFile(kRealModel);
  expectSameAsCpuBuild(makeHairCurves(model, CurveMode::Linear), std::nullopt, nullptr, kSplitLeafPieces);
  expectSameAsCpuBuild(makeHairCurves(model, CurveMode::CatmullRom), std::nullopt, nullptr, kSplitLeafPieces);
}

// `cameraSide` x `cameraSide` camera rays, then random rays from points of
// the model's bounding box in uniform random directions, `total` in all.
std::vector<TraceRay> testRays(const HairCurves& curves, uint32_t cameraSide, size_t total, unsigned seed) {
  const BoundingSphere sphere = boundingSphere(curves);
  std::vector<TraceRay> rays = cameraRays(sphere.centre, sphere.radius, cameraSide, cameraSide, 30.0f);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  const float halfBox = sphere.radius / std::sqrt(3.0f);
  while (rays.size() < total) {
    TraceRay ray;
    ray.origin = sphere.centre + halfBox * glm::vec3(unit(rng), unit(rng), unit(rng));
    const float z = unit(rng), phi = 3.14159265f * unit(rng);
    const float ring = std::sqrt(std::max(0.0f, 1.0f - z * z));
    ray.dir = glm::vec3(ring * std::cos(phi), ring * std::sin(phi), z);
    rays.push_back(ray);
  }
  return rays;
}

// Device hits are the CPU's, bit for bit (same float math, same tree).
bool sameBytes(const Bvh& a, const Bvh& b) {
  return a.nodes.size() == b.nodes.size() &&
         std::equal(reinterpret_cast<const std::byte*>(a.nodes.data()),
                    reinterpret_cast<const std::byte*>(a.nodes.data()) + a.nodes.size() * sizeof(BvhNodeRecord),
                    reinterpret_cast<const std::byte*>(b.nodes.data()));
}

void expectSameHits(const std::vector<TraceHit>& gpu, const std::vector<TraceHit>& cpu, const char* what) {
  ASSERT_EQ(gpu.size(), cpu.size());
  for (size_t i = 0; i < cpu.size(); ++i) {
    ASSERT_EQ(gpu[i].segment, cpu[i].segment) << what << " ray " << i;
    if (!cpu[i].hit()) continue;
    ASSERT_EQ(gpu[i].t, cpu[i].t) << what << " ray " << i;
    ASSERT_EQ(gpu[i].u, cpu[i].u) << what << " ray " << i;
    ASSERT_EQ(gpu[i].h, cpu[i].h) << what << " ray " << i;
  }
}

f32::CurveRay curveRay(const TraceRay& r) {
  f32::CurveRay ray;
  ray.origin = r.origin;
  ray.dir = r.dir;
  return ray;
}

// Closest hits against brute force (tests/curve_brute_force.h): the same
// segment, or where segments tie (the joint ball neighbours share, touching
// strands) t equal within 1e-5 relative: both then solve the same ball
// from different local origins (for cubic curves, the shared end ball is
// the end of a flattening piece of each curve). Rays
// [0, bruteForceRays) are checked; they start nowhere in particular
// (ignoreSegment unset).
void expectMatchesBruteForce(const HairCurves& curves, const std::vector<TraceRay>& rays,
                             const std::vector<TraceHit>& hits, size_t bruteForceRays) {
  const test::CurveBruteForce brute(curveView(curves));
  int hitCount = 0, ties = 0;
  for (size_t i = 0; i < bruteForceRays; ++i) {
    const f32::CurveHit expected = brute.closest(curveRay(rays[i]), rays[i].tMin, rays[i].tMax);
    ASSERT_EQ(hits[i].hit(), expected.hit) << "ray " << i;
    if (!expected.hit) continue;
    ++hitCount;
    if (hits[i].segment != expected.segment) {
      ++ties;
      ASSERT_NEAR(hits[i].t, expected.t, 1e-5f * std::max(1.0f, expected.t)) << "ray " << i;
    } else {
      ASSERT_EQ(hits[i].t, expected.t) << "ray " << i;
    }
  }
  EXPECT_GT(hitCount, int(bruteForceRays / 20)) << "too few hits to mean anything";
  ::testing::Test::RecordProperty("hits", hitCount);
  ::testing::Test::RecordProperty("ties", ties);
}

// Any hit reports a hit exactly when closest hit does, and a segment the ray
// really enters within its range.
void expectAnyHitsAgree(const HairCurves& curves, const std::vector<TraceRay>& rays,
                        const std::vector<TraceHit>& anyHits, const std::vector<TraceHit>& closest) {
  const test::CurveBruteForce brute(curveView(curves));
  for (size_t i = 0; i < rays.size(); ++i) {
    ASSERT_EQ(anyHits[i].hit(), closest[i].hit()) << "ray " << i;
    if (anyHits[i].hit() && rays[i].ignoreSegment == kNoSegment) {
      ASSERT_TRUE(brute.hits(curveRay(rays[i]), anyHits[i].segment, rays[i].tMin, rays[i].tMax)) << "ray " << i;
    }
  }
}

// Per generated model (900 to 3,200 segments or curves): 100,000 rays
// (50,176 camera, the rest random from inside the volume) on the device ==
// on the CPU == brute force; any hit agrees; the random bounces of the
// camera hits (continuing rays, ignoreSegment set) device == CPU. Both
// trees up to `maxLeafPieces` leaves a segment.
void traceAndCompare(vk::Context& ctx, const HairModel& model, CurveMode mode, unsigned seed,
                     uint32_t maxLeafPieces = 1) {
  const HairCurves curves = makeHairCurves(model, mode);
  const GpuBvh gpuBvh = buildLbvhOnGpu(ctx, curves, nullptr, std::nullopt, std::nullopt, maxLeafPieces);
  const Bvh cpuBvh = buildLbvh(curveView(curves), maxLeafPieces);
  const BvhView view = makeBvhView(cpuBvh, curveView(curves));

  const std::vector<TraceRay> rays = testRays(curves, 224, 100000, seed);
  const std::vector<TraceHit> gpuHits = traceOnGpu(ctx, gpuBvh, rays, TraceMode::ClosestHit);
  const std::vector<TraceHit> cpuHits = traceOnCpu(view, rays, TraceMode::ClosestHit);
  expectSameHits(gpuHits, cpuHits, "closest");
  expectMatchesBruteForce(curves, rays, cpuHits, rays.size());
  expectAnyHitsAgree(curves, rays, traceOnGpu(ctx, gpuBvh, rays, TraceMode::AnyHit), cpuHits);

  const std::vector<TraceRay> bounces = randomBounceRays(rays, cpuHits, seed);
  const std::vector<TraceHit> gpuBounceHits = traceOnGpu(ctx, gpuBvh, bounces, TraceMode::ClosestHit);
  expectSameHits(gpuBounceHits, traceOnCpu(view, bounces, TraceMode::ClosestHit), "bounce");
  expectAnyHitsAgree(curves, bounces, traceOnGpu(ctx, gpuBvh, bounces, TraceMode::AnyHit), gpuBounceHits);
}

TEST_F(GpuGeometryTest, TraceFurBallMatchesCpuAndBruteForce) {
  traceAndCompare(ctx(), generateFurBall(test::testModelParams(400, 9)), CurveMode::Linear, 41);
}

TEST_F(GpuGeometryTest, TraceStraightHairMatchesCpuAndBruteForce) {
  traceAndCompare(ctx(), generateStraightHair(test::testModelParams(100, 17)), CurveMode::Linear, 42);
}

TEST_F(GpuGeometryTest, TraceCurlyHairMatchesCpuAndBruteForce) {
  traceAndCompare(ctx(), generateCurlyHair(test::testModelParams(100, 17)), CurveMode::Linear, 43);
}

TEST_F(GpuGeometryTest, TraceCatmullRomFurBallMatchesCpuAndBruteForce) {
  traceAndCompare(ctx(), generateFurBall(test::testModelParams(400, 9)), CurveMode::CatmullRom, 45);
}

TEST_F(GpuGeometryTest, TraceCatmullRomStraightHairMatchesCpuAndBruteForce) {
  traceAndCompare(ctx(), generateStraightHair(test::testModelParams(100, 17)), CurveMode::CatmullRom, 46);
}

TEST_F(GpuGeometryTest, TraceCatmullRomCurlyHairMatchesCpuAndBruteForce) {
  traceAndCompare(ctx(), generateCurlyHair(test::testModelParams(100, 17)), CurveMode::CatmullRom, 47);
}

TEST_F(GpuGeometryTest, TraceBSplineCurlyHairMatchesCpuAndBruteForce) {
  traceAndCompare(ctx(), generateCurlyHair(test::testModelParams(100, 17)), CurveMode::BSpline, 48);
}

// Split references: a segment met again from its other leaves changes no
// hit, on the device as on the CPU.
TEST_F(GpuGeometryTest, TraceSplitLongThinStrandsMatchesCpuAndBruteForce) {
  traceAndCompare(ctx(), test::longThinStrands(), CurveMode::Linear, 50, kSplitLeafPieces);
  traceAndCompare(ctx(), test::longThinStrands(), CurveMode::CatmullRom, 51, kSplitLeafPieces);
}

// The real model (150,000 segments or curves) through the renderers' tree
// (split references): 100,000 rays device == CPU, every 50th (2,000, camera
// and interior rays alike) against brute force (slow over all primitives);
// any hit agrees and the random bounces device == CPU.
void traceRealModel(vk::Context& ctx, CurveMode mode, unsigned seed) {
  const HairCurves curves = makeHairCurves(loadHairFile(kRealModel), mode);
  const GpuBvh gpuBvh = buildLbvhOnGpu(ctx, curves, nullptr, std::nullopt, std::nullopt, kSplitLeafPieces);
  const Bvh cpuBvh = buildLbvh(curveView(curves), kSplitLeafPieces);
  const BvhView view = makeBvhView(cpuBvh, curveView(curves));
  const std::vector<TraceRay> rays = testRays(curves, 224, 100000, seed);
  const std::vector<TraceHit> gpuHits = traceOnGpu(ctx, gpuBvh, rays, TraceMode::ClosestHit);
  expectSameHits(gpuHits, traceOnCpu(view, rays, TraceMode::ClosestHit), "closest");
  std::vector<TraceRay> sampled;
  std::vector<TraceHit> sampledHits;
  for (size_t i = 0; i < rays.size(); i += 50) {
    sampled.push_back(rays[i]);
    sampledHits.push_back(gpuHits[i]);
  }
  expectMatchesBruteForce(curves, sampled, sampledHits, sampled.size());
  const std::vector<TraceHit> anyHits = traceOnGpu(ctx, gpuBvh, rays, TraceMode::AnyHit);
  for (size_t i = 0; i < rays.size(); ++i) ASSERT_EQ(anyHits[i].hit(), gpuHits[i].hit()) << "ray " << i;
  const std::vector<TraceRay> bounces = randomBounceRays(rays, gpuHits, seed);
  expectSameHits(traceOnGpu(ctx, gpuBvh, bounces, TraceMode::ClosestHit),
                 traceOnCpu(view, bounces, TraceMode::ClosestHit), "bounce");
}

TEST_F(GpuGeometryTest, TraceRealModelMatchesCpuAndBruteForce) {
  if (!std::filesystem::exists(kRealModel)) GTEST_SKIP() << kRealModel << " not present";
  traceRealModel(ctx(), CurveMode::Linear, 44);
}

TEST_F(GpuGeometryTest, TraceCatmullRomRealModelMatchesCpuAndBruteForce) {
  if (!std::filesystem::exists(kRealModel)) GTEST_SKIP() << kRealModel << " not present";
  traceRealModel(ctx(), CurveMode::CatmullRom, 49);
}

// A model whose binary build nodes are just over maxStorageBufferRange
// (128 MiB on lavapipe: about 2.1M segments; the planned wide nodes, one per
// binary node before the build, too): its model arrays are read by address,
// bounded by maxMemoryAllocationSize, so it builds, byte-identical to the
// CPU build, and 20,000 rays (4,096 camera, the rest from inside the
// volume) and their random bounces traced on the device hit what the CPU
// traversal hits.
TEST_F(GpuGeometryTest, BuildAndTraceBeyondStorageBufferRange) {
  if (!ctx().hasBufferDeviceAddress()) GTEST_SKIP() << "no bufferDeviceAddress on " << ctx().deviceInfo().name;
  const uint64_t limit = ctx().limits().maxStorageBufferRange;
  const uint64_t nodeCount = limit / sizeof(BvhBinaryNodeRecord) + 1;
  if (nodeCount > 4'000'000) GTEST_SKIP() << "maxStorageBufferRange " << limit << " needs too large a model";
  HairGeneratorParams params;
  params.pointsPerStrand = 65;  // 64 segments
  params.strandCount = uint32_t((nodeCount + 1 + 63) / 64);  // segments = nodes + 1
  const HairCurves curves = makeHairCurves(generateStraightHair(params), CurveMode::Linear);
  ASSERT_GT(uint64_t(curves.segmentCount() - 1) * sizeof(BvhBinaryNodeRecord), limit);

  std::optional<GpuBvh> gpuBvh;
  expectSameAsCpuBuild(curves, std::nullopt, &gpuBvh);
  ASSERT_TRUE(gpuBvh.has_value());
  EXPECT_EQ(gpuBvh->modelArrays, vk::ModelArrays::ByAddress);
  const Bvh cpuBvh = buildLbvh(curveView(curves));
  const BvhView view = makeBvhView(cpuBvh, curveView(curves));
  const std::vector<TraceRay> rays = testRays(curves, 64, 20000, 50);
  const std::vector<TraceHit> cpuHits = traceOnCpu(view, rays, TraceMode::ClosestHit);
  expectSameHits(traceOnGpu(ctx(), *gpuBvh, rays, TraceMode::ClosestHit), cpuHits, "closest");
  EXPECT_GT(std::count_if(cpuHits.begin(), cpuHits.end(), [](const TraceHit& hit) { return hit.hit(); }), 1000);
  const std::vector<TraceRay> bounces = randomBounceRays(rays, cpuHits, 50);
  expectSameHits(traceOnGpu(ctx(), *gpuBvh, bounces, TraceMode::ClosestHit),
                 traceOnCpu(view, bounces, TraceMode::ClosestHit), "bounce");
  ::testing::Test::RecordProperty("segments", std::to_string(curves.segmentCount()));
}

// Traversal by address (trace_rays' MODEL_ARRAYS_BY_ADDRESS variant) hits
// what the CPU hits, closest and any hit, linear and cubic: 20,000 rays
// and their bounces on a 16,000-segment fur ball.
TEST_F(GpuGeometryTest, TraceByAddressMatchesCpu) {
  if (!ctx().hasBufferDeviceAddress()) GTEST_SKIP() << "no bufferDeviceAddress on " << ctx().deviceInfo().name;
  const HairModel model = generateFurBall(test::testModelParams(2000, 9));
  for (CurveMode mode : {CurveMode::Linear, CurveMode::CatmullRom}) {
    const HairCurves curves = makeHairCurves(model, mode);
    const GpuBvh gpuBvh = buildLbvhOnGpu(ctx(), curves, nullptr, vk::ModelArrays::ByAddress);
    const Bvh cpuBvh = buildLbvh(curveView(curves));
    const BvhView view = makeBvhView(cpuBvh, curveView(curves));
    const std::vector<TraceRay> rays = testRays(curves, 64, 20000, 51);
    const std::vector<TraceHit> cpuHits = traceOnCpu(view, rays, TraceMode::ClosestHit);
    expectSameHits(traceOnGpu(ctx(), gpuBvh, rays, TraceMode::ClosestHit), cpuHits, "closest");
    EXPECT_GT(std::count_if(cpuHits.begin(), cpuHits.end(), [](const TraceHit& hit) { return hit.hit(); }), 1000);
    expectAnyHitsAgree(curves, rays, traceOnGpu(ctx(), gpuBvh, rays, TraceMode::AnyHit), cpuHits);
    const std::vector<TraceRay> bounces = randomBounceRays(rays, cpuHits, 51);
    expectSameHits(traceOnGpu(ctx(), gpuBvh, bounces, TraceMode::ClosestHit),
                   traceOnCpu(view, bounces, TraceMode::ClosestHit), "bounce");
  }
}

// The two ways the traversal reads nodes (vk::ModelReads: storage buffer,
// or the MODEL_READS_TEXEL build's texel buffer) over trees built each way:
// the trees are the CPU's bytes, and the hits, closest, any and bounce, are
// the CPU traversal's and each other's, linear and cubic: 20,000 rays and
// their bounces on a 16,000-segment fur ball (seed 52).
TEST_F(GpuGeometryTest, TraceByTexelAndStorageReadsMatchCpuAndEachOther) {
  const HairModel model = generateFurBall(test::testModelParams(2000, 9));
  for (CurveMode mode : {CurveMode::Linear, CurveMode::CatmullRom}) {
    const HairCurves curves = makeHairCurves(model, mode);
    const Bvh cpuBvh = buildLbvh(curveView(curves));
    const BvhView view = makeBvhView(cpuBvh, curveView(curves));
    const std::vector<TraceRay> rays = testRays(curves, 64, 20000, 52);
    const std::vector<TraceHit> cpuHits = traceOnCpu(view, rays, TraceMode::ClosestHit);
    EXPECT_GT(std::count_if(cpuHits.begin(), cpuHits.end(), [](const TraceHit& hit) { return hit.hit(); }), 1000);
    const std::vector<TraceRay> bounces = randomBounceRays(rays, cpuHits, 52);
    const std::vector<TraceHit> cpuBounceHits = traceOnCpu(view, bounces, TraceMode::ClosestHit);
    std::vector<std::vector<TraceHit>> anyHitsByReads;
    for (vk::ModelReads reads : {vk::ModelReads::Storage, vk::ModelReads::Texel}) {
      SCOPED_TRACE(vk::modelReadsName(reads));
      const GpuBvh gpuBvh = buildLbvhOnGpu(ctx(), curves, nullptr, vk::ModelArrays::Bound, reads);
      ASSERT_EQ(gpuBvh.modelReads, reads);
      EXPECT_EQ(gpuBvh.nodes.texelView() != VK_NULL_HANDLE, reads == vk::ModelReads::Texel);
      ASSERT_TRUE(sameBytes(gpuBvh.download(), cpuBvh));
      expectSameHits(traceOnGpu(ctx(), gpuBvh, rays, TraceMode::ClosestHit), cpuHits, "closest");
      anyHitsByReads.push_back(traceOnGpu(ctx(), gpuBvh, rays, TraceMode::AnyHit));
      expectAnyHitsAgree(curves, rays, anyHitsByReads.back(), cpuHits);
      expectSameHits(traceOnGpu(ctx(), gpuBvh, bounces, TraceMode::ClosestHit), cpuBounceHits, "bounce");
    }
    // Any hit is the first found: the same order of visits finds the same.
    expectSameHits(anyHitsByReads[1], anyHitsByReads[0], "any hit, texel vs storage");
  }
}

// Texel reads of trees too small for the build (uploaded from the CPU) and
// of the empty tree, whose node buffer is the smallest one (one texel).
TEST_F(GpuGeometryTest, TraceTinyTreesByTexelReads) {
  for (uint32_t points : {1u, 2u, 3u}) {  // 0, 1 and 2 segments
    const GpuBvh gpuBvh = buildLbvhOnGpu(ctx(), makeHairCurves(test::lineModel(points), CurveMode::Linear), nullptr,
                                         vk::ModelArrays::Bound, vk::ModelReads::Texel);
    TraceRay ray;
    ray.origin = glm::vec3(0.5f, 0.0f, -3.0f);
    ray.dir = glm::vec3(0.0f, 0.0f, 1.0f);
    const std::vector<TraceHit> hits = traceOnGpu(ctx(), gpuBvh, std::span(&ray, 1), TraceMode::ClosestHit);
    EXPECT_EQ(hits[0].hit(), points >= 2) << points;
  }
}

// Texel reads on CPU devices with bound arrays, where they measured faster;
// storage reads by address and on GPUs; no build takes both texel reads
// and arrays by address.
TEST_F(GpuGeometryTest, ModelReadsFollowTheDeviceKind) {
  vk::DeviceInfo device;
  device.type = VK_PHYSICAL_DEVICE_TYPE_CPU;
  EXPECT_EQ(lbvhModelReads(device, vk::ModelArrays::Bound), vk::ModelReads::Texel);
  EXPECT_EQ(lbvhModelReads(device, vk::ModelArrays::ByAddress), vk::ModelReads::Storage);
  for (VkPhysicalDeviceType type : {VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU, VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU}) {
    device.type = type;
    EXPECT_EQ(lbvhModelReads(device, vk::ModelArrays::Bound), vk::ModelReads::Storage);
  }
  EXPECT_THROW(vk::kernelVariant("trace_rays", vk::ModelArrays::ByAddress, vk::ModelReads::Texel),
               std::invalid_argument);
  const HairCurves curves = makeHairCurves(test::lineModel(3), CurveMode::Linear);
  EXPECT_THROW(buildLbvhOnGpu(ctx(), curves, nullptr, vk::ModelArrays::ByAddress, vk::ModelReads::Texel),
               std::invalid_argument);
}

TEST_F(GpuGeometryTest, TraceEmptyAndTinyTrees) {
  for (uint32_t points : {1u, 2u, 3u}) {  // 0, 1 and 2 segments
    const GpuBvh gpuBvh = buildLbvhOnGpu(ctx(), makeHairCurves(test::lineModel(points), CurveMode::Linear));
    TraceRay ray;
    ray.origin = glm::vec3(0.5f, 0.0f, -3.0f);
    ray.dir = glm::vec3(0.0f, 0.0f, 1.0f);
    const std::vector<TraceHit> hits = traceOnGpu(ctx(), gpuBvh, std::span(&ray, 1), TraceMode::ClosestHit);
    EXPECT_EQ(hits[0].hit(), points >= 2) << points;
    EXPECT_TRUE(traceOnGpu(ctx(), gpuBvh, std::span<const TraceRay>(), TraceMode::ClosestHit).empty());
  }
}

}  // namespace
}  // namespace hairvk
