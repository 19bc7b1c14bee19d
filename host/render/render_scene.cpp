#include "render/render_scene.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include <glm/gtc/quaternion.hpp>

#include "errors.h"
#include "io/hair_file.h"
#include "io/hdr_file.h"
#include "io/pbrt_curves.h"
#include "shading/hair_params.h"
#include "io/obj_file.h"
#include "render/host_memory_plan.h"
#include "math/render_math.h"

namespace hairvk {

namespace {

glm::vec3 transformPoint(const glm::dmat4& m, glm::dvec3 p) { return glm::vec3(m * glm::dvec4(p, 1)); }

// Radii scale with the transform's mean linear scale, cbrt|det|.
double radiusScaleOf(const glm::dmat4& m) { return std::cbrt(std::abs(glm::determinant(glm::dmat3(m)))); }

// A problem inside a file the scene names, with the field that names it
// first: "scene.json: objects[0].file: model.hair: truncated header".
template <class Load>
auto loadNamedFile(const std::string& field, Load load) {
  try {
    return load();
  } catch (const InputError& e) {
    throw InputError(field + ": " + e.what());
  }
}

}  // namespace

HairModel loadHairObject(const ObjectDesc& object, const PbrtIncludeCheck& beforeInclude) {
  if (!object.file.empty() && std::filesystem::path(object.file).extension() == ".pbrt") {
    PbrtCurves curves =
        loadNamedFile(object.where + ".file", [&] { return loadPbrtCurves(object.file, beforeInclude); });
    if (!curves.skipped.empty()) {
      std::string list;
      for (const std::string& s : curves.skipped) list += (list.empty() ? "" : ", ") + s;
      std::fprintf(stderr, "hairvk: warning: %s: skipped what hairvk does not read: %s\n", object.file.c_str(),
                   list.c_str());
    }
    return std::move(curves.model);
  }
  if (!object.file.empty()) return loadNamedFile(object.where + ".file", [&] { return loadHairFile(object.file); });
  switch (object.generator) {
    case HairGenerator::FurBall: return generateFurBall(object.generatorParams);
    case HairGenerator::Straight: return generateStraightHair(object.generatorParams);
    case HairGenerator::Curly: return generateCurlyHair(object.generatorParams);
    case HairGenerator::Groom: {
      GroomParams groom = object.groom;
      if (!object.scalpMeshFile.empty()) {
        TriangleMesh scalp =
            loadNamedFile(object.where + ".generator.scalp.mesh", [&] { return loadObjFile(object.scalpMeshFile); });
        groom.mesh.positions = std::move(scalp.positions);
        groom.mesh.triangles = std::move(scalp.triangles);
      }
      try {
        return generateGroom(groom);
      } catch (const InputError& e) {
        throw InputError(object.where + ".generator: " + e.what());
      }
    }
  }
  return {};
}

namespace {

MaterialRecord materialRecord(const MaterialDesc& m) {
  MaterialRecord r{};
  if (m.type == MaterialType::Diffuse) {
    r.type = f32::MATERIAL_DIFFUSE;
    r.color = glm::vec3(m.reflectance);
    return r;
  }
  r.type = f32::MATERIAL_HAIR;
  r.eta = float(m.eta);
  r.betaM = float(m.betaM);
  r.betaN = float(m.betaN);
  r.betaR = float(m.principled ? chiangFromPrincipled(*m.principled, 0.5).betaR : m.betaM);
  r.alpha = float(glm::radians(m.alphaDeg));
  r.color = glm::vec3(m.sigmaA);
  return r;
}

// The record of a principled_hair strand whose roughness the random value
// varies: the material's own when it matches, else the last one appended
// when that does (a fixed random value), else a new one.
uint32_t strandMaterialIndex(std::vector<MaterialRecord>& materials, uint32_t base, const ChiangHair& strand) {
  MaterialRecord r = materials[base];
  r.betaM = float(strand.betaM);
  r.betaN = float(strand.betaN);
  r.betaR = float(strand.betaR);
  auto same = [&](const MaterialRecord& m) { return m.betaM == r.betaM && m.betaN == r.betaN && m.betaR == r.betaR; };
  if (same(materials[base])) return base;
  if (materials.size() > base + 1 && same(materials.back())) return uint32_t(materials.size() - 1);
  materials.push_back(r);
  return uint32_t(materials.size() - 1);
}

// Counts of renderSceneBuildCounts.
std::atomic<uint64_t> gGeometryBuilds{0}, gHostBvhBuilds{0}, gEnvironmentMapReads{0};

void addHair(HairModel& merged, RenderGeometry& out, uint32_t objectIndex, const ObjectDesc& object,
             HostMemoryPlan& plan, uint64_t hostMemoryLimit) {
  HairModel model = loadHairObject(object, [&](const std::string& path, uint64_t bytes) {
    addToHostMemoryPlan(plan, pbrtIncludeItem(object, path, bytes), hostMemoryLimit);
  });
  // To world space first: the split compares lengths with the final radii.
  const double radiusScale = object.radiusScale * radiusScaleOf(object.transform);
  for (size_t i = 0; i < model.points.size(); ++i) {
    model.points[i] = transformPoint(object.transform, glm::dvec3(model.points[i]));
    model.radii[i] = float(object.radiusOverride > 0 ? object.radiusOverride : model.radii[i] * radiusScale);
  }
  if (object.maxSegmentLengthRadii > 0) {
    addToHostMemoryPlan(plan, splitSegmentsItem(object, model), hostMemoryLimit);
    model = splitLongSegments(model, object.maxSegmentLengthRadii);
  }
  const uint32_t pointBase = uint32_t(merged.points.size());
  if (merged.strandFirstPoint.empty()) merged.strandFirstPoint.push_back(0);
  merged.points.insert(merged.points.end(), model.points.begin(), model.points.end());
  merged.radii.insert(merged.radii.end(), model.radii.begin(), model.radii.end());
  HairObjectStrands strands;
  strands.object = objectIndex;
  strands.strandColor = model.strandColor;
  for (size_t strand = 0; strand < model.strandCount(); ++strand) {
    merged.strandFirstPoint.push_back(pointBase + model.strandFirstPoint[strand + 1]);
    strands.strandSegments.push_back(model.strandFirstPoint[strand + 1] - model.strandFirstPoint[strand] - 1);
  }
  out.hairObjects.push_back(std::move(strands));
}

// One record per segment of `strands`, with the absorption of the object's
// material (or of each strand's colour).
void addHairShading(RenderShading& out, const Scene& scene, const HairObjectStrands& strands) {
  if (strands.object >= scene.objects.size() || scene.objects[strands.object].type != ObjectType::Hair)
    throw std::invalid_argument("buildRenderShading: the geometry was not built from this scene's objects");
  const ObjectDesc& object = scene.objects[strands.object];
  const MaterialDesc& material = scene.materials[object.material];
  if (material.useStrandColor && strands.strandColor.empty())
    throw InputError(object.where + ": material \"" + material.name +
                     "\" has use_strand_color but the hair has no strand colours");
  for (size_t strand = 0; strand < strands.strandSegments.size(); ++strand) {
    glm::dvec3 sigmaA = material.sigmaA;
    uint32_t materialIndex = object.material;
    if (material.principled) {
      // Cycles' curve random: the curve's index within its object.
      const double random = material.principled->random.value_or(curveRandom(uint32_t(strand)));
      const ChiangHair converted = chiangFromPrincipled(*material.principled, random);
      sigmaA = converted.sigmaA;
      materialIndex = strandMaterialIndex(out.materials, object.material, converted);
    } else if (material.useStrandColor) {
      // The colour inversion needs reflectances in (0, 1]; .hair colours may be 0.
      glm::dvec3 color = glm::clamp(glm::dvec3(strands.strandColor[strand]), glm::dvec3(1e-3), glm::dvec3(1));
      sigmaA = sigmaAFromSource(AbsorptionSource::Color, color, material.betaN, object.where + ": strand colour");
    }
    out.hairShading.insert(out.hairShading.end(), strands.strandSegments[strand],
                           HairShadingRecord{glm::vec3(sigmaA), materialIndex});
  }
}

void addMesh(RenderGeometry& out, const ObjectDesc& object) {
  TriangleMesh mesh = loadNamedFile(object.where + ".file", [&] { return loadObjFile(object.file); });
  for (const glm::uvec3& tri : mesh.triangles) {
    TriangleRecord r{};
    r.p0 = transformPoint(object.transform, mesh.positions[tri.x]);
    r.p1 = transformPoint(object.transform, mesh.positions[tri.y]);
    r.p2 = transformPoint(object.transform, mesh.positions[tri.z]);
    r.material = object.material;
    out.triangles.push_back(r);
  }
}

// The light's map, its texels finite and, times the light's scale, within
// the float renderer's limit for light (kMaxEmission).
RgbImage loadEnvironmentImage(const LightDesc& light) {
  ++gEnvironmentMapReads;
  return loadNamedFile(light.where + ".map", [&] {
    const std::string& path = light.mapFile;
    RgbImage image = std::filesystem::path(path).extension() == ".hdr" ? readHdr(path) : readExr(path).image;
    const double scale = std::max({light.radiance.x, light.radiance.y, light.radiance.z});
    for (size_t i = 0; i < image.pixels.size(); ++i) {
      const glm::vec3 t = image.pixels[i];
      const std::string texel =
          "environment map texel (" + std::to_string(i % image.width) + ", " + std::to_string(i / image.width) + ")";
      if (!(std::isfinite(t.x) && std::isfinite(t.y) && std::isfinite(t.z))) throw InputError(path + ": " + texel + " is not finite");
      const double radiance = scale * std::max({double(t.x), double(t.y), double(t.z)});
      if (radiance > kMaxEmission) {
        char value[96];
        std::snprintf(value, sizeof value, " of %g times the scale %g is %g, more than %g", std::max({t.x, t.y, t.z}),
                      scale, radiance, kMaxEmission);
        throw InputError(path + ": " + texel + value + ", the float renderer's limit for light");
      }
    }
    return image;
  });
}

}  // namespace

EnvironmentMap buildEnvironmentMap(const RgbImage& image) {
  EnvironmentMap map;
  const uint32_t w = image.width, h = image.height;
  std::vector<double> rowWeight(h, 0.0);
  std::vector<double> columnCdf(size_t(h) * (w + 1), 0.0);
  for (uint32_t row = 0; row < h; ++row) {
    double sum = 0;
    for (uint32_t column = 0; column < w; ++column) {
      columnCdf[size_t(row) * (w + 1) + column] = sum;
      sum += f64::environmentTexelSamplingWeight(glm::dvec3(image.pixels[size_t(row) * w + column]), row, h);
    }
    columnCdf[size_t(row) * (w + 1) + w] = sum;
    rowWeight[row] = sum;
  }
  double total = 0;
  for (double weight : rowWeight) total += weight;
  if (!(total > 0)) return map;
  map.width = w;
  map.height = h;
  // Reserved: growing by doubling would hold 1.5 times the texels at once,
  // past what the host memory plan counts (kHostBytesPerMapTexelBuilt).
  map.texels.reserve(image.pixels.size());
  for (const glm::vec3& texel : image.pixels) map.texels.emplace_back(glm::max(texel, glm::vec3(0)), 0.0f);
  // Each texel spans (pi / h) (2 pi / w) in (theta, phi); the weights carry sin theta.
  map.integratedLuminance = total * 2 * M_PI * M_PI / (double(w) * h);
  map.rowCdf.resize(h + 1);
  double running = 0;
  for (uint32_t row = 0; row < h; ++row) {
    map.rowCdf[row] = float(running / total);
    running += rowWeight[row];
  }
  map.rowCdf[h] = 1;
  map.columnCdf.resize(columnCdf.size());
  for (uint32_t row = 0; row < h; ++row) {
    for (uint32_t i = 0; i <= w; ++i) {
      const size_t at = size_t(row) * (w + 1) + i;
      // A dark row is never chosen; give it a uniform CDF all the same.
      map.columnCdf[at] = rowWeight[row] > 0 ? float(columnCdf[at] / rowWeight[row]) : float(i) / float(w);
    }
    map.columnCdf[size_t(row) * (w + 1) + w] = 1;
  }
  return map;
}

glm::vec4 environmentMapRotationRecord(const glm::dmat3& mapToWorld) {
  // The record turns world directions into the map's: the inverse, the transpose.
  const glm::dquat worldToMap = glm::normalize(glm::quat_cast(glm::transpose(mapToWorld)));
  return glm::vec4(float(worldToMap.x), float(worldToMap.y), float(worldToMap.z), float(worldToMap.w));
}

LightRecord directionalLightRecord(const LightDesc& light) {
  LightRecord r{};
  r.type = f32::LIGHT_DIRECTIONAL;
  r.direction = glm::vec3(light.direction);
  const double halfAngle = 0.5 * glm::radians(light.angularDiameterDeg);
  // 1 - cos = 2 sin^2(theta / 2), exact for the sun's small cone.
  r.oneMinusCosMax = float(2 * std::pow(std::sin(0.5 * halfAngle), 2));
  r.radiance = halfAngle > 0 ? glm::vec3(light.irradiance / (M_PI * std::pow(std::sin(halfAngle), 2)))
                             : glm::vec3(light.irradiance);
  return r;
}

namespace {

// The radius of a sphere about the centre of the bounds of the scene's
// geometry (hair, meshes, spheres that are not lights); 1 without any.
double sceneBoundingRadius(const RenderGeometry& geometry, const RenderShading& shading) {
  glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  auto add = [&](glm::dvec3 p, double r) {
    lo = glm::min(lo, p - r);
    hi = glm::max(hi, p + r);
  };
  for (const glm::vec4& p : geometry.hairCurves.pointRadius) add(glm::dvec3(p), p.w);
  for (const SphereRecord& s : shading.spheres)
    if (s.light == f32::NO_LIGHT) add(glm::dvec3(s.center), s.radius);
  for (const TriangleRecord& t : geometry.triangles) {
    add(glm::dvec3(t.p0), 0);
    add(glm::dvec3(t.p1), 0);
    add(glm::dvec3(t.p2), 0);
  }
  const double radius = 0.5 * glm::length(hi - lo);
  return lo.x <= hi.x && radius > 0 && std::isfinite(radius) ? radius : 1.0;
}

// An estimate of the power (luminance) the scene receives from a light:
// lights at infinity by their irradiance (a sun's; the environment's
// radiance integrated over directions) over the scene's cross-section
// pi R^2, a sphere light by the power it emits, 4 pi^2 r^2 L.
double lightPowerEstimate(const LightDesc& light, const RenderShading& shading, double crossSection) {
  if (light.type == LightType::Directional) return f64::luminance(light.irradiance) * crossSection;
  if (light.type == LightType::Sphere) return 4 * M_PI * M_PI * light.radius * light.radius * f64::luminance(light.radiance);
  const double integrated = light.mapFile.empty() ? 4 * M_PI : shading.environment.integratedLuminance;
  return f64::luminance(light.radiance) * integrated * crossSection;
}

// Whether next-event estimation leaves `light` to BSDF sampling
// (IntegratorDesc::sampleConstantEnvironment): a constant environment under
// MIS, unless the scene asks for it to be sampled.
bool leftToBsdfSampling(const LightDesc& light, const IntegratorDesc& integrator) {
  return light.type == LightType::Environment && light.mapFile.empty() && !integrator.sampleConstantEnvironment &&
         integrator.lightStrategy == LightStrategy::Mis;
}

// Next-event estimation's light choice (shaders/render/path_shade.glsl):
// every light with power equally likely, or in proportion to
// lightPowerEstimate (scene.integrator.lightSelection). A light without
// power is never chosen, unless no light has power, when all share evenly;
// a light left to BSDF sampling never is (probability 0 also makes the
// BSDF's MIS weight for it 1).
void assignLightSelection(RenderShading& out, const RenderGeometry& geometry, const Scene& scene) {
  const double radius = sceneBoundingRadius(geometry, out);
  std::vector<double> weight;
  std::vector<bool> sampled;
  double total = 0;
  for (const LightDesc& light : scene.lights) {
    double power = std::max(0.0, lightPowerEstimate(light, out, M_PI * radius * radius));
    if (!std::isfinite(power)) power = 0;
    sampled.push_back(!leftToBsdfSampling(light, scene.integrator));
    weight.push_back(!sampled.back()                                         ? 0.0
                     : scene.integrator.lightSelection == LightSelection::Power ? power
                     : power > 0                                              ? 1.0
                                                                              : 0.0);
    total += weight.back();
  }
  const size_t sampledCount = size_t(std::count(sampled.begin(), sampled.end(), true));
  double below = 0;
  for (size_t i = 0; i < out.lights.size(); ++i) {
    const double probability = total > 0 ? weight[i] / total : sampled[i] ? 1.0 / double(sampledCount) : 0.0;
    out.lights[i].selectionProbability = float(probability);
    out.lights[i].selectionCdf = float(below);
    below += probability;
  }
}

}  // namespace

RenderGeometry buildRenderGeometry(const Scene& scene) {
  ++gGeometryBuilds;
  // Before anything is loaded or generated.
  HostMemoryPlan plan = planHostMemory(scene);
  checkHostMemoryPlan(plan, scene.hostMemoryLimit);
  RenderGeometry out;
  HairModel merged;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const ObjectDesc& object = scene.objects[i];
    if (object.type == ObjectType::Hair) addHair(merged, out, uint32_t(i), object, plan, scene.hostMemoryLimit);
    else if (object.type == ObjectType::Mesh) addMesh(out, object);
  }
  const auto hair = std::find_if(scene.objects.begin(), scene.objects.end(),
                                 [](const ObjectDesc& o) { return o.type == ObjectType::Hair; });
  out.hairCurves = makeHairCurves(merged, hair == scene.objects.end() ? CurveMode::Linear : hair->curveMode);
  out.curveFlattening = scene.integrator.curveFlattening;
  if (hair != scene.objects.end()) {
    // The split the host BVH will make (LazyBvh), planned exactly before it is built.
    const BvhView curves = curveView(out.hairCurves);
    addToHostMemoryPlan(plan,
                        bvhReferencesItem(hair->where, curves.segmentCount, bvhReferenceCount(curves, kSplitLeafPieces)),
                        scene.hostMemoryLimit);
  }
  return out;
}

