#include "render/render_scene.h"

#include <algorithm>
#include <cmath>

#include "errors.h"
#include "io/hair_file.h"
#include "shading/hair_params.h"
#include "io/obj_file.h"
#include "math/render_math.h"

namespace hairvk {

namespace {

glm::vec3 transformPoint(const glm::dmat4& m, glm::dvec3 p) { return glm::vec3(m * glm::dvec4(p, 1)); }

// Radii scale with the transform's mean linear scale, cbrt|det|.
double radiusScaleOf(const glm::dmat4& m) { return std::cbrt(std::abs(glm::determinant(glm::dmat3(m)))); }

HairModel loadHairObject(const ObjectDesc& object) {
  if (!object.file.empty()) return loadHairFile(object.file);
  switch (object.generator) {
    case HairGenerator::FurBall: return generateFurBall(object.generatorParams);
    case HairGenerator::Straight: return generateStraightHair(object.generatorParams);
    case HairGenerator::Curly: return generateCurlyHair(object.generatorParams);
  }
  return {};
}

void addHair(HairModel& merged, std::vector<HairShadingRecord>& shading, const Scene& scene,
             const ObjectDesc& object) {
  HairModel model = loadHairObject(object);
  const MaterialDesc& material = scene.materials[object.material];
  if (material.useStrandColor && model.strandColor.empty())
    throw InputError(object.where + ": material \"" + material.name +
                     "\" has use_strand_color but the hair has no strand colours");
  // To world space first: the split compares lengths with the final radii.
  const double radiusScale = object.radiusScale * radiusScaleOf(object.transform);
  for (size_t i = 0; i < model.points.size(); ++i) {
    model.points[i] = transformPoint(object.transform, glm::dvec3(model.points[i]));
    model.radii[i] = float(object.radiusOverride > 0 ? object.radiusOverride : model.radii[i] * radiusScale);
  }
  if (object.maxSegmentLengthRadii > 0) model = splitLongSegments(model, object.maxSegmentLengthRadii);
  const uint32_t pointBase = uint32_t(merged.points.size());
  if (merged.strandFirstPoint.empty()) merged.strandFirstPoint.push_back(0);
  merged.points.insert(merged.points.end(), model.points.begin(), model.points.end());
  merged.radii.insert(merged.radii.end(), model.radii.begin(), model.radii.end());
  for (size_t strand = 0; strand < model.strandCount(); ++strand) {
    merged.strandFirstPoint.push_back(pointBase + model.strandFirstPoint[strand + 1]);
    glm::dvec3 sigmaA = material.sigmaA;
    if (material.useStrandColor) {
      // The colour inversion needs reflectances in (0, 1]; .hair colours may be 0.
      glm::dvec3 color = glm::clamp(glm::dvec3(model.strandColor[strand]), glm::dvec3(1e-3), glm::dvec3(1));
      sigmaA = sigmaAFromSource(AbsorptionSource::Color, color, material.betaN, object.where + ": strand colour");
    }
    const size_t segments = model.strandFirstPoint[strand + 1] - model.strandFirstPoint[strand] - 1;
    for (size_t k = 0; k < segments; ++k) shading.push_back(HairShadingRecord{glm::vec3(sigmaA), object.material});
  }
}

void addMesh(RenderScene& out, const ObjectDesc& object) {
  TriangleMesh mesh = loadObjFile(object.file);
  for (const glm::uvec3& tri : mesh.triangles) {
    TriangleRecord r{};
    r.p0 = transformPoint(object.transform, mesh.positions[tri.x]);
    r.p1 = transformPoint(object.transform, mesh.positions[tri.y]);
    r.p2 = transformPoint(object.transform, mesh.positions[tri.z]);
    r.material = object.material;
    out.triangles.push_back(r);
  }
}

RgbImage loadEnvironmentImage(const std::string& path) {
  RgbImage image = readExr(path).image;
  for (size_t i = 0; i < image.pixels.size(); ++i)
    if (!(std::isfinite(image.pixels[i].x) && std::isfinite(image.pixels[i].y) && std::isfinite(image.pixels[i].z)))
      throw InputError(path + ": environment map texel (" + std::to_string(i % image.width) + ", " +
                       std::to_string(i / image.width) + ") is not finite");
  return image;
}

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
  r.alpha = float(glm::radians(m.alphaDeg));
  r.color = glm::vec3(m.sigmaA);
  return r;
}

}  // namespace

