// Scenes of numbers that each look valid but together exhaust the machine
// or the float range (issue 16 classes 3 and 8, docs/robustness.md): the
// hairvk binary refuses each before any work, exit 2, naming the field and
// the limit, every file of its directory unchanged; a film that would hold
// a non-finite pixel is never written; and the scene-writing aids (every
// error at once, the no-light warning) as the command line shows them.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/image_io.h"
#include "io/scene.h"
#include "geometry/generators.h"
#include "render/host_memory_plan.h"
#include "run_command.h"

namespace hairvk {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A scene that renders in a moment: a small fur ball under a white sky.
json goodScene() {
  return json::parse(R"({
    "camera": {"look_at": {"eye": [0, 0, 4], "target": [0, 0, 0], "up": [0, 1, 0]}, "resolution": [4, 4]},
    "film": {"spp": 1},
    "lights": [{"type": "environment", "radiance": [1, 1, 1]},
               {"type": "directional", "direction": [0, 1, 0], "irradiance": [1, 1, 1]},
               {"type": "sphere", "center": [3, 3, 3], "radius": 0.5, "radiance": [1, 1, 1]}],
    "materials": {"hair": {"type": "hair", "sigma_a": [0.5, 0.5, 0.5]}},
    "objects": [{"type": "hair", "generator": {"type": "furball", "strands": 16, "points_per_strand": 4,
                                               "root_radius": 0.01}, "material": "hair"}]
  })");
}

// Writes the scene's files into `dir`; returns hairvk's arguments.
using Setup = std::function<std::vector<std::string>(const fs::path& dir)>;

struct LimitCase {
  const char* name;
  Setup setup;
  const char* problem;  // in the message
};

void PrintTo(const LimitCase& c, std::ostream* out) { *out << c.name; }

