// Bad input to `hairvk render` (docs/robustness.md lists every row): each
// case writes a scene and the files it names into a fresh directory that
// already holds a good out.exr, runs the hairvk binary, and expects exit 2,
// a message naming the file (and the field where there is one) and the
// problem, out.exr as it was and no other new file.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fuzz/hair_file_bytes.h"
#include "render/image_io.h"
#include "run_command.h"

namespace hairvk {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kPreviousRender = "the previous render";

// A scene that renders in a moment: a small fur ball under a white sky.
json goodScene() {
  return json::parse(R"({
    "camera": {"look_at": {"eye": [0, 0, 4], "target": [0, 0, 0], "up": [0, 1, 0]}, "resolution": [4, 4]},
    "film": {"spp": 1},
    "lights": [{"type": "environment", "radiance": [1, 1, 1]}],
    "materials": {"hair": {"type": "hair", "sigma_a": [0.5, 0.5, 0.5]}, "floor": {"type": "diffuse"}},
    "objects": [{"type": "hair", "generator": {"type": "furball", "strands": 16, "points_per_strand": 4,
                                               "root_radius": 0.01}, "material": "hair"}]
  })");
}

// Where a case's files go, and the file its error must name.
struct CaseFiles {
  fs::path dir;
  fs::path scene;  // the scene to render
  fs::path named;  // the file the message names (the scene, or a file it refers to)
};

void writeScene(const fs::path& path, const json& scene) { test::writeFile(path, scene.dump(2)); }

// The good scene with a hair object read from `bytes`.
void sceneWithHairFile(CaseFiles& f, const std::string& bytes) {
  f.named = f.dir / "model.hair";
  test::writeFile(f.named, bytes);
  json scene = goodScene();
  scene["objects"][0] = {{"type", "hair"}, {"file", "model.hair"}, {"material", "hair"}};
  writeScene(f.scene, scene);
}

void sceneWithHair(CaseFiles& f, const test::HairFileContents& contents) {
  sceneWithHairFile(f, test::hairFileBytes(contents));
}

void sceneWithMesh(CaseFiles& f, const std::string& obj) {
  f.named = f.dir / "mesh.obj";
  test::writeFile(f.named, obj);
  json scene = goodScene();
  scene["objects"].push_back({{"type", "mesh"}, {"file", "mesh.obj"}, {"material", "floor"}});
  writeScene(f.scene, scene);
}

// The good scene lit by the environment map `image`; `damage` edits the
// file's bytes.
void sceneWithMap(CaseFiles& f, const RgbImage& image, const std::function<std::string(std::string)>& damage) {
  f.named = f.dir / "sky.exr";
  writeImage(f.named.string(), image, {});
  test::writeFile(f.named, damage(test::readFile(f.named)));
  json scene = goodScene();
  scene["lights"][0] = {{"type", "environment"}, {"map", "sky.exr"}};
  writeScene(f.scene, scene);
}

std::string unchanged(std::string bytes) { return bytes; }

// The header's data window made one pixel wider than kMaxExrSide: an EXR
// too large to read without writing one.
std::string widenDataWindow(std::string bytes) {
  const std::string attribute("dataWindow\0box2i\0", 17);
  const size_t at = bytes.find(attribute);
  if (at == std::string::npos) throw std::runtime_error("no dataWindow attribute in the EXR header");
  const size_t box = at + attribute.size() + 4;  // after the attribute's size: xMin, yMin, xMax, yMax
  int32_t xMin;
  std::memcpy(&xMin, bytes.data() + box, 4);
  const int32_t xMax = xMin + kMaxExrSide;
  std::memcpy(bytes.data() + box + 8, &xMax, 4);
  return bytes;
}

RgbImage skyWithTexel(glm::vec3 texel) {
  RgbImage image{8, 4, std::vector<glm::vec3>(32, glm::vec3(1))};
  image.pixels[9] = texel;  // (1, 1)
  return image;
}

// The good scene with the field at `pointer` set to `value` (JSON text).
std::function<void(CaseFiles&)> field(const char* pointer, const char* value) {
  return [=](CaseFiles& f) {
    json scene = goodScene();
    scene[json::json_pointer(pointer)] = json::parse(value);
    writeScene(f.scene, scene);
  };
}

// The good scene's text with `edit` applied.
std::function<void(CaseFiles&)> sceneText(const std::function<std::string(std::string)>& edit) {
  return [=](CaseFiles& f) { test::writeFile(f.scene, edit(goodScene().dump(2))); };
}

std::function<void(CaseFiles&)> hair(const std::function<void(test::HairFileContents&)>& edit) {
  return [=](CaseFiles& f) {
    test::HairFileContents contents = test::twoStrandHair();
    edit(contents);
    sceneWithHair(f, contents);
  };
}

