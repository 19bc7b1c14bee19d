// Scene files: a scene using every field loads with the values it gives;
// each kind of bad input is an InputError naming the file, the JSON path of
// the field and what was expected.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "errors.h"
#include "fuzz/hair_file_bytes.h"
#include "geometry/generators.h"
#include "io/image_io.h"
#include "io/obj_file.h"
#include "render/cpu_renderer.h"
#include "render/host_memory_plan.h"
#include "render/render_scene.h"
#include "io/scene.h"
#include "render_test_support.h"

namespace hairvk {
namespace {

using nlohmann::json;
using test::fs::path;

// A scene with one of every light, material and object kind.
json fullScene() {
  return json::parse(R"({
    "comment": "every field",
    "camera": {"look_at": {"eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0]}, "vfov_deg": 30,
               "resolution": [32, 16]},
    "film": {"output": "out.png", "spp": 4, "seed": 9, "sampler": "independent", "filter": {"type": "gaussian", "width": 2}},
    "integrator": {"max_depth": 12, "rr_start": 3, "clamp": 10, "hair_lobes": 2, "light_sampling": "light",
                   "light_selection": "power", "sample_constant_environment": true},
    "lights": [
      {"type": "environment", "radiance": [0.1, 0.2, 0.3]},
      {"type": "directional", "direction": [0, 2, 0], "irradiance": [3, 3, 3], "angular_diameter_deg": 0.53},
      {"type": "sphere", "center": [1, 2, 3], "radius": 0.5, "radiance": [4, 5, 6]}
    ],
    "materials": {
      "blond": {"type": "hair", "eta": 1.5, "beta_m": 0.2, "beta_n": 0.4, "alpha_deg": 3, "melanin": {"eumelanin": 0.3}},
      "red": {"type": "hair", "color": [0.8, 0.3, 0.2]},
      "clear": {"type": "hair", "sigma_a": [0, 0, 0]},
      "floor": {"type": "diffuse", "reflectance": [0.5, 0.5, 0.5]}
    },
    "objects": [
      {"type": "hair", "generator": {"type": "curly", "strands": 5, "points_per_strand": 4, "length": 0.5,
                                     "root_radius": 0.01, "tip_radius": 0.005, "randomness": 0.2, "seed": 3},
       "transform": {"translate": [0, 1, 0], "scale": 2, "rotate": {"axis": [0, 1, 0], "angle_deg": 90}},
       "curve_mode": "linear", "radius_scale": 1.5, "material": "blond"},
      {"type": "hair", "generator": {"type": "straight", "strands": 3}, "radius": 0.02, "material": "red"},
      {"type": "sphere", "center": [0, -2, 0], "radius": 1, "material": "floor"},
      {"type": "mesh", "file": "quad.obj", "transform": {"matrix": [1,0,0,0, 0,1,0,-1, 0,0,1,0, 0,0,0,1]},
       "material": "floor"}
    ]
  })");
}

const char* kQuadObj = "# a quad\nv -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nvn 0 1 0\nf 1//1 2//1 3//1 -1//1\n";

class SceneFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::freshTestDirectory();
    test::writeText(dir_ / "quad.obj", kQuadObj);
    test::writeText(dir_ / "fake.exr", "not an image");
  }

  std::string write(const json& scene) {
    std::string file = (dir_ / "scene.json").string();
    test::writeText(file, scene.dump(2));
    return file;
  }