std::vector<std::string> renderOf(const fs::path& dir, const json& scene, std::vector<std::string> extra = {}) {
  test::writeFile(dir / "scene.json", scene.dump(2));
  std::vector<std::string> args = {"render", (dir / "scene.json").string(), "-o", (dir / "out.exr").string()};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

// The good scene with `patch` (a JSON merge patch, RFC 7386) applied.
Setup patched(const char* patch, std::vector<std::string> extra = {}) {
  return [=](const fs::path& dir) {
    json scene = goodScene();
    scene.merge_patch(json::parse(patch));
    return renderOf(dir, scene, extra);
  };
}

// The good scene with the field at `pointer` set to `value` (JSON text).
Setup withField(const char* pointer, const char* value) {
  return [=](const fs::path& dir) {
    json scene = goodScene();
    scene[json::json_pointer(pointer)] = json::parse(value);
    return renderOf(dir, scene);
  };
}

// The hair object split at one radius, with `fields` added to it.
Setup split(const char* fields) {
  return [=](const fs::path& dir) {
    json scene = goodScene();
    scene["objects"][0].update(json::parse(fields));
    scene["objects"][0]["split_segments"] = 1;
    return renderOf(dir, scene);
  };
}

// The good scene lit by an 8x4 map whose texel (1, 1) is `texel`.
Setup map(float texel, const char* scale) {
  return [=](const fs::path& dir) {
    RgbImage sky{8, 4, std::vector<glm::vec3>(32, glm::vec3(1))};
    sky.pixels[9] = glm::vec3(texel);
    writeImage((dir / "sky.exr").string(), sky, {});
    json scene = goodScene();
    scene["lights"][0] = {{"type", "environment"}, {"map", "sky.exr"}, {"scale", json::parse(scale)}};
    return renderOf(dir, scene);
  };
}

// A Radiance .hdr of width x height texels of about 1, each scanline run-length
// encoded (runs of 127 and the rest, per component): 76 bytes a row at 1024.
std::string hdrMapBytes(uint32_t width, uint32_t height) {
  std::string bytes = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y " + std::to_string(height) + " +X " +
                      std::to_string(width) + "\n";
  std::string row = {2, 2, char(width >> 8), char(width & 0xFF)};
  for (const char value : {char(128), char(128), char(128), char(129)})
    for (uint32_t x = 0; x < width; x += 127) row += {char(128 + std::min(127u, width - x)), value};
  for (uint32_t y = 0; y < height; ++y) bytes += row;
  return bytes;
}

// The good scene lit by `sky.hdr` of width x height texels.
Setup hdrMap(uint32_t width, uint32_t height, std::vector<std::string> extra) {
  return [=](const fs::path& dir) {
    test::writeFile(dir / "sky.hdr", hdrMapBytes(width, height));
    json scene = goodScene();
    scene["lights"][0] = {{"type", "environment"}, {"map", "sky.hdr"}};
    return renderOf(dir, scene, extra);
  };
}

// The good scene lit by an 8x4 EXR whose header's data window says
// width x height (the file holds 8x4 texels: never read that far).
Setup exrMapDeclaring(int32_t width, int32_t height) {
  return [=](const fs::path& dir) {
    writeImage((dir / "sky.exr").string(), RgbImage{8, 4, std::vector<glm::vec3>(32, glm::vec3(1))}, {});
    std::string bytes = test::readFile(dir / "sky.exr");
    const std::string attribute("dataWindow\0box2i\0\x10\0\0\0", 21);
    const size_t at = bytes.find(attribute);
    EXPECT_NE(at, std::string::npos);
    const int32_t window[4] = {0, 0, width - 1, height - 1};
    bytes.replace(at + attribute.size(), sizeof window, reinterpret_cast<const char*>(window), sizeof window);
    test::writeFile(dir / "sky.exr", bytes);
    json scene = goodScene();
    scene["lights"][0] = {{"type", "environment"}, {"map", "sky.exr"}};
    return renderOf(dir, scene);
  };
}

// The good scene's hair from model.pbrt, which includes a.pbrt, which
// includes big.pbrt: one curve, then `bytes` of spaces (a comment would do
// as well), counted before big.pbrt is read.
Setup pbrtIncluding(uint64_t bytes, std::vector<std::string> extra) {
  return [=](const fs::path& dir) {
    test::writeFile(dir / "model.pbrt", "Include \"a.pbrt\"\n");
    test::writeFile(dir / "a.pbrt", "Include \"big.pbrt\"\n");
    test::writeFile(dir / "big.pbrt",
                    "Shape \"curve\" \"point3 P\" [0 0 0 0 0.1 0 0 0.2 0 0 0.3 0] \"float width\" [0.01]\n" +
                        std::string(bytes, ' '));
    json scene = goodScene();
    scene["objects"][0] = {{"type", "hair"}, {"file", "model.pbrt"}, {"material", "hair"}};
    return renderOf(dir, scene, extra);
  };
}

const LimitCase kLimitCases[] = {
    // Class 3: allocations that each field allows but together are unbounded.
    {"generator_of_1e7_strands_of_400_points",
     patched(R"({"objects": [{"type": "hair", "generator": {"type": "furball", "strands": 10000000,
                 "points_per_strand": 400}, "material": "hair"}]})"),
     "scene.json: objects[0].generator: 10000000 strands of 400 points plan 848.0 GiB of host memory; the scene "
     "would need 907.6 GiB, more than the limit of 8.0 GiB (--max-host-memory GIB raises it)"},
    {"generator_over_a_raised_limit",
     patched(R"({"objects": [{"type": "hair", "generator": {"type": "furball", "strands": 10000000,
                 "points_per_strand": 400}, "material": "hair"}]})",
             {"--max-host-memory", "500"}),
     "more than the limit of 500.0 GiB"},
    {"groom_of_1e7_strands_of_1000_points",
     patched(R"({"objects": [{"type": "hair", "generator": {"type": "groom", "scalp": {"ellipsoid": {"radii": [1, 1, 1]}},
                 "strands": 10000000, "points_per_strand": 1000}, "material": "hair"}]})"),
     "scene.json: objects[0].generator: 10000000 strands of 1000 points plan "},
    {"small_scene_under_a_lowered_limit", patched("{}", {"--max-host-memory", "0.000001"}),
     "scene.json: objects[0].generator: 16 strands of 4 points plan 12.0 KiB of host memory; the scene would "
     "need 13.9 KiB, more than the limit of 1.0 KiB"},
    {"split_radius_1e_minus_300", split(R"({"radius": 1e-300})"),
     "scene.json: objects[0].split_segments: split 48 segments into infinitely many pieces (a radius rounds to 0 in "
     "float) plan more than 2^64 bytes of host memory"},
    {"split_radius_scale_1e_minus_300", split(R"({"radius_scale": 1e-300})"),
     "objects[0].split_segments: split 48 segments into infinitely many pieces"},
    {"split_radius_1e_minus_9", split(R"({"radius": 1e-9})"), "objects[0].split_segments: split 48 segments into "},
    // The host BVH's split references, counted from the loaded curves before the tree is built.
    {"split_references_over_a_lowered_limit",
     patched(R"({"objects": [{"type": "hair", "generator": {"type": "furball", "strands": 2000, "points_per_strand": 2,
                 "root_radius": 0.001, "tip_radius": 0.001}, "material": "hair"}]})",
             {"--max-host-memory", "0.001"}),
     "scene.json: objects[0]: its BVH's "},
    // An environment map is planned from its header, before its texels are read.
    {"environment_exr_header_of_16384_squared", exrMapDeclaring(16384, 16384),
     "scene.json: lights[0].map: 16384x16384 texels plan 10.0 GiB of host memory; the scene would need 14.0 GiB, "
     "more than the limit of 8.0 GiB (--max-host-memory GIB raises it)"},
    {"environment_hdr_over_a_lowered_limit", hdrMap(1024, 1024, {"--max-host-memory", "0.02"}),
     "scene.json: lights[0].map: 1024x1024 texels plan 40.0 MiB of host memory; the scene would need 56.0 MiB, more "
     "than the limit of 20.5 MiB"},
    // The files a pbrt file includes, each planned before it is read.
    {"pbrt_include_over_a_lowered_limit", pbrtIncluding(1 << 20, {"--max-host-memory", "0.01"}),
     "scene.json: objects[0].file: DIR/a.pbrt:1: Include: DIR/big.pbrt: 1.0 MiB of pbrt text plan "},
    // Class 8: emission whose products overflow float.
    {"directional_irradiance_1e300", withField("/lights/1/irradiance", "[1e300, 1e300, 1e300]"),
     "scene.json: lights[1].irradiance[0]: expected at most 1e+20 (the float renderer's limit for light), got 1e+300"},
    {"sphere_radiance_1e300", withField("/lights/2/radiance", "[1, 1e300, 1]"),
     "scene.json: lights[2].radiance[1]: expected at most 1e+20 (the float renderer's limit for light), got 1e+300"},
    {"environment_radiance_3e38", withField("/lights/0/radiance", "[3e38, 3e38, 3e38]"),
     "scene.json: lights[0].radiance[0]: expected at most 1e+20"},
    {"sun_cone_radiance_overflows", withField("/lights/1/angular_diameter_deg", "1e-12"),
     "scene.json: lights[1]: irradiance 1 over angular_diameter_deg 1e-12 is a radiance of "},
    {"environment_scale_1e300", map(1, "1e300"),
     "scene.json: lights[0].scale: expected at most 1e+20 (the float renderer's limit for light), got 1e+300"},
    {"environment_texels_3e38", map(3e38f, "1"),
     "scene.json: lights[0].map: "},
    {"environment_texels_times_scale", map(1e19f, "[1, 100, 1]"),
     "sky.exr: environment map texel (1, 1) of 1e+19 times the scale 100 is 1e+21, more than 1e+20, the float "
     "renderer's limit for light"},
    // The commands that plan a scene as render does take the same option.
    {"bench_render_over_a_lowered_limit",
     [](const fs::path& dir) {
       renderOf(dir, goodScene());
       return std::vector<std::string>{"bench", "render", "--scene", (dir / "scene.json").string(), "--res", "4x4",
                                       "--spp", "1", "--max-host-memory", "0.000001"};
     },
     "scene.json: objects[0].generator: 16 strands of 4 points plan 12.0 KiB of host memory; the scene would need "},
    // A point past float's range: an eye at 1e300 was "up parallel to target - eye".
    {"camera_eye_1e300", withField("/camera/look_at/eye", "[0, 0, 1e300]"),
     "scene.json: camera.look_at.eye[2]: expected a number in [-1e+18, 1e+18] (the float renderer's limit for "
     "positions), got 1e+300"},
    {"sphere_centre_minus_1e19", withField("/lights/2/center", "[3, -1e19, 3]"),
     "scene.json: lights[2].center[1]: expected a number in [-1e+18, 1e+18]"},
};

