// The hairvk binary's command line as a user meets it (HAIRVK_BINARY, as a
// subprocess): --help on every command exits 0 on stdout, --version, a
// render whose options come before the scene as --opt=value, tradeoff
// --device cpu without Vulkan as render --device cpu runs, and every
// command that writes a file naming it once, on its last line.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "build_info.h"
#include "io/image_io.h"
#include "run_command.h"

namespace hairvk {
namespace {

namespace fs = std::filesystem;
using test::RunResult;

const std::string kFurnace = HAIRVK_SCENES_DIR "/furnace.json";
const std::string kMissingLoader = "/nonexistent/libvulkan.so.1";

class CliCommands : public ::testing::Test {
 protected:
  fs::path path(const std::string& name) const { return dir_.path() / name; }
  RunResult hairvk(const std::vector<std::string>& args,
                   const std::vector<std::pair<std::string, std::string>>& environment = {}) const {
    return test::runCommand(HAIRVK_BINARY, args, environment, dir_);
  }

  test::TemporaryDirectory dir_;
};

std::string lastLine(const std::string& text) {
  const size_t end = text.find_last_not_of('\n');
  if (end == std::string::npos) return "";
  const size_t start = text.rfind('\n', end);
  return text.substr(start == std::string::npos ? 0 : start + 1, end - (start == std::string::npos ? 0 : start + 1) + 1);
}

size_t occurrences(const std::string& text, const std::string& part) {
  size_t count = 0;
  for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++count;
  return count;
}

TEST_F(CliCommands, HelpOnEveryCommandExitsZeroOnStdout) {
  for (const std::vector<std::string>& path :
       std::vector<std::vector<std::string>>{{"devices"}, {"bsdf"}, {"bench"}, {"bench", "bsdf"}, {"bench", "trace"},
                                             {"bench", "render"}, {"render"}, {"merge"}, {"tradeoff"}, {"preview"},
                                             {"convert"}, {"info"}}) {
    std::vector<std::string> args = path;
    args.push_back("--help");
    const RunResult r = hairvk(args);
    std::string name = "hairvk";
    for (const std::string& word : path) name += " " + word;
    EXPECT_EQ(r.status, 0) << name << ": " << r.err;
    EXPECT_EQ(r.out.rfind("usage: " + name + " ", 0), 0u) << r.out;
    EXPECT_EQ(r.err, "") << name;
  }
}

TEST_F(CliCommands, VersionPrintsTheProjectVersion) {
  const RunResult r = hairvk({"--version"});
  EXPECT_EQ(r.status, 0) << r.err;
  // The build's version and commit, as every EXR it writes names them.
  EXPECT_EQ(r.out, std::string("hairvk " HAIRVK_VERSION " (git commit ") + kHairvkGitCommit + ")\n");
}

// pbrt's and Blender's users write the options first and --opt=value; the
// render is the one the ordinary line makes.
TEST_F(CliCommands, RenderTakesOptionsBeforeTheSceneAsOptEqualsValue) {
  const RunResult r = hairvk({"render", "--spp=2", "--res=8x6", "--seed=5", "--outfile=" + path("a.exr").string(),
                              kFurnace});
  ASSERT_EQ(r.status, 0) << r.err;
  const ExrFile a = readExr(path("a.exr").string());
  EXPECT_EQ(a.image.width, 8u);
  EXPECT_EQ(a.image.height, 6u);
  EXPECT_EQ(a.metadata.spp, 2u);
  EXPECT_EQ(a.metadata.seed, 5u);
  EXPECT_EQ(lastLine(r.err), "render: wrote " + path("a.exr").string() + " (2 spp)") << r.err;
  EXPECT_EQ(occurrences(r.err, "wrote"), 1u) << r.err;
  ASSERT_EQ(hairvk({"render", kFurnace, "-o", path("b.exr").string(), "--spp", "2", "--res", "8x6", "--seed", "5"})
                .status,
            0);
  EXPECT_EQ(readExr(path("b.exr").string()).image.pixels, a.image.pixels);
}

// Without a Vulkan loader, --device cpu runs every knob on the CPU
// reference, as render --device cpu does; the default (gpu) needs Vulkan.
TEST_F(CliCommands, TradeoffOnTheCpuNeedsNoVulkan) {
  const std::vector<std::string> line = {"tradeoff", kFurnace, "--knobs", "spp,max_depth", "--res", "8x8",
                                         "--spp", "1", "--reference-spp", "2", "-o", path("t.csv").string()};
  std::vector<std::string> onCpu = line;
  onCpu.insert(onCpu.end(), {"--device", "cpu"});
  const RunResult r = hairvk(onCpu, {{"HAIRVK_VULKAN_LOADER", kMissingLoader}});
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream csv(test::readFile(path("t.csv")));
  std::string row;
  std::getline(csv, row);
  size_t rows = 0;
  for (; std::getline(csv, row); ++rows) EXPECT_NE(row.find(",cpu-float,"), std::string::npos) << row;
  EXPECT_EQ(rows, 3u + 8u);  // spp 1, 2, 4; max_depth 1 to 128
  EXPECT_EQ(lastLine(r.err), "tradeoff: wrote " + path("t.csv").string() + " (11 rows)") << r.err;

  fs::remove(path("t.csv"));
  const RunResult gpu = hairvk(line, {{"HAIRVK_VULKAN_LOADER", kMissingLoader}});
  EXPECT_EQ(gpu.status, 3) << gpu.err;
  EXPECT_NE(gpu.err.find("cannot load the Vulkan loader"), std::string::npos) << gpu.err;
  EXPECT_FALSE(fs::exists(path("t.csv")));
}

TEST_F(CliCommands, MergeConvertAndBsdfNameWhatTheyWrote) {
  for (const char* seed : {"1", "2"}) {
    const std::string out = path(std::string("r") + seed + ".exr").string();
    ASSERT_EQ(hairvk({"render", kFurnace, "-o", out, "--spp", "1", "--res", "4x4", "--seed", seed}).status, 0);
  }
  const RunResult merge =
      hairvk({"merge", "--outfile", path("m.exr").string(), path("r1.exr").string(), path("r2.exr").string()});
  ASSERT_EQ(merge.status, 0) << merge.err;
  EXPECT_EQ(merge.err, "merge: wrote " + path("m.exr").string() + " (2 spp from 2 renders)\n");
  const RunResult convert = hairvk({"convert", path("m.exr").string(), path("m.png").string(), "--exposure", "-1"});
  ASSERT_EQ(convert.status, 0) << convert.err;
  EXPECT_EQ(convert.err, "convert: wrote " + path("m.png").string() + "\n");

  test::writeFile(path("q.csv"),
                  "h,beta_m,beta_n,alpha_deg,eta,sigma_a_r,sigma_a_g,sigma_a_b,wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\n"
                  "0.3,0.3,0.3,2,1.55,0.5,0.5,0.5,0.3,0.5,0.8,-0.2,0.1,0.9\n");
  const RunResult bsdf = hairvk({"bsdf", "--in", path("q.csv").string(), "--outfile", path("r.csv").string()});
  ASSERT_EQ(bsdf.status, 0) << bsdf.err;
  EXPECT_EQ(bsdf.err, "bsdf: wrote " + path("r.csv").string() + " (1 row)\n");
}

TEST_F(CliCommands, UsageErrorsExitTwoNamingTheProblem) {
  for (const auto& [args, message] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"render", kFurnace, "--spp=-1"}, "render: --spp = '-1' is not an integer in [1, 16777216]"},
           {{"devices", "--fast"}, "devices: unknown option '--fast'"},
           {{"bench", "render", "--spp"}, "bench render: --spp needs a value"},
           {{"tradeoff", kFurnace, "--device", "cpu", "--res", "nan"}, "tradeoff: --res = 'nan' is not WxH"}}) {
    const RunResult r = hairvk(args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(r.err.rfind("hairvk: error: " + message, 0), 0u) << r.err;
    EXPECT_EQ(r.out, "");
  }
}

}  // namespace
}  // namespace hairvk