  // The message of the InputError loading `scene` throws ("" if none).
  std::string errorOf(const json& scene) {
    std::string file = write(scene);
    try {
      buildRenderScene(loadScene(file));
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }

  path dir_;
};

TEST_F(SceneFileTest, EveryFieldLoadsWithItsValue) {
  const std::string file = write(fullScene());
  const Scene scene = loadScene(file);
  EXPECT_EQ(scene.camera.width, 32u);
  EXPECT_EQ(scene.camera.height, 16u);
  EXPECT_DOUBLE_EQ(scene.camera.vfovDeg, 30);
  EXPECT_EQ(scene.film.output, "out.png");
  EXPECT_EQ(scene.film.spp, 4u);
  EXPECT_EQ(scene.film.seed, 9u);
  EXPECT_EQ(scene.camera.sampling.sampler, SamplerKind::Independent);
  EXPECT_EQ(scene.camera.sampling.filter, PixelFilterKind::Gaussian);
  EXPECT_EQ(scene.camera.sampling.filterWidth, 2);
  EXPECT_EQ(scene.integrator.maxDepth, 12u);
  EXPECT_EQ(scene.integrator.rouletteStartDepth, 3u);
  EXPECT_DOUBLE_EQ(scene.integrator.clamp, 10);
  EXPECT_EQ(scene.integrator.hairExplicitLobes, 2u);
  EXPECT_EQ(scene.integrator.lightStrategy, LightStrategy::LightOnly);
  EXPECT_EQ(scene.integrator.lightSelection, LightSelection::Power);
  EXPECT_TRUE(scene.integrator.sampleConstantEnvironment);
  ASSERT_EQ(scene.lights.size(), 3u);
  EXPECT_EQ(scene.lights[1].direction, glm::dvec3(0, 1, 0));  // normalised
  EXPECT_DOUBLE_EQ(scene.lights[1].angularDiameterDeg, 0.53);
  ASSERT_EQ(scene.materials.size(), 4u);
  // Materials keep the file's order of names (nlohmann sorts keys): blond, clear, floor, red.
  EXPECT_EQ(scene.materials[0].name, "blond");
  EXPECT_NEAR(scene.materials[0].sigmaA.x, 0.3 * 0.419, 1e-12);
  EXPECT_DOUBLE_EQ(scene.materials[0].betaN, 0.4);
  EXPECT_EQ(scene.materials[1].sigmaA, glm::dvec3(0));
  EXPECT_EQ(scene.materials[2].type, MaterialType::Diffuse);
  EXPECT_GT(scene.materials[3].sigmaA.z, scene.materials[3].sigmaA.x);  // red hair absorbs blue most
  ASSERT_EQ(scene.objects.size(), 4u);
  EXPECT_EQ(scene.objects[0].curveMode, CurveMode::Linear);
  // translate * rotate(90 about y) * scale 2 maps +x to -2z, then up by 1.
  const glm::dvec4 x = scene.objects[0].transform * glm::dvec4(1, 0, 0, 1);
  EXPECT_NEAR(x.x, 0, 1e-12);
  EXPECT_NEAR(x.y, 1, 1e-12);
  EXPECT_NEAR(x.z, -2, 1e-12);
  EXPECT_EQ(scene.objects[0].generatorParams.strandCount, 5u);
  EXPECT_DOUBLE_EQ(scene.objects[1].radiusOverride, 0.02);
  EXPECT_NEAR(scene.objects[3].transform[3][1], -1, 0);  // row-major matrix: translation in the last column

  const RenderScene render = buildRenderScene(scene);
  EXPECT_EQ(render.geometry.triangles.size(), 2u);                // the quad as a fan
  EXPECT_EQ(render.shading.spheres.size(), 2u);                  // the object, then the sphere light
  EXPECT_EQ(render.shading.spheres[1].light, 2u);
  EXPECT_EQ(render.shading.hairShading.size(), 5u * 3 + 3u * 15);  // curly 5 x 3 segments, straight 3 x 15 (default 16 points)
  EXPECT_FLOAT_EQ(render.geometry.triangles[0].p0.y, -1);
  // Radii: curly root 0.01 x radius_scale 1.5 x transform scale 2.
  EXPECT_NEAR(render.geometry.hairCurves.pointRadius[0].w, 0.03, 1e-6);
  EXPECT_FLOAT_EQ(render.geometry.hairCurves.pointRadius.back().w, 0.02f);
  // The sun: L = E / (pi sin^2(theta)), theta = half of 0.53 degrees.
  const double theta = 0.5 * 0.53 * M_PI / 180;
  EXPECT_NEAR(render.shading.lights[1].radiance.x / (3 / (M_PI * std::pow(std::sin(theta), 2))), 1, 1e-6);
  EXPECT_NEAR(render.shading.lights[1].oneMinusCosMax / (1 - std::cos(theta)), 1, 1e-6);
}

TEST_F(SceneFileTest, MinimalSceneHasTheDocumentedDefaults) {
  const Scene scene = loadScene(write(json::parse(R"({"camera": {"look_at": {"eye": [0, 0, 1], "target": [0, 0, 0], "up": [0, 1, 0]}}})")));
  EXPECT_EQ(scene.camera.width, 64u);
  EXPECT_DOUBLE_EQ(scene.camera.vfovDeg, 40);
  EXPECT_EQ(scene.film.output, "render.exr");
  EXPECT_EQ(scene.film.spp, 16u);
  EXPECT_EQ(scene.camera.sampling.sampler, SamplerKind::Sobol);
  EXPECT_EQ(scene.camera.sampling.filter, PixelFilterKind::BlackmanHarris);
  EXPECT_EQ(scene.camera.sampling.filterWidth, 1.5);
  EXPECT_EQ(scene.integrator.maxDepth, 64u);
  EXPECT_EQ(scene.integrator.rouletteStartDepth, 8u);
  EXPECT_EQ(scene.integrator.clamp, 0);
  EXPECT_EQ(scene.integrator.hairExplicitLobes, 3u);
  EXPECT_EQ(scene.integrator.lightStrategy, LightStrategy::Mis);
  EXPECT_EQ(scene.integrator.lightSelection, LightSelection::Uniform);
  EXPECT_FALSE(scene.integrator.sampleConstantEnvironment);
  EXPECT_TRUE(scene.lights.empty());
  EXPECT_TRUE(scene.objects.empty());
}

// Cubic curve modes: one Bezier segment (4 control points) per polyline
// segment, shading records still one per segment, and the integrator's
// flattening reaches the traversal view.
TEST_F(SceneFileTest, CubicCurveModesBuildCubicSegments) {
  for (const char* mode : {"cubic", "catmull-rom", "bspline"}) {
    json file = fullScene();
    file["objects"][0]["curve_mode"] = mode;
    file["objects"][1]["curve_mode"] = mode;
    file["integrator"]["cubic_max_depth"] = 3;
    file["integrator"]["cubic_tolerance"] = 0.25;
    const Scene scene = loadScene(write(file));
    const CurveMode expected = std::string(mode) == "bspline" ? CurveMode::BSpline : CurveMode::CatmullRom;
    EXPECT_EQ(scene.objects[1].curveMode, expected) << mode;
    const RenderScene render = buildRenderScene(scene);
    EXPECT_EQ(render.geometry.hairCurves.mode, expected) << mode;
    EXPECT_EQ(render.geometry.hairCurves.segmentCount(), render.shading.hairShading.size()) << mode;
    EXPECT_EQ(render.geometry.hairCurves.pointRadius.size(), 4 * render.shading.hairShading.size()) << mode;
    const RenderSceneView view = render.view();
    EXPECT_EQ(view.hair.curveMode, f32::BVH_CURVE_CUBIC);
    EXPECT_EQ(view.hair.cubicMaxDepth, 3u);
    EXPECT_FLOAT_EQ(view.hair.cubicTolerance, 0.25f);
  }
}

// split_segments 1 cuts the straight hair's segments (about 1/30 long at
// 16 points over length 0.5; radius 0.02: 1.7 radii) into pieces of at
// most one radius, and only that object's.
TEST_F(SceneFileTest, SplitSegmentsCutsLongSegments) {
  json file = fullScene();
  file["objects"][1]["split_segments"] = 1;
  const RenderScene split = buildRenderScene(loadScene(write(file)));
  const RenderScene whole = buildRenderScene(loadScene(write(fullScene())));
  EXPECT_GE(split.shading.hairShading.size(), whole.shading.hairShading.size() + 3u * 15);
  EXPECT_EQ(split.geometry.hairCurves.segmentCount(), split.shading.hairShading.size());
  // The curly object's 5 x 3 segments come first and are not split.
  const std::vector<glm::vec4>& p = split.geometry.hairCurves.pointRadius;
  const std::vector<uint32_t>& firsts = split.geometry.hairCurves.segmentFirstPoint;
  for (size_t i = 15; i < firsts.size(); ++i)
    EXPECT_LE(glm::distance(glm::vec3(p[firsts[i]]), glm::vec3(p[firsts[i] + 1])), 0.02f * (1 + 1e-5f)) << i;
}

struct BadField {
  const char* name;
  const char* jsonPointer;  // the field to set (RFC 6901), or to remove when value is null
  const char* value;        // JSON text, or nullptr to remove the field
  const char* expected;     // a substring of the message after "<file>: "
};

const BadField kBadFields[] = {
    {"vfov_out_of_range", "/camera/vfov_deg", "200", "camera.vfov_deg: expected a number in (0, 180), got 200"},
    {"vfov_not_a_number", "/camera/vfov_deg", "\"wide\"", "camera.vfov_deg: expected a number in (0, 180), got \"wide\""},
    {"eye_wrong_length", "/camera/look_at/eye", "[0, 0]", "camera.look_at.eye: expected an array of 3 numbers, got an array"},
    {"up_parallel", "/camera/look_at/up", "[0, 0, 1]", "camera.look_at.up: expected a direction not parallel to target - eye"},
    {"resolution_zero", "/camera/resolution", "[0, 16]", "camera.resolution[0]: expected an integer in [1, 16384], got 0"},
    {"resolution_fraction", "/camera/resolution", "[32.5, 16]", "camera.resolution[0]: expected an integer in [1, 16384], got 32.5"},
    {"missing_camera", "/camera", nullptr, "missing field \"camera\""},
    {"spp_zero", "/film/spp", "0", "film.spp: expected an integer in [1, 16777216], got 0"},
    {"seed_negative", "/film/seed", "-1", "film.seed: expected an integer in [0, 4294967295], got -1"},
    {"sampler_name", "/film/sampler", "\"halton\"", "film.sampler: expected one of \"sobol\", \"independent\", got \"halton\""},
    {"filter_name", "/film/filter", "\"mitchell\"", "film.filter: expected one of \"box\", \"gaussian\", \"blackman-harris\", got \"mitchell\""},
    {"filter_width", "/film/filter", "{\"type\": \"box\", \"width\": 0}", "film.filter.width: expected a number in (0, 16] pixels, got 0"},
    {"output_extension", "/film/output", "\"out.jpg\"", "film.output: expected a file name ending in .exr or .png, got \"out.jpg\""},
    {"max_depth_type", "/integrator/max_depth", "true", "integrator.max_depth: expected an integer in [0, 1024], got a boolean"},
    {"light_selection_name", "/integrator/light_selection", "\"area\"",
     "integrator.light_selection: expected one of \"uniform\", \"power\", got \"area\""},
    {"clamp_negative", "/integrator/clamp", "-1", "integrator.clamp: expected a number in [0, inf), got -1"},
    {"sample_constant_environment_number", "/integrator/sample_constant_environment", "1",
     "integrator.sample_constant_environment: expected true or false, got 1"},
    {"light_type", "/lights/1/type", "\"spot\"", "lights[1].type: expected one of \"directional\", \"sphere\", \"environment\", got \"spot\""},
    {"irradiance_string", "/lights/1/irradiance", "\"bright\"", "lights[1].irradiance: expected an array of 3 numbers >= 0 (RGB), got \"bright\""},
    {"radiance_negative", "/lights/0/radiance", "[1, -1, 1]", "lights[0].radiance[1]: expected a number in [0, inf), got -1"},
    {"angular_diameter", "/lights/1/angular_diameter_deg", "180", "lights[1].angular_diameter_deg: expected a number in [0, 180), got 180"},
    {"direction_zero", "/lights/1/direction", "[0, 0, 0]", "lights[1].direction: expected a non-zero direction"},
    {"sphere_radius", "/lights/2/radius", "0", "lights[2].radius: expected a number in (0, inf), got 0"},
    {"second_environment", "/lights/1", "{\"type\": \"environment\", \"radiance\": [1, 1, 1]}", "lights[1]: expected at most one environment light"},
    {"environment_radiance_and_map", "/lights/0/map", "\"quad.obj\"", "lights[0]: expected exactly one of \"radiance\", \"map\""},
    {"environment_map_missing", "/lights/0", "{\"type\": \"environment\", \"map\": \"sky.exr\"}", "lights[0].map: no such file: "},
    {"environment_map_not_exr", "/lights/0", "{\"type\": \"environment\", \"map\": \"quad.obj\"}", "lights[0].map: expected an .exr or .hdr file"},
    {"beta_m_range", "/materials/blond/beta_m", "2", "materials.blond: beta_m = 2 is outside [0.01, 1]"},
    {"eta_range", "/materials/blond/eta", "0.9", "materials.blond: eta = 0.9 is outside (1, 3]"},
    {"two_absorptions", "/materials/blond/sigma_a", "[1, 1, 1]", "materials.blond: expected exactly one of \"sigma_a\", \"melanin\", \"color\""},
    {"no_absorption", "/materials/red/color", nullptr, "materials.red: expected exactly one of \"sigma_a\", \"melanin\", \"color\""},
    {"color_range", "/materials/red/color", "[0, 0.5, 0.5]", "materials.red.color: color_r = 0 is outside (0, 1]"},
    {"melanin_negative", "/materials/blond/melanin/eumelanin", "-1", "materials.blond.melanin: eumelanin = -1 is outside [0, inf)"},
    {"reflectance_above_one", "/materials/floor/reflectance", "[0.5, 1.5, 0.5]", "materials.floor.reflectance[1]: expected a number in [0, 1], got 1.5"},
    {"material_type", "/materials/floor/type", "\"metal\"", "materials.floor.type: expected one of \"hair\", \"principled_hair\", \"diffuse\", got \"metal\""},
    {"unknown_top_level", "/lihgts", "[]", "lihgts: unknown field"},
    {"unknown_camera_field", "/camera/fov", "40", "camera.fov: unknown field"},
    {"unknown_material_field", "/materials/blond/shine", "1", "materials.blond.shine: unknown field"},
    {"unknown_generator_field", "/objects/0/generator/density", "1", "objects[0].generator.density: unknown field"},
    {"unknown_material", "/objects/0/material", "\"platinum\"", "objects[0].material: expected the name of a material in \"materials\", got \"platinum\""},
    {"hair_on_sphere", "/objects/2/material", "\"blond\"", "objects[2].material: expected a diffuse material, \"blond\" is hair"},
    {"strands_zero", "/objects/0/generator/strands", "0", "objects[0].generator.strands: expected an integer in [1, 10000000], got 0"},
    {"randomness_range", "/objects/0/generator/randomness", "1.5", "objects[0].generator.randomness: expected a number in [0, 1], got 1.5"},
    {"generator_type", "/objects/0/generator/type", "\"wavy\"", "objects[0].generator.type: expected one of \"furball\", \"straight\", \"curly\", \"groom\", got \"wavy\""},
    {"file_and_generator", "/objects/0/file", "\"x.hair\"", "objects[0]: expected exactly one of \"file\", \"generator\""},
    {"missing_hair_file", "/objects/1", "{\"type\": \"hair\", \"file\": \"missing.hair\", \"material\": \"red\"}", "objects[1].file: no such file: "},
    {"missing_mesh_file", "/objects/3/file", "\"missing.obj\"", "objects[3].file: no such file: "},
    {"split_segments_below_one", "/objects/1/split_segments", "0.5", "objects[1].split_segments: expected a number in [1, inf), got 0.5"},
    {"split_segments_cubic", "/objects/1", "{\"type\": \"hair\", \"generator\": {\"type\": \"straight\"}, \"curve_mode\": \"bspline\", \"split_segments\": 4, \"material\": \"red\"}", "objects[1]: expected \"split_segments\" only with curve_mode \"linear\""},
    {"curve_mode_unknown", "/objects/0/curve_mode", "\"hermite\"", "objects[0].curve_mode: expected one of \"linear\", \"cubic\", \"catmull-rom\", \"bspline\", got \"hermite\""},
    {"curve_modes_mixed", "/objects/1/curve_mode", "\"bspline\"", "objects[1]: expected the curve_mode of objects[0] (\"linear\"): every hair object uses the same one"},
    {"cubic_max_depth_range", "/integrator/cubic_max_depth", "9", "integrator.cubic_max_depth: expected an integer in [0, 8], got 9"},
    {"hair_lobes_range", "/integrator/hair_lobes", "5", "integrator.hair_lobes: expected an integer in [1, 4], got 5"},
    {"light_sampling_unknown", "/integrator/light_sampling", "\"path\"", "integrator.light_sampling: expected one of \"mis\", \"light\", \"bsdf\", got \"path\""},
    {"cubic_tolerance_zero", "/integrator/cubic_tolerance", "0", "integrator.cubic_tolerance: expected a number in (0, inf), got 0"},
    {"transform_matrix_and_translate", "/objects/3/transform/translate", "[1, 2, 3]", "objects[3].transform.translate: expected either \"matrix\" or translate/rotate/scale"},
    {"singular_transform", "/objects/3/transform/matrix", "[1,0,0,0, 0,0,0,0, 0,0,1,0, 0,0,0,1]", "objects[3].transform: expected an invertible transform"},
    {"scale_negative", "/objects/0/transform/scale", "-2", "objects[0].transform.scale: expected a number in (0, inf), got -2"},
    {"radius_override_zero", "/objects/1/radius", "0", "objects[1].radius: expected a number in (0, inf), got 0"},
    {"comment_not_string", "/comment", "3", "comment: expected a string, got 3"},
};

class BadSceneField : public SceneFileTest, public ::testing::WithParamInterface<BadField> {};

TEST_P(BadSceneField, IsAnInputErrorNamingFileFieldAndExpectation) {
  const BadField& bad = GetParam();
  json scene = fullScene();
  const json::json_pointer pointer(bad.jsonPointer);
  if (bad.value) {
    scene[pointer] = json::parse(bad.value);
  } else {
    scene[pointer.parent_pointer()].erase(pointer.back());
  }
  const std::string message = errorOf(scene);
  const std::string file = (dir_ / "scene.json").string();
  EXPECT_EQ(message.rfind(file + ": ", 0), 0u) << message;
  EXPECT_NE(message.find(bad.expected), std::string::npos) << "message: " << message;
}

INSTANTIATE_TEST_SUITE_P(Fields, BadSceneField, ::testing::ValuesIn(kBadFields),
                         [](const auto& info) { return std::string(info.param.name); });

// Errors inside a file a scene names come from that file's reader and name
// it, after the field that names the file.
TEST_F(SceneFileTest, UnreadableEnvironmentMapNamesTheFieldAndTheMap) {
  json scene = fullScene();
  scene["lights"][0] = json::parse(R"({"type": "environment", "map": "fake.exr", "scale": 2})");
  const std::string message = errorOf(scene);
  EXPECT_EQ(message.rfind((dir_ / "scene.json").string() + ": lights[0].map: " + (dir_ / "fake.exr").string() +
                              ": cannot read the EXR file",
                          0),
            0u)
      << message;
}

TEST_F(SceneFileTest, BadHairAndMeshFilesNameTheirFields) {
  test::writeText(dir_ / "empty.hair", "");
  test::writeText(dir_ / "faceless.obj", "v 0 0 0\n");
  json scene = fullScene();
  scene["objects"][1] = json::parse(R"({"type": "hair", "file": "empty.hair", "material": "red"})");
  std::string message = errorOf(scene);
  EXPECT_EQ(message.rfind((dir_ / "scene.json").string() + ": objects[1].file: hair file '" +
                              (dir_ / "empty.hair").string() + "': truncated header",
                          0),
            0u)
      << message;
  scene = fullScene();
  scene["objects"][3]["file"] = "faceless.obj";
  message = errorOf(scene);
  EXPECT_EQ(message, (dir_ / "scene.json").string() + ": objects[3].file: " + (dir_ / "faceless.obj").string() + ": no faces");
}

// The lines of a message.
std::vector<std::string> linesOf(const std::string& message) {
  std::vector<std::string> lines;
  std::istringstream in(message);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// One run names every problem of a scene, each on its line with the file
// and the field's path, in the order of the file's sections; a material
// whose fields are wrong is not also "not a material" where an object
// names it.
TEST_F(SceneFileTest, EveryErrorOfTheSceneIsReportedAtOnceWithItsPath) {
  json scene = fullScene();
  scene["camera"]["vfov_deg"] = 200;
  scene["film"]["spp"] = 0;
  scene["lights"][0]["radiance"] = json::parse("[1, -1, 1]");
  scene["lights"][2]["radius"] = 0;
  scene["materials"]["blond"]["beta_m"] = 2;
  scene["objects"][0]["generator"]["strands"] = 0;
  scene["objects"][2]["material"] = "platinum";
  scene["lihgts"] = json::array();
  const std::string file = (dir_ / "scene.json").string();
  const std::vector<std::string> expected = {
      file + ": camera.vfov_deg: expected a number in (0, 180), got 200",
      file + ": film.spp: expected an integer in [1, 16777216], got 0",
      file + ": lights[0].radiance[1]: expected a number in [0, inf), got -1",
      file + ": lights[2].radius: expected a number in (0, inf), got 0",
      file + ": materials.blond: beta_m = 2 is outside [0.01, 1]",
      file + ": objects[0].generator.strands: expected an integer in [1, 10000000], got 0",
      file + ": objects[2].material: expected the name of a material in \"materials\", got \"platinum\"",
      file + ": lihgts: unknown field; did you mean \"lights\"?",
  };
  EXPECT_EQ(linesOf(errorOf(scene)), expected);
}

TEST_F(SceneFileTest, ManyErrorsAreCountedPastFifty) {
  json scene = fullScene();
  for (int i = 0; i < 60; ++i) scene["objects"].push_back({{"type", "sphere"}, {"center", {0, 0, 0}}, {"radius", -1}, {"material", "floor"}});
  const std::vector<std::string> lines = linesOf(errorOf(scene));
  ASSERT_EQ(lines.size(), 51u);
  EXPECT_EQ(lines.back(), "... and 10 more errors");
}

struct Misspelling {
  const char* name;
  const char* jsonPointer;
  const char* value;
  const char* expected;
};

// Unknown fields, names of choices and material names get the nearest
// known one, where it is near enough to be a typo; a word like none gets
// no guess.
const Misspelling kMisspellings[] = {
    {"fov", "/camera/fov", "30", "camera.fov: unknown field; did you mean \"vfov_deg\"?"},
    {"resolutoin", "/camera/resolutoin", "[4, 4]", "camera.resolutoin: unknown field; did you mean \"resolution\"?"},
    {"strand", "/objects/0/generator/strand", "4", "objects[0].generator.strand: unknown field; did you mean \"strands\"?"},
    {"sphere_light_irradiance", "/lights/2/irradiance", "[1, 1, 1]",
     "lights[2].irradiance: unknown field; did you mean \"radiance\"?"},
    {"betam", "/materials/blond/betam", "0.3", "materials.blond.betam: unknown field; did you mean \"beta_m\"?"},
    {"use_strand_colour", "/materials/red/use_strand_colour", "true",
     "materials.red.use_strand_colour: unknown field; did you mean \"use_strand_color\"?"},
    {"no_guess", "/camera/zoom", "2", "camera.zoom: unknown field"},
    {"filter_choice", "/film/filter", "\"blackman_harris\"",
     "film.filter: expected one of \"box\", \"gaussian\", \"blackman-harris\", got \"blackman_harris\"; did you mean "
     "\"blackman-harris\"?"},
    {"material_name", "/objects/0/material", "\"blnd\"",
     "objects[0].material: expected the name of a material in \"materials\", got \"blnd\"; did you mean \"blond\"?"},
};

class MisspelledSceneField : public SceneFileTest, public ::testing::WithParamInterface<Misspelling> {};

TEST_P(MisspelledSceneField, NamesTheNearestKnownOne) {
  json scene = fullScene();
  scene[json::json_pointer(GetParam().jsonPointer)] = json::parse(GetParam().value);
  const std::string message = errorOf(scene);
  EXPECT_EQ(message, (dir_ / "scene.json").string() + ": " + GetParam().expected);
}

INSTANTIATE_TEST_SUITE_P(Fields, MisspelledSceneField, ::testing::ValuesIn(kMisspellings),
                         [](const auto& info) { return std::string(info.param.name); });

TEST_F(SceneFileTest, CommentsAreAllowed) {
  const std::string file = (dir_ / "scene.json").string();
  test::writeText(file, "// a scene written by hand\n{\n  /* the camera */ \"camera\": {\"look_at\": {\"eye\": [0, 0, 1], "
                        "\"target\": [0, 0, 0], \"up\": [0, 1, 0]}}, // trailing\n  \"film\": {\"spp\": 3}\n}\n");
  EXPECT_EQ(loadScene(file).film.spp, 3u);
}

// No light, or only black ones: the scene loads (and renders) with a
// warning; one light with power is enough to silence it.
TEST_F(SceneFileTest, ASceneWithoutLightWarns) {
  json scene = fullScene();
  EXPECT_TRUE(loadScene(write(scene)).warnings.empty());
  scene["lights"] = json::array();
  std::vector<std::string> warnings = loadScene(write(scene)).warnings;
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].rfind((dir_ / "scene.json").string() + ": the scene has no light: the image will be black", 0), 0u)
      << warnings[0];
  scene["lights"] = json::parse(R"([{"type": "environment", "radiance": [0, 0, 0]},
                                    {"type": "directional", "direction": [0, 1, 0], "irradiance": [0, 0, 0]}])");
  warnings = loadScene(write(scene)).warnings;
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("every light of the scene is black"), std::string::npos) << warnings[0];
  scene["lights"][1]["irradiance"] = json::parse("[0, 0, 1]");
  EXPECT_TRUE(loadScene(write(scene)).warnings.empty());
}

