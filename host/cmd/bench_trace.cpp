// hairvk bench trace: LBVH build time, BVH memory and ray throughput on a
// Vulkan device and on the CPU reference, per hair model and curve mode;
// built with Embree (HAIRVK_WITH_EMBREE), Embree's build time and rays/s on
// the same curves and rays beside them (docs/performance.md).
#include <algorithm>
#include <cstddef>
#include <chrono>
#include <cstdio>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <sys/resource.h>

#include "cmd/commands.h"
#include "errors.h"
#include "render/host_memory_plan.h"
#include "geometry/cubic_curves.h"
#include "geometry/generators.h"
#include "geometry/gpu_lbvh.h"
#include "io/hair_file.h"
#include "geometry/sah_bvh.h"
#include "geometry/trace.h"
#include "geometry/traversal_counts.h"
#include "vk/context.h"
#ifdef HAIRVK_WITH_EMBREE
#include <embree3/rtcore_config.h>

#include "geometry/embree_trace.h"
#endif

namespace hairvk {
namespace {

constexpr uint32_t kImageSize = 512;
constexpr float kFovDegrees = 30.0f;

struct BenchModel {
  std::string name;
  HairModel hair;
};

const std::set<std::string> kGenerators{"furball", "straight", "curly"};

BenchModel generatedModel(const std::string& generator, uint32_t strands, uint32_t segmentsPerStrand) {
  // The fur ball's strands are the peers' (scenes/bench/furball_peer.json
  // renders it), in the requested number.
  HairGeneratorParams params = generator == "furball" ? peerFurBallParams() : HairGeneratorParams{};
  params.strandCount = strands;
  params.pointsPerStrand = segmentsPerStrand + 1;
  const std::string name = generator + " " + std::to_string(strands) + "x" + std::to_string(segmentsPerStrand);
  if (generator == "furball") return {name, generateFurBall(params)};
  if (generator == "straight") return {name, generateStraightHair(params)};
  return {name, generateCurlyHair(params)};
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double sumMs(const vk::StageTimings& stages) {
  double total = 0;
  for (const auto& stage : stages) total += stage.second;
  return total;
}

// The tree the rays are traced through: the LBVH over split references
// that the renderer builds (lbvh.h buildLbvh, up to kSplitLeafPieces leaves
// a segment), the LBVH without them (one leaf a segment), or the binned-SAH
// tree that bounds what tree quality can buy (sah_bvh.h, built on the CPU).
enum class TreeKind { Lbvh, Sah, Split };

struct TimedTree {
  Bvh bvh;
  double buildMs;
};

TimedTree buildTree(TreeKind tree, const BvhView& curves) {
  const auto start = std::chrono::steady_clock::now();
  Bvh bvh = tree == TreeKind::Sah     ? buildSahBvh(curves)
            : tree == TreeKind::Split ? buildLbvh(curves, kSplitLeafPieces)
                                      : buildLbvh(curves);
  return {std::move(bvh), secondsSince(start) * 1e3};
}

// The device's LBVH with its wide nodes replaced by another tree's over the
// same curves.
GpuBvh withNodes(vk::Context& ctx, GpuBvh lbvh, const Bvh& tree) {
  vk::Buffer nodes(ctx, "bvh nodes", tree.nodes.size() * sizeof(BvhNodeRecord), vk::MemoryKind::DeviceLocal,
                   lbvhNodeUsage(lbvh.modelArrays, lbvh.modelReads));
  nodes.upload(tree.nodes);
  GpuBvh bvh{lbvh.segmentCount, uint32_t(tree.nodes.size()), lbvh.curveMode, lbvh.modelArrays,
             lbvh.modelReads,   lbvh.flattening,   std::move(nodes),            std::move(lbvh.pointRadius),
             std::move(lbvh.segmentFirstPoint)};
  bvh.referenceCount = bvhLeafCount(tree);
  return bvh;
}

bool sameTree(const Bvh& a, const Bvh& b) {
  // std::equal: an empty tree's null data() is no undefined behaviour, as it would be for memcmp.
  const auto bytes = [](const Bvh& bvh) { return reinterpret_cast<const std::byte*>(bvh.nodes.data()); };
  return a.nodes.size() == b.nodes.size() &&
         std::equal(bytes(a), bytes(a) + a.nodes.size() * sizeof(BvhNodeRecord), bytes(b));
}

// A wall-clock measurement on all threads and the cores the process got
// meanwhile (its CPU time over the wall clock). This 2-core machine is
// shared: a run reading low with fewer cores than the machine has was
// loaded from outside, not slowed by the code (no thread of ours, Embree's
// included, runs while another measurement is timed).
struct WallClock {
  double seconds;
  double cores;
};

double processCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  auto seconds = [](timeval t) { return double(t.tv_sec) + 1e-6 * double(t.tv_usec); };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

template <class Work>
WallClock timeOnAllThreads(Work&& work) {
  const double cpuStart = processCpuSeconds();
  const auto start = std::chrono::steady_clock::now();
  work();
  const double seconds = secondsSince(start);
  return {seconds, (processCpuSeconds() - cpuStart) / seconds};
}

struct ThroughputRow {
  double deviceRaysPerSecond;
  double cpuRaysPerSecond;
  double cpuCores;
  double embreeRaysPerSecond = 0;  // HAIRVK_WITH_EMBREE only
  double embreeCores = 0;
};

// Device rays/s from the kernel's timestamps (wall clock without them).
ThroughputRow measureThroughput(vk::Context& ctx, const GpuBvh& gpu, const BvhView& cpu,
                                const std::vector<TraceRay>& rays, std::vector<TraceHit>* cpuHits) {
  double kernelMs = 0;
  const auto deviceStart = std::chrono::steady_clock::now();
  traceOnGpu(ctx, gpu, rays, TraceMode::ClosestHit, &kernelMs);
  const double deviceSeconds = ctx.hasTimestamps() ? kernelMs * 1e-3 : secondsSince(deviceStart);
  std::vector<TraceHit> hits;
  const WallClock cpuTime = timeOnAllThreads([&] { hits = traceOnCpu(cpu, rays, TraceMode::ClosestHit); });
  if (cpuHits) *cpuHits = std::move(hits);
  return {double(rays.size()) / deviceSeconds, double(rays.size()) / cpuTime.seconds, cpuTime.cores};
}

// Where the traversal's time goes (--stats): per ray, the nodes visited and
// primitives read; how many lock-step iterations of a SIMD group find work;
// and the device's rays/s when the same rays are regrouped so each group's
// rays visit about as many nodes (sorted by that count, the groups then
// shuffled, seed 5, so the contiguous range of workgroups each lavapipe
// thread takes stays balanced): what removing the divergence within groups
// could buy, an upper bound for ray reordering.
struct DivergenceRow {
  TraversalProfile profile;
  double deviceRaysPerSecond = 0, regroupedRaysPerSecond = 0;
};

std::vector<TraceRay> regroupedByCost(const std::vector<TraceRay>& rays, const std::vector<TraversalCounts>& counts,
                                      uint32_t lanes) {
  std::vector<size_t> byCost(rays.size());
  for (size_t i = 0; i < byCost.size(); ++i) byCost[i] = i;
  std::stable_sort(byCost.begin(), byCost.end(), [&](size_t a, size_t b) { return counts[a].nodes < counts[b].nodes; });
  std::vector<size_t> groups((rays.size() + lanes - 1) / lanes);
  for (size_t g = 0; g < groups.size(); ++g) groups[g] = g;
  std::mt19937 rng(5);
  std::shuffle(groups.begin(), groups.end(), rng);
  std::vector<TraceRay> regrouped;
  regrouped.reserve(rays.size());
  for (size_t g : groups)
    for (size_t i = g * lanes; i < std::min(rays.size(), (g + 1) * lanes); ++i) regrouped.push_back(rays[byCost[i]]);
  return regrouped;
}

double deviceRaysPerSecond(vk::Context& ctx, const GpuBvh& gpu, const std::vector<TraceRay>& rays) {
  double kernelMs = 0;
  const auto start = std::chrono::steady_clock::now();
  traceOnGpu(ctx, gpu, rays, TraceMode::ClosestHit, &kernelMs);
  return double(rays.size()) / (ctx.hasTimestamps() ? kernelMs * 1e-3 : secondsSince(start));
}

DivergenceRow measureDivergence(vk::Context& ctx, const GpuBvh& gpu, const BvhView& cpu,
                                const std::vector<TraceRay>& rays) {
  const std::vector<TraversalCounts> counts = countTraversal(cpu, rays, TraceMode::ClosestHit);
  DivergenceRow row;
  row.profile = traversalProfile(counts, ctx.subgroupSize());
  row.deviceRaysPerSecond = deviceRaysPerSecond(ctx, gpu, rays);
  row.regroupedRaysPerSecond = deviceRaysPerSecond(ctx, gpu, regroupedByCost(rays, counts, ctx.subgroupSize()));
  return row;
}

#ifdef HAIRVK_WITH_EMBREE
// Wall clock on all threads, as the CPU's.
void measureEmbree(const EmbreeCurves& embree, const std::vector<TraceRay>& rays, ThroughputRow& row) {
  const WallClock time = timeOnAllThreads([&] { embree.trace(rays); });
  row.embreeRaysPerSecond = double(rays.size()) / time.seconds;
  row.embreeCores = time.cores;
}
#endif

struct ModelResult {
  std::string name;
  CurveMode mode;
  size_t segments;
  double deviceBuildMs, cpuBuildMs;
  vk::StageTimings stages;
  uint64_t bvhBytes, geometryBytes;
  bool identical;
  size_t cameraRays, secondaryRays;
  ThroughputRow camera, secondary;
  double embreeBuildMs = 0;  // HAIRVK_WITH_EMBREE only
  BoundingSphere framed;     // what the camera frames
  SahCost lbvhCost, sahTreeCost, splitCost;  // --stats only (splitCost: --tree split)
  double sahBuildMs = 0;          // --stats only
  DivergenceRow cameraDivergence, bounceDivergence;  // --stats only
  vk::ModelArrays modelArrays;  // how the device's kernels read nodes and points
  vk::ModelReads modelReads;    // ... and whether nodes as texels
};

ModelResult benchModel(vk::Context& ctx, const BenchModel& model, CurveMode mode, CurveFlattening flattening,
                       uint32_t seed, TreeKind tree, bool stats, std::optional<vk::ModelArrays> arrays,
                       std::optional<vk::ModelReads> reads) {
  ModelResult result;
  result.name = model.name;
  result.mode = mode;
  const HairCurves curves = makeHairCurves(model.hair, mode);
  const BvhView curvesOnly = curveView(curves, flattening);
  result.segments = curves.segmentCount();

  // The unsplit LBVH always (the SAH costs compare with it), the split one
  // for --tree split; the device builds the traced LBVH (the unsplit one for
  // --tree sah, whose tree replaces its nodes).
  const TimedTree lbvh = buildTree(TreeKind::Lbvh, curvesOnly);
  const TimedTree split = tree == TreeKind::Split ? buildTree(TreeKind::Split, curvesOnly) : TimedTree{};
  const uint32_t deviceLeafPieces = tree == TreeKind::Split ? kSplitLeafPieces : 1;
  GpuBvh onDevice = buildLbvhOnGpu(ctx, curves, &result.stages, arrays, reads, deviceLeafPieces);
  result.modelArrays = onDevice.modelArrays;
  result.modelReads = onDevice.modelReads;
  onDevice.flattening = flattening;
  result.deviceBuildMs = sumMs(result.stages);
  result.identical = sameTree(onDevice.download(), tree == TreeKind::Split ? split.bvh : lbvh.bvh);
  const TimedTree sah = tree == TreeKind::Sah || stats ? buildTree(TreeKind::Sah, curvesOnly) : TimedTree{};
  if (stats) {
    result.lbvhCost = sahCost(lbvh.bvh, curvesOnly);
    result.sahTreeCost = sahCost(sah.bvh, curvesOnly);
    result.sahBuildMs = sah.buildMs;
  }
  if (stats && tree == TreeKind::Split) result.splitCost = sahCost(split.bvh, curvesOnly);
  const TimedTree& traced = tree == TreeKind::Sah ? sah : tree == TreeKind::Split ? split : lbvh;
  const GpuBvh gpuBvh = tree == TreeKind::Sah ? withNodes(ctx, std::move(onDevice), traced.bvh) : std::move(onDevice);
  result.cpuBuildMs = traced.buildMs;
  result.bvhBytes = gpuBvh.nodeBytes();
  result.geometryBytes = gpuBvh.geometryBytes();

  const BvhView view = makeBvhView(traced.bvh, curvesOnly);
  const BoundingSphere sphere = boundingSphere(curves);
  result.framed = sphere;
  const std::vector<TraceRay> camera = cameraRays(sphere.centre, sphere.radius, kImageSize, kImageSize, kFovDegrees);
  std::vector<TraceHit> cameraHits;
  result.cameraRays = camera.size();
  result.camera = measureThroughput(ctx, gpuBvh, view, camera, &cameraHits);
  const std::vector<TraceRay> bounces = randomBounceRays(camera, cameraHits, seed);
  result.secondaryRays = bounces.size();
  result.secondary = measureThroughput(ctx, gpuBvh, view, bounces, nullptr);
  if (stats) {
    result.cameraDivergence = measureDivergence(ctx, gpuBvh, view, camera);
    result.bounceDivergence = measureDivergence(ctx, gpuBvh, view, bounces);
  }
#ifdef HAIRVK_WITH_EMBREE
  const EmbreeCurves embree(curves);
  result.embreeBuildMs = embree.buildSeconds() * 1e3;
  measureEmbree(embree, camera, result.camera);
  measureEmbree(embree, bounces, result.secondary);
#endif
  return result;
}

#ifdef HAIRVK_WITH_EMBREE
// The same curves and rays in Embree 3 (embree_trace.h), and the device's
// rays/s over Embree's: the figure the performance targets are stated in.
void printEmbreeTable(const std::vector<ModelResult>& results, int nameWidth) {
  std::printf("\nEmbree %d.%d.%d side by side: round linear / round Bezier curves, rtcIntersect1 on %u threads, wall "
              "clock; ours = the device's rays/s above; Embree cores as CPU cores above\n\n",
              RTC_VERSION_MAJOR, RTC_VERSION_MINOR, RTC_VERSION_PATCH, std::max(1u, std::thread::hardware_concurrency()));
  std::printf("| %-*s | %-11s | %12s | %15s | %14s | %15s | %14s | %12s |\n", nameWidth, "model", "curve",
              "Embree build", "camera Embree", "camera ours/E", "bounce Embree", "bounce ours/E", "Embree cores");
  std::printf("|%s|-------------|--------------|-----------------|----------------|-----------------|----------------|"
              "--------------|\n",
              std::string(nameWidth + 2, '-').c_str());
  for (const ModelResult& r : results) {
    std::printf("| %-*s | %-11s | %9.1f ms | %8.3f Mray/s | %13.3fx | %8.3f Mray/s | %13.3fx | %5.2f / %4.2f |\n",
                nameWidth, r.name.c_str(), curveModeName(r.mode), r.embreeBuildMs, r.camera.embreeRaysPerSecond * 1e-6,
                r.camera.deviceRaysPerSecond / r.camera.embreeRaysPerSecond, r.secondary.embreeRaysPerSecond * 1e-6,
                r.secondary.deviceRaysPerSecond / r.secondary.embreeRaysPerSecond, r.camera.embreeCores,
                r.secondary.embreeCores);
  }
}
#endif

void printTable(const std::vector<ModelResult>& results, const std::string& deviceName, CurveFlattening flattening,
                TreeKind tree, bool stats) {
  std::printf("cubic curves flattened to at most 2^%u pieces within %g radii (--cubic-depth %u, "
              "--cubic-tolerance %g)\n\n",
              flattening.maxDepth, double(flattening.tolerance), flattening.maxDepth, double(flattening.tolerance));
  int nameWidth = 24;  // wide enough for the generated models' names; .hair paths widen it
  for (const ModelResult& r : results) nameWidth = std::max(nameWidth, int(r.name.size()));
  std::printf("| %-*s | %-11s | %10s | %12s | %9s | %7s | %7s | %9s | %15s | %15s | %15s | %15s | %11s |\n",
              nameWidth, "model", "curve", "primitives", "device build", "CPU build", "BVH MiB", "BVH/geo", "same tree",
              "camera dev", "camera CPU", "bounce dev", "bounce CPU", "CPU cores");
  std::printf("|%s|-------------|------------|--------------|-----------|---------|---------|"
              "-----------|-----------------|-----------------|-----------------|-----------------|-------------|\n",
              std::string(nameWidth + 2, '-').c_str());
  for (const ModelResult& r : results) {
    std::printf("| %-*s | %-11s | %10zu | %9.1f ms | %6.1f ms | %7.2f | %7.2f | %9s | %8.3f Mray/s | %8.3f Mray/s | "
                "%8.3f Mray/s | %8.3f Mray/s | %4.2f / %4.2f |\n",
                nameWidth, r.name.c_str(), curveModeName(r.mode), r.segments, r.deviceBuildMs, r.cpuBuildMs,
                double(r.bvhBytes) / (1 << 20), double(r.bvhBytes) / double(r.geometryBytes),
                r.identical ? "yes" : "NO", r.camera.deviceRaysPerSecond * 1e-6, r.camera.cpuRaysPerSecond * 1e-6,
                r.secondary.deviceRaysPerSecond * 1e-6, r.secondary.cpuRaysPerSecond * 1e-6, r.camera.cpuCores,
                r.secondary.cpuCores);
  }
  std::printf("\ndevice: %s (build and rays/s from timestamps); CPU: float traversal on all threads, single-threaded "
              "build, wall clock.\nprimitives: linear segments or cubic Bezier curves (one per strand segment)."
              "\nsame tree: the device's BVH is byte for "
              "byte the CPU's. BVH/geo: node bytes over point (control point) and segment-index bytes.\ncamera: "
              "%ux%u pinhole from -y framing the bounding sphere, %.0f deg fov, z up; bounce: one uniform random "
              "direction from each camera hit.\nCPU cores: camera / bounce, the process's CPU time over the wall clock "
              "while the CPU traversal was timed; under the %u hardware threads, other work held cores and its rays/s "
              "read low.\n",
              deviceName.c_str(), kImageSize, kImageSize, double(kFovDegrees),
              std::max(1u, std::thread::hardware_concurrency()));
  if (tree == TreeKind::Sah) {
    std::printf("tree: sah (--tree): rays/s, CPU build and BVH size are the binned-SAH tree's (built on the CPU, "
                "collapsed as the LBVH, uploaded); device build and same tree are the unsplit LBVH's.\n");
  } else if (tree == TreeKind::Split) {
    std::printf("tree: split (--tree split|lbvh|sah), the renderer's: the LBVH over split references, up to %u leaves "
                "a segment.\n",
                kSplitLeafPieces);
  } else {
    std::printf("tree: lbvh (--tree): the LBVH without split references, one leaf a segment.\n");
  }
  for (const ModelResult& r : results) {
    const glm::vec3 eye = framingEye(r.framed.centre, r.framed.radius, kFovDegrees);
    std::printf("%s, %s: %zu camera rays (eye [%.6g, %.6g, %.6g], target the bounding sphere's centre [%.6g, %.6g, "
                "%.6g], radius %.6g), %zu bounce rays\n",
                r.name.c_str(), curveModeName(r.mode), r.cameraRays, double(eye.x), double(eye.y), double(eye.z),
                double(r.framed.centre.x), double(r.framed.centre.y), double(r.framed.centre.z),
                double(r.framed.radius), r.secondaryRays);
  }
  for (const ModelResult& r : results) {
    std::printf("%s, %s: model arrays %s (--model-arrays auto|bound|address; device build and rays/s are theirs), "
                "nodes read as %s (--model-reads auto|texel|storage; rays/s are theirs)\n",
                r.name.c_str(), curveModeName(r.mode),
                r.modelArrays == vk::ModelArrays::ByAddress ? "read by address" : "bound",
                r.modelReads == vk::ModelReads::Texel ? "texels" : "storage buffers");
  }
#ifdef HAIRVK_WITH_EMBREE
  printEmbreeTable(results, nameWidth);
#endif
  if (!stats) return;
  std::printf("\ndevice build stages (ms):\n");
  for (const ModelResult& r : results) {
    std::printf("  %s, %s:", r.name.c_str(), curveModeName(r.mode));
    for (const auto& [label, ms] : r.stages) std::printf("  %s %.2f", label.c_str(), ms);
    std::printf("\n");
  }
  std::printf("\nSAH cost of the wide trees: expected nodes visited / leaves tested by a ray through the root box "
              "(sahCost):\n");
  for (const ModelResult& r : results) {
    std::printf("  %s, %s: LBVH %.1f / %.1f, SAH tree %.1f / %.1f (CPU build %.0f ms)", r.name.c_str(),
                curveModeName(r.mode), r.lbvhCost.nodes, r.lbvhCost.leaves, r.sahTreeCost.nodes,
                r.sahTreeCost.leaves, r.sahBuildMs);
    if (tree == TreeKind::Split) std::printf(", split LBVH %.1f / %.1f", r.splitCost.nodes, r.splitCost.leaves);
    std::printf("\n");
  }
  std::printf("\ntraversal profile (counted on the CPU over the traced tree): nodes visited and primitives read per "
              "ray; lane use, the share of a SIMD group's lock-step iterations in which a lane has a node to visit; "
              "device rays/s as traced and with the rays regrouped so each group's rays visit about as many nodes:\n");
  for (const ModelResult& r : results) {
    for (const auto& [kind, d] : {std::pair{"camera", &r.cameraDivergence}, std::pair{"bounce", &r.bounceDivergence}}) {
      std::printf("  %s, %s, %s: %.1f nodes, %.1f primitives, lane use %.2f; %.3f -> %.3f Mray/s regrouped (%.2fx)\n",
                  r.name.c_str(), curveModeName(r.mode), kind, d->profile.nodesPerRay, d->profile.primitivesPerRay,
                  d->profile.laneUtilization, d->deviceRaysPerSecond * 1e-6, d->regroupedRaysPerSecond * 1e-6,
                  d->regroupedRaysPerSecond / d->deviceRaysPerSecond);
    }
  }
}

}  // namespace

int runCommand(const BenchTraceArgs& args) {
  const uint32_t seed = args.seed;
  CurveFlattening flattening;
  flattening.maxDepth = args.cubicDepth.value_or(flattening.maxDepth);
  flattening.tolerance = float(args.cubicTolerance.value_or(flattening.tolerance));
  // Without --curve: linear and Catmull-Rom, the modes issue 3 compares.
  const std::string curve = args.curve.value_or("");
  std::vector<CurveMode> modes;
  for (CurveMode mode : {CurveMode::Linear, CurveMode::CatmullRom, CurveMode::BSpline}) {
    const bool chosen = curve.empty() ? mode != CurveMode::BSpline : curve == "all" || curve == curveModeName(mode);
    if (chosen) modes.push_back(mode);
  }

  const TreeKind tree = args.tree == "sah" ? TreeKind::Sah : args.tree == "split" ? TreeKind::Split : TreeKind::Lbvh;
  // auto: as the renderer, by address only for a model too large to bind;
  // the others measure the two kernel builds (shaders/kernels/model_arrays.glsl).
  const std::optional<vk::ModelArrays> arrays =
      args.modelArrays == "auto"    ? std::nullopt
      : args.modelArrays == "bound" ? std::optional(vk::ModelArrays::Bound)
                                    : std::optional(vk::ModelArrays::ByAddress);
  // auto: as the renderer, texels on a CPU device with bound arrays
  // (lbvhModelReads); the others measure the two traversal builds.
  const std::optional<vk::ModelReads> reads = args.modelReads == "auto"    ? std::nullopt
                                              : args.modelReads == "texel" ? std::optional(vk::ModelReads::Texel)
                                                                           : std::optional(vk::ModelReads::Storage);

  std::vector<BenchModel> models;
  const std::string modelName = args.model.value_or("");
  // Before the model is generated or read, as a scene's hair is (cubic
  // curves, the larger, when --curve may build them).
  if (args.model) {
    ObjectDesc object;
    object.where = "bench trace: " + modelName;
    object.curveMode = curve == "linear" ? CurveMode::Linear : CurveMode::BSpline;
    if (kGenerators.count(modelName)) {
      object.generatorParams.strandCount = args.strands;
      object.generatorParams.pointsPerStrand = args.segments + 1;
    } else {
      object.file = modelName;
    }
    checkHostMemoryPlan({{hairObjectItem(object)}}, args.maxHostMemoryBytes.value_or(kDefaultHostMemoryLimit),
                        std::string("fewer --strands or --segments; ") + kHostMemoryLimitRemedy);
  }
  if (!args.model) {
    models.push_back(generatedModel("furball", 20000, 7));
    models.push_back(generatedModel("furball", 62500, 16));  // 1,000,000 segments
  } else if (kGenerators.count(modelName)) {
    models.push_back(generatedModel(modelName, args.strands, args.segments));
  } else if (modelName.size() > 5 && modelName.substr(modelName.size() - 5) == ".hair") {
    models.push_back({modelName, loadHairFile(modelName)});
  } else {
    throw InputError("bench trace: MODEL '" + modelName + "' is neither a .hair file nor one of furball, straight, curly");
  }

  vk::ContextOptions contextOptions;
  contextOptions.deviceSelector = args.device.vulkanSelector;
  vk::Context context(contextOptions);
  std::vector<ModelResult> results;
  for (const BenchModel& model : models) {
    for (CurveMode mode : modes) {
      results.push_back(
          benchModel(context, model, mode, flattening, seed, tree, args.stats, arrays, reads));
    }
  }
  printTable(results, context.deviceInfo().name, flattening, tree, args.stats);
  return exitStatusAfterValidation(context, 0);
}

}  // namespace hairvk
