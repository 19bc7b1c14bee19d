#include "render/gpu_renderer.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "embedded_shaders.h"
#include "errors.h"
#include "geometry/cubic_curves.h"
#include "geometry/gpu_lbvh.h"
#include "math/render_math.h"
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

// std430 twins of shaders/kernels/render_kernel_buffers.glsl.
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
  uint32_t samplerKind;
  uint32_t pixelFilter;
  float pixelFilterWidth;
  uint32_t reserved0;
  uint32_t reserved1;
  uint32_t reserved2;
};
static_assert(sizeof(RenderConstantsRecord) == 144);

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
  uint32_t firstPixel;  // a pass position (shaders/pass_order.glsl)
  uint32_t pixelCount;
  uint32_t firstSample;
  uint32_t sampleCount;
  uint32_t round;
  uint32_t pixelOrder = f32::PASS_ORDER_ROW_MAJOR;  // of positions to pixels (shaders/pass_order.glsl)
};

// The bindings of render_kernel_buffers.glsl, in order.
enum Binding : uint32_t {
  kNodes, kPointRadius, kSegmentFirstPoint, kConstants, kHairShading, kSpheres, kTriangles, kLights, kMaterials,
  kEnvironmentTexels, kEnvironmentRowCdf, kEnvironmentColumnCdf, kPathOriginDepth, kPathDirectionPdf,
  kPathThroughputFlags, kPathRadianceIgnore, kPathPixelSample, kHits, kShadowOriginTMax, kShadowDirectionIgnore,
  kShadowContribution, kPathQueues, kShadowQueue, kQueues, kChunkSums, kChunkSquaredDeviations, kBindingCount
};

// Bounce rounds of a chunk: shadePath ends every path at depth maxDepth.
uint32_t roundsFor(const IntegratorDesc& integrator) { return integrator.maxDepth + 1; }

template <class T>
vk::PlannedBuffer recordsBuffer(std::string name, const std::vector<T>& records) {
  return {std::move(name), records.size() * sizeof(T)};
}

// The buffers of the shading records, which updateShading replaces.
struct ShadingRecordBuffers {
  vk::PlannedBuffer hairShading, spheres, lights, materials;
  vk::PlannedBuffer environmentTexels, environmentRowCdf, environmentColumnCdf;
};

ShadingRecordBuffers shadingRecordBuffers(const RenderShading& shading) {
  return {recordsBuffer("hair shading", shading.hairShading),
          recordsBuffer("spheres", shading.spheres),
          recordsBuffer("lights", shading.lights),
          recordsBuffer("materials", shading.materials),
          recordsBuffer("environment texels", shading.environment.texels),
          recordsBuffer("environment row cdf", shading.environment.rowCdf),
          recordsBuffer("environment column cdf", shading.environment.columnCdf)};
}

// Every device buffer a GpuRenderer makes, with the size it makes it with.
struct RendererBuffers {
  vk::ModelArrays modelArrays;  // as the BVH is built with
  LbvhBuildBuffers bvh;
  vk::PlannedBuffer constants, triangles;
  ShadingRecordBuffers records;
  // The path pool, and a chunk's queues and sums.
  vk::PlannedBuffer pathOriginDepth, pathDirectionPdf, pathThroughputFlags, pathRadianceIgnore, pathPixelSample, hits;
  vk::PlannedBuffer shadowOriginTMax, shadowDirectionIgnore, shadowContribution, pathQueues, shadowQueue, queues;
  vk::PlannedBuffer chunkSums, chunkSquaredDeviations;

  // The BVH build's scratch is freed before the rest is made.
  std::vector<vk::MemoryPhase> phases() const {
    std::vector<vk::PlannedBuffer> building = bvh.building(), rendering = bvh.bvh();
    rendering.insert(rendering.end(),
                     {constants, records.hairShading, records.spheres, triangles, records.lights,
                      records.materials, records.environmentTexels, records.environmentRowCdf,
                      records.environmentColumnCdf, pathOriginDepth, pathDirectionPdf, pathThroughputFlags,
                      pathRadianceIgnore, pathPixelSample, hits, shadowOriginTMax, shadowDirectionIgnore,
                      shadowContribution, pathQueues, shadowQueue, queues, chunkSums, chunkSquaredDeviations});
    return {{"device memory while building the BVH", building}, {"device memory while rendering", rendering}};
  }
};