// Lights and maps whose values the float renderer would carry to inf
// (kMaxEmission) are refused with the limit.
TEST_F(SceneFileTest, EmissionBeyondTheFloatRangeIsRefused) {
  struct Case {
    const char* pointer;
    const char* value;
    const char* expected;
  };
  const Case cases[] = {
      {"/lights/1/irradiance", "[1e300, 1, 1]", "lights[1].irradiance[0]: expected at most 1e+20 (the float renderer's limit for light), got 1e+300"},
      {"/lights/2/radiance", "[1, 1, 3e38]", "lights[2].radiance[2]: expected at most 1e+20 (the float renderer's limit for light), got 3e+38"},
      {"/lights/0/radiance", "[1e21, 0, 0]", "lights[0].radiance[0]: expected at most 1e+20"},
      {"/lights/1/angular_diameter_deg", "1e-9", "lights[1]: irradiance 3 over angular_diameter_deg 1e-09 is a radiance of 1.25394e+22, more than 1e+20"},
      {"/lights/1/angular_diameter_deg", "1e-30", "lights[1]: angular_diameter_deg 1e-30 is too small for the float renderer's cone"},
  };
  for (const Case& c : cases) {
    json scene = fullScene();
    scene[json::json_pointer(c.pointer)] = json::parse(c.value);
    const std::string message = errorOf(scene);
    EXPECT_EQ(message.rfind((dir_ / "scene.json").string() + ": " + c.expected, 0), 0u) << c.pointer << ": " << message;
  }
  // The limit itself is accepted.
  json scene = fullScene();
  scene["lights"][1]["irradiance"] = json::parse("[1e20, 1, 1]");
  scene["lights"][1]["angular_diameter_deg"] = 0;
  EXPECT_EQ(errorOf(scene), "");
}