EnvironmentMap buildEnvironmentMap(const RgbImage& image) {
  EnvironmentMap map;
  const uint32_t w = image.width, h = image.height;
  std::vector<double> rowWeight(h, 0.0);
  std::vector<double> columnCdf(size_t(h) * (w + 1), 0.0);
  for (uint32_t row = 0; row < h; ++row) {
    const double sinTheta = std::sin((row + 0.5) / h * M_PI);
    double sum = 0;
    for (uint32_t column = 0; column < w; ++column) {
      const glm::dvec3 texel = glm::max(glm::dvec3(image.pixels[size_t(row) * w + column]), glm::dvec3(0));
      columnCdf[size_t(row) * (w + 1) + column] = sum;
      sum += f64::luminance(texel) * sinTheta;
    }
    columnCdf[size_t(row) * (w + 1) + w] = sum;
    rowWeight[row] = sum;
  }
  double total = 0;
  for (double weight : rowWeight) total += weight;
  if (!(total > 0)) return map;
  map.width = w;
  map.height = h;
  for (const glm::vec3& texel : image.pixels) map.texels.emplace_back(glm::max(texel, glm::vec3(0)), 0.0f);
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

RenderScene buildRenderScene(const Scene& scene) {
  RenderScene out;
  HairModel merged;
  for (const MaterialDesc& m : scene.materials) out.materials.push_back(materialRecord(m));
  for (const ObjectDesc& object : scene.objects) {
    if (object.type == ObjectType::Hair) {
      addHair(merged, out.hairShading, scene, object);
    } else if (object.type == ObjectType::Mesh) {
      addMesh(out, object);
    } else {
      SphereRecord s{};
      s.center = glm::vec3(object.center);
      s.radius = float(object.radius);
      s.material = object.material;
      s.light = f32::NO_LIGHT;
      out.spheres.push_back(s);
    }
  }
  for (const LightDesc& light : scene.lights) {
    LightRecord r{};
    if (light.type == LightType::Directional) {
      r = directionalLightRecord(light);
    } else if (light.type == LightType::Environment) {
      r.type = light.mapFile.empty() ? f32::LIGHT_ENVIRONMENT : f32::LIGHT_ENVIRONMENT_MAP;
      r.radiance = glm::vec3(light.radiance);
      if (!light.mapFile.empty()) out.environment = buildEnvironmentMap(loadEnvironmentImage(light.mapFile));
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
  const auto hair = std::find_if(scene.objects.begin(), scene.objects.end(),
                                 [](const ObjectDesc& o) { return o.type == ObjectType::Hair; });
  out.hairCurves = makeHairCurves(merged, hair == scene.objects.end() ? CurveMode::Linear : hair->curveMode);
  out.curveFlattening = scene.integrator.curveFlattening;
  out.hairBvh = buildLbvh(curveView(out.hairCurves));
  return out;
}

namespace {

template <class T>
uint64_t bytesOf(const std::vector<T>& values) {
  return values.size() * sizeof(T);
}

}  // namespace

uint64_t RenderScene::recordBytes() const {
  return bytesOf(hairCurves.pointRadius) + bytesOf(hairCurves.segmentFirstPoint) + bytesOf(hairBvh.nodes) +
         bytesOf(hairShading) + bytesOf(spheres) + bytesOf(triangles) + bytesOf(lights) + bytesOf(materials) +
         bytesOf(environment.texels) + bytesOf(environment.rowCdf) + bytesOf(environment.columnCdf);
}

RenderSceneView RenderScene::view() const {
  RenderSceneView v{};
  v.hair = makeBvhView(hairBvh, curveView(hairCurves, curveFlattening));
  v.hairShading = hairShading.data();
  v.sphereCount = uint32_t(spheres.size());
  v.spheres = spheres.data();
  v.triangleCount = uint32_t(triangles.size());
  v.triangles = triangles.data();
  v.lightCount = uint32_t(lights.size());
  v.lights = lights.data();
  v.materials = materials.data();
  v.environmentWidth = environment.width;
  v.environmentHeight = environment.height;
  v.environmentTexels = environment.texels.data();
  v.environmentRowCdf = environment.rowCdf.data();
  v.environmentColumnCdf = environment.columnCdf.data();
  return v;
}

}  // namespace hairvk