// A listing of every file under `dir` with its contents.
std::map<fs::path, std::string> contentsOf(const fs::path& dir) {
  std::map<fs::path, std::string> contents;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) contents[entry.path()] = test::readFile(entry.path());
  return contents;
}

test::RunResult runHairvk(const test::TemporaryDirectory& directory, std::vector<std::string> args) {
  args.insert(args.begin(), {"-k", "5", "60", HAIRVK_BINARY});
  return test::runCommand("timeout", args, {}, directory);
}

class SceneLimit : public ::testing::TestWithParam<LimitCase> {};

TEST_P(SceneLimit, IsRefusedBeforeAnyWorkNamingTheFieldAndTheLimit) {
  test::TemporaryDirectory directory;
  const fs::path dir = directory.path() / "à tester";
  fs::create_directory(dir);
  const std::vector<std::string> args = GetParam().setup(dir);
  test::writeFile(dir / "out.exr", "the previous render");
  const std::map<fs::path, std::string> before = contentsOf(directory.path());
  const test::RunResult run = runHairvk(directory, args);
  RecordProperty("message", run.err);
  EXPECT_EQ(run.status, 2) << "(124: it hung; 4: it ran out of memory) " << run.err;
  EXPECT_EQ(run.err.rfind("hairvk: error: ", 0), 0u) << run.err;
  // DIR in a row's message: the scene's directory.
  std::string problem = GetParam().problem;
  for (size_t at; (at = problem.find("DIR")) != std::string::npos;) problem.replace(at, 3, dir.string());
  EXPECT_NE(run.err.find(problem), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("render: pass"), std::string::npos) << "rendered before refusing: " << run.err;
  EXPECT_EQ(contentsOf(directory.path()), before) << "the failed command changed a file";
}

