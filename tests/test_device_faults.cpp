// Vulkan failures part way through a GPU render (docs/robustness.md), made
// by HAIRVK_INJECT_VK_ERROR: `hairvk render --device gpu` exits 3 naming the
// error, with the image of the passes finished before it (its spp attribute
// says how many) or, when none had, nothing written and an existing output
// left alone; `hairvk tradeoff` exits 3 without its CSV; a malformed value of
// the switch is an input error naming it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "io/image_io.h"
#include "run_command.h"

namespace hairvk {
namespace {

namespace fs = std::filesystem;

const std::string kPreviousRender = "the previous render";
constexpr const char* kSpp = "100";

// A small fur ball whose paths end within 9 rounds, so each chunk is two
// submissions (rounds, accumulate): 16x16 pixels in chunks of a 64-path
// pool make a pass of 8 submissions after the BVH build's (one more since the
// build reads its reference count back, split references).
const char* kScene = R"({
  "camera": {"look_at": {"eye": [0, 0, 4], "target": [0, 0, 0], "up": [0, 1, 0]}, "resolution": [16, 16]},
  "film": {"spp": 1},
  "integrator": {"max_depth": 8},
  "lights": [{"type": "environment", "radiance": [1, 1, 1]}],
  "materials": {"hair": {"type": "hair", "sigma_a": [0.5, 0.5, 0.5]}},
  "objects": [{"type": "hair", "generator": {"type": "furball", "strands": 16, "points_per_strand": 4,
                                             "root_radius": 0.01}, "material": "hair"}]
})";
constexpr uint32_t kSubmissionsBeforeFirstPass = 2;
constexpr uint32_t kSubmissionsPerPass = 8;

struct FaultyRender {
  test::TemporaryDirectory directory;
  fs::path output = directory.path() / "out.exr";
  test::RunResult run;
};

// Renders kScene on the GPU over an existing out.exr with the switch set to `fault`.
void renderWithFault(FaultyRender& r, const std::string& fault) {
  test::writeFile(r.directory.path() / "scene.json", kScene);
  test::writeFile(r.output, kPreviousRender);
  r.run = test::runCommand(HAIRVK_BINARY,
                           {"render", (r.directory.path() / "scene.json").string(), "-o", r.output.string(), "--spp",
                            kSpp, "--device", "gpu", "--pool", "64"},
                           {{"HAIRVK_INJECT_VK_ERROR", fault}}, r.directory);
}

std::set<std::string> filesIn(const fs::path& dir) {
  std::set<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) names.insert(entry.path().filename().string());
  return names;
}

struct FaultCase {
  const char* kind;    // as HAIRVK_INJECT_VK_ERROR spells it
  const char* result;  // the VkResult the message names
};

void PrintTo(const FaultCase& c, std::ostream* out) { *out << c.kind; }

class DeviceFaults : public ::testing::TestWithParam<FaultCase> {};

// The fault lands in the fourth pass: three whole passes are written, with
// spp 3 (the last pass the render reported) and finite pixels.
TEST_P(DeviceFaults, WritesThePassesFinishedBeforeTheFault) {
  FaultyRender r;
  const uint32_t submission = kSubmissionsBeforeFirstPass + 3 * kSubmissionsPerPass + 2;
  renderWithFault(r, std::to_string(submission) + ":" + GetParam().kind);
  EXPECT_EQ(r.run.status, 3) << r.run.err;
  EXPECT_NE(r.run.err.find(std::string("hairvk: Vulkan error: ")), std::string::npos) << r.run.err;
  EXPECT_NE(r.run.err.find(GetParam().result), std::string::npos) << r.run.err;
  const std::regex passLine("pass (\\d+)/100");
  std::string lastPass;
  for (auto it = std::sregex_iterator(r.run.err.begin(), r.run.err.end(), passLine);
       it != std::sregex_iterator(); ++it)
    lastPass = (*it)[1];
  EXPECT_EQ(lastPass, "3") << r.run.err;
  EXPECT_NE(r.run.err.find("wrote the 3 of 100 samples per pixel finished to " + r.output.string()), std::string::npos)
      << r.run.err;
  const ExrFile exr = readExr(r.output.string());
  EXPECT_EQ(exr.metadata.spp, 3u);
  EXPECT_EQ(exr.image.width, 16u);
  EXPECT_EQ(exr.image.height, 16u);
  size_t lit = 0;
  for (const glm::vec3& p : exr.image.pixels) {
    ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
    if (p != glm::vec3(0)) ++lit;
  }
  EXPECT_GT(lit, 0u);
  EXPECT_EQ(filesIn(r.directory.path()), (std::set<std::string>{"out.exr", "scene.json"}));
}

