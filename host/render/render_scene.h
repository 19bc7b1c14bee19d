// A loaded scene turned into the flat records the shared path tracer reads
// (math/scene_records.h), in two parts that change at different rates:
// - RenderGeometry: what the files and generators make (hair of every
//   object merged and transformed to world space as curves, mesh
//   triangles), built once; the host LBVH over the hair only when a CPU
//   renderer first asks for it (the GPU renderer builds its own on the
//   device).
// - RenderShading: materials, lights, the spheres, per-segment hair
//   absorption and the environment map's tables, rebuilt from the scene
//   description on a look-development edit without touching the geometry.
#pragma once

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "geometry/cubic_curves.h"
#include "geometry/lbvh.h"
#include "io/image_io.h"
#include "io/pbrt_curves.h"
#include "io/scene.h"
#include "math/scene_records.h"

namespace hairvk {

// An equirectangular environment map with its sampling CDFs
// (shaders/render/environment_map.glsl); width 0 for none.
struct EnvironmentMap {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<glm::vec4> texels;
  std::vector<float> rowCdf;
  std::vector<float> columnCdf;
  // Luminance integrated over the sphere of directions (before the light's scale).
  double integratedLuminance = 0;
};

// Texel weights luminance * sin(theta at the row's centre), summed in
// double; negative texels count as 0, texels must be finite. A map without
// light gets width 0 (it emits nothing).
EnvironmentMap buildEnvironmentMap(const RgbImage& image);

// The strands one hair object added to the merged curves, in order: what
// the per-segment absorption is computed from.
struct HairObjectStrands {
  uint32_t object = 0;                      // index into Scene::objects
  std::vector<uint32_t> strandSegments;     // segments of each strand (after splitting)
  std::vector<glm::vec3> strandColor;       // the file's colour of each strand, or empty
};

// The host LBVH of some curves over split references (kSplitLeafPieces, the
// GPU renderer's tree byte for byte), built on first use (thread-safe); a
// copy takes the built tree along, if any.
class LazyBvh {
 public:
  LazyBvh() = default;
  LazyBvh(const LazyBvh& other);
  LazyBvh& operator=(const LazyBvh& other);

  const Bvh& get(const HairCurves& curves) const;

 private:
  mutable std::mutex mutex_;
  mutable std::optional<Bvh> bvh_;
};

struct RenderGeometry {
  // Hair of every object, in the scene's curve mode (one for all hair).
  HairCurves hairCurves{CurveMode::Linear, {}, {}};
  CurveFlattening curveFlattening;
  std::vector<HairObjectStrands> hairObjects;
  std::vector<TriangleRecord> triangles;

  // The LBVH of hairCurves (LazyBvh), built at the first call; hairCurves
  // must not change after it.
  const Bvh& hostBvh() const { return hostBvh_.get(hairCurves); }

 private:
  LazyBvh hostBvh_;
};

struct RenderShading {
  std::vector<HairShadingRecord> hairShading;  // one per segment of the geometry's hair
  // Objects' spheres, then the sphere lights': a sphere light's centre is a
  // light parameter, and spheres need no acceleration structure.
  std::vector<SphereRecord> spheres;
  std::vector<LightRecord> lights;
  std::vector<MaterialRecord> materials;
  EnvironmentMap environment;
  std::string environmentFile;  // the EXR `environment` was built from; empty for none
};

struct RenderScene {
  RenderGeometry geometry;
  RenderShading shading;

  // For the CPU renderer: builds the host BVH if it is not built yet.
  RenderSceneView view() const;
  // Bytes of the records the CPU renderer reads (curves, BVH, shading,
  // lights, ...); builds the host BVH if it is not built yet.
  uint64_t recordBytes() const;
};

// Loads the hair and mesh files and runs the generators. Throws InputError
// for bad files.
RenderGeometry buildRenderGeometry(const Scene& scene);

// A hair object's strands as its file or generator gives them, in the
// object's own space (before its transform and radius scale).
// `beforeInclude` sees each file a pbrt file includes before it is read
// (loadPbrtCurves).
HairModel loadHairObject(const ObjectDesc& object, const PbrtIncludeCheck& beforeInclude = {});

// The shading of `scene` on `geometry` (built from a scene with the same
// objects; std::invalid_argument otherwise). The environment map's tables
// are taken from `previous` when it was built from the same map file, else
// the file is read. Throws InputError for a bad map file or a
// use_strand_color material on hair without colours.
RenderShading buildRenderShading(const Scene& scene, const RenderGeometry& geometry,
                                 const RenderShading* previous = nullptr);

// buildRenderGeometry, then buildRenderShading on it.
RenderScene buildRenderScene(const Scene& scene);

// How often this process has run the costly steps above (all threads), so
// tests can check that a shading edit runs none of them.
struct RenderSceneBuildCounts {
  uint64_t geometry = 0;          // buildRenderGeometry: file loads, generators, curves
  uint64_t hostBvh = 0;           // host LBVH builds
  uint64_t environmentMaps = 0;   // environment map files read
};
RenderSceneBuildCounts renderSceneBuildCounts();

// The radiance of a directional light: its irradiance for a delta light,
// else E / (pi sin^2 theta_max), the uniform radiance over its cone whose
// irradiance at normal incidence is E.
LightRecord directionalLightRecord(const LightDesc& light);
// LightRecord.mapRotation for an environment map whose directions the
// rotation takes to the world's (the identity gives exactly (0, 0, 0, 1)).
glm::vec4 environmentMapRotationRecord(const glm::dmat3& mapToWorld);

}  // namespace hairvk