RendererBuffers rendererBuffers(const RenderScene& scene, const IntegratorDesc& integrator,
                                const GpuRendererSettings& settings, const vk::MemoryLimits& limits) {
  const uint64_t pool = settings.poolSize;
  const uint64_t segments = scene.geometry.hairCurves.segmentCount(),
                 points = scene.geometry.hairCurves.pointRadius.size();
  const vk::ModelArrays arrays = settings.modelArrays.value_or(lbvhModelArrays(limits, segments, points));
  return {arrays,
          lbvhBuildBuffers(segments, points, kMostWideNodes, arrays),
          {"render constants", sizeof(RenderConstantsRecord)},
          recordsBuffer("triangles", scene.geometry.triangles),
          shadingRecordBuffers(scene.shading),
          {"path origins", pool * 16},
          {"path directions", pool * 16},
          {"path throughputs", pool * 16},
          {"path radiances", pool * 16},
          {"path pixels", pool * 8},
          {"path hits", pool * 64},
          {"shadow origins", pool * 16},
          {"shadow directions", pool * 16},
          {"shadow contributions", pool * 16},
          {"path queues", pool * 2 * 4},
          {"shadow queue", pool * 4},
          {"render queues", uint64_t(roundsFor(integrator) + 1) * sizeof(RenderQueueRecord)},
          // A chunk holds at most the pool's paths, so at most that many
          // pixels whatever the camera becomes.
          {"chunk sums", pool * 16},
          {"chunk squared deviations", pool * 16}};
}

template <class T>
vk::Buffer uploadedBuffer(vk::Context& ctx, const vk::PlannedBuffer& planned, const std::vector<T>& values) {
  vk::Buffer buffer(ctx, planned.name, planned.bytes, vk::MemoryKind::DeviceLocal);
  buffer.upload(values);
  return buffer;
}

vk::Buffer deviceBuffer(vk::Context& ctx, const vk::PlannedBuffer& planned,
                        vk::BufferUsage usage = vk::BufferUsage::Storage) {
  return vk::Buffer(ctx, planned.name, planned.bytes, vk::MemoryKind::DeviceLocal, usage);
}

void addTimings(vk::StageTimings& total, const vk::StageTimings& run) {
  for (const auto& [label, ms] : run) {
    auto at = std::find_if(total.begin(), total.end(), [&](const auto& entry) { return entry.first == label; });
    if (at == total.end()) total.emplace_back(label, ms);
    else at->second += ms;
  }
}

// The camera's part of the constants: film size, view, sampler and pixel filter.
void setCameraConstants(RenderConstantsRecord& c, const CameraDesc& camera) {
  const f32::PinholeCamera pinhole = f32::cameraFor(camera);
  const f32::RenderSettings sampling = f32::withPixelSampling(f32::RenderSettings{}, camera.sampling);
  c.samplerKind = sampling.samplerKind;
  c.pixelFilter = sampling.pixelFilter;
  c.pixelFilterWidth = sampling.pixelFilterWidth;
  c.cameraEye = glm::vec4(pinhole.eye, 0);
  c.cameraForward = glm::vec4(pinhole.forward, 0);
  c.cameraRight = glm::vec4(pinhole.right, 0);
  c.cameraUp = glm::vec4(pinhole.up, 0);
  c.filmWidth = camera.width;
  c.filmHeight = camera.height;
}

// The geometry's part.
void setGeometryConstants(RenderConstantsRecord& c, const RenderGeometry& geometry, const GpuBvh& bvh) {
  c.nodeCount = bvh.nodeCount;
  c.segmentCount = bvh.segmentCount;
  c.triangleCount = uint32_t(geometry.triangles.size());
}

