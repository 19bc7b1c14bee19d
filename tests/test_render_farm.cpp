// Long renders: `hairvk render --checkpoint` writes readable images with a
// growing spp while it runs, `--time-limit` stops after the pass that crosses
// it, and `--resume` continues a checkpoint with the samples an uninterrupted
// render would have drawn (the same image to float rounding with the same
// seed; statistically the same image as an independent render).
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <fcntl.h>

#include <chrono>
#include <regex>
#include <set>
#include <thread>

#include "errors.h"
#include "render/cpu_renderer.h"
#include "render/render_merge.h"
#include "io/image_io.h"
#include "render/render_scene.h"
#include "io/scene.h"
#include "render_test_support.h"

extern char** environ;

namespace hairvk {
namespace {

namespace fs = std::filesystem;
using test::CommandRun;
using test::runHairvk;

const std::string kFurnace = HAIRVK_SCENES_DIR "/furnace.json";
const std::string kFurball = HAIRVK_SCENES_DIR "/furball.json";

// Images of the same samples summed in a different order: the checkpoint
// stores its mean in float (relative rounding 2^-24), which the resumed
// render multiplies back by its spp and adds to, then rounds again.
void expectSameSamples(const RgbImage& a, const RgbImage& b, double relativeRounding) {
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  for (size_t i = 0; i < a.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c)
      ASSERT_NEAR(a.pixels[i][c], b.pixels[i][c], relativeRounding * std::max(1.0f, std::abs(b.pixels[i][c])))
          << "pixel " << i << " channel " << c;
}

// The same seed: resuming a 3-spp checkpoint to 8 spp gives the 8-spp render
// (sample indices 3..7 continue the checkpoint's 0..2). A resume that
// restarted the indices at 0 would repeat the checkpoint's samples and
// differ by the noise, far beyond rounding.
struct ResumeCase {
  const char* device;
  double relativeRounding;  // the CPU film sums in double; the GPU's chunk sums are float
};

class RenderResume : public ::testing::TestWithParam<ResumeCase> {};

TEST_P(RenderResume, ContinuesTheSampleSequenceOfTheCheckpoint) {
  const fs::path dir = test::freshTestDirectory();
  const std::vector<std::string> common = {kFurball, "--res", "12x10", "--device", GetParam().device};
  auto render = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"render"};
    args.insert(args.end(), common.begin(), common.end());
    args.insert(args.end(), extra.begin(), extra.end());
    return runHairvk(args, dir);
  };
  CommandRun run = render({"-o", "whole.exr", "--spp", "8", "--seed", "5"});
  ASSERT_EQ(run.status, 0) << run.err;
  run = render({"-o", "part.exr", "--spp", "3", "--seed", "5"});
  ASSERT_EQ(run.status, 0) << run.err;
  run = runHairvk({"render", kFurball, "--device", GetParam().device, "--resume", "part.exr", "--spp", "8", "-o",
                   "resumed.exr"},
                  dir);
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.err.find("render: pass 8/8"), std::string::npos) << run.err;
  const ExrFile whole = readExr((dir / "whole.exr").string());
  const ExrFile resumed = readExr((dir / "resumed.exr").string());
  EXPECT_EQ(resumed.image.width, 12u);
  EXPECT_EQ(resumed.image.height, 10u);
  EXPECT_EQ(resumed.metadata.spp, 8u);
  EXPECT_EQ(resumed.metadata.seed, 5u);
  EXPECT_GT(resumed.metadata.renderSeconds, readExr((dir / "part.exr").string()).metadata.renderSeconds);
  expectSameSamples(resumed.image, whole.image, GetParam().relativeRounding);
  // The checkpoint alone is another image: the comparison above can fail.
  const ExrFile part = readExr((dir / "part.exr").string());
  double largestDifference = 0;
  for (size_t i = 0; i < part.image.pixels.size(); ++i)
    largestDifference = std::max(largestDifference, double(glm::length(part.image.pixels[i] - whole.image.pixels[i])));
  EXPECT_GT(largestDifference, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Devices, RenderResume,
                         ::testing::Values(ResumeCase{"cpu", 4e-7}, ResumeCase{"gpu", 4e-6}),
                         [](const auto& info) { return std::string(info.param.device); });

