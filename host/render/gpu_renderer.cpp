#include "render/gpu_renderer.h"

#include <algorithm>
#include <bit>
#include <array>
#include <chrono>
#include <cstddef>
#include <optional>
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
// Bounce rounds recorded per submission, at most: 3 timestamps each stay
// under a command list's 256, and a chunk stops within this many empty
// rounds of its last path.
constexpr uint32_t kMostRoundsPerSubmission = 16;
// Submissions are kept to about this long by halving or doubling their
// rounds: far below the submit timeout (vk::kDefaultSubmitTimeout) on a
// slow or shared device, where 16 rounds of a full pool can take minutes,
// and short enough that Ctrl-C and the preview see progress.
constexpr double kSubmissionTargetSeconds = 2.0;

// The kernels' interface (shaders/kernels/render_kernel_records.glsl),
// compiled as C++: bindings, specialization-constant ids, records.
namespace render_kernel {
using namespace ::hairvk::glsl;
#include "kernels/render_kernel_records.glsl"
}  // namespace render_kernel
using namespace render_kernel;

// The C++ layout is the std430 one the kernels read.
static_assert(sizeof(RenderConstantsRecord) == 144 && offsetof(RenderConstantsRecord, nodeCount) == 64);
static_assert(sizeof(RenderQueueRecord) == 32);
static_assert(sizeof(RenderPushRecord) == 24);
static_assert(sizeof(SurfaceHitRecord) == 64 && offsetof(SurfaceHitRecord, kind) == 48);
constexpr VkDeviceSize kShadowArgsOffset = offsetof(RenderQueueRecord, shadowGroupsX);

// The pool's arrays as their field lists declare them: a binding, a name,
// bytes per pool slot.
struct PoolArray {
  uint32_t binding;
  const char* name;
  VkDeviceSize bytesPerSlot;
};
#define POOL_VEC3_SCALAR_ARRAY(bindingIndex, array, vec3Field, scalarField) {bindingIndex, #array, sizeof(glm::uvec4)},
#define POOL_VEC3_ARRAY(bindingIndex, array, vec3Field) {bindingIndex, #array, sizeof(glm::uvec4)},
#define POOL_UINT2_ARRAY(bindingIndex, array, xField, yField) {bindingIndex, #array, sizeof(glm::uvec2)},
constexpr PoolArray kPoolArrays[] = {
    RENDER_PATH_POOL(POOL_VEC3_SCALAR_ARRAY, POOL_VEC3_SCALAR_ARRAY, POOL_VEC3_ARRAY, POOL_UINT2_ARRAY)
        RENDER_SHADOW_POOL(POOL_VEC3_SCALAR_ARRAY, POOL_VEC3_SCALAR_ARRAY, POOL_VEC3_ARRAY, POOL_UINT2_ARRAY)};
#undef POOL_VEC3_SCALAR_ARRAY
#undef POOL_VEC3_ARRAY
#undef POOL_UINT2_ARRAY

// The BVH's buffers (GpuBvh) take the first bindings; the renderer makes
// the rest.
constexpr uint32_t kFirstRendererBinding = RENDER_CONSTANTS_BINDING;
static_assert(RENDER_NODES_BINDING < kFirstRendererBinding && RENDER_POINT_RADIUS_BINDING < kFirstRendererBinding &&
              RENDER_SEGMENT_FIRST_POINT_BINDING < kFirstRendererBinding);

// Bounce rounds of a chunk: shadePath ends every path at depth maxDepth.
uint32_t roundsFor(const IntegratorDesc& integrator) { return integrator.maxDepth + 1; }

template <class T>
vk::PlannedBuffer recordsBuffer(std::string name, const std::vector<T>& records) {
  return {std::move(name), records.size() * sizeof(T)};
}

// A plan for each binding, indexed by binding.
using BindingPlans = std::array<vk::PlannedBuffer, RENDER_BINDING_COUNT>;