INSTANTIATE_TEST_SUITE_P(Rows, SceneLimit, ::testing::ValuesIn(kLimitCases),
                         [](const auto& info) { return std::string(info.param.name); });

// The controls: the good scene renders (exit 0, finite pixels) under the
// default limit and with the limit raised, and at the emission limit itself.
TEST(SceneLimitControls, TheGoodSceneAndTheLimitsThemselvesRender) {
  for (const std::vector<std::string>& extra :
       std::vector<std::vector<std::string>>{{}, {"--max-host-memory", "64"}}) {
    test::TemporaryDirectory directory;
    json scene = goodScene();
    scene["lights"][1]["irradiance"] = json::parse("[1e20, 1e20, 1e20]");
    const test::RunResult run = runHairvk(directory, renderOf(directory.path(), scene, extra));
    ASSERT_EQ(run.status, 0) << run.err;
    const RgbImage image = readExr((directory.path() / "out.exr").string()).image;
    for (const glm::vec3& p : image.pixels) EXPECT_TRUE(std::isfinite(p.x + p.y + p.z));
  }
}

// The plan less the GPU's upload staging, which the CPU renderer does not use.
double cpuPlanned(const HostMemoryPlan& plan) { return double(plan.total() - plan.uploadStagingBytes()); }

// The plan bounds what the build takes: hairvk render's peak resident
// memory (getrusage of the finished child) above that of a scene without
// geometry is at most the planned bytes, for linear and cubic curves, a
// split and an environment map, on the CPU renderer (which also builds the
// host BVH). The map's case found its texels copied once more than planned
// (a conditional expression's result): measured 47.5 MiB against 40.1.
TEST(SceneLimitControls, ThePlanBoundsTheMeasuredPeak) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's shadow memory and quarantine are not the renderer's";
#endif
  auto peakKib = [](const test::TemporaryDirectory& directory, const json& scene) {
    test::writeFile(directory.path() / "scene.json", scene.dump());
    // Python's own memory is not among its children's (RUSAGE_CHILDREN).
    const test::RunResult run = test::runCommand(
        "python3",
        {"-c",
         "import resource, subprocess, sys; subprocess.run(sys.argv[1:], check=True, stderr=subprocess.DEVNULL); "
         "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)",
         HAIRVK_BINARY, "render", (directory.path() / "scene.json").string(), "-o", (directory.path() / "out.exr").string(),
         "--threads", "1"},
        {}, directory);
    EXPECT_EQ(run.status, 0) << run.err;
    return std::stod(run.out.empty() ? "0" : run.out);
  };
  test::TemporaryDirectory directory;
  json empty = goodScene();
  empty.erase("objects");
  const double baselineKib = peakKib(directory, empty);
  for (const char* variant : {R"({"curve_mode": "linear"})", R"({"curve_mode": "bspline"})", R"({"split_segments": 4})"}) {
    json scene = goodScene();
    scene["camera"]["resolution"] = json::parse("[8, 8]");
    scene["objects"][0]["generator"] = json::parse(R"({"type": "furball", "strands": 50000, "points_per_strand": 16})");
    scene["objects"][0].update(json::parse(variant));
    const double measured = (peakKib(directory, scene) - baselineKib) * 1024;
    Scene loaded = loadScene((directory.path() / "scene.json").string());
    HostMemoryPlan plan = planHostMemory(loaded);
    if (loaded.objects[0].maxSegmentLengthRadii > 0) {
      // The split's item, as the build adds it, from the generated model.
      plan.items.push_back(splitSegmentsItem(loaded.objects[0], generateFurBall(loaded.objects[0].generatorParams)));
    }
    RecordProperty(std::string("measured_") + variant, std::to_string(measured));
    const double planned = cpuPlanned(plan);
    std::printf("%s: measured %.1f MiB, planned %.1f MiB\n", variant, measured / 1048576, planned / 1048576);
    EXPECT_GT(measured, 0.3 * planned) << variant << ": the plan is far from what the build takes";
    EXPECT_LE(measured, planned) << variant << ": the build took more than planned";
  }
  // A 1024x1024 map (40 MiB built), the hair 16 strands.
  hdrMap(1024, 1024, {})(directory.path());
  const json mapScene = json::parse(test::readFile(directory.path() / "scene.json"));
  const double measured = (peakKib(directory, mapScene) - baselineKib) * 1024;
  const double planned = cpuPlanned(planHostMemory(loadScene((directory.path() / "scene.json").string())));
  std::printf("1024x1024 map: measured %.1f MiB, planned %.1f MiB\n", measured / 1048576, planned / 1048576);
  EXPECT_GT(measured, 0.3 * planned) << "map: the plan is far from what the build takes";
  EXPECT_LE(measured, planned) << "map: the build took more than planned";
}