std::function<void(CaseFiles&)> hairBytes(const std::function<std::string(std::string)>& edit) {
  return [=](CaseFiles& f) { sceneWithHairFile(f, edit(test::hairFileBytes(test::twoStrandHair()))); };
}

std::function<void(CaseFiles&)> mesh(const char* obj) {
  return [=](CaseFiles& f) { sceneWithMesh(f, obj); };
}

std::function<void(CaseFiles&)> map(const RgbImage& image, const std::function<std::string(std::string)>& damage) {
  return [=](CaseFiles& f) { sceneWithMap(f, image, damage); };
}

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

struct BadInput {
  const char* name;
  std::function<void(CaseFiles&)> setup;
  const char* problem;  // in the message after the file's name
  bool unreadable = false;  // chmod 000 the named file after setup
};

const BadInput kBadInputs[] = {
    // The scene file itself.
    {"scene_missing", [](CaseFiles&) {}, ": cannot open the scene file"},
    {"scene_is_directory", [](CaseFiles& f) { fs::create_directory(f.scene); }, ": cannot open the scene file: is a directory"},
    {"scene_unreadable", field("/film/spp", "1"), ": cannot open the scene file", true},
    {"scene_empty", sceneText([](std::string) { return std::string(); }), ": malformed JSON: "},
    {"scene_truncated", sceneText([](std::string t) { return t.substr(0, t.size() / 2); }),
     ": malformed JSON: [json.exception.parse_error.101] parse error at line"},
    {"scene_trailing_bytes", sceneText([](std::string t) { return t + "\n{}"; }),
     ": malformed JSON: [json.exception.parse_error.101] parse error at line"},
    {"scene_wrong_magic", sceneText([](std::string) { return std::string("\x89PNG\r\n\x1a\n", 8); }),
     ": malformed JSON: [json.exception.parse_error.101] parse error at line 1, column 1"},
    {"scene_nan_literal", sceneText([](std::string t) { return t.replace(t.find("\"spp\": 1"), 8, "\"spp\": NaN"); }),
     ": malformed JSON: [json.exception.parse_error.101]"},
    {"scene_number_overflows_double",
     sceneText([](std::string t) { return t.replace(t.find("\"spp\": 1"), 8, "\"spp\": 1e999"); }),
     ": malformed JSON: [json.exception.out_of_range.406] number overflow parsing '1e999'"},
    {"scene_unknown_field", field("/camera/fov", "40"), ": camera.fov: unknown field"},
    {"scene_wrong_type", field("/film/spp", "\"16\""), ": film.spp: expected an integer in [1, 16777216], got \"16\""},
    {"scene_spp_over_32_bits", field("/film/spp", "4294967297"), ": film.spp: expected an integer in [1, 16777216], got 4.29497e+09"},
    {"scene_seed_over_32_bits", field("/film/seed", "4294967296"), ": film.seed: expected an integer in [0, 4294967295], got 4.29497e+09"},
    {"scene_resolution_negative", field("/camera/resolution", "[-4, 4]"), ": camera.resolution[0]: expected an integer in [1, 16384], got -4"},
    {"scene_negative_radiance", field("/lights/0/radiance", "[1, -1, 1]"), ": lights[0].radiance[1]: expected a number in [0, inf), got -1"},
    {"scene_strands_over_32_bits", field("/objects/0/generator/strands", "4294967296"),
     ": objects[0].generator.strands: expected an integer in [1, 10000000], got 4.29497e+09"},
    {"scene_null_field", field("/objects/0/material", "null"), ": objects[0].material: expected a string, got null"},

    // A .hair file a hair object names.
    {"hair_missing", [](CaseFiles& f) {
       json scene = goodScene();
       scene["objects"][0] = {{"type", "hair"}, {"file", "model.hair"}, {"material", "hair"}};
       writeScene(f.scene, scene);
       f.named = f.dir / "model.hair";
     }, "no such file: "},
    {"hair_is_directory", [](CaseFiles& f) {
       sceneWithHair(f, test::twoStrandHair());
       fs::remove(f.named);
       fs::create_directory(f.named);
     }, "objects[0].file: is a directory: "},
    {"hair_unreadable", hair([](test::HairFileContents&) {}), ": cannot open the hair file: Permission denied", true},
    {"hair_empty", hairBytes([](std::string) { return std::string(); }), "': truncated header: 0 bytes"},
    {"hair_truncated", hairBytes([](std::string b) { return b.substr(0, b.size() - 1); }),
     "': truncated: the header's counts (2 strands, 5 points) need 292 bytes, the file has 291"},
    {"hair_trailing_bytes", hairBytes([](std::string b) { return b + "extra"; }),
     "': file size 297 bytes disagrees with the header's counts, which need 292"},
    {"hair_wrong_magic", hairBytes([](std::string b) { return "HIAR" + b.substr(4); }), "': wrong magic (not a .hair file)"},
    {"hair_strand_count_max_uint32", hair([](test::HairFileContents& c) {
       c.arrays = 0x02;
       c.segments.clear();
       c.thickness.clear();
       c.transparency.clear();
       c.colors.clear();
       c.strandCount = 0xFFFFFFFFu;
       c.defaultSegments = 0;
     }), "': 4294967295 strands but 5 points: every strand has at least one point"},
    {"hair_default_segments_overflow_32_bits", hair([](test::HairFileContents& c) {
       c.arrays = 0x02;
       c.segments.clear();
       c.thickness.clear();
       c.transparency.clear();
       c.colors.clear();
       c.strandCount = 1;
       c.defaultSegments = 0xFFFFFFFFu;  // 2^32 points
     }), "': segment counts overflow: the strands need more than 2^32 - 1 points"},
    {"hair_points_over_32_bits", [](CaseFiles& f) {
       // 65537 strands of 65535 segments need 2^32 + 65536 points.
       test::HairFileContents c;
       c.strandCount = 65537;
       c.pointCount = 65537;
       c.arrays = 0x03;
       c.segments.assign(65537, 65535);
       c.points.assign(3 * 65537, 0.0f);
       sceneWithHair(f, c);
     }, "': segment counts overflow: the strands need more than 2^32 - 1 points"},
    {"hair_nan_position", hair([](test::HairFileContents& c) { c.points[4] = kNaN; }),
     "': position of point 1 is nan (must be finite)"},
    {"hair_infinite_thickness", hair([](test::HairFileContents& c) { c.thickness[2] = kInf; }),
     "': thickness of point 2 is inf (must be finite and >= 0"},
    {"hair_negative_thickness", hair([](test::HairFileContents& c) { c.thickness[3] = -0.1f; }),
     "': thickness of point 3 is -0.100000 (must be finite and >= 0"},
    {"hair_negative_colour", hair([](test::HairFileContents& c) { c.colors[5] = -1; }),
     "': colour of point 1 is -1.000000 (must be finite and >= 0"},
    {"hair_transparency_over_one", hair([](test::HairFileContents& c) { c.transparency[0] = 2; }),
     "': transparency of point 0 is 2.000000 (must be finite and >= 0"},

    // An OBJ mesh a mesh object names.
    {"obj_empty", mesh(""), ": no faces"},
    {"obj_truncated_face", mesh("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2"), ":4: expected a face with at least 3 vertices"},
    {"obj_binary", mesh("\x89PNG\r\n\x1a\n"), ": no faces"},  // a PNG signature: unknown statements
    {"obj_nan_vertex", mesh("v nan 0 0\n"), ":1: expected a number, got 'nan'"},
    {"obj_infinite_vertex", mesh("v 0 inf 0\n"), ":1: expected a number, got 'inf'"},
    {"obj_vertex_overflows_double", mesh("v 0 0 1e999\n"), ":1: expected a number, got '1e999'"},
    {"obj_index_over_64_bits", mesh("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n"),
     ":4: expected a vertex index (1-based, or negative from the end), got '99999999999999999999'"},
    {"obj_index_over_32_bits", mesh("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4294967297\n"),
     ":4: vertex index 4294967297 is outside the 3 vertices defined so far"},

    // An EXR environment map.
    {"exr_missing", [](CaseFiles& f) {
       json scene = goodScene();
       scene["lights"][0] = {{"type", "environment"}, {"map", "sky.exr"}};
       writeScene(f.scene, scene);
       f.named = f.dir / "sky.exr";
     }, "no such file: "},
    {"exr_unreadable", map(skyWithTexel(glm::vec3(1)), unchanged), ": cannot open the EXR file: Permission denied", true},
    {"exr_empty", map(skyWithTexel(glm::vec3(1)), [](std::string) { return std::string(); }), ": cannot read the EXR file: "},
    {"exr_truncated", map(skyWithTexel(glm::vec3(1)), [](std::string b) { return b.substr(0, b.size() / 2); }),
     ": cannot read the EXR file: "},
    {"exr_wrong_magic", map(skyWithTexel(glm::vec3(1)), [](std::string b) { return "HAIR" + b.substr(4); }),
     ": cannot read the EXR file: "},
    {"exr_over_the_size_limit", map(skyWithTexel(glm::vec3(1)), widenDataWindow),
     ". The width of the data window exceeds the maximum width of 16384pixels."},
    {"exr_nan_texel", map(skyWithTexel(glm::vec3(kNaN)), unchanged), ": environment map texel (1, 1) is not finite"},
    {"exr_infinite_texel", map(skyWithTexel(glm::vec3(0, kInf, 0)), unchanged), ": environment map texel (1, 1) is not finite"},
};