// Calls f(binding, name, records) for each of the shading's record arrays,
// which updateShading replaces.
template <class F>
void forEachShadingArray(const RenderShading& shading, F&& f) {
  f(RENDER_HAIR_SHADING_BINDING, "hair shading", shading.hairShading);
  f(RENDER_SPHERES_BINDING, "spheres", shading.spheres);
  f(RENDER_LIGHTS_BINDING, "lights", shading.lights);
  f(RENDER_MATERIALS_BINDING, "materials", shading.materials);
  f(RENDER_ENVIRONMENT_TEXELS_BINDING, "environment texels", shading.environment.texels);
  f(RENDER_ENVIRONMENT_ROW_CDF_BINDING, "environment row cdf", shading.environment.rowCdf);
  f(RENDER_ENVIRONMENT_COLUMN_CDF_BINDING, "environment column cdf", shading.environment.columnCdf);
}

// Every device buffer a GpuRenderer makes, with the size it makes it with.
struct RendererBuffers {
  vk::ModelArrays modelArrays;  // as the BVH is built with (before the build: as planned)
  LbvhBuildBuffers bvh;
  BindingPlans bindings;  // from kFirstRendererBinding; the BVH's are bvh.bvh()

  // The BVH build's scratch is freed before the rest is made.
  std::vector<vk::MemoryPhase> phases() const {
    std::vector<vk::PlannedBuffer> building = bvh.building(), rendering = bvh.bvh();
    rendering.insert(rendering.end(), bindings.begin() + kFirstRendererBinding, bindings.end());
    return {{"device memory while building the BVH", building}, {"device memory while rendering", rendering}};
  }
};