TEST_F(SceneFileTest, EnvironmentScaleAndTexelsBeyondTheFloatRangeAreRefused) {
  RgbImage sky{8, 4, std::vector<glm::vec3>(32, glm::vec3(1))};
  writeImage((dir_ / "sky.exr").string(), sky, {});
  sky.pixels[9] = glm::vec3(0, 3e38f, 0);
  writeImage((dir_ / "bright.exr").string(), sky, {});
  json scene = fullScene();
  scene["lights"][0] = json::parse(R"({"type": "environment", "map": "sky.exr", "scale": 1e300})");
  EXPECT_EQ(errorOf(scene), (dir_ / "scene.json").string() +
                                ": lights[0].scale: expected at most 1e+20 (the float renderer's limit for light), got 1e+300");
  scene["lights"][0] = json::parse(R"({"type": "environment", "map": "sky.exr", "scale": 1e20})");
  EXPECT_EQ(errorOf(scene), "");
  scene["lights"][0] = json::parse(R"({"type": "environment", "map": "bright.exr"})");
  EXPECT_EQ(errorOf(scene), (dir_ / "scene.json").string() + ": lights[0].map: " + (dir_ / "bright.exr").string() +
                                ": environment map texel (1, 1) of 3e+38 times the scale 1 is 3e+38, more than 1e+20, the "
                                "float renderer's limit for light");
  // A map within the limit, whose scale takes it past it.
  scene["lights"][0] = json::parse(R"({"type": "environment", "map": "sky.exr", "scale": [1, 2e20, 1]})");
  EXPECT_NE(errorOf(scene).find("lights[0].scale: expected at most 1e+20"), std::string::npos);
}

