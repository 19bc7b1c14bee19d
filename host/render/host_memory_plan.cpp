#include "render/host_memory_plan.h"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "errors.h"
#include "io/hdr_file.h"
#include "io/image_io.h"
#include "io/input_file.h"
#include "render/film.h"
#include "render/gpu_renderer.h"

namespace hairvk {

namespace {

uint64_t fileBytes(const std::string& path) {
  struct stat status {};
  return ::stat(path.c_str(), &status) == 0 ? uint64_t(status.st_size) : 0;
}

std::string formatBytes(double bytes) {
  char text[64];
  if (bytes >= double(uint64_t(1) << 30)) std::snprintf(text, sizeof text, "%.1f GiB", bytes / double(uint64_t(1) << 30));
  else if (bytes >= double(1 << 20)) std::snprintf(text, sizeof text, "%.1f MiB", bytes / double(1 << 20));
  else if (bytes >= 1024) std::snprintf(text, sizeof text, "%.1f KiB", bytes / 1024);
  else std::snprintf(text, sizeof text, "%.0f B", bytes);
  return text;
}

// Saturates rather than wrapping: a plan past 2^64 is refused all the same.
uint64_t bytesOf(double bytes) {
  return bytes < 1.8e19 ? uint64_t(bytes) : std::numeric_limits<uint64_t>::max();
}

uint64_t hairBytes(double strands, double points, double segments, CurveMode mode) {
  const double perSegment = mode == CurveMode::Linear ? kHostBytesPerHairSegment : kHostBytesPerCubicSegment;
  return bytesOf(strands * kHostBytesPerStrand + points * kHostBytesPerHairPoint + segments * perSegment);
}

// A groom's strands, plus its clump guides (12 bytes a point while it runs).
HostMemoryItem groomItem(const ObjectDesc& object) {
  const GroomParams& g = object.groom;
  const double strands = g.strandCount, points = strands * g.pointsPerStrand;
  const double guidePoints = double(g.clumpCount) * g.pointsPerStrand;
  return {object.where + ".generator",
          std::to_string(g.strandCount) + " strands of " + std::to_string(g.pointsPerStrand) + " points",
          bytesOf(double(hairBytes(strands, points, points - strands, object.curveMode)) + guidePoints * 12), points};
}

// Its points as the GPU's curves hold them (16 bytes each, 4 of them a
// cubic segment).
uint64_t hairUploadBytes(double points, CurveMode mode) {
  return bytesOf(points * (mode == CurveMode::Linear ? 16.0 : 64.0));
}

HostMemoryItem withHairUpload(HostMemoryItem item, CurveMode mode) {
  item.upload = UploadArray::HairPoints;
  item.uploadBytes = hairUploadBytes(item.points, mode);
  return item;
}

HostMemoryItem hairFileItem(const ObjectDesc& object);

HostMemoryItem hairItem(const ObjectDesc& object) {
  if (object.file.empty() && object.generator == HairGenerator::Groom) return groomItem(object);
  if (object.file.empty()) {
    const HairGeneratorParams& p = object.generatorParams;
    const double strands = p.strandCount, points = double(p.strandCount) * p.pointsPerStrand;
    return {object.where + ".generator",
            std::to_string(p.strandCount) + " strands of " + std::to_string(p.pointsPerStrand) + " points",
            hairBytes(strands, points, points - strands, object.curveMode), points};
  }
  return hairFileItem(object);
}

// A .hair point takes 12 bytes of positions at least, and the loader
// reads thickness, transparency and colour (20 bytes a point) beside it; a
// pbrt point is three numbers of two characters at least, read as tokens.
HostMemoryItem hairTextItem(std::string field, std::string what, uint64_t size, bool pbrt, CurveMode mode) {
  const double points = pbrt ? double(size) / 6 : double(size) / 12;
  const double loader = pbrt ? double(size) * 32 : double(size) + points * 20;
  return {std::move(field), std::move(what), bytesOf(double(hairBytes(points, points, points, mode)) + loader), points};
}

HostMemoryItem hairFileItem(const ObjectDesc& object) {
  const uint64_t size = fileBytes(object.file);
  return hairTextItem(object.where + ".file", object.file + " (" + formatBytes(double(size)) + ")", size,
                      std::filesystem::path(object.file).extension() == ".pbrt", object.curveMode);
}

// An OBJ line "v 0 0 0" (8 bytes) is a vertex of 24 bytes; each corner past
// the second of a face ("1 ", 2 bytes) a triangle of 12 index and 48 record
// bytes; the text is held twice while parsed.
HostMemoryItem meshItem(const std::string& field, const std::string& file) {
  const uint64_t size = fileBytes(file);
  HostMemoryItem item{field, file + " (" + formatBytes(double(size)) + ")",
                      bytesOf(double(size) * (2 + 24.0 / 8 + 60.0 / 2))};
  item.upload = UploadArray::Triangles;
  item.uploadBytes = bytesOf(double(size) / 2 * 48);
  return item;
}

// The size an environment map's header declares; the largest map read when
// its header is longer than kMapHeaderBytes. None when the file cannot be
// read or shows no size (or one outside [1, kMaxExrSide]): the loader names
// the problem before it allocates.
std::optional<ImageSize> mapSize(const std::string& path) {
  std::string start;
  try {
    start = readInputFileStart(path, "the map", kMaxExrFileBytes, kMapHeaderBytes);
  } catch (const InputError&) {
    return std::nullopt;
  }
  const bool hdr = std::filesystem::path(path).extension() == ".hdr";
  std::optional<ImageSize> size = hdr ? hdrImageSize(start) : exrImageSize(start);
  if (!size && start.size() == kMapHeaderBytes) return ImageSize{kMaxExrSide, kMaxExrSide};
  if (size && (size->width < 1 || size->height < 1 || size->width > kMaxExrSide || size->height > kMaxExrSide))
    return std::nullopt;
  return size;
}

HostMemoryItem environmentMapItem(const LightDesc& light) {
  const std::optional<ImageSize> size = mapSize(light.mapFile);
  const double width = size ? double(size->width) : 0, height = size ? double(size->height) : 0;
  const double texels = width * height, columnCdf = (width + 1) * height;
  const double read = double(fileBytes(light.mapFile)) + texels * kHostBytesPerMapTexelRead;
  const double built = texels * kHostBytesPerMapTexelBuilt + (columnCdf - texels) * 12 + height * kHostBytesPerMapRow;
  const std::string what = size ? std::to_string(size->width) + "x" + std::to_string(size->height) + " texels"
                                : light.mapFile + " (" + formatBytes(double(fileBytes(light.mapFile))) + ")";
  HostMemoryItem item{light.where + ".map", what, bytesOf(std::max(read, built))};
  item.upload = UploadArray::Own;
  item.uploadBytes = bytesOf(texels * 16);
  return item;
}

uint64_t saturatingSum(uint64_t a, uint64_t b) { return b > ~0ull - a ? ~0ull : a + b; }

}  // namespace

uint64_t HostMemoryPlan::uploadStagingBytes() const {
  uint64_t hair = 0, triangles = 0, largest = 0;
  for (const HostMemoryItem& item : items) {
    if (item.upload == UploadArray::HairPoints) hair = saturatingSum(hair, item.uploadBytes);
    if (item.upload == UploadArray::Triangles) triangles = saturatingSum(triangles, item.uploadBytes);
    if (item.upload == UploadArray::Own) largest = std::max(largest, item.uploadBytes);
  }
  return std::max({hair, triangles, largest});
}

uint64_t HostMemoryPlan::total() const {
  uint64_t sum = uploadStagingBytes();
  for (const HostMemoryItem& item : items) sum = saturatingSum(sum, item.bytes);
  return sum;
}

std::optional<DeclaredExr> declaredExr(const std::string& path) {
  const std::optional<ImageSize> size =
      exrImageSize(readInputFileStart(path, "the EXR file", kMaxExrFileBytes, kMapHeaderBytes));
  if (!size || size->width < 1 || size->height < 1 || size->width > kMaxExrSide || size->height > kMaxExrSide)
    return std::nullopt;
  return DeclaredExr{uint64_t(size->width) * uint64_t(size->height), size->channels, uint64_t(size->height),
                     fileBytes(path)};
}

HostMemoryItem hairObjectItem(const ObjectDesc& object) { return withHairUpload(hairItem(object), object.curveMode); }

HostMemoryPlan planHostMemory(const Scene& scene) {
  HostMemoryPlan plan;
  for (const ObjectDesc& object : scene.objects) {
    if (object.type == ObjectType::Hair) plan.items.push_back(hairObjectItem(object));
    else if (object.type == ObjectType::Mesh) plan.items.push_back(meshItem(object.where + ".file", object.file));
    // A groom's scalp is read like a mesh object, and held while it grows.
    if (!object.scalpMeshFile.empty())
      plan.items.push_back(meshItem(object.where + ".generator.scalp.mesh", object.scalpMeshFile));
  }
  for (const LightDesc& light : scene.lights)
    if (light.type == LightType::Environment && !light.mapFile.empty()) plan.items.push_back(environmentMapItem(light));
  const CameraDesc& camera = scene.camera;
  const AovSet aovs = scene.film.aovs;
  plan.items.push_back({scene.path + ": camera.resolution",
                        "a " + std::to_string(camera.width) + "x" + std::to_string(camera.height) + " film" +
                            (aovs.empty() ? std::string() : " with the AOVs " + aovListText(aovs)),
                        filmHostBytes(uint64_t(camera.width) * camera.height, aovs)});
  if (scene.gpuPathPool > 0)
    plan.items.push_back({scene.path + ": camera.resolution",
                          "the GPU renderer's downloads of a " + std::to_string(camera.width) + "x" +
                              std::to_string(camera.height) + " pass",
                          gpuRendererDownloadHostBytes(uint64_t(camera.width) * camera.height, aovs,
                                                       scene.gpuPathPool)});
  return plan;
}

namespace {

[[noreturn]] void refuseOverTheLimit(const HostMemoryItem& named, uint64_t total, uint64_t limit,
                                    const std::string& remedy) {
  throw InputError(named.field + ": " + named.what + " plan " +
                   (named.bytes == ~0ull ? std::string("more than 2^64 bytes") : formatBytes(double(named.bytes))) +
                   " of host memory; the scene would need " +
                   (total == ~0ull ? std::string("more than 2^64 bytes") : formatBytes(double(total))) +
                   ", more than the limit of " + formatBytes(double(limit)) + " (" + remedy + ")");
}

}  // namespace

void checkHostMemoryPlan(const HostMemoryPlan& plan, uint64_t limit, const std::string& remedy) {
  const uint64_t total = plan.total();
  if (total > limit && !plan.items.empty())
    refuseOverTheLimit(*std::max_element(plan.items.begin(), plan.items.end(),
                                         [](const HostMemoryItem& a, const HostMemoryItem& b) { return a.bytes < b.bytes; }),
                       total, limit, remedy);
  double points = 0;
  for (const HostMemoryItem& item : plan.items) {
    points += item.points;
    if (!(points <= double(std::numeric_limits<uint32_t>::max())))
      throw InputError(item.field + ": " + item.what + " take the scene's hair past 2^32 - 1 points, the most its "
                       "curves can index");
  }
}

HostMemoryItem pbrtIncludeItem(const ObjectDesc& object, const std::string& path, uint64_t bytes) {
  return withHairUpload(hairTextItem(path, formatBytes(double(bytes)) + " of pbrt text", bytes, true, object.curveMode),
                        object.curveMode);
}

void addToHostMemoryPlan(HostMemoryPlan& plan, HostMemoryItem item, uint64_t limit) {
  plan.items.push_back(std::move(item));
  if (const uint64_t total = plan.total(); total > limit) refuseOverTheLimit(plan.items.back(), total, limit,
                                                                             kHostMemoryLimitRemedy);
  checkHostMemoryPlan(plan, limit);
}

HostMemoryItem splitSegmentsItem(const ObjectDesc& object, const HairModel& model) {
  const double pieces = splitSegmentCount(model, object.maxSegmentLengthRadii);
  const double added = pieces - double(model.segmentCount());
  char what[160];
  if (std::isfinite(pieces))
    std::snprintf(what, sizeof what, "split %zu segments into %.0f pieces", model.segmentCount(), pieces);
  else
    std::snprintf(what, sizeof what, "split %zu segments into infinitely many pieces (a radius rounds to 0 in float)",
                  model.segmentCount());
  // Each added piece is a point and a segment, and the split holds a second
  // copy of the object's points (16 bytes each) while it is made.
  const double bytes = added * double(kHostBytesPerHairPoint + kHostBytesPerHairSegment) +
                       (double(model.points.size()) + added) * 16;
  HostMemoryItem item{object.where + ".split_segments", what, std::isfinite(bytes) ? bytesOf(bytes) : ~0ull, added};
  item.upload = UploadArray::HairPoints;
  item.uploadBytes = std::isfinite(added) ? hairUploadBytes(added, object.curveMode) : ~0ull;
  return item;
}

HostMemoryItem bvhReferencesItem(const std::string& where, uint64_t segments, uint64_t references) {
  const uint64_t added = references > segments ? references - segments : 0;
  return {where, "its BVH's " + std::to_string(references) + " leaf references for " + std::to_string(segments) +
                     " segments (long thin ones split)",
          bytesOf(double(added) * double(kHostBytesPerBvhReference)), 0};
}

}  // namespace hairvk
