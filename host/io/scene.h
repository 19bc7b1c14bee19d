// Scene files (JSON, docs/scene-format.md): the description as loaded and
// validated, in the scene's own units, before it becomes render records.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/cubic_curves.h"
#include "geometry/generators.h"
#include "geometry/groom.h"
#include "geometry/lbvh.h"
#include "shading/hair_params.h"

namespace hairvk {

// How a pixel's samples are drawn (shaders/common/rng.glsl, shaders/render/camera.glsl).
enum class SamplerKind { Independent, Sobol };
enum class PixelFilterKind { Box, Gaussian, BlackmanHarris };

// Read from the scene's "film" section; kept with the camera, which every
// renderer takes, as the film's sampling of the camera's view.
struct PixelSampling {
  SamplerKind sampler = SamplerKind::Sobol;
  PixelFilterKind filter = PixelFilterKind::BlackmanHarris;
  double filterWidth = 1.5;  // pixels, as Cycles' filter width (support: pixelFilterSupport in camera.glsl)
};

// The names scene files and EXR attributes use.
const char* samplerName(SamplerKind sampler);
const char* pixelFilterName(PixelFilterKind filter);
// The filter's name and width, "blackman-harris 1.5".
std::string pixelFilterDescription(const PixelSampling& sampling);

struct CameraDesc {
  glm::dvec3 eye{0, 0, 5};
  glm::dvec3 target{0, 0, 0};
  glm::dvec3 up{0, 1, 0};
  double vfovDeg = 40;
  uint32_t width = 64;
  uint32_t height = 64;
  PixelSampling sampling;
};

// The passes (AOVs) an EXR holds beside the colour (docs/outputs.md), a bit
// each. Depth carries alpha with it: merge and --resume weigh a pixel's
// depth by its coverage.
enum class Aov : uint32_t { Alpha = 1, Depth = 2, Normal = 4, Tangent = 8, Variance = 16, Samples = 32 };
constexpr Aov kAllAovs[] = {Aov::Alpha, Aov::Depth, Aov::Normal, Aov::Tangent, Aov::Variance, Aov::Samples};
// The names scenes, --aovs and the hairvk:aovs attribute use ("alpha", ...).
const char* aovName(Aov aov);

struct AovSet {
  uint32_t mask = 0;
  bool has(Aov aov) const { return (mask & uint32_t(aov)) != 0; }
  bool empty() const { return mask == 0; }
  // Any pass of the camera ray's first hit (alpha, depth, normal, tangent):
  // what the renderers must trace for (render/primary_aovs.glsl).
  bool needsPrimaryHit() const {
    return (mask & (uint32_t(Aov::Alpha) | uint32_t(Aov::Depth) | uint32_t(Aov::Normal) | uint32_t(Aov::Tangent))) != 0;
  }
  void add(Aov aov) { mask |= uint32_t(aov) | (aov == Aov::Depth ? uint32_t(Aov::Alpha) : 0u); }
  bool operator==(const AovSet&) const = default;
};
// "alpha,depth" (the order of kAllAovs); "" for none.
std::string aovListText(AovSet aovs);
// A comma-separated list of AOV names (or "none"), as --aovs and the
// hairvk:aovs attribute write it. Throws InputError "WHERE: unknown AOV
// \"nromal\"; did you mean \"normal\"? (expected ...)".
AovSet parseAovList(std::string_view list, const std::string& where);
// The EXR channels of `aovs` (docs/outputs.md), in the order Film::image
// writes them: A, Z, N.X N.Y N.Z, T.X T.Y T.Z, variance.R .G .B, samples.
std::vector<std::string> aovChannelNames(AovSet aovs);

struct FilmDesc {
  std::string output = "render.exr";  // relative to the working directory
  uint32_t spp = 16;
  uint32_t seed = 1;
  AovSet aovs;  // "aovs": ["alpha", ...]
};

// Which ways of reaching a light a path uses (shaders/render/path_shade.glsl).
enum class LightStrategy { Mis, LightOnly, BsdfOnly };

// How next-event estimation picks a light (LightRecord.selectionProbability):
// each light with power equally likely, or in proportion to its power.
enum class LightSelection { Uniform, Power };
const char* lightSelectionName(LightSelection selection);

struct IntegratorDesc {
  uint32_t maxDepth = 64;
  uint32_t rouletteStartDepth = 8;
  double clamp = 0;  // 0 = off
  // How traversals flatten cubic curves (unused for linear ones).
  CurveFlattening curveFlattening;
  uint32_t hairExplicitLobes = 3;  // pMax of the hair BSDF, [1, 4]
  LightStrategy lightStrategy = LightStrategy::Mis;
  LightSelection lightSelection = LightSelection::Uniform;
  // Whether next-event estimation samples a constant (map-less)
  // environment. Off, BSDF sampling alone reaches it (with MIS weight 1):
  // for a uniform radiance that is the better of the two strategies, and it
  // leaves every light sample to the lights that need one (docs/renderer.md).
  // Light sampling alone (lightStrategy LightOnly) samples it regardless.
  bool sampleConstantEnvironment = false;
};

enum class LightType { Directional, Sphere, Environment };

// The most radiance or irradiance (per channel) a light may have, and the
// most an environment map's scale times its texels may give: float's
// largest value, 3.4e38, divided by what a path multiplies emission by
// (light selection and sampling pdfs, BSDF weights, up to 1e11 together)
// and by the 2^24 samples a pixel's sum may add, with room to spare.
constexpr double kMaxEmission = 1e20;
// The largest |coordinate| of a point the scene places (the camera's eye
// and target, a sphere's centre): float's 3.4e38 holds the squared
// distance between two such points (4e36) 85 times over.
constexpr double kMaxCoordinate = 1e18;

struct LightDesc {
  std::string where;  // "FILE: lights[i]", for messages about the light's data
  LightType type = LightType::Environment;
  glm::dvec3 direction{0, 1, 0};  // directional: unit, towards the light
  glm::dvec3 irradiance{1};       // directional
  double angularDiameterDeg = 0;  // directional: 0 = delta
  glm::dvec3 center{0};           // sphere
  double radius = 1;              // sphere
  glm::dvec3 radiance{1};         // sphere, environment; a map's scale
  std::string mapFile;            // environment: an equirectangular EXR or Radiance HDR, resolved; empty = constant
  glm::dmat3 mapRotation{1};      // environment map: takes the map's directions to the world's
};

enum class MaterialType { Hair, Diffuse };

struct MaterialDesc {
  std::string name;
  MaterialType type = MaterialType::Hair;
  double eta = 1.55;
  double betaM = 0.3;
  double betaN = 0.3;
  double alphaDeg = 2;
  glm::dvec3 sigmaA{0};       // hair, from sigma_a, melanin or color
  bool useStrandColor = false;
  // principled_hair: Blender's inputs, converted per strand (its random
  // value varies colour and roughness); the fields above hold the
  // conversion at random = 0.5, where neither varies, less lobe R's own
  // roughness (coat), which only the conversion has.
  std::optional<PrincipledHair> principled;
  glm::dvec3 reflectance{0.5};  // diffuse
};

enum class ObjectType { Hair, Sphere, Mesh };
enum class HairGenerator { FurBall, Straight, Curly, Groom };

struct ObjectDesc {
  ObjectType type = ObjectType::Hair;
  std::string where;  // "objects[i]", for messages about the object's data
  std::string file;   // hair or mesh file, resolved against the scene's directory; empty if generated
  HairGenerator generator = HairGenerator::FurBall;
  HairGeneratorParams generatorParams;
  GroomParams groom;          // generator "groom"; its scalp mesh is read from scalpMeshFile when set
  std::string scalpMeshFile;  // resolved
  glm::dmat4 transform{1};
  double radiusScale = 1;
  double radiusOverride = 0;  // > 0: every point's radius
  CurveMode curveMode = CurveMode::Linear;  // hair; the same for every hair object
  double maxSegmentLengthRadii = 0;         // hair, linear: > 0 splits longer segments (splitLongSegments)
  glm::dvec3 center{0};       // sphere
  double radius = 1;          // sphere
  uint32_t material = 0;      // index into Scene::materials
};

// The host memory a scene's geometry may plan (host/render/host_memory_plan.h)
// unless the command raises it (hairvk render --max-host-memory).
constexpr uint64_t kDefaultHostMemoryLimit = uint64_t(8) << 30;
// How a refusal over the limit ends: every command that plans host memory
// has the option.
constexpr const char* kHostMemoryLimitRemedy = "--max-host-memory GIB raises it";

struct Scene {
  std::string path;
  // What renders but likely not as meant ("FILE: the scene has no light: ..."),
  // for the commands to print.
  std::vector<std::string> warnings;
  // Building the render scene refuses a plan over this many bytes.
  uint64_t hostMemoryLimit = kDefaultHostMemoryLimit;
  // The GPU renderer's path pool when the scene renders on the GPU, whose
  // downloads the plan then counts (GpuRendererSettings::poolSize); 0 for
  // the CPU renderer, which makes none.
  uint32_t gpuPathPool = 0;
  CameraDesc camera;
  FilmDesc film;
  IntegratorDesc integrator;
  std::vector<LightDesc> lights;
  std::vector<MaterialDesc> materials;
  std::vector<ObjectDesc> objects;
};

// Throws InputError "<file>: <json path>: expected ..." for a missing or
// malformed file, a field of the wrong type or outside its range, an
// unknown field (with the nearest known one: "did you mean") or a reference
// to a material that is not there. Every problem of the file is found: the
// message has one line per problem (at most 50, then a count). JSON comments
// (// and /* */) are allowed.
Scene loadScene(const std::string& path);

// The same for a scene file's text already in memory; `path` is the file
// named in messages, and relative file names resolve against its directory.
Scene parseScene(std::string_view text, const std::string& path);

}  // namespace hairvk