// The host memory plan refuses what would not fit before building
// anything, naming the field; a larger limit lets the same plan pass.
TEST_F(SceneFileTest, HostMemoryPlanRefusesGeneratorsAndSplitsNamingTheField) {
  json scene = fullScene();
  scene["objects"][0]["generator"]["strands"] = 10'000'000;
  scene["objects"][0]["generator"]["points_per_strand"] = 400;
  Scene loaded = loadScene(write(scene));
  const RenderSceneBuildCounts before = renderSceneBuildCounts();
  const std::string file = (dir_ / "scene.json").string();
  try {
    buildRenderGeometry(loaded);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(file + ": objects[0].generator: 10000000 strands of 400 points plan ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("more than the limit of 8.0 GiB (--max-host-memory GIB raises it)"),
              std::string::npos)
        << e.what();
  }
  const HostMemoryPlan plan = planHostMemory(loaded);
  EXPECT_GE(plan.total(), uint64_t(4e9) * kHostBytesPerHairPoint);
  EXPECT_NO_THROW(checkHostMemoryPlan(plan, plan.total()));
  EXPECT_THROW(checkHostMemoryPlan(plan, plan.total() - 1), InputError);
  EXPECT_EQ(renderSceneBuildCounts().geometry, before.geometry + 1) << "one build, refused";

  // Splits into pieces of radius 1e-300 (0 in float), 1e-9, or radii scaled to 1e-300.
  for (const char* edit : {R"({"radius": 1e-300})", R"({"radius": 1e-9})", R"({"radius_scale": 1e-300})"}) {
    scene = fullScene();
    scene["objects"][1].erase("radius");
    scene["objects"][1].update(json::parse(edit));
    scene["objects"][1]["split_segments"] = 1;
    const std::string message = errorOf(scene);
    EXPECT_EQ(message.rfind(file + ": objects[1].split_segments: split 45 segments into ", 0), 0u) << edit << ": " << message;
    EXPECT_NE(message.find("more than the limit of 8.0 GiB"), std::string::npos) << message;
  }
  // Past 2^32 - 1 points the curves cannot index the hair, whatever the limit.
  scene = fullScene();
  scene["objects"][1]["radius"] = 1e-10;  // 1.5e10 pieces
  scene["objects"][1]["split_segments"] = 1;
  loaded = loadScene(write(scene));
  loaded.hostMemoryLimit = ~0ull;
  try {
    buildRenderGeometry(loaded);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("objects[1].split_segments: split 45 segments into "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("take the scene's hair past 2^32 - 1 points, the most its curves can index"),
              std::string::npos)
        << e.what();
  }
  // A small limit refuses a small scene; the same scene builds under the default.
  loaded = loadScene(write(fullScene()));
  loaded.hostMemoryLimit = 1000;
  EXPECT_THROW(buildRenderGeometry(loaded), InputError);
  loaded.hostMemoryLimit = kDefaultHostMemoryLimit;
  EXPECT_NO_THROW(buildRenderGeometry(loaded));
}