// hairvk `args` run as python3's child: its exit status, stderr and peak
// resident memory in KiB (Python's own is not among its children's).
struct PeakRun {
  int status = -1;
  std::string err;
  double peakKib = 0;
};
PeakRun runMeasuringPeak(const test::TemporaryDirectory& directory, const std::vector<std::string>& args) {
  std::vector<std::string> command = {
      "-c",
      "import resource, subprocess, sys; run = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, "
      "stderr=subprocess.PIPE, text=True, errors='replace'); sys.stderr.write(run.stderr); "
      "print(run.returncode, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)",
      "timeout", "-k", "5", "60", HAIRVK_BINARY};
  command.insert(command.end(), args.begin(), args.end());
  const test::RunResult run = test::runCommand("python3", command, {}, directory);
  PeakRun result;
  result.err = run.err;
  if (std::sscanf(run.out.c_str(), "%d %lf", &result.status, &result.peakKib) != 2) result.status = -1;
  return result;
}

// The GPU renderer's downloads are planned (Scene::gpuPathPool): hairvk
// render --device gpu's peak resident memory at 1024x1024 above that at
// 128x128, a scene without geometry and a pool of 16384 paths at both
// sizes (so the same device buffers: lavapipe's device memory is host
// memory), is within the plan's difference (the film, a pass of chunk sums)
// and above 0.3 of it.
TEST(SceneLimitControls, ThePlanBoundsTheGpuRenderersMeasuredPeak) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's shadow memory and quarantine are not the renderer's";
#endif
  test::TemporaryDirectory directory;
  json scene = goodScene();
  scene.erase("objects");
  test::writeFile(directory.path() / "scene.json", scene.dump());
  Scene loaded = loadScene((directory.path() / "scene.json").string());
  loaded.gpuPathPool = 16384;
  auto measuredAndPlanned = [&](uint32_t side) {
    const std::string resolution = std::to_string(side) + "x" + std::to_string(side);
    const PeakRun run = runMeasuringPeak(
        directory, {"render", (directory.path() / "scene.json").string(), "-o", (directory.path() / "out.exr").string(),
                    "--device", "gpu", "--pool", "16384", "--res", resolution});
    EXPECT_EQ(run.status, 0) << run.err;
    loaded.camera.width = loaded.camera.height = side;
    return std::pair<double, double>(run.peakKib * 1024, double(planHostMemory(loaded).total()));
  };
  const auto [smallMeasured, smallPlanned] = measuredAndPlanned(128);
  const auto [largeMeasured, largePlanned] = measuredAndPlanned(1024);
  const double measured = largeMeasured - smallMeasured, planned = largePlanned - smallPlanned;
  RecordProperty("measured", std::to_string(measured));
  std::printf("GPU 1024x1024 over 128x128: measured %.1f MiB, planned %.1f MiB\n", measured / 1048576,
              planned / 1048576);
  EXPECT_GT(measured, 0.3 * planned) << "the plan is far from what the render takes";
  EXPECT_LE(measured, planned) << "the render took more than planned";
}

