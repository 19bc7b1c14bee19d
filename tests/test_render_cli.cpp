// `hairvk render` and `hairvk merge` run as subprocesses (HAIRVK_BINARY):
// bad flags exit 2 naming the problem and write nothing (an existing output
// stays as it was); a render writes its EXR with the true spp; SIGINT ends
// a long render after the current pass with the image of the passes done;
// merge averages by spp.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>
#include <regex>
#include <thread>

#include "io/image_io.h"
#include "io/scene_hash.h"
#include "render/render_measure.h"
#include "render_test_support.h"

extern char** environ;

namespace hairvk {
namespace {

namespace fs = std::filesystem;
using test::CommandRun;
using test::runHairvk;

const std::string kFurnace = HAIRVK_SCENES_DIR "/furnace.json";

struct BadFlags {
  const char* name;
  std::vector<std::string> args;  // after "render"
  const char* expected;
};

const std::string kOld = "the previous render";

class RenderBadFlags : public ::testing::TestWithParam<BadFlags> {};

TEST_P(RenderBadFlags, ExitTwoAndLeaveTheOutputAlone) {
  const fs::path dir = test::freshTestDirectory();
  test::writeText(dir / "out.exr", kOld);
  std::vector<std::string> args = {"render"};
  args.insert(args.end(), GetParam().args.begin(), GetParam().args.end());
  const CommandRun run = runHairvk(args, dir);
  EXPECT_EQ(run.status, 2) << run.err;
  EXPECT_NE(run.err.find(GetParam().expected), std::string::npos) << run.err;
  EXPECT_EQ(test::readText(dir / "out.exr"), kOld);
  size_t files = std::distance(fs::directory_iterator(dir), fs::directory_iterator());
  EXPECT_EQ(files, 3u) << "only out.exr, stdout.txt, stderr.txt";
}

const BadFlags kBadFlags[] = {
    {"spp_zero", {kFurnace, "-o", "out.exr", "--spp", "0"}, "render: --spp = '0' is not an integer in [1, 16777216]"},
    {"spp_text", {kFurnace, "-o", "out.exr", "--spp", "many"}, "render: --spp = 'many' is not an integer"},
    {"res_one_number", {kFurnace, "-o", "out.exr", "--res", "64"}, "render: --res = '64' is not WxH"},
    {"res_zero", {kFurnace, "-o", "out.exr", "--res", "0x8"}, "render: --res = '0x8' is not WxH"},
    {"seed_negative", {kFurnace, "-o", "out.exr", "--seed", "-1"}, "render: --seed = '-1' is not an integer"},
    {"gpu_double", {kFurnace, "-o", "out.exr", "--device", "gpu", "--precision", "double"},
     "render: --precision double runs on the CPU only (--device cpu)"},
    {"precision", {kFurnace, "-o", "out.exr", "--precision", "half"}, "render: --precision = 'half' is not one of"},
    {"pool_zero", {kFurnace, "-o", "out.exr", "--device", "gpu", "--pool", "0"}, "render: --pool = '0' is not an integer in [1, 67108864]"},
    {"pool_on_cpu", {kFurnace, "-o", "out.exr", "--pool", "1024"}, "render: --pool sizes the GPU renderer's path pool"},
    {"threads_on_gpu", {kFurnace, "-o", "out.exr", "--device", "gpu", "--threads", "2"}, "render: --threads sets the CPU renderer's threads"},
    {"unknown_flag", {kFurnace, "-o", "out.exr", "--fast"}, "render: unknown option '--fast'"},
    {"missing_value", {kFurnace, "-o", "out.exr", "--spp"}, "render: --spp needs a value"},
    {"output_extension", {kFurnace, "-o", "out.jpg"}, "out.jpg: expected an output file name ending in .exr or .png"},
    {"output_directory", {kFurnace, "-o", "no/such/dir/out.exr"}, "no/such/dir/out.exr: the output directory does not exist"},
    {"no_scene", {"-o", "out.exr"}, "render: SCENE.json is required"},
    {"missing_scene", {"missing.json", "-o", "out.exr"}, "missing.json: cannot open the scene file"},
};

INSTANTIATE_TEST_SUITE_P(Flags, RenderBadFlags, ::testing::ValuesIn(kBadFlags),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(RenderCommand, WritesAnExrWithItsMetadataAndAPng) {
  const fs::path dir = test::freshTestDirectory();
  CommandRun run = runHairvk({"render", kFurnace, "-o", "out.exr", "--spp", "3", "--res", "8x6", "--seed", "77", "--stats"}, dir);
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.err.find("render: pass 3/3"), std::string::npos) << run.err;
  EXPECT_NE(test::readText(dir / "stdout.txt").find("shadow rays"), std::string::npos);
  const ExrFile exr = readExr((dir / "out.exr").string());
  EXPECT_EQ(exr.image.width, 8u);
  EXPECT_EQ(exr.image.height, 6u);
  EXPECT_EQ(exr.metadata.spp, 3u);
  EXPECT_EQ(exr.metadata.seed, 77u);
  EXPECT_EQ(exr.metadata.scene, kFurnace);
  EXPECT_GT(exr.metadata.renderSeconds, 0);
  run = runHairvk({"render", kFurnace, "-o", "out.png", "--spp", "1", "--res", "8x6", "--precision", "double"}, dir);
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(test::readText(dir / "out.png").substr(1, 3), "PNG");
}

TEST(RenderCommand, MergeAveragesBySpp) {
  const fs::path dir = test::freshTestDirectory();
  ASSERT_EQ(runHairvk({"render", kFurnace, "-o", "a.exr", "--spp", "1", "--res", "8x8", "--seed", "1"}, dir).status, 0);
  ASSERT_EQ(runHairvk({"render", kFurnace, "-o", "b.exr", "--spp", "3", "--res", "8x8", "--seed", "2"}, dir).status, 0);
  CommandRun run = runHairvk({"merge", "a.exr", "b.exr", "-o", "c.exr"}, dir);
  ASSERT_EQ(run.status, 0) << run.err;
  const ExrFile a = readExr((dir / "a.exr").string());
  const ExrFile b = readExr((dir / "b.exr").string());
  const ExrFile c = readExr((dir / "c.exr").string());
  EXPECT_EQ(c.metadata.spp, 4u);
  for (size_t i = 0; i < c.image.pixels.size(); ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(c.image.pixels[i][k], (a.image.pixels[i][k] + 3 * b.image.pixels[i][k]) / 4, 1e-6);
  run = runHairvk({"merge", "a.exr", "-o", "d.exr"}, dir);
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("merge: expected at least two input files"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir / "d.exr"));
}

// --device gpu: the same image file and metadata; --stats adds the device,
// its time per kernel, the peak memory and the longest dispatch. A device name that matches nothing exits 3
// (a Vulkan error) and writes nothing.
TEST(RenderCommand, GpuWritesAnExrWithKernelTimes) {
  const fs::path dir = test::freshTestDirectory();
  CommandRun run = runHairvk(
      {"render", kFurnace, "-o", "out.exr", "--spp", "3", "--res", "8x6", "--seed", "77", "--device", "gpu", "--stats"},
      dir);
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.err.find("render: pass 3/3"), std::string::npos) << run.err;
  const std::string stats = test::readText(dir / "stdout.txt");
  for (const char* line : {"shadow rays", "kernel extend", "kernel shade", "kernel connect", "peak device memory"})
    EXPECT_NE(stats.find(line), std::string::npos) << line << " in\n" << stats;
  // The longest dispatch lies between 0 and the summed kernel times; the
  // 48 pixels' 3 samples fit one chunk of the default pool.
  double kernelSum = 0, longest = -1;
  int chunkPaths = -1;
  std::istringstream lines(stats);
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (std::regex_match(line, m, std::regex(R"(kernel \S+ +([0-9.]+) ms)"))) kernelSum += std::stod(m[1]);
    if (std::regex_match(line, m,
                         std::regex(R"(longest dispatch ([0-9.]+) ms \(at most ([0-9]+) paths a dispatch; --pool bounds it\))"))) {
      longest = std::stod(m[1]);
      chunkPaths = std::stoi(m[2]);
    }
  }
  EXPECT_GT(longest, 0) << stats;
  EXPECT_LE(longest, kernelSum) << stats;
  EXPECT_EQ(chunkPaths, 8 * 6 * 3) << stats;
  const ExrFile exr = readExr((dir / "out.exr").string());
  EXPECT_EQ(exr.image.width, 8u);
  EXPECT_EQ(exr.image.height, 6u);
  EXPECT_EQ(exr.metadata.spp, 3u);
  EXPECT_EQ(exr.metadata.seed, 77u);
  run = runHairvk({"render", kFurnace, "-o", "none.exr", "--res", "8x6", "--device", "no-such-device"}, dir);
  EXPECT_EQ(run.status, 3) << run.err;
  EXPECT_FALSE(fs::exists(dir / "none.exr"));
}