// A hair material takes its absorption from exactly one of sigma_a,
// melanin, color and use_strand_color: true (the .hair file's colours,
// each strand's through the colour inversion). Rendered, hair whose every
// strand has colour C is, bit for bit, the same hair under a "color": C
// material, and a file of another colour renders otherwise.
class StrandColorTest : public SceneFileTest {
 protected:
  // The furball generator's strands as a .hair file of one colour.
  void writeColouredHair(const std::string& name, glm::vec3 color) {
    HairGeneratorParams params;
    params.strandCount = 200;
    params.pointsPerStrand = 5;
    params.rootRadius = 0.02f;
    params.tipRadius = 0.01f;
    const HairModel model = generateFurBall(params);
    test::HairFileContents c;
    c.strandCount = uint32_t(model.strandCount());
    c.pointCount = uint32_t(model.points.size());
    c.arrays = 0x01 | 0x02 | 0x04 | 0x10;
    for (size_t s = 0; s < model.strandCount(); ++s)
      c.segments.push_back(uint16_t(model.strandFirstPoint[s + 1] - model.strandFirstPoint[s] - 1));
    for (size_t i = 0; i < model.points.size(); ++i) {
      c.points.insert(c.points.end(), {model.points[i].x, model.points[i].y, model.points[i].z});
      c.thickness.push_back(2 * model.radii[i]);
      c.colors.insert(c.colors.end(), {color.x, color.y, color.z});
    }
    test::writeText(dir_ / name, test::hairFileBytes(c));
  }

