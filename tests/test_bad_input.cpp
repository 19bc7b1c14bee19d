// Bad input to `hairvk render` (docs/robustness.md lists every row): each
// case writes a scene and the files it names into a fresh directory that
// already holds a good out.exr, runs the hairvk binary, and expects exit 2,
// a message naming the file (and the field where there is one) and the
// problem, out.exr as it was and no other new file.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fuzz/hair_file_bytes.h"
#include "io/image_io.h"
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

// ---------------------------------------------------------------------------
// Hostile input to every command (docs/robustness.md, "Hostile input to
// every command"): each row sets up files in a fresh directory and gives
// hairvk's arguments. hairvk must finish within 60 s (no read that blocks,
// no endless file), exit 2 with a message that starts "hairvk: error: " and
// holds the row's problem, do no work first (no pass, no reference render
// printed) and leave every file of the directory as it was.

using Setup = std::function<std::vector<std::string>(const fs::path& dir)>;

struct HostileInput {
  const char* name;
  Setup setup;          // writes the files, returns the arguments after `hairvk`
  const char* problem;  // in the message
};

void PrintTo(const HostileInput& bad, std::ostream* out) { *out << bad.name; }

// The good scene at `path`, its output a 4x4 image.
std::string scene(const fs::path& path) {
  writeScene(path, goodScene());
  return path.string();
}

// A render of the good scene by the hairvk binary, spp 1.
std::string render(const fs::path& dir, const std::string& name, uint32_t seed, const std::string& resolution = "4x4") {
  const fs::path scenePath = dir / "render scene.json";
  if (!fs::exists(scenePath)) writeScene(scenePath, goodScene());
  const std::string out = (dir / name).string();
  test::TemporaryDirectory logs;
  const test::RunResult run = test::runCommand(
      HAIRVK_BINARY, {"render", scenePath.string(), "-o", out, "--seed", std::to_string(seed), "--res", resolution}, {},
      logs);
  if (run.status != 0) throw std::runtime_error("the good render failed: " + run.err);
  return out;
}

// An EXR as merge takes it (the scene hash of `render`'s scene) with the
// given changes.
std::string exrWith(const fs::path& dir, const std::string& name, const std::function<void(ExrFile&)>& edit) {
  ExrFile file = readExr(render(dir, ".template.exr", 99));
  fs::remove(dir / ".template.exr");
  edit(file);
  writeImage((dir / name).string(), file.image, file.metadata);
  return (dir / name).string();
}

std::string fifo(const fs::path& path) {
  if (::mkfifo(path.c_str(), 0644) != 0) throw std::runtime_error("mkfifo failed: " + path.string());
  return path.string();
}

std::string symlinkLoop(const fs::path& path) {
  fs::create_symlink(path.filename(), path);
  return path.string();
}

std::string tooLongName(const fs::path& dir, const std::string& extension) {
  return (dir / (std::string(300, 'n') + extension)).string();
}

// The good scene naming `file` for a hair object.
std::vector<std::string> renderWithHairFile(const fs::path& dir, const std::string& file) {
  json s = goodScene();
  s["objects"][0] = {{"type", "hair"}, {"file", file}, {"material", "hair"}};
  writeScene(dir / "scene.json", s);
  return {"render", (dir / "scene.json").string(), "-o", (dir / "out.exr").string()};
}

std::vector<std::string> renderWithMap(const fs::path& dir, const std::string& map) {
  json s = goodScene();
  s["lights"][0] = {{"type", "environment"}, {"map", map}};
  writeScene(dir / "scene.json", s);
  return {"render", (dir / "scene.json").string(), "-o", (dir / "out.exr").string()};
}

std::vector<std::string> renderWithMesh(const fs::path& dir, const std::string& mesh) {
  json s = goodScene();
  s["objects"].push_back({{"type", "mesh"}, {"file", mesh}, {"material", "floor"}});
  writeScene(dir / "scene.json", s);
  return {"render", (dir / "scene.json").string(), "-o", (dir / "out.exr").string()};
}