// The shading's and the integrator's part.
void setShadingConstants(RenderConstantsRecord& c, const RenderShading& shading, const IntegratorDesc& integrator,
                         const GpuRendererSettings& rendererSettings) {
  const f32::RenderSettings settings = f32::settingsFor(integrator, rendererSettings.seed);
  c.sphereCount = uint32_t(shading.spheres.size());
  c.lightCount = uint32_t(shading.lights.size());
  c.environmentWidth = shading.environment.width;
  c.environmentHeight = shading.environment.height;
  c.poolSize = rendererSettings.poolSize;
  c.maxDepth = settings.maxDepth;
  c.rouletteStartDepth = settings.rouletteStartDepth;
  c.seed = settings.seed;
  c.clampRadiance = settings.clampRadiance;
}

// What a scene holds, as render_kernel_buffers.glsl's SCENE_FEATURES and
// SOLE_*_TYPE constants say it.
struct SceneFeatures {
  uint32_t mask = f32::FEATURE_HAIR | f32::FEATURE_SPHERES | f32::FEATURE_TRIANGLES | f32::FEATURE_TILT |
                  f32::FEATURE_ABSORPTION;
  int soleMaterialType = f32::MIXED_TYPES;
  int soleLightType = f32::MIXED_TYPES;

  bool operator==(const SceneFeatures&) const = default;
};

template <class Record>
int soleTypeOf(const std::vector<Record>& records) {
  if (records.empty()) return f32::MIXED_TYPES;
  for (const Record& r : records)
    if (r.type != records.front().type) return f32::MIXED_TYPES;
  return records.front().type;
}

// The features the geometry decides: hair, triangles.
uint32_t geometryFeaturesOf(const RenderGeometry& geometry) {
  uint32_t mask = 0;
  if (geometry.hairCurves.segmentCount() > 0) mask |= f32::FEATURE_HAIR;
  if (!geometry.triangles.empty()) mask |= f32::FEATURE_TRIANGLES;
  return mask;
}

SceneFeatures sceneFeaturesOf(uint32_t geometryFeatures, const RenderShading& shading) {
  SceneFeatures f;
  f.mask = geometryFeatures;
  if (!shading.spheres.empty()) f.mask |= f32::FEATURE_SPHERES;
  for (const MaterialRecord& m : shading.materials)
    if (m.type == f32::MATERIAL_HAIR && m.alpha != 0) f.mask |= f32::FEATURE_TILT;
  for (const HairShadingRecord& s : shading.hairShading)
    if (s.sigmaA != glm::vec3(0)) f.mask |= f32::FEATURE_ABSORPTION;
  f.soleMaterialType = soleTypeOf(shading.materials);
  f.soleLightType = soleTypeOf(shading.lights);
  return f;
}

GpuBvh sceneBvhOnGpu(vk::Context& ctx, const RenderScene& scene, vk::ModelArrays arrays,
                     std::optional<vk::ModelReads> reads) {
  GpuBvh bvh = buildLbvhOnGpu(ctx, scene.geometry.hairCurves, nullptr, arrays, reads);
  bvh.flattening = scene.geometry.curveFlattening;
  return bvh;
}

const GpuRendererSettings& checkedSettings(const vk::Context& ctx, const GpuRendererSettings& settings) {
  if (settings.poolSize == 0) throw InputError("GPU renderer: the path pool needs at least one slot");
  // A round's queue may hold the whole pool in one dispatch.
  if (uint64_t(settings.poolSize) > uint64_t(ctx.limits().maxComputeWorkGroupCount[0]) * kRenderLocalSize)
    throw vk::VulkanError("GPU renderer: a pool of " + std::to_string(settings.poolSize) +
                          " paths exceeds one dispatch on " + ctx.deviceInfo().name);
  return settings;
}