// Faults in the BVH build and in the first pass's first and last
// submissions: nothing written, the previous output untouched.
TEST_P(DeviceFaults, WritesNothingWhenNoPassFinished) {
  for (uint32_t submission : {1u, kSubmissionsBeforeFirstPass + 1, kSubmissionsBeforeFirstPass + kSubmissionsPerPass}) {
    FaultyRender r;
    renderWithFault(r, std::to_string(submission) + ":" + GetParam().kind);
    EXPECT_EQ(r.run.status, 3) << submission << ": " << r.run.err;
    EXPECT_NE(r.run.err.find(GetParam().result), std::string::npos) << r.run.err;
    EXPECT_EQ(r.run.err.find("pass 1/"), std::string::npos) << r.run.err;
    EXPECT_EQ(test::readFile(r.output), kPreviousRender);
    EXPECT_EQ(filesIn(r.directory.path()), (std::set<std::string>{"out.exr", "scene.json"}));
  }
}

// The trade-off study stops with the error and writes no CSV.
TEST_P(DeviceFaults, TradeoffExitsThreeWithoutItsCsv) {
  test::TemporaryDirectory directory;
  test::writeFile(directory.path() / "scene.json", kScene);
  const fs::path csv = directory.path() / "t.csv";
  const test::RunResult run = test::runCommand(
      HAIRVK_BINARY,
      {"tradeoff", (directory.path() / "scene.json").string(), "--res", "8x8", "--spp", "1", "--reference-spp", "2",
       "--knobs", "spp", "-o", csv.string()},
      {{"HAIRVK_INJECT_VK_ERROR", std::string("3:") + GetParam().kind}}, directory);
  EXPECT_EQ(run.status, 3) << run.err;
  EXPECT_NE(run.err.find(GetParam().result), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(csv));
}

INSTANTIATE_TEST_SUITE_P(Results, DeviceFaults,
                         ::testing::Values(FaultCase{"device-lost", "VK_ERROR_DEVICE_LOST"},
                                           FaultCase{"out-of-device-memory", "VK_ERROR_OUT_OF_DEVICE_MEMORY"}),
                         [](const auto& info) { return std::string(info.param.result); });

// A typo in the switch must not pass for a test that injected nothing.
TEST(DeviceFaultSwitch, MalformedValuesAreInputErrorsNamingThem) {
  for (const char* value : {"", "device-lost", "0:device-lost", "-1:device-lost", "3", "3:", "3:lost",
                            "3:device-lost:", " 3:device-lost", "99999999999999999999:device-lost"}) {
    FaultyRender r;
    renderWithFault(r, value);
    EXPECT_EQ(r.run.status, 2) << "'" << value << "': " << r.run.err;
    EXPECT_NE(r.run.err.find(std::string("hairvk: error: HAIRVK_INJECT_VK_ERROR='") + value +
                             "': expected <n>:device-lost or <n>:out-of-device-memory"),
              std::string::npos)
        << r.run.err;
    EXPECT_EQ(test::readFile(r.output), kPreviousRender);
  }
}

}  // namespace
}  // namespace hairvk