RenderShading buildRenderShading(const Scene& scene, const RenderGeometry& geometry, const RenderShading* previous) {
  RenderShading out;
  for (const MaterialDesc& m : scene.materials) out.materials.push_back(materialRecord(m));
  for (const HairObjectStrands& strands : geometry.hairObjects) addHairShading(out, scene, strands);
  for (const ObjectDesc& object : scene.objects) {
    if (object.type != ObjectType::Sphere) continue;
    SphereRecord s{};
    s.center = glm::vec3(object.center);
    s.radius = float(object.radius);
    s.material = object.material;
    s.light = f32::NO_LIGHT;
    out.spheres.push_back(s);
  }
  for (const LightDesc& light : scene.lights) {
    LightRecord r{};
    if (light.type == LightType::Directional) {
      r = directionalLightRecord(light);
    } else if (light.type == LightType::Environment) {
      r.type = light.mapFile.empty() ? f32::LIGHT_ENVIRONMENT : f32::LIGHT_ENVIRONMENT_MAP;
      r.radiance = glm::vec3(light.radiance);
      r.mapRotation = environmentMapRotationRecord(light.mapRotation);
      if (!light.mapFile.empty()) {
        // Not a conditional expression: its result, a copy of whichever
        // branch, held the new map's texels twice (found by the host memory
        // plan's measured-peak test).
        if (previous && previous->environmentFile == light.mapFile)
          out.environment = previous->environment;
        else
          out.environment = buildEnvironmentMap(loadEnvironmentImage(light));
        out.environmentFile = light.mapFile;
      }
    } else {
      r.type = f32::LIGHT_SPHERE;
      r.radiance = glm::vec3(light.radiance);
      r.center = glm::vec3(light.center);
      r.radius = float(light.radius);
      SphereRecord s{};
      s.center = r.center;
      s.radius = r.radius;
      s.light = uint32_t(out.lights.size());
      out.spheres.push_back(s);
    }
    out.lights.push_back(r);
  }
  assignLightSelection(out, geometry, scene);
  return out;
}

