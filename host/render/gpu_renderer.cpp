#include "render/gpu_renderer.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

#include "embedded_shaders.h"
#include "errors.h"
#include "geometry/cubic_curves.h"
#include "geometry/gpu_lbvh.h"
#include "render/render_math.h"
#include "vk/buffer.h"
#include "vk/commands.h"
#include "vk/kernel.h"

namespace hairvk {

namespace f32 {
#include "render/path_loop.inl"
}  // namespace f32

namespace {

constexpr uint32_t kRenderLocalSize = 64;
// Samples per pixel one chunk may hold: render_accumulate loops over them,
// and lavapipe caps one invocation's loop iterations.
constexpr uint32_t kMaxSamplesPerChunk = 64;
// Bounce rounds recorded per submission: 3 timestamps each stay under a
// command list's 256, and a chunk stops within this many empty rounds of
// its last path.
constexpr uint32_t kRoundsPerSubmission = 16;

// std430 twins of shaders/render_kernel_buffers.glsl.
struct RenderConstantsRecord {
  glm::vec4 cameraEye;
  glm::vec4 cameraForward;
  glm::vec4 cameraRight;
  glm::vec4 cameraUp;
  uint32_t nodeCount;
  uint32_t segmentCount;
  uint32_t sphereCount;
  uint32_t triangleCount;
  uint32_t lightCount;
  uint32_t environmentWidth;
  uint32_t environmentHeight;
  uint32_t poolSize;
  uint32_t filmWidth;
  uint32_t filmHeight;
  uint32_t maxDepth;
  uint32_t rouletteStartDepth;
  uint32_t seed;
  float clampRadiance;
  uint32_t reserved0;
  uint32_t reserved1;
};
static_assert(sizeof(RenderConstantsRecord) == 128);

struct RenderQueueRecord {
  uint32_t pathGroupsX;
  uint32_t pathGroupsY;
  uint32_t pathGroupsZ;
  uint32_t pathCount;
  uint32_t shadowGroupsX;
  uint32_t shadowGroupsY;
  uint32_t shadowGroupsZ;
  uint32_t shadowCount;
};
static_assert(sizeof(RenderQueueRecord) == 32);
constexpr VkDeviceSize kShadowArgsOffset = offsetof(RenderQueueRecord, shadowGroupsX);

struct RenderPush {
  uint32_t firstPixel;
  uint32_t pixelCount;
  uint32_t firstSample;
  uint32_t sampleCount;
  uint32_t round;
};

// The bindings of render_kernel_buffers.glsl, in order.
enum Binding : uint32_t {
  kNodes, kPointRadius, kSegmentFirstPoint, kConstants, kHairShading, kSpheres, kTriangles, kLights, kMaterials,
  kEnvironmentTexels, kEnvironmentRowCdf, kEnvironmentColumnCdf, kPathOriginDepth, kPathDirectionPdf,
  kPathThroughputFlags, kPathRadianceIgnore, kPathPixelSample, kHits, kShadowOriginTMax, kShadowDirectionIgnore,
  kShadowContribution, kPathQueues, kShadowQueue, kQueues, kChunkSums, kChunkSquaredDeviations, kBindingCount
};

template <class T>
vk::Buffer uploadedBuffer(vk::Context& ctx, std::string name, const std::vector<T>& values) {
  vk::Buffer buffer(ctx, std::move(name), values.size() * sizeof(T), vk::MemoryKind::DeviceLocal);
  buffer.upload(values);
  return buffer;
}

vk::Buffer poolBuffer(vk::Context& ctx, std::string name, uint64_t bytes) {
  return vk::Buffer(ctx, std::move(name), bytes, vk::MemoryKind::DeviceLocal);
}

void addTimings(vk::StageTimings& total, const vk::StageTimings& run) {
  for (const auto& [label, ms] : run) {
    auto at = std::find_if(total.begin(), total.end(), [&](const auto& entry) { return entry.first == label; });
    if (at == total.end()) total.emplace_back(label, ms);
    else at->second += ms;
  }
}

RenderConstantsRecord constantsFor(const RenderScene& scene, const GpuBvh& bvh, const CameraDesc& camera,
                                   const IntegratorDesc& integrator, const GpuRenderOptions& options) {
  const f32::PinholeCamera pinhole = f32::cameraFor(camera);
  const f32::RenderSettings settings = f32::settingsFor(integrator, options.seed);
  RenderConstantsRecord c{};
  c.cameraEye = glm::vec4(pinhole.eye, 0);
  c.cameraForward = glm::vec4(pinhole.forward, 0);
  c.cameraRight = glm::vec4(pinhole.right, 0);
  c.cameraUp = glm::vec4(pinhole.up, 0);
  c.nodeCount = bvh.nodeCount;
  c.segmentCount = bvh.segmentCount;
  c.sphereCount = uint32_t(scene.spheres.size());
  c.triangleCount = uint32_t(scene.triangles.size());
  c.lightCount = uint32_t(scene.lights.size());
  c.environmentWidth = scene.environment.width;
  c.environmentHeight = scene.environment.height;
  c.poolSize = options.poolSize;
  c.filmWidth = camera.width;
  c.filmHeight = camera.height;
  c.maxDepth = settings.maxDepth;
  c.rouletteStartDepth = settings.rouletteStartDepth;
  c.seed = settings.seed;
  c.clampRadiance = settings.clampRadiance;
  return c;
}

}  // namespace

GpuRender renderGpu(vk::Context& ctx, const RenderScene& scene, const CameraDesc& camera,
                    const IntegratorDesc& integrator, const GpuRenderOptions& options) {
  if (options.poolSize == 0) throw InputError("GPU renderer: the path pool needs at least one slot");
  // A round's queue may hold the whole pool in one dispatch.
  if (uint64_t(options.poolSize) > uint64_t(ctx.limits().maxComputeWorkGroupCount[0]) * kRenderLocalSize)
    throw vk::VulkanError("GPU renderer: a pool of " + std::to_string(options.poolSize) +
                          " paths exceeds one dispatch on " + ctx.deviceInfo().name);
  const auto start = std::chrono::steady_clock::now();
  GpuBvh bvh = buildLbvhOnGpu(ctx, scene.hairCurves);
  bvh.flattening = scene.curveFlattening;

  const uint32_t pool = options.poolSize;
  const uint32_t pixels = camera.width * camera.height;
  const uint32_t rounds = integrator.maxDepth + 1;  // shadePath ends every path at depth maxDepth
  const RenderConstantsRecord constants = constantsFor(scene, bvh, camera, integrator, options);
  vk::Buffer constantsBuffer(ctx, "render constants", sizeof(constants), vk::MemoryKind::DeviceLocal);
  constantsBuffer.upload(&constants, sizeof(constants));
  const vk::Buffer hairShading = uploadedBuffer(ctx, "hair shading", scene.hairShading);
  const vk::Buffer spheres = uploadedBuffer(ctx, "spheres", scene.spheres);
  const vk::Buffer triangles = uploadedBuffer(ctx, "triangles", scene.triangles);
  const vk::Buffer lights = uploadedBuffer(ctx, "lights", scene.lights);
  const vk::Buffer materials = uploadedBuffer(ctx, "materials", scene.materials);
  const vk::Buffer environmentTexels = uploadedBuffer(ctx, "environment texels", scene.environment.texels);
  const vk::Buffer environmentRowCdf = uploadedBuffer(ctx, "environment row cdf", scene.environment.rowCdf);
  const vk::Buffer environmentColumnCdf = uploadedBuffer(ctx, "environment column cdf", scene.environment.columnCdf);
  const vk::Buffer pathOriginDepth = poolBuffer(ctx, "path origins", uint64_t(pool) * 16);
  const vk::Buffer pathDirectionPdf = poolBuffer(ctx, "path directions", uint64_t(pool) * 16);
  const vk::Buffer pathThroughputFlags = poolBuffer(ctx, "path throughputs", uint64_t(pool) * 16);
  const vk::Buffer pathRadianceIgnore = poolBuffer(ctx, "path radiances", uint64_t(pool) * 16);
  const vk::Buffer pathPixelSample = poolBuffer(ctx, "path pixels", uint64_t(pool) * 8);
  const vk::Buffer hits = poolBuffer(ctx, "path hits", uint64_t(pool) * 64);
  const vk::Buffer shadowOriginTMax = poolBuffer(ctx, "shadow origins", uint64_t(pool) * 16);
  const vk::Buffer shadowDirectionIgnore = poolBuffer(ctx, "shadow directions", uint64_t(pool) * 16);
  const vk::Buffer shadowContribution = poolBuffer(ctx, "shadow contributions", uint64_t(pool) * 16);
  const vk::Buffer pathQueues = poolBuffer(ctx, "path queues", uint64_t(pool) * 2 * 4);
  const vk::Buffer shadowQueue = poolBuffer(ctx, "shadow queue", uint64_t(pool) * 4);
  vk::Buffer queues(ctx, "render queues", uint64_t(rounds + 1) * sizeof(RenderQueueRecord),
                    vk::MemoryKind::DeviceLocal, vk::BufferUsage::StorageAndIndirectArgs);
  const uint32_t pixelsPerChunk = std::min(pixels, pool);
  const uint32_t samplesPerChunk = std::clamp(pool / pixelsPerChunk, 1u, kMaxSamplesPerChunk);
  const vk::Buffer chunkSums = poolBuffer(ctx, "chunk sums", uint64_t(pixelsPerChunk) * 16);
  const vk::Buffer chunkSquaredDeviations = poolBuffer(ctx, "chunk squared deviations", uint64_t(pixelsPerChunk) * 16);
  std::vector<const vk::Buffer*> bindings(kBindingCount);
  bindings[kNodes] = &bvh.nodes;
  bindings[kPointRadius] = &bvh.pointRadius;
  bindings[kSegmentFirstPoint] = &bvh.segmentFirstPoint;
  bindings[kConstants] = &constantsBuffer;
  bindings[kHairShading] = &hairShading;
  bindings[kSpheres] = &spheres;
  bindings[kTriangles] = &triangles;
  bindings[kLights] = &lights;
  bindings[kMaterials] = &materials;
  bindings[kEnvironmentTexels] = &environmentTexels;
  bindings[kEnvironmentRowCdf] = &environmentRowCdf;
  bindings[kEnvironmentColumnCdf] = &environmentColumnCdf;
  bindings[kPathOriginDepth] = &pathOriginDepth;
  bindings[kPathDirectionPdf] = &pathDirectionPdf;
  bindings[kPathThroughputFlags] = &pathThroughputFlags;
  bindings[kPathRadianceIgnore] = &pathRadianceIgnore;
  bindings[kPathPixelSample] = &pathPixelSample;
  bindings[kHits] = &hits;
  bindings[kShadowOriginTMax] = &shadowOriginTMax;
  bindings[kShadowDirectionIgnore] = &shadowDirectionIgnore;
  bindings[kShadowContribution] = &shadowContribution;
  bindings[kPathQueues] = &pathQueues;
  bindings[kShadowQueue] = &shadowQueue;
  bindings[kQueues] = &queues;
  bindings[kChunkSums] = &chunkSums;
  bindings[kChunkSquaredDeviations] = &chunkSquaredDeviations;

  const vk::Specialization specialization{{0, kRenderLocalSize},
                                          {1, bvh.curveMode},
                                          {2, bvh.flattening.maxDepth},
                                          {3, std::bit_cast<uint32_t>(bvh.flattening.tolerance)},
                                          {4, options.fault}};
  auto kernel = [&](const char* name) {
    return vk::Kernel(ctx, name, embeddedShader(name), kBindingCount, sizeof(RenderPush), specialization);
  };
  const vk::Kernel generate = kernel("render_generate");
  const vk::Kernel extend = kernel("render_extend");
  const vk::Kernel shade = kernel("render_shade");
  const vk::Kernel connect = kernel("render_connect");
  const vk::Kernel accumulate = kernel("render_accumulate");

  GpuRender render;
  Film& film = render.film;
  film.width = camera.width;
  film.height = camera.height;
  film.sum.assign(pixels, glm::dvec3(0));
  film.sumSquares = film.sum;

  // One chunk: paths from generation to their end, then into the film. The
  // chunk's sum S and squared deviations M2 over its k samples add
  // M2 + S^2 / k to the film's sum of squares, in double.
  auto traceChunk = [&](RenderPush push) {
    const uint32_t paths = push.pixelCount * push.sampleCount;
    std::vector<RenderQueueRecord> initial(rounds + 1, RenderQueueRecord{0, 1, 1, 0, 0, 1, 1, 0});
    initial[0].pathGroupsX = vk::groupCountFor(paths, kRenderLocalSize);
    initial[0].pathCount = paths;
    queues.upload(initial);
    for (uint32_t first = 0; first < rounds; first += kRoundsPerSubmission) {
      const uint32_t end = std::min(rounds, first + kRoundsPerSubmission);
      addTimings(render.kernelMilliseconds, ctx.run([&](vk::CommandList& cmd) {
        if (first == 0) {
          cmd.dispatch(generate, bindings, vk::pushConstants(push), vk::groupCountFor(paths, kRenderLocalSize));
          cmd.barrier();
          cmd.timestamp("generate");
        }
        for (push.round = first; push.round < end; ++push.round) {
          const VkDeviceSize record = push.round * sizeof(RenderQueueRecord);
          cmd.dispatchIndirect(extend, bindings, vk::pushConstants(push), queues, record);
          cmd.barrier();
          cmd.timestamp("extend");
          cmd.dispatchIndirect(shade, bindings, vk::pushConstants(push), queues, record);
          cmd.barrier();
          cmd.timestamp("shade");
          cmd.dispatchIndirect(connect, bindings, vk::pushConstants(push), queues, record + kShadowArgsOffset);
          cmd.barrier();
          cmd.timestamp("connect");
        }
      }));
      if (queues.download<RenderQueueRecord>(1, end * sizeof(RenderQueueRecord))[0].pathCount == 0) break;
    }
    addTimings(render.kernelMilliseconds, ctx.run([&](vk::CommandList& cmd) {
      cmd.dispatch(accumulate, bindings, vk::pushConstants(push), vk::groupCountFor(push.pixelCount, kRenderLocalSize));
      cmd.timestamp("accumulate");
    }));
    const std::vector<glm::vec4> sums = chunkSums.download<glm::vec4>(push.pixelCount);
    const std::vector<glm::vec4> squaredDeviations = chunkSquaredDeviations.download<glm::vec4>(push.pixelCount);
    for (uint32_t i = 0; i < push.pixelCount; ++i) {
      const glm::dvec3 sum = glm::dvec3(glm::vec3(sums[i]));
      film.sum[push.firstPixel + i] += sum;
      film.sumSquares[push.firstPixel + i] +=
          glm::dvec3(glm::vec3(squaredDeviations[i])) + sum * sum / double(push.sampleCount);
    }
    for (const RenderQueueRecord& q : queues.download<RenderQueueRecord>(rounds + 1)) {
      render.stats.rays += q.pathCount;
      render.stats.shadowRays += q.shadowCount;
    }
  };

  while (film.samplesPerPixel < options.spp) {
    if (options.stop && options.stop->load()) break;
    const uint32_t samples = std::min(samplesPerChunk, options.spp - film.samplesPerPixel);
    for (uint32_t firstPixel = 0; firstPixel < pixels; firstPixel += pixelsPerChunk)
      traceChunk(RenderPush{firstPixel, std::min(pixelsPerChunk, pixels - firstPixel), film.samplesPerPixel, samples, 0});
    film.samplesPerPixel += samples;
    render.stats.paths += uint64_t(pixels) * samples;
    render.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (options.onPass) options.onPass(film.samplesPerPixel, render.stats);
  }

  render.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return render;
}

}  // namespace hairvk