// A render of 10^6 passes gets SIGINT (or SIGTERM) after a few passes (the
// third on the CPU; the GPU's passes hold up to 64 samples, so its first):
// it writes an image whose spp is the number of samples it reported and
// exits 128 + the signal (130, 143), so a scheduler does not take a
// preempted render for a finished one.
struct SigintCase {
  const char* device;
  const char* waitFor;  // in stderr before the signal
  uint32_t leastSamples;
  int signal = SIGINT;
};

class RenderSigint : public ::testing::TestWithParam<SigintCase> {};

TEST_P(RenderSigint, WritesThePassesDone) {
  const fs::path dir = test::freshTestDirectory();
  const std::string out = (dir / "partial.exr").string(), err = (dir / "stderr.txt").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> args = {HAIRVK_BINARY, "render", kFurnace, "-o", out, "--spp", "1000000", "--res", "16x16",
                                   "--device", GetParam().device};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, HAIRVK_BINARY, &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (test::readText(err).find(GetParam().waitFor) == std::string::npos && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_EQ(kill(pid, GetParam().signal), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  const std::string log = test::readText(err);
  ASSERT_TRUE(WIFEXITED(status)) << log;
  EXPECT_EQ(WEXITSTATUS(status), 128 + GetParam().signal) << log;
  std::smatch match;
  ASSERT_TRUE(std::regex_search(log, match, std::regex("stopped by a signal after (\\d+) of 1000000"))) << log;
  const uint32_t done = uint32_t(std::stoul(match[1]));
  EXPECT_GE(done, GetParam().leastSamples);
  EXPECT_LT(done, 1000000u);
  EXPECT_NE(log.find("pass " + std::to_string(done) + "/1000000"), std::string::npos) << log;
  EXPECT_EQ(readExr(out).metadata.spp, done);
}

INSTANTIATE_TEST_SUITE_P(Devices, RenderSigint,
                         ::testing::Values(SigintCase{"cpu", "pass 3/", 3}, SigintCase{"gpu", "pass ", 1},
                                           SigintCase{"cpu", "pass 3/", 3, SIGTERM}),
                         [](const auto& info) {
                           return std::string(info.param.device) + (info.param.signal == SIGTERM ? "_sigterm" : "");
                         });

// hairvk tradeoff on a few knobs at a tiny size: one CSV row per setting
// with finite, positive figures, and the error falling with spp (8 spp
// against 1: at 16x16 with the same seed, an 8x smaller variance is not
// lost to chance). A knob the scene lacks is an input error.
TEST(TradeoffCommand, WritesOneRowPerSettingAndErrorFallsWithSpp) {
  const fs::path dir = test::freshTestDirectory();
  const CommandRun run = runHairvk({"tradeoff", kFurnace, "--res", "16x16", "--spp", "2", "--reference-spp", "64",
                                    "--knobs", "spp,hair_lobes,precision", "--images", "img", "-o", "t.csv"},
                                   dir);
  ASSERT_EQ(run.status, 0) << run.err;
  std::istringstream csv(test::readText(dir / "t.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line,
            "scene,knob,value,engine,spp,seeds,seconds,seconds_std,setup_seconds,samples_per_second,rel_mse,"
            "rel_mse_se,reference_rel_mse,image");
  // The reference is a render of the scene as its file says; a knob's image
  // is not, so its scene hash differs (merge would refuse to mix them).
  const ExrFile reference = readExr((dir / "img" / "reference.exr").string());
  EXPECT_EQ(reference.image.width, 16u);
  Scene scene = loadScene(kFurnace);
  scene.camera.width = scene.camera.height = 16;
  EXPECT_EQ(reference.metadata.sceneHash, sceneHash(scene));
  EXPECT_EQ(reference.metadata.commandLine.rfind("hairvk tradeoff " + kFurnace + " --res 16x16", 0), 0u);
  const ExrFile lobes = readExr((dir / "img" / "hair_lobes_1_seed1.exr").string());
  EXPECT_NE(lobes.metadata.sceneHash, "");
  EXPECT_NE(lobes.metadata.sceneHash, reference.metadata.sceneHash);
  EXPECT_EQ(lobes.metadata.commandLine, reference.metadata.commandLine);
  std::map<std::string, double> errorBySpp;
  size_t rows = 0;
  for (; std::getline(csv, line); ++rows) {
    std::vector<std::string> cells;
    std::stringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 14u) << line;
    EXPECT_EQ(cells[0], "furnace");
    EXPECT_EQ(cells[5], "1") << line;  // seeds
    EXPECT_TRUE(fs::is_regular_file(dir / "img" / cells[13])) << line;
    for (size_t i : {6, 8, 9, 10, 12}) {
      const double value = std::stod(cells[i]);
      EXPECT_TRUE(std::isfinite(value) && value > 0) << line;
    }
    // One seed has no spread to tell.
    EXPECT_EQ(cells[7], "") << line;
    EXPECT_EQ(cells[11], "") << line;
    if (cells[1] == "spp") errorBySpp[cells[2]] = std::stod(cells[10]);
  }
  EXPECT_EQ(rows, 4u + 4u + 2u);  // spp 1, 2, 4, 8; pMax 1-4; float and double
  ASSERT_EQ(errorBySpp.size(), 4u);
  EXPECT_LT(errorBySpp["8"], errorBySpp["1"] / 2);

  const CommandRun bad = runHairvk({"tradeoff", kFurnace, "--knobs", "spp,warp", "-o", "u.csv"}, dir);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("tradeoff: --knobs: 'warp' is not a knob of this scene"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "u.csv"));

  const CommandRun noKnobs = runHairvk({"tradeoff", kFurnace, "--knobs", "", "-o", "u.csv"}, dir);
  EXPECT_EQ(noKnobs.status, 2);
  EXPECT_NE(noKnobs.err.find("tradeoff: --knobs: expected one or more knobs"), std::string::npos) << noKnobs.err;
  test::writeText(dir / "a_file", "not a directory");
  const CommandRun badImages = runHairvk({"tradeoff", kFurnace, "--images", "a_file", "-o", "u.csv"}, dir);
  EXPECT_EQ(badImages.status, 2);
  EXPECT_NE(badImages.err.find("tradeoff: --images: a_file is not a directory that can be made"), std::string::npos)
      << badImages.err;
  EXPECT_FALSE(fs::exists(dir / "u.csv"));
}

// Relative MSE as hairvk tradeoff defines it (render_measure.h), of images
// read back from its EXRs.
double relativeMseOf(const RgbImage& image, const RgbImage& reference) {
  double sum = 0;
  for (size_t i = 0; i < reference.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double r = reference.pixels[i][c], x = image.pixels[i][c];
      sum += (x - r) * (x - r) / (r * r + kRelMseEpsilon);
    }
  return sum / double(3 * reference.pixels.size());
}

// --seeds 3: each row's three images are renders of seeds 1, 2, 3 (not the
// reference's), different images, and the row's rel_mse and rel_mse_se are
// the mean of their errors against the reference image and its standard
// error (n - 1 in the variance), as this test computes them from the EXRs.
// A knob at the scene's own value (sampler sobol) reuses the spp 2 renders.
TEST(TradeoffCommand, SeedsGiveTheMeanErrorAndItsStandardError) {
  const fs::path dir = test::freshTestDirectory();
  const CommandRun run = runHairvk({"tradeoff", kFurnace, "--res", "8x8", "--spp", "2", "--reference-spp", "16",
                                    "--knobs", "spp,sampler", "--seeds", "3", "--device", "cpu", "--images", "img",
                                    "-o", "t.csv"},
                                   dir);
  ASSERT_EQ(run.status, 0) << run.err;
  const ExrFile reference = readExr((dir / "img" / "reference.exr").string());
  std::istringstream csv(test::readText(dir / "t.csv"));
  std::string line;
  std::getline(csv, line);
  std::vector<std::string> header;
  std::stringstream names(line);
  for (std::string name; std::getline(names, name, ',');) header.push_back(name);
  std::map<std::string, std::map<std::string, std::string>> rows;  // by knob and value
  for (; std::getline(csv, line);) {
    std::vector<std::string> cells;
    std::stringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), header.size()) << line;
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < cells.size(); ++i) row[header[i]] = cells[i];
    rows[row["knob"] + " " + row["value"]] = row;
  }
  ASSERT_EQ(rows.size(), 4u + 2u);  // spp 1, 2, 4, 8; sampler sobol, independent
  for (auto& [name, row] : rows) {
    SCOPED_TRACE(name);
    EXPECT_EQ(row["seeds"], "3");
    std::vector<std::string> images;
    std::stringstream files(row["image"]);
    for (std::string file; std::getline(files, file, ';');) images.push_back(file);
    ASSERT_EQ(images.size(), 3u) << row["image"];
    std::vector<double> errors;
    std::vector<RgbImage> renders;
    for (size_t i = 0; i < images.size(); ++i) {
      const ExrFile render = readExr((dir / "img" / images[i]).string());
      EXPECT_EQ(render.metadata.seed, i + 1) << images[i];
      EXPECT_NE(render.metadata.seed, reference.metadata.seed);
      errors.push_back(relativeMseOf(render.image, reference.image));
      renders.push_back(render.image);
    }
    EXPECT_NE(renders[0].pixels, renders[1].pixels);
    EXPECT_NE(renders[1].pixels, renders[2].pixels);
    const double mean = (errors[0] + errors[1] + errors[2]) / 3;
    double squares = 0;
    for (double e : errors) squares += (e - mean) * (e - mean);
    const double standardError = std::sqrt(squares / 2) / std::sqrt(3.0);
    // The CSV prints 6 digits; the EXRs hold the images in float.
    EXPECT_NEAR(std::stod(row["rel_mse"]), mean, 1e-5 * mean);
    EXPECT_NEAR(std::stod(row["rel_mse_se"]), standardError, 1e-4 * standardError);
    EXPECT_GE(std::stod(row["seconds_std"]), 0);
  }
  EXPECT_EQ(rows["sampler sobol"]["image"], rows["spp 2"]["image"]);
  EXPECT_NE(rows["sampler independent"]["image"], rows["spp 2"]["image"]);
}

}  // namespace
}  // namespace hairvk