// Before anything is allocated: a scene too large for the device fails
// naming the limit, not part way through the allocations.
RendererBuffers checkedBuffers(const vk::Context& ctx, const RenderScene& scene, const IntegratorDesc& integrator,
                               const GpuRendererSettings& settings) {
  const vk::MemoryLimits limits = vk::memoryLimitsOf(ctx);
  RendererBuffers buffers = rendererBuffers(scene, integrator, settings, limits);
  vk::checkMemoryPlan(buffers.phases(), limits);
  return buffers;
}

}  // namespace

struct GpuRenderer::State {
  State(vk::Context& context, const RenderScene& scene, const CameraDesc& cameraDesc,
        const IntegratorDesc& integratorDesc, const GpuRendererSettings& rendererSettings)
      : ctx(context),
        settings(checkedSettings(context, rendererSettings)),
        buffers(checkedBuffers(context, scene, integratorDesc, settings)),
        camera(cameraDesc),
        integrator(integratorDesc),
        rounds(roundsFor(integratorDesc)),
        start(std::chrono::steady_clock::now()),
        bvh(sceneBvhOnGpu(context, scene, buffers.modelArrays, settings.modelReads)),
        geometryFeatures(geometryFeaturesOf(scene.geometry)),
        features(settings.specialize ? sceneFeaturesOf(geometryFeatures, scene.shading) : SceneFeatures{}),
        constants(deviceBuffer(context, buffers.constants)),
        triangles(uploadedBuffer(context, buffers.triangles, scene.geometry.triangles)),
        hairShading(uploadedBuffer(context, buffers.records.hairShading, scene.shading.hairShading)),
        spheres(uploadedBuffer(context, buffers.records.spheres, scene.shading.spheres)),
        lights(uploadedBuffer(context, buffers.records.lights, scene.shading.lights)),
        materials(uploadedBuffer(context, buffers.records.materials, scene.shading.materials)),
        environmentTexels(
            uploadedBuffer(context, buffers.records.environmentTexels, scene.shading.environment.texels)),
        environmentRowCdf(
            uploadedBuffer(context, buffers.records.environmentRowCdf, scene.shading.environment.rowCdf)),
        environmentColumnCdf(
            uploadedBuffer(context, buffers.records.environmentColumnCdf, scene.shading.environment.columnCdf)),
        pathOriginDepth(deviceBuffer(context, buffers.pathOriginDepth)),
        pathDirectionPdf(deviceBuffer(context, buffers.pathDirectionPdf)),
        pathThroughputFlags(deviceBuffer(context, buffers.pathThroughputFlags)),
        pathRadianceIgnore(deviceBuffer(context, buffers.pathRadianceIgnore)),
        pathPixelSample(deviceBuffer(context, buffers.pathPixelSample)),
        hits(deviceBuffer(context, buffers.hits)),
        shadowOriginTMax(deviceBuffer(context, buffers.shadowOriginTMax)),
        shadowDirectionIgnore(deviceBuffer(context, buffers.shadowDirectionIgnore)),
        shadowContribution(deviceBuffer(context, buffers.shadowContribution)),
        pathQueues(deviceBuffer(context, buffers.pathQueues)),
        shadowQueue(deviceBuffer(context, buffers.shadowQueue)),
        queues(deviceBuffer(context, buffers.queues, vk::BufferUsage::StorageAndIndirectArgs)),
        chunkSums(deviceBuffer(context, buffers.chunkSums)),
        chunkSquaredDeviations(deviceBuffer(context, buffers.chunkSquaredDeviations)),
        generate(kernel("render_generate")),
        extend(traversalKernel("render_extend")),
        shade(kernel("render_shade")),
        connect(traversalKernel("render_connect")),
        accumulate(kernel("render_accumulate")) {
    // In the order of render_kernel_buffers.glsl (enum Binding).
    bindings = {&bvh.nodes, &bvh.pointRadius, &bvh.segmentFirstPoint, &constants, &hairShading, &spheres, &triangles,
                &lights, &materials, &environmentTexels, &environmentRowCdf, &environmentColumnCdf, &pathOriginDepth,
                &pathDirectionPdf, &pathThroughputFlags, &pathRadianceIgnore, &pathPixelSample, &hits,
                &shadowOriginTMax, &shadowDirectionIgnore, &shadowContribution, &pathQueues, &shadowQueue, &queues,
                &chunkSums, &chunkSquaredDeviations};
    static_assert(kBindingCount == 26);
    // Planned with the most wide nodes the build could make; now exact.
    buffers.bvh =
        lbvhBuildBuffers(bvh.segmentCount, scene.geometry.hairCurves.pointRadius.size(), bvh.nodeCount,
                         bvh.modelArrays);
    setCameraConstants(constantsRecord, camera);
    setGeometryConstants(constantsRecord, scene.geometry, bvh);
    setShadingConstants(constantsRecord, scene.shading, integrator, settings);
    constants.upload(&constantsRecord, sizeof(constantsRecord));
    clearFilm();
  }