std::vector<std::string> renderArgs(const fs::path& dir, std::vector<std::string> extra) {
  std::vector<std::string> args = {"render", scene(dir / "scene.json"), "-o", (dir / "out.exr").string()};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

std::vector<std::string> mergeArgs(const fs::path& dir, std::vector<std::string> inputs) {
  std::vector<std::string> args = {"merge"};
  args.insert(args.end(), inputs.begin(), inputs.end());
  args.insert(args.end(), {"-o", (dir / "merged.exr").string()});
  return args;
}

const std::string kQueryHeader = "h,beta_m,beta_n,alpha_deg,eta,sigma_a_r,sigma_a_g,sigma_a_b,wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n";

const HostileInput kHostileInputs[] = {
    // Reads that would block or never end.
    {"scene_fifo", [](const fs::path& d) { return std::vector<std::string>{"render", fifo(d / "scene.json")}; },
     "scene.json: cannot open the scene file: not a regular file (a FIFO)"},
    {"scene_dev_zero", [](const fs::path&) { return std::vector<std::string>{"render", "/dev/zero"}; },
     "/dev/zero: cannot open the scene file: not a regular file (a character device)"},
    {"hair_fifo", [](const fs::path& d) { return renderWithHairFile(d, fifo(d / "model.hair")); },
     "objects[0].file: not a regular file (a FIFO): "},
    {"map_dev_zero", [](const fs::path& d) { return renderWithMap(d, "/dev/zero"); },
     "lights[0].map: not a regular file (a character device): /dev/zero"},
    {"merge_input_fifo", [](const fs::path& d) { return mergeArgs(d, {render(d, "a.exr", 1), fifo(d / "b.exr")}); },
     "b.exr: cannot open the EXR file: not a regular file (a FIFO)"},
    {"merge_input_dev_zero", [](const fs::path& d) { return mergeArgs(d, {render(d, "a.exr", 1), "/dev/zero"}); },
     "/dev/zero: cannot open the EXR file: not a regular file (a character device)"},
    {"convert_input_fifo",
     [](const fs::path& d) {
       return std::vector<std::string>{"convert", fifo(d / "in.exr"), (d / "out.png").string()};
     },
     "in.exr: cannot open the EXR file: not a regular file (a FIFO)"},
    {"info_input_dev_zero", [](const fs::path&) { return std::vector<std::string>{"info", "/dev/zero"}; },
     "/dev/zero: cannot open the EXR file: not a regular file (a character device)"},
    {"bsdf_in_fifo",
     [](const fs::path& d) {
       return std::vector<std::string>{"bsdf", "--in", fifo(d / "q.csv"), "--out", (d / "r.csv").string()};
     },
     "q.csv: cannot open the CSV file: not a regular file (a FIFO)"},

    // Filesystem errors: bad input naming the path, never an internal error.
    {"scene_symlink_loop", [](const fs::path& d) { return std::vector<std::string>{"render", symlinkLoop(d / "loop.json")}; },
     "loop.json: cannot open the scene file: Too many levels of symbolic links"},
    {"scene_name_too_long", [](const fs::path& d) { return std::vector<std::string>{"render", tooLongName(d, ".json")}; },
     ".json: cannot open the scene file: File name too long"},
    {"hair_symlink_loop", [](const fs::path& d) { return renderWithHairFile(d, symlinkLoop(d / "loop.hair")); },
     "objects[0].file: Too many levels of symbolic links: "},
    {"hair_name_too_long", [](const fs::path& d) { return renderWithHairFile(d, tooLongName(d, ".hair")); },
     "objects[0].file: File name too long: "},
    {"obj_symlink_loop", [](const fs::path& d) { return renderWithMesh(d, symlinkLoop(d / "loop.obj")); },
     "objects[1].file: Too many levels of symbolic links: "},
    {"map_name_too_long", [](const fs::path& d) { return renderWithMap(d, tooLongName(d, ".exr")); },
     "lights[0].map: File name too long: "},
    {"merge_input_symlink_loop",
     [](const fs::path& d) { return mergeArgs(d, {render(d, "a.exr", 1), symlinkLoop(d / "loop.exr")}); },
     "loop.exr: cannot open the EXR file: Too many levels of symbolic links"},
    {"merge_input_name_too_long",
     [](const fs::path& d) { return mergeArgs(d, {render(d, "a.exr", 1), tooLongName(d, ".exr")}); },
     ".exr: cannot open the EXR file: File name too long"},
    {"output_name_too_long", [](const fs::path& d) { return renderArgs(d, {"-o", tooLongName(d, ".exr")}); },
     ": the file name is 304 bytes, more than the 255 its directory allows"},

    // Outputs that are the same file as an input, by identity, not spelling.
    {"output_is_the_scene",
     [](const fs::path& d) {
       const std::string s = scene(d / "scene.exr");
       return std::vector<std::string>{"render", s, "-o", (d / "." / "scene.exr").string()};
     },
     "the output is the same file as the input "},
    {"film_output_names_the_scene",
     [](const fs::path& d) {
       json s = goodScene();
       s["film"]["output"] = (d / "scene.exr").string();
       writeScene(d / "scene.exr", s);
       return std::vector<std::string>{"render", (d / "scene.exr").string()};
     },
     "the output is the same file as the input "},
    {"output_is_the_environment_map",
     [](const fs::path& d) {
       writeImage((d / "sky.exr").string(), skyWithTexel(glm::vec3(1)), {});
       std::vector<std::string> args = renderWithMap(d, "sky.exr");
       args[3] = (d / "sky.exr").string();
       return args;
     },
     "the output is the same file as the input "},
    {"output_is_a_hard_link_of_the_hair_file",
     [](const fs::path& d) {
       test::writeFile(d / "model.hair", test::hairFileBytes(test::twoStrandHair()));
       fs::create_hard_link(d / "model.hair", d / "link.exr");
       std::vector<std::string> args = renderWithHairFile(d, "model.hair");
       args[3] = (d / "link.exr").string();
       return args;
     },
     "the output is the same file as the input "},
    {"tradeoff_output_is_the_scene",
     [](const fs::path& d) {
       const std::string s = scene(d / "scene.json");
       return std::vector<std::string>{"tradeoff", s, "--knobs", "spp", "-o", s};
     },
     "the output is the same file as the input "},
    {"merge_output_is_an_input",
     [](const fs::path& d) {
       const std::string a = render(d, "a.exr", 1), b = render(d, "b.exr", 2);
       return std::vector<std::string>{"merge", a, b, "-o", a};
     },
     "the output is the same file as the input "},
    {"convert_output_is_a_symlink_to_the_input",
     [](const fs::path& d) {
       const std::string in = render(d, "a.exr", 1);
       fs::create_symlink("a.exr", d / "a.png");
       return std::vector<std::string>{"convert", in, (d / "a.png").string()};
     },
     "the output is the same file as the input "},
    {"bsdf_out_is_in",
     [](const fs::path& d) {
       test::writeFile(d / "q.csv", kQueryHeader + "0.3,0.3,0.3,2,1.55,0.5,0.5,0.5,0.3,0.5,0.8,-0.2,0.1,0.9\n");
       return std::vector<std::string>{"bsdf", "--in", (d / "q.csv").string(), "--out", (d / "." / "q.csv").string()};
     },
     "the output is the same file as the input "},

    // Integers that would wrap.
    {"res_width_wraps", [](const fs::path& d) { return renderArgs(d, {"--res", "4294967312x16"}); },
     "--res = '4294967312x16' is not WxH with W and H in [1, 16384]"},
    {"res_height_wraps", [](const fs::path& d) { return renderArgs(d, {"--res", "16x4294967297"}); },
     "--res = '16x4294967297' is not WxH with W and H in [1, 16384]"},
    {"res_over_64_bits", [](const fs::path& d) { return renderArgs(d, {"--res", "99999999999999999999x4"}); },
     "is not WxH with W and H in [1, 16384]"},
    {"res_with_space", [](const fs::path& d) { return renderArgs(d, {"--res", "4x 4"}); },
     "--res = '4x 4' is not WxH"},
    {"seed_over_32_bits", [](const fs::path& d) { return renderArgs(d, {"--seed", "4294967296"}); },
     "--seed = '4294967296' is not an integer in [0, 4294967295]"},
    {"spp_with_plus_sign", [](const fs::path& d) { return renderArgs(d, {"--spp", "+4"}); },
     "--spp = '+4' is not an integer in [1, 16777216]"},
    {"spp_with_leading_space", [](const fs::path& d) { return renderArgs(d, {"--spp", " 4"}); },
     "--spp = ' 4' is not an integer in [1, 16777216]"},
    {"threads_negative", [](const fs::path& d) { return renderArgs(d, {"--threads", "-1"}); },
     "--threads = '-1' is not an integer in [0, 1024]"},

    // merge trusts nothing in its inputs.
    {"merge_spp_negative",
     [](const fs::path& d) {
       return mergeArgs(d, {render(d, "a.exr", 1), exrWith(d, "b.exr", [](ExrFile& f) {
                              f.metadata.spp = 0xFFFFFFFFu;  // written as the int -1
                              f.metadata.seeds = {2};
                            })});
     },
     "b.exr: attribute \"spp\" is -1, not a sample count >= 1"},
    {"merge_spp_sum_overflows",
     [](const fs::path& d) {
       const auto big = [](uint32_t seed) {
         return [seed](ExrFile& f) {
           f.metadata.spp = 0x7FFFFFFFu;
           f.metadata.seeds = {seed};
         };
       };
       return mergeArgs(d, {exrWith(d, "a.exr", big(1)), exrWith(d, "b.exr", big(2))});
     },
     "b.exr: the inputs' spp sum to 4294967294 with this one, more than 2147483647"},
    {"merge_red_channel_only",
     [](const fs::path& d) {
       const std::string a = render(d, "a.exr", 1);
       test::writeFile(d / "b.exr", test::readFile(render(d, "b.exr", 2)));
       // "B" and "G" renamed in the channel list: an image of channels R, X, Y.
       std::string bytes = test::readFile(d / "b.exr");
       const size_t list = bytes.find(std::string("channels\0chlist\0", 16));
       bytes[list + 16 + 4] = 'X';
       bytes[list + 16 + 4 + 18] = 'Y';
       test::writeFile(d / "b.exr", bytes);
       return mergeArgs(d, {a, (d / "b.exr").string()});
     },
     "b.exr: has the channels R, X, Y but no G; expected R, G and B"},
    {"merge_different_scenes",
     [](const fs::path& d) {
       const std::string a = render(d, "a.exr", 1);
       json other = goodScene();
       other["lights"][0]["radiance"] = {2, 2, 2};
       writeScene(d / "render scene.json", other);
       return mergeArgs(d, {a, render(d, "b.exr", 2)});
     },
     "b.exr: a render of another scene: its hairvk:sceneHash"},
    {"merge_different_sizes",
     [](const fs::path& d) { return mergeArgs(d, {render(d, "a.exr", 1), render(d, "b.exr", 2, "4x2")}); },
     "b.exr: a render of another scene"},  // the resolution is part of the scene hash
    {"merge_same_file_twice",
     [](const fs::path& d) {
       const std::string a = render(d, "a.exr", 1);
       return mergeArgs(d, {a, render(d, "b.exr", 2), (d / "." / "a.exr").string()});
     },
     "a.exr: the same file as "},
    {"merge_repeated_seed",
     [](const fs::path& d) {
       const std::string a = render(d, "a.exr", 7);
       fs::copy_file(a, d / "copy.exr");
       return mergeArgs(d, {a, (d / "copy.exr").string()});
     },
     "copy.exr: seed 7 is also in "},
    {"merge_seed_repeated_through_an_earlier_merge",
     [](const fs::path& d) {
       const std::string a = render(d, "a.exr", 1), b = render(d, "b.exr", 2);
       test::TemporaryDirectory logs;
       test::runCommand(HAIRVK_BINARY, {"merge", a, b, "-o", (d / "ab.exr").string()}, {}, logs);
       return mergeArgs(d, {(d / "ab.exr").string(), render(d, "c.exr", 2)});
     },
     "c.exr: seed 2 is also in "},
    {"merge_without_scene_hash",
     [](const fs::path& d) {
       return mergeArgs(d, {render(d, "a.exr", 1), exrWith(d, "b.exr", [](ExrFile& f) {
                              f.metadata.sceneHash.clear();
                              f.metadata.seeds = {2};
                            })});
     },
     "b.exr: no hairvk:sceneHash attribute"},
    {"merge_non_finite_pixel",
     [](const fs::path& d) {
       return mergeArgs(d, {render(d, "a.exr", 1), exrWith(d, "b.exr", [](ExrFile& f) {
                              f.image.pixels[5] = glm::vec3(kInf);
                              f.metadata.seeds = {2};
                            })});
     },
     "b.exr: pixel (1, 1) is not finite"},

    // Silent wrong data.
    {"map_luminance_only",
     [](const fs::path& d) {
       writeImage((d / "sky.exr").string(), skyWithTexel(glm::vec3(1)), {});
       std::string bytes = test::readFile(d / "sky.exr");
       const size_t list = bytes.find(std::string("channels\0chlist\0", 16));
       for (int channel = 0; channel < 3; ++channel) bytes[list + 16 + 4 + 18 * channel] = "YZW"[channel];
       test::writeFile(d / "sky.exr", bytes);
       return renderWithMap(d, "sky.exr");
     },
     "sky.exr: has the channels W, Y, Z but no R; expected R, G and B"},
    {"file_name_with_nul",
     [](const fs::path& d) {
       test::writeFile(d / "good.hair", test::hairFileBytes(test::twoStrandHair()));
       return renderWithHairFile(d, std::string("good.hair\0.junk", 15));
     },
     "objects[0].file: the file name contains a NUL byte"},
    {"bsdf_number_with_nul",
     [](const fs::path& d) {
       test::writeFile(d / "q.csv", kQueryHeader + std::string("0.3,0.3,0.3,2,1.55,0.5,0.5,0.5,0.3,0.5,0.8,-0.2,0.1,0.1\0" "9\n", 57));
       return std::vector<std::string>{"bsdf", "--in", (d / "q.csv").string(), "--out", (d / "r.csv").string()};
     },
     "column 'wi_z': '0.1<NUL>9' is not a number"},

    // Outputs checked before any work.
    {"tradeoff_output_directory_missing",
     [](const fs::path& d) {
       return std::vector<std::string>{"tradeoff", scene(d / "scene.json"), "--knobs", "spp", "-o",
                                       (d / "missing" / "t.csv").string()};
     },
     "missing/t.csv: the output directory does not exist"},
    {"merge_output_directory_missing",
     [](const fs::path& d) {
       return std::vector<std::string>{"merge", render(d, "a.exr", 1), render(d, "b.exr", 2), "-o",
                                       (d / "missing" / "m.exr").string()};
     },
     "missing/m.exr: the output directory does not exist"},
    {"output_is_a_directory",
     [](const fs::path& d) {
       fs::create_directory(d / "taken.exr");
       return renderArgs(d, {"-o", (d / "taken.exr").string()});
     },
     "taken.exr: is a directory, expected an output file name"},
    // A pbrt file's Include was read with an ifstream, past every check:
    // a FIFO there hung, /dev/zero never ended.
    {"pbrt_include_fifo",
     [](const fs::path& d) {
       fifo(d / "pipe.pbrt");
       test::writeFile(d / "model.pbrt", "Include \"pipe.pbrt\"\n");
       return renderWithHairFile(d, "model.pbrt");
     },
     "pipe.pbrt: cannot open the pbrt file: not a regular file (a FIFO)"},
    {"pbrt_import_dev_zero",
     [](const fs::path& d) {
       test::writeFile(d / "model.pbrt", "Import \"/dev/zero\"\n");
       return renderWithHairFile(d, "model.pbrt");
     },
     "model.pbrt:1: Import: /dev/zero: cannot open the pbrt file: not a regular file (a character device)"},
    // std::filesystem::is_directory threw on a name too long (exit 4).
    {"bench_render_scenes_name_too_long",
     [](const fs::path& d) { return std::vector<std::string>{"bench", "render", "--scenes", tooLongName(d, "")}; },
     "' does not exist (File name too long); run from the repository root or pass --scenes DIR or --scene PATH"},
    // 10^8 queries, --count's largest, allocated until out of memory (std::bad_alloc, exit 4).
    {"bench_bsdf_count_over_the_memory_limit",
     [](const fs::path&) { return std::vector<std::string>{"bench", "bsdf", "--count", "100000000"}; },
     "bench bsdf: --count 100000000 plans "},
    // A CSV of millions of short rows: each held as read, as written and as
    // a query and result, planned from the file's lines before any is parsed.
    {"bsdf_in_rows_over_the_memory_limit",
     [](const fs::path& d) {
       std::string csv = kQueryHeader;
       for (int i = 0; i < 6000000; ++i) csv += "0\n";
       test::writeFile(d / "q.csv", csv);
       return std::vector<std::string>{"bsdf", "--in", (d / "q.csv").string(), "--out", (d / "r.csv").string()};
     },
     "q.csv: 6000000 lines of rows plan "},
    // bench trace generated 10^7 strands of 10^4 segments unplanned (std::bad_alloc or the machine's memory).
    {"bench_trace_generator_over_the_memory_limit",
     [](const fs::path&) {
       return std::vector<std::string>{"bench", "trace", "furball", "--strands", "10000000", "--segments", "300"};
     },
     "bench trace: furball.generator: 10000000 strands of 301 points plan "},
    // A render whose header's data window says 16384 x 16384 (the file 4x4):
    // merge held a film and a part of that size (some 20 GB) before the read failed.
    {"merge_input_header_of_16384_squared",
     [](const fs::path& d) {
       std::string bytes = test::readFile(render(d, "b.exr", 2));
       const std::string attribute("dataWindow\0box2i\0\x10\0\0\0", 21);
       const int32_t window[4] = {0, 0, 16383, 16383};
       bytes.replace(bytes.find(attribute) + attribute.size(), sizeof window, reinterpret_cast<const char*>(window),
                     sizeof window);
       test::writeFile(d / "b.exr", bytes);
       return mergeArgs(d, {render(d, "a.exr", 1), (d / "b.exr").string()});
     },
     "b.exr: merging an image of the size its header declares plans "},
    // --max-host-memory in every command that plans host memory from its
    // input (only render had it): lowered under a small input's plan (the
    // scene's commands: test_scene_limits.cpp).
    {"merge_over_a_lowered_limit",
     [](const fs::path& d) {
       std::vector<std::string> args = mergeArgs(d, {render(d, "a.exr", 1), render(d, "b.exr", 2)});
       args.insert(args.end(), {"--max-host-memory", "0.000001"});
       return args;
     },
     "of host memory, more than the limit of 1.0 KiB (--max-host-memory GIB raises it)"},
    {"convert_over_a_lowered_limit",
     [](const fs::path& d) {
       return std::vector<std::string>{"convert", render(d, "a.exr", 1), (d / "a.png").string(), "--max-host-memory",
                                       "0.0000001"};
     },
     "a.exr: converting an image of the size its header declares plans "},
    {"bsdf_in_over_a_lowered_limit",
     [](const fs::path& d) {
       test::writeFile(d / "q.csv", kQueryHeader + "0.3,0.3,0.3,2,1.55,0.5,0.5,0.5,0.3,0.5,0.8,-0.2,0.1,0.9\n");
       return std::vector<std::string>{"bsdf", "--in", (d / "q.csv").string(), "--out", (d / "r.csv").string(),
                                       "--max-host-memory", "0.000001"};
     },
     "q.csv: 1 lines of rows plan "},
    {"bench_bsdf_over_a_lowered_limit",
     [](const fs::path&) {
       return std::vector<std::string>{"bench", "bsdf", "--count", "1000", "--max-host-memory", "0.000001"};
     },
     "bench bsdf: --count 1000 plans "},
    {"bench_trace_over_a_lowered_limit",
     [](const fs::path&) {
       return std::vector<std::string>{"bench", "trace", "furball", "--strands", "100", "--max-host-memory", "0.000001"};
     },
     "bench trace: furball.generator: 100 strands of 8 points plan "},
    {"output_is_a_fifo",  // the rename replaced the FIFO (as root, -o /dev/null would replace /dev/null)
     [](const fs::path& d) { return renderArgs(d, {"-o", fifo(d / "pipe.exr")}); },
     "pipe.exr: not a regular file (a FIFO), expected an output file name (a new or regular file)"},
    {"merge_output_is_a_fifo",
     [](const fs::path& d) {
       std::vector<std::string> args = mergeArgs(d, {render(d, "a.exr", 1), render(d, "b.exr", 2)});
       args.back() = fifo(d / "pipe.exr");
       return args;
     },
     "pipe.exr: not a regular file (a FIFO), expected an output file name"},
    // preview --save wrote OUT.exr and OUT.png over the scene's own files
    // (checked before the window opens, so no display is needed).
    {"preview_save_onto_the_scene",
     [](const fs::path& d) {
       writeScene(d / "scene.exr", goodScene());
       return std::vector<std::string>{"preview", (d / "scene.exr").string(), "--frames", "1", "--save",
                                       (d / "scene.exr").string()};
     },
     "scene.exr: the output is the same file as the input "},
    {"preview_save_variance_onto_the_environment_map",
     [](const fs::path& d) {
       writeImage((d / "sky.variance.exr").string(), skyWithTexel(glm::vec3(1)), {});
       const std::vector<std::string> args = renderWithMap(d, "sky.variance.exr");
       return std::vector<std::string>{"preview", args[1], "--frames", "1", "--save", (d / "sky.exr").string(),
                                       "--save-variance"};
     },
     "sky.variance.exr: the output is the same file as the input "},
    {"preview_save_directory_missing",
     [](const fs::path& d) {
       return std::vector<std::string>{"preview", scene(d / "scene.json"), "--frames", "1", "--save",
                                       (d / "missing" / "p.exr").string()};
     },
     "missing/p.exr: the output directory does not exist"},
    {"preview_save_name_too_long",  // std::filesystem::is_directory threw on it (exit 4)
     [](const fs::path& d) {
       return std::vector<std::string>{"preview", scene(d / "scene.json"), "--frames", "1", "--save",
                                       (d / std::string(300, 'n')).string() + "/p.exr"};
     },
     "the output directory does not exist"},
};

// A listing of every file under `dir` with its contents (a FIFO's are not
// read), to see that a failed command changed nothing.
std::map<fs::path, std::string> contentsOf(const fs::path& dir) {
  std::map<fs::path, std::string> contents;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const fs::file_status status = fs::symlink_status(entry.path());
    contents[entry.path()] = fs::is_regular_file(status) ? test::readFile(entry.path()) : "(not a regular file)";
  }
  return contents;
}