// A file a pbrt file includes, 1.5 GiB (sparse, so no disk), within the
// 2 GiB the reader takes but planned at 114 GiB, is refused naming it before
// a byte of it is read: the run's peak resident memory stays far below its
// size (read, it took 1.5 GiB, then failed on its first NUL byte).
TEST(SceneLimitControls, AHugeIncludedPbrtFileIsRefusedBeforeItIsRead) {
  test::TemporaryDirectory directory;
  const fs::path dir = directory.path();
  test::writeFile(dir / "model.pbrt", "Include \"big.pbrt\"\n");
  test::writeFile(dir / "big.pbrt", "");
  fs::resize_file(dir / "big.pbrt", uint64_t(3) << 29);
  json scene = goodScene();
  scene["objects"][0] = {{"type", "hair"}, {"file", "model.pbrt"}, {"material", "hair"}};
  const PeakRun run = runMeasuringPeak(directory, renderOf(dir, scene));
  EXPECT_EQ(run.status, 2) << run.err;
  EXPECT_NE(run.err.find("scene.json: objects[0].file: " + (dir / "model.pbrt").string() + ":1: Include: " +
                         (dir / "big.pbrt").string() + ": 1.5 GiB of pbrt text plan "),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("more than the limit of 8.0 GiB (--max-host-memory GIB raises it)"), std::string::npos)
      << run.err;
#if !defined(__SANITIZE_ADDRESS__)
  EXPECT_LT(run.peakKib, 256 * 1024) << "read before it was refused";
#endif
  EXPECT_EQ(fs::file_size(dir / "big.pbrt"), uint64_t(3) << 29);
}