  // The kernels of the current features, rebuilt when updateShading
  // changes them.
  void buildKernels() {
    generate = kernel("render_generate");
    extend = traversalKernel("render_extend");
    shade = kernel("render_shade");
    connect = traversalKernel("render_connect");
    accumulate = kernel("render_accumulate");
  }

  // The extension and shadow kernels, which traverse the hair BVH, read its
  // nodes as the BVH says (binding 0, a texel buffer for ModelReads::Texel).
  vk::Kernel traversalKernel(const char* name) const { return kernel(name, bvh.modelReads); }

  vk::Kernel kernel(const char* name, vk::ModelReads reads = vk::ModelReads::Storage) const {
    const f32::RenderSettings renderSettings = f32::settingsFor(integrator, settings.seed);
    const vk::Specialization specialization{{0, kRenderLocalSize},
                                            {1, bvh.curveMode},
                                            {2, bvh.flattening.maxDepth},
                                            {3, std::bit_cast<uint32_t>(bvh.flattening.tolerance)},
                                            {4, settings.fault},
                                            {5, uint32_t(renderSettings.hairExplicitLobes)},
                                            {6, renderSettings.lightStrategy},
                                            {7, features.mask},
                                            {8, uint32_t(features.soleMaterialType)},
                                            {9, uint32_t(features.soleLightType)}};
    return vk::Kernel(ctx, name, embeddedShader(vk::kernelVariant(name, bvh.modelArrays, reads)), kBindingCount,
                      sizeof(RenderPush), specialization, bvh.modelArrays, traversalTexelBindings(reads, 0));
  }

  uint32_t pixelCount() const { return camera.width * camera.height; }
  uint32_t pixelsPerChunk() const { return std::min(pixelCount(), settings.poolSize); }
  uint32_t samplesPerChunk() const { return std::clamp(settings.poolSize / pixelsPerChunk(), 1u, kMaxSamplesPerChunk); }

  // Stats time the render from the start of the constructor (BVH build and
  // pipelines included) or from the last restart.
  void restart() {
    clearFilm();
    start = std::chrono::steady_clock::now();
  }

  void clearFilm() {
    film = Film{};
    film.width = camera.width;
    film.height = camera.height;
    film.sum.assign(pixelCount(), glm::dvec3(0));
    film.sumSquares = film.sum;
    passPixelsDone = 0;
    pixelInPass.assign(pixelCount(), 0);
    stats = RenderStats{};
    kernelMilliseconds.clear();
    longestDispatchMs = 0;
    largestChunkPaths = 0;
  }

  // Each timed stage is one dispatch (and its barrier).
  void noteTimings(const vk::StageTimings& run) {
    addTimings(kernelMilliseconds, run);
    for (const auto& [label, ms] : run) longestDispatchMs = std::max(longestDispatchMs, ms);
  }

  // One chunk's samples, downloaded: per pixel of the chunk, the sum S
  // and the squared deviations M2 of its k samples.
  struct ChunkSums {
    RenderPush push;
    std::vector<glm::vec4> sums, squaredDeviations;
  };