  json sceneOf(const std::string& hairFile, const json& material) {
    json scene = json::parse(R"({
      "camera": {"look_at": {"eye": [0, 0, 4], "target": [0, 0, 0], "up": [0, 1, 0]}, "resolution": [16, 16]},
      "lights": [{"type": "environment", "radiance": [1, 1, 1]}],
      "objects": [{"type": "hair", "material": "hair"}]
    })");
    scene["objects"][0]["file"] = hairFile;
    scene["materials"]["hair"] = material;
    return scene;
  }

  RgbImage render(const json& file) {
    const Scene scene = loadScene(write(file));
    CpuRenderOptions options;
    options.spp = 2;
    options.seed = 5;
    options.threads = 1;
    return renderCpu(buildRenderScene(scene), scene.camera, scene.integrator, options).film.mean();
  }
};

TEST_F(StrandColorTest, StrandColoursRenderAsTheSameColourMaterial) {
  // Dyadic colours: every strand's mean colour is exactly the points' colour.
  writeColouredHair("ginger.hair", glm::vec3(0.75f, 0.5f, 0.25f));
  writeColouredHair("blue.hair", glm::vec3(0.25f, 0.5f, 0.75f));
  const json strandColor = {{"type", "hair"}, {"use_strand_color", true}};
  const RgbImage fromStrands = render(sceneOf("ginger.hair", strandColor));
  const RgbImage fromMaterial = render(sceneOf("ginger.hair", {{"type", "hair"}, {"color", {0.75, 0.5, 0.25}}}));
  const RgbImage blueStrands = render(sceneOf("blue.hair", strandColor));
  ASSERT_EQ(fromStrands.pixels.size(), 256u);
  EXPECT_EQ(std::memcmp(fromStrands.pixels.data(), fromMaterial.pixels.data(), 256 * sizeof(glm::vec3)), 0);
  double rb = 0, rbBlue = 0;  // red minus blue over the image: ginger hair is red, blue hair blue
  for (size_t i = 0; i < 256; ++i) {
    rb += fromStrands.pixels[i].x - fromStrands.pixels[i].z;
    rbBlue += blueStrands.pixels[i].x - blueStrands.pixels[i].z;
  }
  EXPECT_GT(rb, 0);
  EXPECT_LT(rbBlue, 0);
}

TEST_F(StrandColorTest, UseStrandColorIsTheOneAbsorptionSource) {
  writeColouredHair("ginger.hair", glm::vec3(0.75f, 0.5f, 0.25f));
  const std::string file = (dir_ / "scene.json").string();
  // Beside another source it is an error, not silently one or the other.
  for (const char* other : {"melanin", "color", "sigma_a"}) {
    json material = {{"type", "hair"}, {"use_strand_color", true}};
    material[other] = std::string(other) == "melanin" ? json::parse(R"({"eumelanin": 1})") : json::parse("[0.5, 0.5, 0.5]");
    EXPECT_EQ(errorOf(sceneOf("ginger.hair", material)),
              file + ": materials.hair: expected exactly one of \"sigma_a\", \"melanin\", \"color\" or "
                     "\"use_strand_color\": true (use_strand_color takes the absorption from the hair's colours)")
        << other;
  }
  // false is the default: another source is then needed.
  EXPECT_EQ(errorOf(sceneOf("ginger.hair", {{"type", "hair"}, {"use_strand_color", false}})),
            file + ": materials.hair: expected exactly one of \"sigma_a\", \"melanin\", \"color\" or \"use_strand_color\": true");
  EXPECT_EQ(errorOf(sceneOf("ginger.hair", {{"type", "hair"}, {"use_strand_color", false}, {"color", {0.5, 0.5, 0.5}}})), "");
  // Hair without colours (a generator) cannot take them.
  json generated = sceneOf("ginger.hair", {{"type", "hair"}, {"use_strand_color", true}});
  generated["objects"][0].erase("file");
  generated["objects"][0]["generator"] = {{"type", "furball"}, {"strands", 4}};
  EXPECT_EQ(errorOf(generated), file + ": objects[0]: material \"hair\" has use_strand_color but the hair has no strand colours");
}

TEST_F(SceneFileTest, MissingFileIsAnInputError) {
  const std::string file = (dir_ / "nope.json").string();
  try {
    loadScene(file);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), file + ": cannot open the scene file: no such file");
  }
}

TEST_F(SceneFileTest, MalformedJsonNamesTheLine) {
  const std::string file = (dir_ / "scene.json").string();
  test::writeText(file, "{\n  \"camera\": {\n    \"vfov_deg\": 40,,\n  }\n}\n");
  try {
    loadScene(file);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(file + ": malformed JSON: ", 0), 0u) << message;
    EXPECT_NE(message.find("line 3"), std::string::npos) << message;
  }
}

struct BadObj {
  const char* name;
  const char* text;
  const char* expected;
};

