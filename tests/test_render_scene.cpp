// Scene files: a scene using every field loads with the values it gives;
// each kind of bad input is an InputError naming the file, the JSON path of
// the field and what was expected.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "errors.h"
#include "io/image_io.h"
#include "io/obj_file.h"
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
                   "light_selection": "power"},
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
    {"light_type", "/lights/1/type", "\"spot\"", "lights[1].type: expected one of \"directional\", \"sphere\", \"environment\", got \"spot\""},
    {"irradiance_string", "/lights/1/irradiance", "\"bright\"", "lights[1].irradiance: expected an array of 3 numbers >= 0 (RGB), got \"bright\""},
    {"radiance_negative", "/lights/0/radiance", "[1, -1, 1]", "lights[0].radiance[1]: expected a number in [0, inf), got -1"},
    {"angular_diameter", "/lights/1/angular_diameter_deg", "180", "lights[1].angular_diameter_deg: expected a number in [0, 180), got 180"},
    {"direction_zero", "/lights/1/direction", "[0, 0, 0]", "lights[1].direction: expected a non-zero direction"},
    {"sphere_radius", "/lights/2/radius", "0", "lights[2].radius: expected a number in (0, inf), got 0"},
    {"second_environment", "/lights/1", "{\"type\": \"environment\", \"radiance\": [1, 1, 1]}", "lights[1]: expected at most one environment light"},
    {"environment_radiance_and_map", "/lights/0/map", "\"quad.obj\"", "lights[0]: expected exactly one of \"radiance\", \"map\""},
    {"environment_map_missing", "/lights/0", "{\"type\": \"environment\", \"map\": \"sky.exr\"}", "lights[0].map: no such file: "},
    {"environment_map_not_exr", "/lights/0", "{\"type\": \"environment\", \"map\": \"quad.obj\"}", "lights[0].map: expected an .exr file"},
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

// Errors inside a file a scene names come from that file's reader and name it.
TEST_F(SceneFileTest, UnreadableEnvironmentMapNamesTheMap) {
  json scene = fullScene();
  scene["lights"][0] = json::parse(R"({"type": "environment", "map": "fake.exr", "scale": 2})");
  const std::string message = errorOf(scene);
  EXPECT_EQ(message.rfind((dir_ / "fake.exr").string() + ": cannot read the EXR file", 0), 0u) << message;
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