class HostileInputTest : public ::testing::TestWithParam<HostileInput> {};

TEST_P(HostileInputTest, ExitsTwoNamingTheProblemBeforeAnyWorkAndChangesNothing) {
  const HostileInput& bad = GetParam();
  test::TemporaryDirectory directory;
  const fs::path dir = directory.path() / "à tester";
  fs::create_directory(dir);
  std::vector<std::string> args = bad.setup(dir);
  const std::map<fs::path, std::string> before = contentsOf(directory.path());
  args.insert(args.begin(), {"-k", "5", "60", HAIRVK_BINARY});
  const test::RunResult run = test::runCommand("timeout", args, {}, directory);
  RecordProperty("message", run.err);
  EXPECT_EQ(run.status, 2) << "(124: it hung) " << run.err;
  EXPECT_EQ(run.err.rfind("hairvk: error: ", 0), 0u) << run.err;
  EXPECT_NE(run.err.find(bad.problem), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("render: pass"), std::string::npos) << "rendered before refusing: " << run.err;
  EXPECT_EQ(run.err.find("tradeoff: reference"), std::string::npos) << "rendered before refusing: " << run.err;
  EXPECT_EQ(contentsOf(directory.path()), before) << "the failed command changed a file";
}

INSTANTIATE_TEST_SUITE_P(Rows, HostileInputTest, ::testing::ValuesIn(kHostileInputs),
                         [](const auto& info) { return std::string(info.param.name); });