// A checkpoint of 8 spp (seed 3), resumed to 32 spp, against an independent
// uninterrupted render of 128 spp (seed 9, in process, so its per-pixel
// sample variance s^2 is known). Under the null hypothesis both are means of
// independent samples of the same pixel distribution, so per pixel channel
// (resumed - reference) / sqrt(s^2 (1/32 + 1/128)) is close to standard
// normal. The furnace's samples are bounded (expectFurnaceConverges), so
// every pixel channel must be within z for a family-wise false-alarm rate of
// 1e-4 (Bonferroni over the pixel channels). The fur ball's sphere light
// makes its samples too heavy-tailed for per-pixel tests with one image's
// variance (a glint the reference's 128 samples missed gives z > 100), so
// for both scenes the image-wide test: the summed difference over all
// pixel channels against its standard error, two-sided 1e-4. Seeds are
// fixed, so the outcome is deterministic; the rates say how unlikely a
// failure of a correct resume is over seeds. 16x16 pixels.
struct AgreementCase {
  const char* name;
  std::string scene;
  bool perPixel;
};

class ResumeAgreement : public ::testing::TestWithParam<AgreementCase> {};

TEST_P(ResumeAgreement, AgreesWithAnUninterruptedRender) {
  const fs::path dir = test::freshTestDirectory();
  const std::string& scenePath = GetParam().scene;
  CommandRun run = runHairvk({"render", scenePath, "--res", "16x16", "--spp", "8", "--seed", "3", "-o", "part.exr"}, dir);
  ASSERT_EQ(run.status, 0) << run.err;
  run = runHairvk({"render", scenePath, "--resume", "part.exr", "--spp", "32", "-o", "resumed.exr"}, dir);
  ASSERT_EQ(run.status, 0) << run.err;
  const ExrFile resumed = readExr((dir / "resumed.exr").string());
  ASSERT_EQ(resumed.metadata.spp, 32u);

  Scene scene = loadScene(scenePath);
  scene.camera.width = scene.camera.height = 16;
  CpuRenderOptions options;
  options.spp = 128;
  options.seed = 9;
  const Film reference = renderCpu(buildRenderScene(scene), scene.camera, scene.integrator, options).film;
  const size_t pixels = reference.sum.size();
  const double zLimit = test::twoSidedNormalQuantile(1e-4 / double(3 * pixels));
  double differenceSum = 0, varianceSum = 0, largestZ = 0;
  size_t noisy = 0, constantMismatches = 0;
  for (size_t i = 0; i < pixels; ++i)
    for (int c = 0; c < 3; ++c) {
      const test::PixelEstimate r = test::pixelEstimate(reference, i, c);
      const double difference = resumed.image.pixels[i][c] - r.mean;
      if (r.variance == 0) {
        constantMismatches += std::abs(difference) > 1e-5 * std::max(1.0, std::abs(r.mean));
        continue;
      }
      ++noisy;
      const double variance = r.variance * (1.0 / 32 + 1.0 / 128);
      largestZ = std::max(largestZ, std::abs(difference) / std::sqrt(variance));
      differenceSum += difference;
      varianceSum += variance;
    }
  EXPECT_GT(noisy, pixels);
  const double summedZ = differenceSum / std::sqrt(varianceSum);
  EXPECT_LE(std::abs(summedZ), test::twoSidedNormalQuantile(1e-4));
  if (GetParam().perPixel) {
    EXPECT_EQ(constantMismatches, 0u);
    EXPECT_LE(largestZ, zLimit);
  }
  std::printf("resume %s: %zu noisy channels, largest |z| %.2f (per-pixel limit %.2f, %s), summed z %.2f\n",
              GetParam().name, noisy, largestZ, zLimit, GetParam().perPixel ? "applied" : "not applied", summedZ);
}

INSTANTIATE_TEST_SUITE_P(Scenes, ResumeAgreement,
                         ::testing::Values(AgreementCase{"furnace", kFurnace, true},
                                           AgreementCase{"furball", kFurball, false}),
                         [](const auto& info) { return std::string(info.param.name); });

// hairvk render SCENE args... as a child process with stderr to `err`.
pid_t spawnRender(std::vector<std::string> args, const std::string& err) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  args.insert(args.begin(), {HAIRVK_BINARY, "render"});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, HAIRVK_BINARY, &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