// Test names, not bytes, in gtest's messages.
void PrintTo(const BadInput& bad, std::ostream* out) { *out << bad.name; }

std::set<fs::path> filesIn(const fs::path& dir) {
  std::set<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) files.insert(entry.path());
  return files;
}

class BadRenderInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadRenderInput, ExitsTwoNamingTheFileAndWritesNothing) {
  const BadInput& bad = GetParam();
  test::TemporaryDirectory directory;
  // Spaces and non-ASCII in every path the message has to name.
  CaseFiles f;
  f.dir = directory.path() / "scènes à tester";
  fs::create_directory(f.dir);
  f.scene = f.dir / "bad scène.json";
  f.named = f.scene;
  bad.setup(f);
  const fs::path output = directory.path() / "out.exr";
  test::writeFile(output, kPreviousRender);
  // As root, chmod 000 stops nobody reading: the render then runs as the
  // user nobody (setpriv), for whom the test's directories are opened up.
  std::vector<std::string> command = {HAIRVK_BINARY, "render", f.scene.string(), "-o", output.string(), "--device", "cpu"};
  if (bad.unreadable) {
    fs::permissions(f.named, fs::perms::none);
    if (::access(f.named.c_str(), R_OK) == 0) {
      if (::geteuid() != 0) GTEST_SKIP() << "chmod 000 does not stop this user from reading " << f.named;
      // The output's directory writable too: outputs are checked first.
      fs::permissions(directory.path(), fs::perms::all);
      fs::permissions(f.dir, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                 fs::perms::others_read | fs::perms::others_exec);
      command.insert(command.begin(), {"setpriv", "--reuid=65534", "--regid=65534", "--clear-groups"});
    }
  }
  const std::set<fs::path> before = filesIn(directory.path());