RenderScene buildRenderScene(const Scene& scene) {
  RenderScene out;
  out.geometry = buildRenderGeometry(scene);
  out.shading = buildRenderShading(scene, out.geometry);
  return out;
}

RenderSceneBuildCounts renderSceneBuildCounts() {
  return {gGeometryBuilds.load(), gHostBvhBuilds.load(), gEnvironmentMapReads.load()};
}

LazyBvh::LazyBvh(const LazyBvh& other) {
  const std::lock_guard<std::mutex> lock(other.mutex_);
  bvh_ = other.bvh_;
}

LazyBvh& LazyBvh::operator=(const LazyBvh& other) {
  if (this == &other) return *this;
  std::scoped_lock lock(mutex_, other.mutex_);
  bvh_ = other.bvh_;
  return *this;
}

const Bvh& LazyBvh::get(const HairCurves& curves) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!bvh_) {
    ++gHostBvhBuilds;
    bvh_ = buildLbvh(curveView(curves), kSplitLeafPieces);
  }
  return *bvh_;
}

namespace {

template <class T>
uint64_t bytesOf(const std::vector<T>& values) {
  return values.size() * sizeof(T);
}

}  // namespace

uint64_t RenderScene::recordBytes() const {
  const RenderGeometry& g = geometry;
  const RenderShading& s = shading;
  return bytesOf(g.hairCurves.pointRadius) + bytesOf(g.hairCurves.segmentFirstPoint) + bytesOf(g.hostBvh().nodes) +
         bytesOf(s.hairShading) + bytesOf(s.spheres) + bytesOf(g.triangles) + bytesOf(s.lights) +
         bytesOf(s.materials) + bytesOf(s.environment.texels) + bytesOf(s.environment.rowCdf) +
         bytesOf(s.environment.columnCdf);
}

RenderSceneView RenderScene::view() const {
  const RenderGeometry& g = geometry;
  const RenderShading& s = shading;
  RenderSceneView v{};
  v.hair = makeBvhView(g.hostBvh(), curveView(g.hairCurves, g.curveFlattening));
  v.hairShading = s.hairShading.data();
  v.sphereCount = uint32_t(s.spheres.size());
  v.spheres = s.spheres.data();
  v.triangleCount = uint32_t(g.triangles.size());
  v.triangles = g.triangles.data();
  v.lightCount = uint32_t(s.lights.size());
  v.lights = s.lights.data();
  v.materials = s.materials.data();
  v.environmentWidth = s.environment.width;
  v.environmentHeight = s.environment.height;
  v.environmentTexels = s.environment.texels.data();
  v.environmentRowCdf = s.environment.rowCdf.data();
  v.environmentColumnCdf = s.environment.columnCdf.data();
  return v;
}

}  // namespace hairvk
