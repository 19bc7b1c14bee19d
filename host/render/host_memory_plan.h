// The host memory building a scene's render geometry takes, planned from
// the scene's fields and the sizes of the files it names before anything is
// loaded or generated, so a scene of numbers that each look valid (10^7
// strands of 400 points, a split into pieces of a 1e-300 radius) is refused
// naming the field instead of exhausting the machine (docs/robustness.md).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "geometry/hair_model.h"
#include "io/scene.h"

namespace hairvk {

// Bytes each element costs at the build's peak, all its copies together
// (host/render/render_scene.cpp): a hair point is in the object's model, the
// merged model and the curves (16 bytes each); a segment has its first
// point, its shading record and its share of the host BVH and its build;
// a strand its first-point entries, segment count and colour.
constexpr uint64_t kHostBytesPerHairPoint = 48;
// A leaf reference's share of the host BVH and its build (one a segment
// unless the build splits it: bvhReferencesItem counts the rest).
constexpr uint64_t kHostBytesPerBvhReference = 160;
constexpr uint64_t kHostBytesPerHairSegment = 4 + 16 + kHostBytesPerBvhReference;
constexpr uint64_t kHostBytesPerCubicSegment = kHostBytesPerHairSegment + 64;  // 4 control points
constexpr uint64_t kHostBytesPerStrand = 36;

// An environment map's texel is read into an RgbImage (12 bytes), then
// built into the sampling tables beside it (render/render_scene.cpp's
// buildEnvironmentMap): the texels as vec4 (16), a column CDF entry in
// double while summed and in float after (8 + 4, one more a row) and the
// row weights and CDF (8 + 4 a row). Reading holds the file's bytes and the
// RgbImage.
constexpr uint64_t kHostBytesPerMapTexelRead = 12;
constexpr uint64_t kHostBytesPerMapTexelBuilt = 12 + 16 + 8 + 4;
constexpr uint64_t kHostBytesPerMapRow = 8 + 4 + 8 + 4;
// The most of a map file read for its header: a larger header (attributes
// before its data window over 1 MiB) is planned at the largest map read.
constexpr uint64_t kMapHeaderBytes = uint64_t(1) << 20;

// What an item uploads to the GPU: a device whose memory the host cannot
// map copies each upload through a host staging buffer of its size, one at
// a time. The hair of every object is one array (its points, 16 bytes each,
// 64 a segment for cubic curves), the meshes' triangles another (48 bytes
// each); a map's texels (16 bytes each) its own.
enum class UploadArray { None, HairPoints, Triangles, Own };

struct HostMemoryItem {
  std::string field;  // "FILE: objects[0].generator", what the message names
  std::string what;   // "10000000 strands of 400 points"
  uint64_t bytes = 0;
  double points = 0;  // hair points it adds (the curves index them in 32 bits)
  UploadArray upload = UploadArray::None;
  uint64_t uploadBytes = 0;  // its part of that array
};

struct HostMemoryPlan {
  std::vector<HostMemoryItem> items;
  // The largest upload's staging buffer: the hair's points, the triangles or
  // a map's texels, whichever is largest.
  uint64_t uploadStagingBytes() const;
  // The items and the staging.
  uint64_t total() const;
};

// What a command reading one EXR plans from before it reads it (merge,
// convert): the size its header declares (its first MiB read; none when it
// shows none in [1, kMaxExrSide]: the reader then names the problem) and
// the file's bytes.
struct DeclaredExr {
  uint64_t pixels = 0;
  uint32_t channels = 0;
  uint64_t height = 0;
  uint64_t fileBytes = 0;
};
std::optional<DeclaredExr> declaredExr(const std::string& path);

// The plan of every object's geometry: generators from their strand and
// point counts, .hair, pbrt and OBJ files (meshes and grooms' scalps) from
// their sizes (the most a file of that size can hold); every environment
// map from the size its header declares (read first, kMapHeaderBytes at
// most); the film at the camera's resolution with the film's AOVs
// (filmHostBytes); the GPU renderer's downloads when the scene renders on
// the GPU (Scene::gpuPathPool, gpuRendererDownloadHostBytes); and the GPU's
// upload staging (counted for every render, an upper bound for the CPU
// renderer and devices with mappable memory).
HostMemoryPlan planHostMemory(const Scene& scene);

// The item of one hair object (a generator or a file), its upload included:
// what planHostMemory counts for it, for a caller that loads hair without a
// scene (bench trace).
HostMemoryItem hairObjectItem(const ObjectDesc& object);

// Throws InputError naming the largest item's field when the plan's total
// exceeds `limit` bytes, or the one that takes the hair past 2^32 - 1
// points, which the curves cannot index whatever the limit. `remedy` ends
// the message.
void checkHostMemoryPlan(const HostMemoryPlan& plan, uint64_t limit,
                         const std::string& remedy = kHostMemoryLimitRemedy);

// The item of a file a pbrt file includes or imports (`bytes` its size),
// counted as the object's own pbrt file is, before it is read.
HostMemoryItem pbrtIncludeItem(const ObjectDesc& object, const std::string& path, uint64_t bytes);

// Adds `item` (found while loading: an include, a split) and refuses the
// plan over `limit` naming that item, which took it there.
void addToHostMemoryPlan(HostMemoryPlan& plan, HostMemoryItem item, uint64_t limit);

// The item for the host BVH's split references (buildLbvh with
// maxLeafPieces > 1): the `references` beyond one a segment, counted from
// the loaded curves before the tree is built; `where` names the hair.
HostMemoryItem bvhReferencesItem(const std::string& where, uint64_t segments, uint64_t references);

// The item for splitting `model` (an object's hair, as loaded) at
// maxLengthInRadii: the pieces it adds, counted before any is made.
HostMemoryItem splitSegmentsItem(const ObjectDesc& object, const HairModel& model);

}  // namespace hairvk