  // One chunk: paths from generation to their end, then their sums.
  ChunkSums traceChunk(RenderPush push) {
    const uint32_t paths = push.pixelCount * push.sampleCount;
    largestChunkPaths = std::max(largestChunkPaths, paths);
    std::vector<RenderQueueRecord> initial(rounds + 1, RenderQueueRecord{0, 1, 1, 0, 0, 1, 1, 0});
    initial[0].pathGroupsX = vk::groupCountFor(paths, kRenderLocalSize);
    initial[0].pathCount = paths;
    queues.upload(initial);
    for (uint32_t first = 0; first < rounds; first += kRoundsPerSubmission) {
      const uint32_t end = std::min(rounds, first + kRoundsPerSubmission);
      noteTimings(ctx.run([&](vk::CommandList& cmd) {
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
    noteTimings(ctx.run([&](vk::CommandList& cmd) {
      cmd.dispatch(accumulate, bindings, vk::pushConstants(push), vk::groupCountFor(push.pixelCount, kRenderLocalSize));
      cmd.timestamp("accumulate");
    }));
    ChunkSums chunk{push, chunkSums.download<glm::vec4>(push.pixelCount),
                    chunkSquaredDeviations.download<glm::vec4>(push.pixelCount)};
    for (const RenderQueueRecord& q : queues.download<RenderQueueRecord>(rounds + 1)) {
      stats.rays += q.pathCount;
      stats.shadowRays += q.shadowCount;
    }
    stats.paths += paths;
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return chunk;
  }

  // Host arithmetic only, so it cannot fail part way. M2 + S^2 / k goes
  // into the film's sum of squares, in double.
  // `inPass`: the chunk is part of a pass in progress, whose pixels the
  // film marks until the pass ends.
  void addToFilm(const ChunkSums& chunk, bool inPass) {
    const glm::uvec2 resolution(camera.width, camera.height);
    for (uint32_t i = 0; i < chunk.push.pixelCount; ++i) {
      const uint32_t pixel = f32::passPixel(chunk.push.firstPixel + i, resolution, chunk.push.pixelOrder);
      const glm::dvec3 sum = glm::dvec3(glm::vec3(chunk.sums[i]));
      film.sum[pixel] += sum;
      film.sumSquares[pixel] +=
          glm::dvec3(glm::vec3(chunk.squaredDeviations[i])) + sum * sum / double(chunk.push.sampleCount);
      if (inPass) pixelInPass[pixel] = 1;
    }
  }

  vk::Context& ctx;
  const GpuRendererSettings settings;
  RendererBuffers buffers;  // what the members below are made with
  CameraDesc camera;
  const IntegratorDesc integrator;
  const uint32_t rounds;
  std::chrono::steady_clock::time_point start;
  const GpuBvh bvh;
  const uint32_t geometryFeatures;  // geometryFeaturesOf the scene it was made with
  SceneFeatures features;
  RenderConstantsRecord constantsRecord{};
  vk::Buffer constants;
  const vk::Buffer triangles;
  vk::Buffer hairShading, spheres, lights, materials;
  vk::Buffer environmentTexels, environmentRowCdf, environmentColumnCdf;
  const vk::Buffer pathOriginDepth, pathDirectionPdf, pathThroughputFlags, pathRadianceIgnore, pathPixelSample, hits;
  const vk::Buffer shadowOriginTMax, shadowDirectionIgnore, shadowContribution, pathQueues, shadowQueue;
  vk::Buffer queues;
  const vk::Buffer chunkSums, chunkSquaredDeviations;
  vk::Kernel generate, extend, shade, connect, accumulate;
  std::vector<const vk::Buffer*> bindings;

  Film film;
  uint32_t passPixelsDone = 0;
  std::vector<uint8_t> pixelInPass;  // 1: holds the sample of the pass in progress
  RenderStats stats;
  vk::StageTimings kernelMilliseconds;
  double longestDispatchMs = 0;
  uint32_t largestChunkPaths = 0;
};

GpuRenderer::GpuRenderer(vk::Context& ctx, const RenderScene& scene, const CameraDesc& camera,
                         const IntegratorDesc& integrator, const GpuRendererSettings& settings)
    : state_(std::make_unique<State>(ctx, scene, camera, integrator, settings)) {}

GpuRenderer::~GpuRenderer() = default;

void GpuRenderer::setCamera(const CameraDesc& camera) {
  State& s = *state_;
  s.camera = camera;
  setCameraConstants(s.constantsRecord, camera);
  s.constants.upload(&s.constantsRecord, sizeof(s.constantsRecord));
  s.restart();
}

void GpuRenderer::updateShading(const RenderShading& shading) {
  State& s = *state_;
  if (shading.hairShading.size() != s.bvh.segmentCount)
    throw std::invalid_argument("GpuRenderer::updateShading: " + std::to_string(shading.hairShading.size()) +
                                " hair shading records for the renderer's " + std::to_string(s.bvh.segmentCount) +
                                " segments: not its geometry's shading");
  const ShadingRecordBuffers records = shadingRecordBuffers(shading);
  s.hairShading = uploadedBuffer(s.ctx, records.hairShading, shading.hairShading);
  s.spheres = uploadedBuffer(s.ctx, records.spheres, shading.spheres);
  s.lights = uploadedBuffer(s.ctx, records.lights, shading.lights);
  s.materials = uploadedBuffer(s.ctx, records.materials, shading.materials);
  s.environmentTexels = uploadedBuffer(s.ctx, records.environmentTexels, shading.environment.texels);
  s.environmentRowCdf = uploadedBuffer(s.ctx, records.environmentRowCdf, shading.environment.rowCdf);
  s.environmentColumnCdf = uploadedBuffer(s.ctx, records.environmentColumnCdf, shading.environment.columnCdf);
  setShadingConstants(s.constantsRecord, shading, s.integrator, s.settings);
  s.constants.upload(&s.constantsRecord, sizeof(s.constantsRecord));
  const SceneFeatures features = sceneFeaturesOf(s.geometryFeatures, shading);
  if (s.settings.specialize && features != s.features) {
    s.features = features;
    s.buildKernels();
  }
  s.restart();
}

void GpuRenderer::restart() { state_->restart(); }

void GpuRenderer::addSamples(uint32_t samples) {
  State& s = *state_;
  if (s.passPixelsDone != 0)
    throw std::logic_error("GpuRenderer::addSamples: a pass is in progress (advance); restart first");
  const uint32_t pixels = s.pixelCount();
  const uint32_t pixelsPerChunk = s.pixelsPerChunk();
  for (uint32_t done = 0; done < samples;) {
    const uint32_t batch = std::min(s.samplesPerChunk(), samples - done);
    // The film takes a pass only once all its chunks are done, so a failure
    // part way leaves it holding whole samples.
    std::vector<State::ChunkSums> pass;
    for (uint32_t firstPixel = 0; firstPixel < pixels; firstPixel += pixelsPerChunk)
      pass.push_back(s.traceChunk(
          RenderPush{firstPixel, std::min(pixelsPerChunk, pixels - firstPixel), s.settings.firstSample + s.film.samplesPerPixel, batch, 0}));
    for (const State::ChunkSums& chunk : pass) s.addToFilm(chunk, false);
    s.film.samplesPerPixel += batch;
    done += batch;
  }
}

void GpuRenderer::advance(uint64_t pathBudget) {
  State& s = *state_;
  const uint32_t pixels = s.pixelCount();
  uint64_t traced = 0;
  do {
    if (s.passPixelsDone == 0 && pixels <= s.pixelsPerChunk()) {
      // The whole image fits a chunk: as many whole samples as the budget allows.
      const uint64_t affordable = std::max<uint64_t>(1, (pathBudget - traced) / pixels);
      const uint32_t batch = uint32_t(std::min<uint64_t>(s.samplesPerChunk(), affordable));
      s.addToFilm(s.traceChunk(RenderPush{0, pixels, s.settings.firstSample + s.film.samplesPerPixel, batch, 0}), false);
      s.film.samplesPerPixel += batch;
      traced += uint64_t(pixels) * batch;
      continue;
    }
    const uint32_t count = std::min(s.pixelsPerChunk(), pixels - s.passPixelsDone);
    // Coarse to fine, so that the whole image shows while the pass is in
    // progress.
    const RenderPush push{s.passPixelsDone, count, s.settings.firstSample + s.film.samplesPerPixel, 1, 0,
                          f32::PASS_ORDER_COARSE_TO_FINE};
    s.addToFilm(s.traceChunk(push), true);
    traced += count;
    s.passPixelsDone += count;
    if (s.passPixelsDone == pixels) {
      s.passPixelsDone = 0;
      std::fill(s.pixelInPass.begin(), s.pixelInPass.end(), 0);
      ++s.film.samplesPerPixel;
    }
  } while (traced < pathBudget);
}

const Film& GpuRenderer::film() const { return state_->film; }
uint32_t GpuRenderer::passPixelsDone() const { return state_->passPixelsDone; }
uint32_t GpuRenderer::pixelSamples(size_t pixel) const {
  return state_->film.samplesPerPixel + state_->pixelInPass[pixel];
}
const RenderStats& GpuRenderer::stats() const { return state_->stats; }
const vk::StageTimings& GpuRenderer::kernelMilliseconds() const { return state_->kernelMilliseconds; }
double GpuRenderer::longestDispatchMs() const { return state_->longestDispatchMs; }
uint32_t GpuRenderer::largestChunkPaths() const { return state_->largestChunkPaths; }
uint32_t GpuRenderer::samplesPerChunk() const { return state_->samplesPerChunk(); }
uint64_t GpuRenderer::plannedPeakDeviceBytes() const { return vk::peakBytes(state_->buffers.phases()); }
vk::ModelArrays GpuRenderer::modelArrays() const { return state_->bvh.modelArrays; }
vk::ModelReads GpuRenderer::modelReads() const { return state_->bvh.modelReads; }

std::vector<vk::MemoryPhase> gpuRendererMemoryPlan(const RenderScene& scene, const IntegratorDesc& integrator,
                                                   const GpuRendererSettings& settings,
                                                   const vk::MemoryLimits& limits) {
  return rendererBuffers(scene, integrator, settings, limits).phases();
}

RgbImage GpuRenderer::meanImage() const {
  const State& s = *state_;
  RgbImage image;
  image.width = s.film.width;
  image.height = s.film.height;
  image.pixels.resize(s.film.sum.size());
  for (size_t i = 0; i < image.pixels.size(); ++i) {
    const uint32_t samples = pixelSamples(i);
    image.pixels[i] = samples ? glm::vec3(s.film.sum[i] / double(samples)) : glm::vec3(0);
  }
  return image;
}

GpuRender renderGpu(vk::Context& ctx, const RenderScene& scene, const CameraDesc& camera,
                    const IntegratorDesc& integrator, const GpuRenderOptions& options) {
  ctx.resetPeakDeviceBytes();
  GpuRenderer renderer(ctx, scene, camera, integrator, options.settings);
  const auto result = [&] {
    return GpuRender{renderer.film(),           renderer.stats(),
                     renderer.kernelMilliseconds(), ctx.peakDeviceBytes(),
                     renderer.plannedPeakDeviceBytes(), renderer.longestDispatchMs(),
                     renderer.largestChunkPaths(),  renderer.modelArrays(),
                     renderer.modelReads()};
  };
  while (renderer.film().samplesPerPixel < options.spp) {
    if (options.stop && options.stop->load()) break;
    try {
      renderer.addSamples(std::min(renderer.samplesPerChunk(), options.spp - renderer.film().samplesPerPixel));
    } catch (const vk::VulkanError& error) {
      throw GpuRenderFailure(error, result());
    }
    if (options.onPass && !options.onPass(renderer.film(), renderer.stats())) break;
  }
  return result();
}

double timeSampling(GpuRenderer& renderer, uint32_t samples) {
  renderer.addSamples(1);
  renderer.restart();
  const auto start = std::chrono::steady_clock::now();
  renderer.addSamples(samples);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace hairvk
