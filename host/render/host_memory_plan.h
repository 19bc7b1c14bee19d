// The host memory building a scene's render geometry takes, planned from
// the scene's fields and the sizes of the files it names before anything is
// loaded or generated, so a scene of numbers that each look valid (10^7
// strands of 400 points, a split into pieces of a 1e-300 radius) is refused
// naming the field instead of exhausting the machine (docs/robustness.md).
#pragma once

#include <cstdint>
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
constexpr uint64_t kHostBytesPerHairSegment = 4 + 16 + 160;
constexpr uint64_t kHostBytesPerCubicSegment = kHostBytesPerHairSegment + 64;  // 4 control points
constexpr uint64_t kHostBytesPerStrand = 36;

struct HostMemoryItem {
  std::string field;  // "FILE: objects[0].generator", what the message names
  std::string what;   // "10000000 strands of 400 points"
  uint64_t bytes = 0;
  double points = 0;  // hair points it adds (the curves index them in 32 bits)
};

struct HostMemoryPlan {
  std::vector<HostMemoryItem> items;
  uint64_t total() const;
};

// The plan of every object's geometry: generators from their strand and
// point counts, .hair, pbrt and OBJ files (meshes and grooms' scalps) from
// their sizes (the most a file of that size can hold); and of the film at
// the camera's resolution with the film's AOVs (filmHostBytes).
HostMemoryPlan planHostMemory(const Scene& scene);

// Throws InputError naming the largest item's field when the plan's total
// exceeds `limit` bytes, or the one that takes the hair past 2^32 - 1
// points, which the curves cannot index whatever the limit.
void checkHostMemoryPlan(const HostMemoryPlan& plan, uint64_t limit);

// The item for splitting `model` (an object's hair, as loaded) at
// maxLengthInRadii: the pieces it adds, counted before any is made.
HostMemoryItem splitSegmentsItem(const ObjectDesc& object, const HairModel& model);

}  // namespace hairvk