// A render of 10^6 passes with --checkpoint 0.2 and --time-limit 3: while it
// runs, the output is read whenever it exists, and every read must succeed
// (the checkpoint replaces the file atomically) and find a spp that never
// falls; at least two different checkpoints are seen. It ends by the time
// limit with exit 0, writing the samples it reports, after at least 3 s of
// rendering (the pass that crosses the limit ends it).
TEST(RenderCheckpoint, WritesReadableImagesWhileItRuns) {
  const fs::path dir = test::freshTestDirectory();
  const std::string out = (dir / "long.exr").string(), err = (dir / "stderr.txt").string();
  const pid_t pid = spawnRender({kFurnace, "-o", out, "--spp", "1000000", "--res", "16x16", "--checkpoint", "0.2",
                                 "--time-limit", "3"},
                                err);
  ASSERT_GT(pid, 0);
  std::set<uint32_t> seen;
  uint32_t lastSpp = 0;
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      FAIL() << "the render did not stop by its --time-limit of 3 s within 60 s";
    }
    if (fs::exists(out)) {
      const ExrFile checkpoint = readExr(out);  // throws, failing the test, on a partly written file
      EXPECT_GE(checkpoint.metadata.spp, lastSpp);
      EXPECT_EQ(checkpoint.image.width, 16u);
      lastSpp = checkpoint.metadata.spp;
      seen.insert(lastSpp);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const std::string log = test::readText(err);
  ASSERT_TRUE(WIFEXITED(status)) << log;
  EXPECT_EQ(WEXITSTATUS(status), 0) << log;
  EXPECT_GE(seen.size(), 2u) << "checkpoints seen while rendering\n" << log;
  std::smatch match;
  ASSERT_TRUE(std::regex_search(log, match, std::regex("reached --time-limit 3 s after (\\d+) of 1000000"))) << log;
  const ExrFile final = readExr(out);
  EXPECT_EQ(final.metadata.spp, uint32_t(std::stoul(match[1])));
  EXPECT_GE(final.metadata.spp, lastSpp);
  EXPECT_GE(final.metadata.renderSeconds, 3.0);
}

// --time-limit on the GPU renderer: the same stop after the crossing pass.
TEST(RenderTimeLimit, StopsTheGpuRenderAfterThePassThatCrossesIt) {
  const fs::path dir = test::freshTestDirectory();
  const CommandRun run = runHairvk(
      {"render", kFurnace, "-o", "out.exr", "--spp", "1000000", "--res", "8x8", "--device", "gpu", "--time-limit", "1"},
      dir);
  ASSERT_EQ(run.status, 0) << run.err;
  std::smatch match;
  ASSERT_TRUE(std::regex_search(run.err, match, std::regex("reached --time-limit 1 s after (\\d+) of 1000000")))
      << run.err;
  const ExrFile exr = readExr((dir / "out.exr").string());
  EXPECT_EQ(exr.metadata.spp, uint32_t(std::stoul(match[1])));
  EXPECT_GE(exr.metadata.renderSeconds, 1.0);
}

struct BadFarmFlags {
  const char* name;
  std::vector<std::string> args;  // after "render SCENE -o out.exr"
  const char* expected;
};

class RenderFarmBadFlags : public ::testing::TestWithParam<BadFarmFlags> {};

// Each exits 2 naming the problem and leaves the output as it was. The
// checkpoint `part.exr` holds 4 spp of seed 7 at 8x8; `plain.exr` is an EXR
// without hairvk's spp attribute.
TEST_P(RenderFarmBadFlags, ExitTwoAndLeaveTheOutputAlone) {
  const fs::path dir = test::freshTestDirectory();
  ASSERT_EQ(runHairvk({"render", kFurnace, "-o", "part.exr", "--spp", "4", "--res", "8x8", "--seed", "7"}, dir).status, 0);
  ASSERT_EQ(runHairvk({"render", kFurball, "-o", "other.exr", "--spp", "4", "--res", "8x8", "--seed", "7"}, dir).status, 0);
  writeImage((dir / "plain.exr").string(), RgbImage{8, 8, std::vector<glm::vec3>(64, glm::vec3(1))}, {});
  ExrFile minusOne = readExr((dir / "part.exr").string());
  minusOne.metadata.spp = 0xFFFFFFFFu;  // written as the int -1
  writeImage((dir / "spp_minus_1.exr").string(), minusOne.image, minusOne.metadata);
  const std::string kOld = "the previous render";
  test::writeText(dir / "out.exr", kOld);
  std::vector<std::string> args = {"render", kFurnace, "-o", "out.exr"};
  args.insert(args.end(), GetParam().args.begin(), GetParam().args.end());
  const CommandRun run = runHairvk(args, dir);
  EXPECT_EQ(run.status, 2) << run.err;
  EXPECT_NE(run.err.find(GetParam().expected), std::string::npos) << run.err;
  EXPECT_EQ(test::readText(dir / "out.exr"), kOld);
}