  const test::RunResult run =
      test::runCommand(command.front(), std::vector<std::string>(command.begin() + 1, command.end()), {}, directory);
  if (bad.unreadable) fs::permissions(f.named, fs::perms::owner_all);
  // In the XML report (--gtest_output=xml), for docs/robustness.md's table.
  RecordProperty("message", run.err);

  EXPECT_EQ(run.status, 2) << run.err;
  EXPECT_EQ(run.err.rfind("hairvk: error: ", 0), 0u) << run.err;
  EXPECT_NE(run.err.find(f.named.string()), std::string::npos) << "names " << f.named << ": " << run.err;
  EXPECT_NE(run.err.find(bad.problem), std::string::npos) << run.err;
  EXPECT_EQ(test::readFile(output), kPreviousRender);
  EXPECT_EQ(filesIn(directory.path()), before) << "the failed render wrote or removed a file";
}

INSTANTIATE_TEST_SUITE_P(Rows, BadRenderInput, ::testing::ValuesIn(kBadInputs),
                         [](const auto& info) { return std::string(info.param.name); });

// The control for the table: the good scene, from the same directory with
// spaces and non-ASCII, renders, and a render over an existing output
// replaces it; a directory in the output's place is an error before the
// render, which leaves the directory and no temporary file behind.
TEST(BadRenderInput, GoodSceneRendersAndAnOutputDirectoryIsAnError) {
  test::TemporaryDirectory directory;
  const fs::path dir = directory.path() / "scènes à tester";
  fs::create_directory(dir);
  const fs::path scene = dir / "good scène.json";
  writeScene(scene, goodScene());
  const fs::path output = directory.path() / "rendu à côté.exr";
  test::writeFile(output, kPreviousRender);
  test::RunResult run = test::runCommand(HAIRVK_BINARY, {"render", scene.string(), "-o", output.string(), "--device", "cpu"},
                                         {}, directory);
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(readExr(output.string()).image.width, 4u);

  const fs::path directoryOutput = directory.path() / "taken.exr";
  fs::create_directory(directoryOutput);
  const std::set<fs::path> before = filesIn(directory.path());
  run = test::runCommand(HAIRVK_BINARY, {"render", scene.string(), "-o", directoryOutput.string(), "--device", "cpu"}, {},
                         directory);
  EXPECT_EQ(run.status, 2) << run.err;
  EXPECT_NE(run.err.find(directoryOutput.string() + ": is a directory, expected an output file name"), std::string::npos)
      << run.err;
  EXPECT_EQ(run.err.find("render: pass"), std::string::npos) << "refused before any work: " << run.err;
  EXPECT_TRUE(fs::is_directory(directoryOutput));
  EXPECT_EQ(filesIn(directory.path()), before);
}

}  // namespace
}  // namespace hairvk