// tradeoff takes the limit too. It announces its reference before building
// it, so the refusal is its second line, before any render (no pass, no CSV).
TEST(SceneLimitControls, TradeoffRefusesAPlanOverALoweredLimit) {
  test::TemporaryDirectory directory;
  const fs::path dir = directory.path();
  renderOf(dir, goodScene());
  const std::map<fs::path, std::string> before = contentsOf(dir);
  const test::RunResult run =
      runHairvk(directory, {"tradeoff", (dir / "scene.json").string(), "--knobs", "spp", "--device", "cpu", "-o",
                            (dir / "t.csv").string(), "--max-host-memory", "0.000001"});
  EXPECT_EQ(run.status, 2) << run.err;
  EXPECT_NE(run.err.find("hairvk: error: " + (dir / "scene.json").string() +
                         ": objects[0].generator: 16 strands of 4 points plan 12.0 KiB of host memory; the scene "
                         "would need 13.9 KiB, more than the limit of 1.0 KiB (--max-host-memory GIB raises it)"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(run.err.find("render: pass"), std::string::npos) << run.err;
  EXPECT_EQ(contentsOf(dir), before) << "the failed command changed a file";
}

// A map within the limit renders: the 1024x1024 map refused above under a
// raised limit, and an EXR map whose header says its true size.
TEST(SceneLimitControls, AMapWithinTheLimitRenders) {
  for (const hairvk::Setup& setup : {hdrMap(1024, 1024, {"--max-host-memory", "0.06"}), exrMapDeclaring(8, 4)}) {
    test::TemporaryDirectory directory;
    const test::RunResult run = runHairvk(directory, setup(directory.path()));
    ASSERT_EQ(run.status, 0) << run.err;
    const RgbImage image = readExr((directory.path() / "out.exr").string()).image;
    for (const glm::vec3& p : image.pixels) EXPECT_TRUE(std::isfinite(p.x + p.y + p.z));
  }
}

// The last guard: a film holding a non-finite pixel is never written. A
// checkpoint with an infinite pixel, resumed, makes one; render exits 2
// and leaves the checkpoint and the output as they were, with or without
// --checkpoint (which would write it after every pass).
TEST(SceneLimitControls, AFilmWithANonFinitePixelIsNeverWritten) {
  for (const std::vector<std::string>& extra :
       std::vector<std::vector<std::string>>{{}, {"--checkpoint", "0.000001"}}) {
    test::TemporaryDirectory directory;
    const fs::path dir = directory.path();
    std::vector<std::string> args = renderOf(dir, goodScene());
    test::RunResult run = runHairvk(directory, args);
    ASSERT_EQ(run.status, 0) << run.err;
    ExrFile checkpoint = readExr((dir / "out.exr").string());
    checkpoint.image.pixels[5] = glm::vec3(0, std::numeric_limits<float>::infinity(), 0);
    writeImage((dir / "checkpoint.exr").string(), checkpoint.image, checkpoint.metadata);
    for (const std::string output : {"out.exr", "checkpoint.exr"}) {
      const std::map<fs::path, std::string> before = contentsOf(dir);
      std::vector<std::string> resume = {"render", (dir / "scene.json").string(), "-o", (dir / output).string(),
                                         "--resume", (dir / "checkpoint.exr").string(), "--spp", "3"};
      resume.insert(resume.end(), extra.begin(), extra.end());
      run = runHairvk(directory, resume);
      EXPECT_EQ(run.status, 2) << run.err;
      EXPECT_NE(run.err.find("hairvk: error: render: pixel (1, 1) is not finite after 2 samples per pixel; nothing written"),
                std::string::npos)
          << run.err;
      EXPECT_EQ(contentsOf(dir), before) << output << " written";
    }
  }
}

// Every error of a scene in one run, one a line; a scene without light
// warns and renders.
TEST(SceneAuthoring, ErrorsAllAtOnceAndTheNoLightWarning) {
  test::TemporaryDirectory directory;
  json scene = goodScene();
  scene["camera"]["fov"] = 30;
  scene["film"]["spp"] = 0;
  scene["objects"][0]["material"] = "hiar";
  test::RunResult run = runHairvk(directory, renderOf(directory.path(), scene));
  const std::string file = (directory.path() / "scene.json").string();
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.err, "hairvk: error: " + file + ": camera.fov: unknown field; did you mean \"vfov_deg\"?\n" + file +
                         ": film.spp: expected an integer in [1, 16777216], got 0\n" + file +
                         ": objects[0].material: expected the name of a material in \"materials\", got \"hiar\"; did "
                         "you mean \"hair\"?\n");

  scene = goodScene();
  scene.erase("lights");
  run = runHairvk(directory, renderOf(directory.path(), scene));
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.err.rfind("hairvk: warning: " + file + ": the scene has no light: the image will be black", 0), 0u) << run.err;
  EXPECT_TRUE(fs::exists(directory.path() / "out.exr"));
}

}  // namespace
}  // namespace hairvk