const BadFarmFlags kBadFarmFlags[] = {
    {"checkpoint_zero", {"--checkpoint", "0"}, "render: --checkpoint = '0' is not a number greater than 0"},
    {"time_limit_text", {"--time-limit", "soon"}, "render: --time-limit = 'soon' is not a number greater than 0"},
    {"resume_png", {"--resume", "part.png"}, "render: --resume part.png: expected a checkpoint .exr that hairvk render wrote"},
    {"resume_dev_zero", {"--resume", "/dev/zero"}, "render: --resume /dev/zero: expected a checkpoint .exr that hairvk render wrote"},
    {"resume_missing", {"--resume", "missing.exr", "--spp", "8"}, "missing.exr"},
    {"resume_no_spp", {"--resume", "plain.exr", "--spp", "8"},  // written with spp 0
     "plain.exr: attribute \"spp\" is 0, not a sample count >= 1; cannot resume it"},
    {"resume_spp_minus_1", {"--resume", "spp_minus_1.exr", "--spp", "8"},
     "spp_minus_1.exr: attribute \"spp\" is -1, not a sample count >= 1; cannot resume it"},
    {"resume_other_size", {"--resume", "part.exr", "--spp", "8", "--res", "8x9"},
     "render: --res 8x9 differs from part.exr's 8x8"},
    {"resume_other_seed", {"--resume", "part.exr", "--spp", "8", "--seed", "8"},
     "render: --seed differs from part.exr's seed 7"},
    {"resume_spp_reached", {"--resume", "part.exr", "--spp", "4"}, "render: part.exr already holds 4 spp"},
    {"resume_other_scene", {"--resume", "other.exr", "--spp", "8"}, "render: other.exr is a render of another scene"},
};

INSTANTIATE_TEST_SUITE_P(Flags, RenderFarmBadFlags, ::testing::ValuesIn(kBadFarmFlags),
                         [](const auto& info) { return std::string(info.param.name); });

// A part that cannot count (here a seed already counted) is refused and
// leaves the merge as it was: the next good part merges as if it had never
// been offered, weighted by spp.
TEST(RenderMerge, ARefusedPartLeavesTheMergeAsItWas) {
  auto part = [](uint32_t spp, uint32_t seed, float value) {
    ExrFile file;
    file.image = RgbImage(2, 1, std::vector<glm::vec3>(2, glm::vec3(value)));
    file.metadata.spp = spp;
    file.metadata.seed = seed;
    file.metadata.seeds = {seed};
    file.metadata.sceneHash = "fnv1a64:0123456789abcdef";
    return file;
  };
  RenderMerge merge;
  merge.add(part(1, 1, 1), "a.exr");
  try {
    merge.add(part(7, 1, 100), "b.exr");
    FAIL() << "a repeated seed counted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "b.exr: seed 1 is also in a.exr: the same samples would count twice");
  }
  EXPECT_EQ(merge.parts(), 1u);
  merge.add(part(3, 2, 5), "c.exr");
  const ExrFile merged = merge.result();
  EXPECT_EQ(merged.metadata.spp, 4u);
  EXPECT_EQ(merged.metadata.seeds, (std::vector<uint32_t>{1, 2}));
  EXPECT_EQ(merged.metadata.seed, 1u);
  for (const glm::vec3& pixel : merged.image.pixels) EXPECT_FLOAT_EQ(pixel.x, (1 * 1 + 3 * 5) / 4.0f);
  EXPECT_THROW(RenderMerge().result(), InputError) << "nothing to merge";
}

}  // namespace
}  // namespace hairvk