RendererBuffers rendererBuffers(const RenderScene& scene, const IntegratorDesc& integrator,
                                const GpuRendererSettings& settings, const vk::MemoryLimits& limits) {
  const uint64_t pool = settings.poolSize;
  const uint64_t segments = scene.geometry.hairCurves.segmentCount(),
                 points = scene.geometry.hairCurves.pointRadius.size();
  const uint64_t references = lbvhMostReferences(segments, kSplitLeafPieces);
  const vk::ModelArrays arrays =
      settings.modelArrays.value_or(lbvhModelArrays(limits, segments, points, references));
  RendererBuffers buffers{arrays, lbvhBuildBuffers(segments, points, references, kMostWideNodes, arrays), {}};
  BindingPlans& plans = buffers.bindings;
  plans[RENDER_CONSTANTS_BINDING] = {"render constants", sizeof(RenderConstantsRecord)};
  plans[RENDER_TRIANGLES_BINDING] = recordsBuffer("triangles", scene.geometry.triangles);
  forEachShadingArray(scene.shading, [&](uint32_t binding, const char* name, const auto& records) {
    plans[binding] = recordsBuffer(name, records);
  });
  for (const PoolArray& array : kPoolArrays) plans[array.binding] = {array.name, pool * array.bytesPerSlot};
  plans[RENDER_HITS_BINDING] = {"path hits", pool * sizeof(SurfaceHitRecord)};
  plans[RENDER_PATH_QUEUES_BINDING] = {"path queues", pool * 2 * sizeof(uint32_t)};
  plans[RENDER_SHADOW_QUEUE_BINDING] = {"shadow queue", pool * sizeof(uint32_t)};
  plans[RENDER_QUEUES_BINDING] = {"render queues", uint64_t(roundsFor(integrator) + 1) * sizeof(RenderQueueRecord)};
  // A chunk holds at most the pool's paths, so at most that many pixels
  // whatever the camera becomes.
  plans[RENDER_CHUNK_SUMS_BINDING] = {"chunk sums", pool * sizeof(glm::vec4)};
  plans[RENDER_CHUNK_SQUARED_DEVIATIONS_BINDING] = {"chunk squared deviations", pool * sizeof(glm::vec4)};
  // Only a render with first-hit AOVs holds their buffers.
  const uint64_t aovBytes = settings.aovs.needsPrimaryHit() ? RENDER_AOV_VECTORS * sizeof(glm::vec4) : 0;
  plans[RENDER_PATH_AOVS_BINDING] = {"path AOVs", pool * aovBytes};
  plans[RENDER_CHUNK_AOV_SUMS_BINDING] = {"chunk AOV sums", pool * aovBytes};
  for (uint32_t binding = kFirstRendererBinding; binding < RENDER_BINDING_COUNT; ++binding)
    if (plans[binding].name.empty())
      throw std::logic_error("GPU renderer: binding " + std::to_string(binding) + " has no buffer planned");
  return buffers;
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

// The host renderer's tree (RenderGeometry::hostBvh), built on the device:
// split references, the model arrays as `arrays` requests or, without a
// request, as the build chooses for the references it counts.
GpuBvh sceneBvhOnGpu(vk::Context& ctx, const RenderScene& scene, std::optional<vk::ModelArrays> arrays,
                     std::optional<vk::ModelReads> reads) {
  GpuBvh bvh = buildLbvhOnGpu(ctx, scene.geometry.hairCurves, nullptr, arrays, reads, kSplitLeafPieces);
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
        bvh(sceneBvhOnGpu(context, scene, settings.modelArrays, settings.modelReads)),
        geometryFeatures(geometryFeaturesOf(scene.geometry)),
        features(settings.specialize ? sceneFeaturesOf(geometryFeatures, scene.shading) : SceneFeatures{}),
        generate(kernel("render_generate")),
        extend(traversalKernel("render_extend")),
        shade(kernel("render_shade")),
        connect(traversalKernel("render_connect")),
        accumulate(kernel("render_accumulate")) {
    bindings[RENDER_NODES_BINDING] = &bvh.nodes;
    bindings[RENDER_POINT_RADIUS_BINDING] = &bvh.pointRadius;
    bindings[RENDER_SEGMENT_FIRST_POINT_BINDING] = &bvh.segmentFirstPoint;
    for (uint32_t binding = kFirstRendererBinding; binding < RENDER_BINDING_COUNT; ++binding) makeBuffer(binding);
    buffer(RENDER_TRIANGLES_BINDING).upload(scene.geometry.triangles);
    forEachShadingArray(scene.shading, [&](uint32_t binding, const char*, const auto& records) {
      buffer(binding).upload(records);
    });
    // Planned with the most references and wide nodes the build could make;
    // now exact.
    buffers.modelArrays = bvh.modelArrays;
    buffers.bvh = lbvhBuildBuffers(bvh.segmentCount, scene.geometry.hairCurves.pointRadius.size(),
                                   bvh.referenceCount, bvh.nodeCount, bvh.modelArrays);
    setCameraConstants(constantsRecord, camera);
    setGeometryConstants(constantsRecord, scene.geometry, bvh);
    setShadingConstants(constantsRecord, scene.shading, integrator, settings);
    uploadConstants();
    clearFilm();
  }

  vk::Buffer& buffer(uint32_t binding) { return *owned[binding]; }

  // Makes the buffer of `binding` as planned (and binds it in place of the
  // one it had).
  vk::Buffer& makeBuffer(uint32_t binding) {
    const vk::PlannedBuffer& plan = buffers.bindings[binding];
    const vk::BufferUsage usage =
        binding == RENDER_QUEUES_BINDING ? vk::BufferUsage::StorageAndIndirectArgs : vk::BufferUsage::Storage;
    owned[binding] = vk::Buffer(ctx, plan.name, plan.bytes, vk::MemoryKind::DeviceLocal, usage);
    bindings[binding] = &*owned[binding];
    return *owned[binding];
  }

  // New buffers for another shading's records.
  void replaceShading(const RenderShading& shading) {
    forEachShadingArray(shading, [&](uint32_t binding, const char* name, const auto& records) {
      buffers.bindings[binding] = recordsBuffer(name, records);
      makeBuffer(binding).upload(records);
    });
  }

  void uploadConstants() { buffer(RENDER_CONSTANTS_BINDING).upload(&constantsRecord, sizeof(constantsRecord)); }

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
  // nodes as the BVH says (a texel buffer for ModelReads::Texel).
  vk::Kernel traversalKernel(const char* name) const { return kernel(name, bvh.modelReads); }

  vk::Kernel kernel(const char* name, vk::ModelReads reads = vk::ModelReads::Storage) const {
    const f32::RenderSettings renderSettings = f32::settingsFor(integrator, settings.seed);
    const vk::Specialization specialization{
        {RENDER_LOCAL_SIZE_ID, kRenderLocalSize},
        {RENDER_CURVE_MODE_ID, bvh.curveMode},
        {RENDER_FLATTENING_MAX_DEPTH_ID, bvh.flattening.maxDepth},
        {RENDER_FLATTENING_TOLERANCE_ID, std::bit_cast<uint32_t>(bvh.flattening.tolerance)},
        {RENDER_FAULT_ID, settings.fault},
        {RENDER_HAIR_EXPLICIT_LOBES_ID, uint32_t(renderSettings.hairExplicitLobes)},
        {RENDER_LIGHT_STRATEGY_ID, renderSettings.lightStrategy},
        {RENDER_SCENE_FEATURES_ID, features.mask},
        {RENDER_SOLE_MATERIAL_TYPE_ID, uint32_t(features.soleMaterialType)},
        {RENDER_SOLE_LIGHT_TYPE_ID, uint32_t(features.soleLightType)},
        {RENDER_PRIMARY_AOVS_ID, settings.aovs.needsPrimaryHit() ? 1u : 0u}};
    return vk::Kernel(ctx, name, embeddedShader(vk::kernelVariant(name, bvh.modelArrays, reads)), RENDER_BINDING_COUNT,
                      sizeof(RenderPushRecord), specialization, bvh.modelArrays,
                      traversalTexelBindings(reads, RENDER_NODES_BINDING));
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
    film = Film::empty(camera.width, camera.height, settings.aovs);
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
  // and the squared deviations M2 of its k samples, and with first-hit
  // AOVs their sums (RENDER_AOV_VECTORS a pixel).
  struct ChunkSums {
    RenderPushRecord push;
    std::vector<glm::vec4> sums, squaredDeviations, aovSums;
  };

  // After a submission of `submittedRounds` that took `seconds`.
  void adaptRoundsPerSubmission(double seconds, uint32_t submittedRounds) {
    if (seconds > kSubmissionTargetSeconds) roundsPerSubmission = std::max(1u, roundsPerSubmission / 2);
    else if (seconds < kSubmissionTargetSeconds / 4 && submittedRounds == roundsPerSubmission)
      roundsPerSubmission = std::min(kMostRoundsPerSubmission, roundsPerSubmission * 2);
  }

  // One chunk: paths from generation to their end, then their sums.
  ChunkSums traceChunk(RenderPushRecord push) {
    const uint32_t paths = push.pixelCount * push.sampleCount;
    largestChunkPaths = std::max(largestChunkPaths, paths);
    std::vector<RenderQueueRecord> initial(rounds + 1, RenderQueueRecord{0, 1, 1, 0, 0, 1, 1, 0});
    initial[0].pathGroupsX = vk::groupCountFor(paths, kRenderLocalSize);
    initial[0].pathCount = paths;
    vk::Buffer& queues = buffer(RENDER_QUEUES_BINDING);
    queues.upload(initial);
    for (uint32_t first = 0, end = 0; first < rounds; first = end) {
      end = std::min(rounds, first + roundsPerSubmission);
      const auto submitted = std::chrono::steady_clock::now();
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
      adaptRoundsPerSubmission(std::chrono::duration<double>(std::chrono::steady_clock::now() - submitted).count(),
                               end - first);
      if (queues.download<RenderQueueRecord>(1, end * sizeof(RenderQueueRecord))[0].pathCount == 0) break;
    }
    noteTimings(ctx.run([&](vk::CommandList& cmd) {
      cmd.dispatch(accumulate, bindings, vk::pushConstants(push), vk::groupCountFor(push.pixelCount, kRenderLocalSize));
      cmd.timestamp("accumulate");
    }));
    ChunkSums chunk{push, buffer(RENDER_CHUNK_SUMS_BINDING).download<glm::vec4>(push.pixelCount),
                    buffer(RENDER_CHUNK_SQUARED_DEVIATIONS_BINDING).download<glm::vec4>(push.pixelCount),
                    {}};
    if (settings.aovs.needsPrimaryHit())
      chunk.aovSums = buffer(RENDER_CHUNK_AOV_SUMS_BINDING).download<glm::vec4>(RENDER_AOV_VECTORS * push.pixelCount);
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
      if (!chunk.aovSums.empty()) {
        const glm::vec4 normalCoverage = chunk.aovSums[RENDER_AOV_VECTORS * i];
        const glm::vec4 tangentDepth = chunk.aovSums[RENDER_AOV_VECTORS * i + 1];
        film.coverageSum[pixel] += normalCoverage.w;
        film.depthSum[pixel] += tangentDepth.w;
        film.normalSum[pixel] += glm::dvec3(glm::vec3(normalCoverage));
        film.tangentSum[pixel] += glm::dvec3(glm::vec3(tangentDepth));
      }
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
  // The buffers of the bindings from kFirstRendererBinding on.
  std::array<std::optional<vk::Buffer>, RENDER_BINDING_COUNT> owned;
  vk::Kernel generate, extend, shade, connect, accumulate;
  std::vector<const vk::Buffer*> bindings = std::vector<const vk::Buffer*>(RENDER_BINDING_COUNT);

  Film film;
  uint32_t passPixelsDone = 0;
  std::vector<uint8_t> pixelInPass;  // 1: holds the sample of the pass in progress
  RenderStats stats;
  vk::StageTimings kernelMilliseconds;
  double longestDispatchMs = 0;
  uint32_t largestChunkPaths = 0;
  uint32_t roundsPerSubmission = kMostRoundsPerSubmission;  // adaptRoundsPerSubmission
};

GpuRenderer::GpuRenderer(vk::Context& ctx, const RenderScene& scene, const CameraDesc& camera,
                         const IntegratorDesc& integrator, const GpuRendererSettings& settings)
    : state_(std::make_unique<State>(ctx, scene, camera, integrator, settings)) {}

GpuRenderer::~GpuRenderer() = default;

void GpuRenderer::setCamera(const CameraDesc& camera) {
  State& s = *state_;
  s.camera = camera;
  setCameraConstants(s.constantsRecord, camera);
  s.uploadConstants();
  s.restart();
}

void GpuRenderer::updateShading(const RenderShading& shading) {
  State& s = *state_;
  if (shading.hairShading.size() != s.bvh.segmentCount)
    throw std::invalid_argument("GpuRenderer::updateShading: " + std::to_string(shading.hairShading.size()) +
                                " hair shading records for the renderer's " + std::to_string(s.bvh.segmentCount) +
                                " segments: not its geometry's shading");
  s.replaceShading(shading);
  setShadingConstants(s.constantsRecord, shading, s.integrator, s.settings);
  s.uploadConstants();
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
          RenderPushRecord{firstPixel, std::min(pixelsPerChunk, pixels - firstPixel),
                           s.settings.firstSample + s.film.samplesPerPixel, batch, 0, f32::PASS_ORDER_ROW_MAJOR}));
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
      s.addToFilm(s.traceChunk(RenderPushRecord{0, pixels, s.settings.firstSample + s.film.samplesPerPixel, batch, 0,
                                                 f32::PASS_ORDER_ROW_MAJOR}), false);
      s.film.samplesPerPixel += batch;
      traced += uint64_t(pixels) * batch;
      continue;
    }
    const uint32_t count = std::min(s.pixelsPerChunk(), pixels - s.passPixelsDone);
    // Coarse to fine, so that the whole image shows while the pass is in
    // progress.
    const RenderPushRecord push{s.passPixelsDone, count, s.settings.firstSample + s.film.samplesPerPixel, 1, 0,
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
Film GpuRenderer::takeFilm() { return std::move(state_->film); }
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
Bvh GpuRenderer::downloadBvh() const { return state_->bvh.download(); }

uint64_t gpuRendererDownloadHostBytes(uint64_t pixels, AovSet aovs, uint32_t poolSize) {
  const uint64_t vectors = 2 + (aovs.needsPrimaryHit() ? RENDER_AOV_VECTORS : 0);
  const uint64_t largestBuffer = aovs.needsPrimaryHit() ? RENDER_AOV_VECTORS : 1;
  return pixels * (vectors * sizeof(glm::vec4) + sizeof(uint8_t)) +
         std::min<uint64_t>(pixels, poolSize) * largestBuffer * sizeof(glm::vec4);
}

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
  // Its last use of the renderer: the film is moved out.
  const auto result = [&] {
    return GpuRender{renderer.takeFilm(),       renderer.stats(),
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
