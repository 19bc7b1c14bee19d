// A loaded scene turned into the flat records the shared path tracer reads
// (render/scene_records.h): hair of every object merged and transformed to
// world space under one LBVH, spheres, triangles, lights and materials.
#pragma once

#include <vector>

#include "geometry/cubic_curves.h"
#include "geometry/lbvh.h"
#include "io/image_io.h"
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
};

// Texel weights luminance * sin(theta at the row's centre), summed in
// double; negative texels count as 0, texels must be finite. A map without
// light gets width 0 (it emits nothing).
EnvironmentMap buildEnvironmentMap(const RgbImage& image);

struct RenderScene {
  // Hair of every object, in the scene's curve mode (one for all hair).
  HairCurves hairCurves{CurveMode::Linear, {}, {}};
  CurveFlattening curveFlattening;
  Bvh hairBvh;
  std::vector<HairShadingRecord> hairShading;  // one per segment
  std::vector<SphereRecord> spheres;           // objects, then sphere lights
  std::vector<TriangleRecord> triangles;
  std::vector<LightRecord> lights;
  std::vector<MaterialRecord> materials;
  EnvironmentMap environment;

  RenderSceneView view() const;
  // Bytes of the records the renderers read (curves, BVH, shading, lights, ...).
  uint64_t recordBytes() const;
};

// Loads the hair and mesh files and runs the generators. Throws InputError
// for bad files or a use_strand_color material on hair without colours.
RenderScene buildRenderScene(const Scene& scene);

// The radiance of a directional light: its irradiance for a delta light,
// else E / (pi sin^2 theta_max), the uniform radiance over its cone whose
// irradiance at normal incidence is E.
LightRecord directionalLightRecord(const LightDesc& light);

}  // namespace hairvk