// The controls of that table. A seed above 2^31 is stored as the unsigned
// number it is; renders of one scene with different seeds merge (their
// spp summed, their seeds listed), and a merged image merges on with a
// render of a new seed; a legal output name of 255 bytes renders (its
// temporary name, shortened, fits too) and leaves no temporary file.
TEST(HostileInputControls, SeedsAreUnsignedAndRendersOfOneSceneMerge) {
  test::TemporaryDirectory directory;
  const fs::path dir = directory.path();
  const ExrFile a = readExr(render(dir, "a.exr", 3'000'000'000u));
  EXPECT_EQ(a.metadata.seed, 3'000'000'000u);
  EXPECT_EQ(a.metadata.seeds, std::vector<uint32_t>{3'000'000'000u});
  EXPECT_EQ(a.metadata.sceneHash.rfind("fnv1a64:", 0), 0u) << a.metadata.sceneHash;
  EXPECT_TRUE(a.metadataProblem.empty()) << a.metadataProblem;
  render(dir, "b.exr", 2);
  test::RunResult run = test::runCommand(
      HAIRVK_BINARY, {"merge", (dir / "a.exr").string(), (dir / "b.exr").string(), "-o", (dir / "ab.exr").string()}, {},
      directory);
  ASSERT_EQ(run.status, 0) << run.err;
  const ExrFile ab = readExr((dir / "ab.exr").string());
  EXPECT_EQ(ab.metadata.spp, 2u);
  EXPECT_EQ(ab.metadata.seeds, (std::vector<uint32_t>{3'000'000'000u, 2}));
  EXPECT_EQ(ab.metadata.sceneHash, a.metadata.sceneHash);
  render(dir, "c.exr", 5);
  run = test::runCommand(
      HAIRVK_BINARY, {"merge", (dir / "ab.exr").string(), (dir / "c.exr").string(), "-o", (dir / "abc.exr").string()},
      {}, directory);
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(readExr((dir / "abc.exr").string()).metadata.spp, 3u);

  const std::string longName = std::string(251, 'l') + ".exr";
  ASSERT_EQ(longName.size(), 255u);
  const std::set<fs::path> before = filesIn(dir);
  run = test::runCommand(HAIRVK_BINARY, {"render", (dir / "render scene.json").string(), "-o", (dir / longName).string()},
                         {}, directory);
  ASSERT_EQ(run.status, 0) << run.err;
  std::set<fs::path> expected = before;
  expected.insert(dir / longName);
  EXPECT_EQ(filesIn(dir), expected) << "no temporary file left";
}

}  // namespace
}  // namespace hairvk