const BadObj kBadObjs[] = {
    {"bad_number", "v 0 0 x\n", "mesh.obj:1: expected a number, got 'x'"},
    {"short_vertex", "v 0 0\n", "mesh.obj:1: expected 'v x y z [w]'"},
    {"index_out_of_range", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "mesh.obj:4: vertex index 4 is outside the 3 vertices"},
    {"negative_out_of_range", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", "mesh.obj:4: vertex index -4 is outside the 3 vertices"},
    {"zero_index", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "mesh.obj:4: expected a vertex index"},
    {"two_corners", "v 0 0 0\nv 1 0 0\nf 1 2\n", "mesh.obj:3: expected a face with at least 3 vertices"},
    {"no_faces", "v 0 0 0\n", "mesh.obj: no faces"},
};

class BadObjFile : public SceneFileTest, public ::testing::WithParamInterface<BadObj> {};

TEST_P(BadObjFile, IsAnInputErrorNamingTheLine) {
  const std::string file = (dir_ / "mesh.obj").string();
  test::writeText(file, GetParam().text);
  try {
    loadObjFile(file);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(GetParam().expected), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Files, BadObjFile, ::testing::ValuesIn(kBadObjs),
                         [](const auto& info) { return std::string(info.param.name); });

// The records as the renderers read them, byte for byte.
template <class T>
bool sameBytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::equal(reinterpret_cast<const char*>(a.data()),
                                            reinterpret_cast<const char*>(a.data() + a.size()),
                                            reinterpret_cast<const char*>(b.data()));
}

void expectSameShading(const RenderShading& a, const RenderShading& b) {
  EXPECT_TRUE(sameBytes(a.hairShading, b.hairShading));
  EXPECT_TRUE(sameBytes(a.spheres, b.spheres));
  EXPECT_TRUE(sameBytes(a.lights, b.lights));
  EXPECT_TRUE(sameBytes(a.materials, b.materials));
  EXPECT_TRUE(sameBytes(a.environment.texels, b.environment.texels));
  EXPECT_TRUE(sameBytes(a.environment.rowCdf, b.environment.rowCdf));
  EXPECT_TRUE(sameBytes(a.environment.columnCdf, b.environment.columnCdf));
  EXPECT_EQ(a.environmentFile, b.environmentFile);
}

// The geometry is built once, without the host BVH: that waits for the
// first CPU view of the scene (the GPU renderer builds its own), and a copy
// of the scene takes the built tree along.
TEST_F(SceneFileTest, TheHostBvhIsBuiltOnlyWhenTheCpuViewAsks) {
  const Scene scene = loadScene(write(fullScene()));
  const RenderSceneBuildCounts before = renderSceneBuildCounts();
  const RenderScene render = buildRenderScene(scene);
  EXPECT_EQ(renderSceneBuildCounts().geometry, before.geometry + 1);
  EXPECT_EQ(renderSceneBuildCounts().hostBvh, before.hostBvh);
  const RenderSceneView view = render.view();
  EXPECT_EQ(renderSceneBuildCounts().hostBvh, before.hostBvh + 1);
  EXPECT_EQ(view.hair.segmentCount, render.geometry.hairCurves.segmentCount());
  EXPECT_GT(view.hair.nodeCount, 0u);
  render.view();
  const RenderScene copy = render;
  EXPECT_EQ(copy.view().hair.nodeCount, view.hair.nodeCount);
  EXPECT_EQ(renderSceneBuildCounts().hostBvh, before.hostBvh + 1) << "built once, for the scene and its copy";
  EXPECT_EQ(renderSceneBuildCounts().geometry, before.geometry + 1);
}

// What a look-development edit rebuilds: the shading of the edited scene on
// the geometry already built (materials, sphere and environment lights, the
// absorption per segment) equals, record for record, the shading a fresh
// build of the edited scene makes, and runs no geometry build, no host BVH
// and no read of the unchanged environment map. A changed map file is read.
TEST_F(SceneFileTest, ShadingRebuiltForAnEditEqualsAFreshBuildAndRebuildsNoGeometry) {
  RgbImage sky{8, 4, {}};
  for (uint32_t i = 0; i < 32; ++i) sky.pixels.push_back(glm::vec3(0.1f * (i % 8), 0.5f, 0.02f * i));
  writeImage((dir_ / "sky.exr").string(), sky, {});
  for (glm::vec3& p : sky.pixels) p = glm::vec3(1) - p;
  writeImage((dir_ / "other_sky.exr").string(), sky, {});
  json file = fullScene();
  file["lights"][0] = {{"type", "environment"}, {"map", "sky.exr"}};
  const Scene scene = loadScene(write(file));
  const RenderScene render = buildRenderScene(scene);
  ASSERT_EQ(render.shading.environment.width, 8u);

  Scene edited = scene;
  edited.materials[0].betaN = 0.6;
  edited.materials[3].sigmaA = glm::dvec3(0.1, 0.2, 0.3);
  edited.lights[0].radiance = glm::dvec3(2);
  edited.lights[1].direction = glm::normalize(glm::dvec3(1, 1, 0));
  edited.lights[2].center = glm::dvec3(-1, 2, 3);
  const RenderSceneBuildCounts before = renderSceneBuildCounts();
  const RenderShading shading = buildRenderShading(edited, render.geometry, &render.shading);
  const RenderSceneBuildCounts after = renderSceneBuildCounts();
  EXPECT_EQ(after.geometry, before.geometry);
  EXPECT_EQ(after.hostBvh, before.hostBvh);
  EXPECT_EQ(after.environmentMaps, before.environmentMaps);
  expectSameShading(shading, buildRenderScene(edited).shading);
  EXPECT_FALSE(sameBytes(shading.hairShading, render.shading.hairShading)) << "the red hair's absorption changed";
  EXPECT_FALSE(sameBytes(shading.spheres, render.shading.spheres)) << "the sphere light moved";

  edited.lights[0].mapFile = (dir_ / "other_sky.exr").string();
  const RenderSceneBuildCounts beforeNewMap = renderSceneBuildCounts();
  const RenderShading newMap = buildRenderShading(edited, render.geometry, &shading);
  EXPECT_EQ(renderSceneBuildCounts().environmentMaps, beforeNewMap.environmentMaps + 1);
  expectSameShading(newMap, buildRenderScene(edited).shading);
  EXPECT_FALSE(sameBytes(newMap.environment.texels, shading.environment.texels));
}

// Shading for a scene whose objects are not the geometry's is refused.
TEST_F(SceneFileTest, ShadingOfOtherObjectsThanTheGeometrysIsRefused) {
  const Scene scene = loadScene(write(fullScene()));
  const RenderGeometry geometry = buildRenderGeometry(scene);
  Scene fewer = scene;
  fewer.objects.erase(fewer.objects.begin());
  EXPECT_THROW(buildRenderShading(fewer, geometry), std::invalid_argument);
}

TEST_F(SceneFileTest, ObjNegativeIndicesAndPolygonFans) {
  const std::string file = (dir_ / "mesh.obj").string();
  test::writeText(file, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 0\nf -5/1 -4/2 -3/3 -2/4 -1/5\n");
  const TriangleMesh mesh = loadObjFile(file);
  ASSERT_EQ(mesh.triangles.size(), 3u);
  EXPECT_EQ(mesh.triangles[0], glm::uvec3(0, 1, 2));
  EXPECT_EQ(mesh.triangles[2], glm::uvec3(0, 3, 4));
}

}  // namespace
}  // namespace hairvk
