// EXR passes (AOVs, docs/outputs.md): alpha, depth, normal and tangent of
// known geometry against their analytic values on the CPU reference; the
// variance channel against the seed-to-seed variance of the mean; GPU
// against CPU; and through `hairvk render`, `--resume`, `merge`, `info` and
// `convert` as subprocesses.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "errors.h"
#include "render/cpu_renderer.h"
#include "render/film.h"
#include "render/gpu_renderer.h"
#include "render/host_memory_plan.h"
#include "render/render_scene.h"
#include "io/scene.h"
#include "render_test_support.h"
#include "vk/buffer.h"
#include "vk_test_fixture.h"

namespace hairvk {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

constexpr double kVfovDeg = 30;
constexpr double kEyeZ = 5;  // the camera at (0, 0, 5) looks down -z at the origin
constexpr float kDepthOfNothing = 1e10f;

const AovSet kPrimaryAovs = parseAovList("alpha,depth,normal,tangent,variance,samples", "test");

// A scene of `objects` seen from (0, 0, 5) under a grey environment, one
// bounce deep (the passes need only the camera rays).
json sceneWith(const json& objects, uint32_t width, uint32_t height) {
  return json{{"camera",
               {{"look_at", {{"eye", {0, 0, kEyeZ}}, {"target", {0, 0, 0}}, {"up", {0, 1, 0}}}},
                {"vfov_deg", kVfovDeg},
                {"resolution", {width, height}}}},
              {"integrator", {{"max_depth", 1}}},
              {"lights", json::array({{{"type", "environment"}, {"radiance", {0.5, 0.5, 0.5}}}})},
              {"materials",
               {{"grey", {{"type", "diffuse"}, {"reflectance", {0.5, 0.5, 0.5}}}},
                {"hair", {{"type", "hair"}, {"sigma_a", {0.2, 0.3, 0.5}}}}}},
              {"objects", objects}};
}

Scene loadJson(const fs::path& dir, const json& scene) {
  test::writeText(dir / "scene.json", scene.dump(2));
  return loadScene((dir / "scene.json").string());
}

// A quad covering x < -0.1 of the plane z = -2 (the left half of the
// image but for 0.21 pixels at 8 pixels high), facing the camera.
json planeObject(const fs::path& dir) {
  test::writeText(dir / "plane.obj", "v -10 -10 -2\nv -0.1 -10 -2\nv -0.1 10 -2\nv -10 10 -2\nf 1 2 3 4\n");
  return {{"type", "mesh"}, {"file", "plane.obj"}, {"material", "grey"}};
}

// One straight fibre from (-1, 0, 0) to (1, 0, 0), root to tip along +x,
// of radius `radius` (a cubic Bezier with collinear control points).
json strandObject(const fs::path& dir, double radius) {
  test::writeText(dir / "strand.pbrt", "Shape \"curve\" \"point3 P\" [-1 0 0  -0.3 0 0  0.3 0 0  1 0 0] \"float width\" [" +
                                           std::to_string(2 * radius) + "]\n");
  return {{"type", "hair"}, {"file", "strand.pbrt"}, {"material", "hair"}};
}

Film renderOnCpu(const Scene& scene, uint32_t spp, uint32_t seed, AovSet aovs) {
  CpuRenderOptions options;
  options.spp = spp;
  options.seed = seed;
  options.aovs = aovs;
  return renderCpu(buildRenderScene(scene), scene.camera, scene.integrator, options).film;
}

const std::vector<float>& channel(const RgbImage& image, const char* name) {
  const ImageChannel* c = image.channel(name);
  EXPECT_NE(c, nullptr) << "no channel " << name;
  static const std::vector<float> none;
  return c ? c->values : none;
}

glm::dvec3 vectorAt(const RgbImage& image, const char* layer, size_t pixel) {
  const std::string l(layer);
  return {channel(image, (l + ".X").c_str())[pixel], channel(image, (l + ".Y").c_str())[pixel],
          channel(image, (l + ".Z").c_str())[pixel]};
}

// The camera ray through the centre of pixel (x, y), worked out from the
// camera's definition (not the renderer's code): looking down -z, +y up.
glm::dvec3 pixelCentreRay(uint32_t x, uint32_t y, uint32_t width, uint32_t height) {
  const double halfHeight = std::tan(glm::radians(kVfovDeg) / 2), aspect = double(width) / height;
  const double fx = (x + 0.5) / width, fy = (y + 0.5) / height;
  return glm::normalize(glm::dvec3((2 * fx - 1) * halfHeight * aspect, (1 - 2 * fy) * halfHeight, -1));
}

TEST(Aovs, NamesParseWithDidYouMeanAndDepthBringsAlpha) {
  EXPECT_EQ(aovListText(parseAovList("depth", "x")), "alpha,depth");
  EXPECT_EQ(aovListText(parseAovList("samples,normal", "x")), "normal,samples");
  EXPECT_TRUE(parseAovList("none", "x").empty());
  try {
    parseAovList("alpha,nromal", "render: --aovs");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "render: --aovs: unknown AOV \"nromal\"; did you mean \"normal\"? (expected a comma-separated list of "
              "alpha, depth, normal, tangent, variance, samples, or none)");
  }
  EXPECT_THROW(parseAovList("alpha,", "x"), InputError);
}

// The left half of the image sees a plane at camera depth 7, the right half
// only the environment; the plane's edge crosses column 7 at x = 7.79. The
// Blackman-Harris filter (width 1.5) reaches 1.5 px from a pixel's centre:
// columns 6 to 8 may straddle the edge (6 only in the filter's far tail).
TEST(Aovs, PlaneAndEnvironmentGiveExactAlphaDepthAndNormal) {
  const fs::path dir = test::freshTestDirectory();
  const uint32_t width = 16, height = 8, spp = 64;
  const Scene scene = loadJson(dir, sceneWith(json::array({planeObject(dir)}), width, height));
  const RgbImage image = renderOnCpu(scene, spp, 1, kPrimaryAovs).image();
  const auto &alpha = channel(image, "A"), &depth = channel(image, "Z"), &samples = channel(image, "samples");
  for (uint32_t y = 0; y < height; ++y)
    for (uint32_t x = 0; x < width; ++x) {
      const size_t i = size_t(y) * width + x;
      SCOPED_TRACE("pixel (" + std::to_string(x) + ", " + std::to_string(y) + ")");
      EXPECT_EQ(samples[i], float(spp));
      EXPECT_EQ(vectorAt(image, "T", i), glm::dvec3(0)) << "no hair, no tangent";
      if (x <= 5) {  // the filter's support stays left of the edge
        EXPECT_EQ(alpha[i], 1.0f);
        EXPECT_NEAR(depth[i], kEyeZ + 2, 1e-5);
        EXPECT_NEAR(glm::length(vectorAt(image, "N", i) - glm::dvec3(0, 0, 1)), 0, 1e-6);
      } else if (x <= 8) {
        if (x == 7) {
          EXPECT_GT(alpha[i], 0.5f);
        }
        if (x >= 7) {
          EXPECT_LT(alpha[i], 1.0f);
        }
        if (alpha[i] > 0) EXPECT_NEAR(depth[i], kEyeZ + 2, 1e-5) << "the depth of the samples that hit";
        else EXPECT_EQ(depth[i], kDepthOfNothing);
        EXPECT_NEAR(glm::length(vectorAt(image, "N", i) - glm::dvec3(0, 0, alpha[i])), 0, 1e-6)
            << "the normal is premultiplied by the coverage";
      } else {
        EXPECT_EQ(alpha[i], 0.0f);
        EXPECT_EQ(depth[i], kDepthOfNothing);
        EXPECT_EQ(vectorAt(image, "N", i), glm::dvec3(0));
      }
    }
}

// A unit sphere at the origin: per fully covered pixel whose centre ray
// meets it at |h| < 0.8 of its radius, the normal and depth at that centre
// point. The pixel filter (Blackman-Harris of width 0.75, support 1.5 px)
// averages them over about 0.2 px around it, symmetric, which moves them
// by less than 2e-3 there; the Sobol points' error at 32 spp is smaller
// still.
TEST(Aovs, SphereNormalAndDepthMatchTheAnalyticValues) {
  const fs::path dir = test::freshTestDirectory();
  const uint32_t size = 24;
  const json sphere = {{"type", "sphere"}, {"center", {0, 0, 0}}, {"radius", 1}, {"material", "grey"}};
  json sphereScene = sceneWith(json::array({sphere}), size, size);
  sphereScene["film"]["filter"] = {{"type", "blackman-harris"}, {"width", 0.75}};
  const Scene scene = loadJson(dir, sphereScene);
  const RgbImage image = renderOnCpu(scene, 32, 3, kPrimaryAovs).image();
  const auto &alpha = channel(image, "A"), &depth = channel(image, "Z");
  const glm::dvec3 eye(0, 0, kEyeZ);
  size_t checked = 0;
  for (uint32_t y = 0; y < size; ++y)
    for (uint32_t x = 0; x < size; ++x) {
      const glm::dvec3 dir = pixelCentreRay(x, y, size, size);
      const double closest = -glm::dot(eye, dir);
      const double offset2 = glm::dot(eye + closest * dir, eye + closest * dir);
      if (offset2 > 0.8 * 0.8) continue;
      const glm::dvec3 hit = eye + (closest - std::sqrt(1 - offset2)) * dir;
      const size_t i = size_t(y) * size + x;
      SCOPED_TRACE("pixel (" + std::to_string(x) + ", " + std::to_string(y) + ")");
      ASSERT_EQ(alpha[i], 1.0f);
      EXPECT_NEAR(depth[i], eye.z - hit.z, 2e-3);
      EXPECT_NEAR(glm::length(glm::normalize(vectorAt(image, "N", i)) - hit), 0, 5e-3);
      ++checked;
    }
  EXPECT_GT(checked, 100u);
}

// A fibre 0.24 pixels wide along +x through the image's centre row: rows 7
// and 8 see it partly, the tangent of every hit is +x, the normal is
// across it and faces the camera. With a box filter of 1 pixel (whose
// copies over the pixels sum to 1 everywhere, unlike Blackman-Harris's)
// each column's alpha summed over the rows is the fibre's projected width
// in pixels: tested over the middle columns with 4 standard errors of the
// hits counted as independent draws (false alarm < 1e-4; the Sobol points
// only lower the variance).
TEST(Aovs, StraightStrandGivesItsTangentAndSubPixelAlpha) {
  const fs::path dir = test::freshTestDirectory();
  const uint32_t size = 16, spp = 256;
  const double radius = 0.02;
  json strand = sceneWith(json::array({strandObject(dir, radius)}), size, size);
  strand["film"] = {{"filter", "box"}};
  const Scene scene = loadJson(dir, strand);
  const RgbImage image = renderOnCpu(scene, spp, 5, kPrimaryAovs).image();
  const auto& alpha = channel(image, "A");
  const double pixelWorld = 2 * kEyeZ * std::tan(glm::radians(kVfovDeg) / 2) / size;
  const double widthPixels = 2 * radius / pixelWorld;
  double coverage = 0;
  uint32_t samplesCounted = 0;  // of rows 7 and 8 in the middle columns
  for (uint32_t y = 0; y < size; ++y)
    for (uint32_t x = 4; x < 12; ++x) {
      const size_t i = size_t(y) * size + x;
      SCOPED_TRACE("pixel (" + std::to_string(x) + ", " + std::to_string(y) + ")");
      if (y != 7 && y != 8) {
        EXPECT_EQ(alpha[i], 0.0f);
        EXPECT_EQ(vectorAt(image, "T", i), glm::dvec3(0));
        continue;
      }
      ASSERT_GT(alpha[i], 0.0f);
      EXPECT_LT(alpha[i], 0.5f);
      coverage += alpha[i];
      samplesCounted += spp;
      const glm::dvec3 tangent = vectorAt(image, "T", i) / double(alpha[i]);
      EXPECT_NEAR(glm::length(tangent - glm::dvec3(1, 0, 0)), 0, 1e-5);
      const glm::dvec3 normal = vectorAt(image, "N", i) / double(alpha[i]);
      EXPECT_NEAR(normal.x, 0, 1e-5) << "across the fibre";
      EXPECT_LE(glm::length(normal), 1 + 1e-5);
      // Row 7 sees the fibre's upper half (+y), row 8 its lower, each
      // uniformly across (the box filter): the mean normal of a half
      // cylinder facing +z, (0, +-1/2, pi/4); 0.15 is over 4 standard
      // errors of the ~30 hits a pixel has.
      EXPECT_NEAR(normal.y, y == 7 ? 0.5 : -0.5, 0.15);
      EXPECT_NEAR(normal.z, M_PI / 4, 0.15) << "towards the camera";
    }
  // Rows 7 and 8 share the fibre: each of their samples hits it with
  // probability about widthPixels / 2.
  const double columns = 8, perSample = widthPixels / 2;
  const double standardError = std::sqrt(double(samplesCounted) * perSample * (1 - perSample)) / spp / columns;
  EXPECT_NEAR(coverage / columns, widthPixels, 4 * standardError) << "fibre " << widthPixels << " px wide";
}

// The variance channel estimates the variance of a pixel's mean: over 40
// renders with independent numbers (the independent sampler) and different
// seeds, the variance of each pixel's mean between seeds, divided by the
// mean of its variance channel, averages 1 over the noisy pixels. The ratios
// of different pixels are independent; the test is the mean against 1 with
// their own standard error (two-sided, z for 1e-3). A variance of the
// samples rather than of their mean would be 8 times too large, one
// divided by n rather than n - 1 14% too small.
TEST(Aovs, VarianceAgreesWithTheSeedToSeedVarianceOfTheMean) {
  const fs::path dir = test::freshTestDirectory();
  json scene = sceneWith(json::array({planeObject(dir),
                                      {{"type", "sphere"}, {"center", {0.3, 0, 0}}, {"radius", 0.8}, {"material", "grey"}}}),
                         8, 8);
  scene["film"] = {{"sampler", "independent"}};
  scene["integrator"]["max_depth"] = 3;
  scene["lights"].push_back({{"type", "sphere"}, {"center", {1, 2, 2}}, {"radius", 0.5}, {"radiance", {4, 4, 4}}});
  const Scene loaded = loadJson(dir, scene);
  const uint32_t seeds = 40, spp = 8, pixels = 64;
  std::vector<double> meanSum(pixels, 0), meanSquares(pixels, 0), reported(pixels, 0);
  for (uint32_t seed = 1; seed <= seeds; ++seed) {
    const RgbImage image = renderOnCpu(loaded, spp, seed, parseAovList("variance", "test")).image();
    const auto& variance = channel(image, "variance.G");
    for (uint32_t i = 0; i < pixels; ++i) {
      meanSum[i] += image.pixels[i].y;
      meanSquares[i] += double(image.pixels[i].y) * image.pixels[i].y;
      reported[i] += variance[i] / seeds;
    }
  }
  std::vector<double> ratios;
  for (uint32_t i = 0; i < pixels; ++i) {
    const double betweenSeeds = (meanSquares[i] - meanSum[i] * meanSum[i] / seeds) / (seeds - 1);
    if (reported[i] == 0) {  // the environment alone: every sample the same
      EXPECT_NEAR(betweenSeeds, 0, 1e-12) << "pixel " << i;
      continue;
    }
    ratios.push_back(betweenSeeds / reported[i]);
  }
  const double count = double(ratios.size());
  ASSERT_GE(count, 40) << "most pixels should see the lit sphere or plane";
  double mean = 0, squares = 0;
  for (double r : ratios) mean += r / count;
  for (double r : ratios) squares += (r - mean) * (r - mean);
  const double standardError = std::sqrt(squares / (count - 1) / count);
  EXPECT_LE(std::abs(mean - 1), test::twoSidedNormalQuantile(1e-3) * standardError)
      << "seed-to-seed variance / reported variance averages " << mean << " +- " << standardError;
  std::printf("variance ratio %.4f +- %.4f over %.0f pixels\n", mean, standardError, count);
}

// The film's AOV sums are in the host memory plan.
TEST(Aovs, HostMemoryPlanCountsTheAovSums) {
  const fs::path dir = test::freshTestDirectory();
  Scene scene = loadJson(dir, sceneWith(json::array(), 64, 32));
  const uint64_t plain = planHostMemory(scene).total();
  scene.film.aovs = kPrimaryAovs;
  const uint64_t withAovs = planHostMemory(scene).total();
  // Per pixel: coverage, depth (doubles), normal, tangent (dvec3s), and the
  // image's 12 channels of floats.
  EXPECT_EQ(withAovs - plain, uint64_t(64 * 32) * (2 * 8 + 2 * 24 + 12 * 4));
  EXPECT_EQ(filmHostBytes(64 * 32, {}), uint64_t(64 * 32) * (2 * 24 + 12));
}

class AovsOnGpu : public test::VulkanTest {};

// The same scene and seed on both renderers trace the same camera rays (the
// same Sobol points), so their first hits agree but for rounding: per
// pixel alpha within one sample's flip at an edge, and where both cover the
// pixel fully depth, normal and tangent to float rounding. Alpha of
// different seeds agrees within its noise too (the binomial variance of
// independent hits, an upper bound for Sobol points; 1e-4 family-wise).
// Without AOVs the GPU renderer plans no AOV buffers.
TEST_F(AovsOnGpu, AovsMatchTheCpuReference) {
  const fs::path dir = test::freshTestDirectory();
  const uint32_t size = 16, spp = 32;
  const json sphere = {{"type", "sphere"}, {"center", {0.5, -0.3, 0.5}}, {"radius", 0.5}, {"material", "grey"}};
  const Scene scene =
      loadJson(dir, sceneWith(json::array({planeObject(dir), sphere, strandObject(dir, 0.01)}), size, size));
  const RenderScene renderScene = buildRenderScene(scene);
  auto gpuImage = [&](uint32_t seed) {
    GpuRenderOptions options;
    options.spp = spp;
    options.settings.seed = seed;
    options.settings.aovs = kPrimaryAovs;
    return renderGpu(ctx(), renderScene, scene.camera, scene.integrator, options).film.image();
  };
  const RgbImage gpu = gpuImage(11), cpu = renderOnCpu(scene, spp, 11, kPrimaryAovs).image();
  const auto &gpuAlpha = channel(gpu, "A"), &cpuAlpha = channel(cpu, "A");
  size_t fullyCovered = 0, partial = 0;
  for (size_t i = 0; i < size_t(size) * size; ++i) {
    SCOPED_TRACE("pixel " + std::to_string(i));
    EXPECT_LE(std::abs(gpuAlpha[i] - cpuAlpha[i]), 1.0 / spp + 1e-6);
    EXPECT_EQ(channel(gpu, "samples")[i], float(spp));
    if (gpuAlpha[i] > 0 && gpuAlpha[i] < 1) ++partial;
    if (gpuAlpha[i] != cpuAlpha[i]) continue;  // a hit flipped by rounding
    fullyCovered += gpuAlpha[i] == 1;
    EXPECT_NEAR(channel(gpu, "Z")[i], channel(cpu, "Z")[i], 1e-4 * channel(cpu, "Z")[i]);
    EXPECT_NEAR(glm::length(vectorAt(gpu, "N", i) - vectorAt(cpu, "N", i)), 0, 1e-4);
    EXPECT_NEAR(glm::length(vectorAt(gpu, "T", i) - vectorAt(cpu, "T", i)), 0, 1e-4);
  }
  EXPECT_GT(fullyCovered, 50u);
  EXPECT_GT(partial, 10u) << "the edges and the fibre";

  const RgbImage other = gpuImage(12);
  const auto& otherAlpha = channel(other, "A");
  const double z = test::twoSidedNormalQuantile(1e-4 / (size * size));
  for (size_t i = 0; i < size_t(size) * size; ++i) {
    const double a = otherAlpha[i], b = cpuAlpha[i];
    const double variance = (a * (1 - a) + b * (1 - b)) / spp;
    if (variance == 0) EXPECT_EQ(a, b) << "pixel " << i;
    else EXPECT_LE(std::abs(a - b), z * std::sqrt(variance)) << "pixel " << i;
  }

  const vk::MemoryLimits limits = vk::memoryLimitsOf(ctx());
  GpuRendererSettings settings;
  const uint64_t plain = vk::peakBytes(gpuRendererMemoryPlan(renderScene, scene.integrator, settings, limits));
  settings.aovs = parseAovList("variance,samples", "test");
  EXPECT_EQ(vk::peakBytes(gpuRendererMemoryPlan(renderScene, scene.integrator, settings, limits)), plain)
      << "variance and samples come from the film on the host";
  settings.aovs = kPrimaryAovs;
  EXPECT_EQ(vk::peakBytes(gpuRendererMemoryPlan(renderScene, scene.integrator, settings, limits)),
            plain + 2 * uint64_t(settings.poolSize) * 2 * 16 - 2 * vk::kSmallestBufferBytes)
      << "per pool slot and per chunk pixel, two vec4s, in place of two empty buffers";
}

// The AOV buffers add to the measured peak what they add to the plan.
TEST_F(AovsOnGpu, PlannedPeakMemoryGrowsAsTheMeasuredOneWithAovs) {
  const fs::path dir = test::freshTestDirectory();
  const Scene scene = loadJson(dir, sceneWith(json::array({strandObject(dir, 0.01)}), 8, 8));
  const RenderScene renderScene = buildRenderScene(scene);
  auto render = [&](AovSet aovs) {
    GpuRenderOptions options;
    options.spp = 1;
    options.settings.poolSize = 4096;
    options.settings.aovs = aovs;
    return renderGpu(ctx(), renderScene, scene.camera, scene.integrator, options);
  };
  const GpuRender plain = render({}), withAovs = render(kPrimaryAovs);
  EXPECT_EQ(withAovs.plannedPeakDeviceBytes - plain.plannedPeakDeviceBytes, 4096u * 2 * 2 * 16 - 2 * vk::kSmallestBufferBytes);
  EXPECT_EQ(withAovs.peakDeviceBytes - plain.peakDeviceBytes,
            withAovs.plannedPeakDeviceBytes - plain.plannedPeakDeviceBytes);
}

// `hairvk render` with AOVs, as a user runs it.
class AovsCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::freshTestDirectory();
    const json sphere = {{"type", "sphere"}, {"center", {0.5, 0, 0}}, {"radius", 0.5}, {"material", "grey"}};
    test::writeText(dir_ / "scene.json",
                    sceneWith(json::array({planeObject(dir_), sphere, strandObject(dir_, 0.01)}), 8, 6).dump(2));
  }
  test::CommandRun render(std::vector<std::string> args) {
    args.insert(args.begin(), {"render", "scene.json", "--threads", "1"});
    return test::runHairvk(args, dir_);
  }
  ExrFile read(const char* name) { return readExr((dir_ / name).string(), ExrChannels::ColourAndAovs); }
  fs::path dir_;
};

TEST_F(AovsCommand, BadNamesPngAndMismatchedResumesAreRefused) {
  test::CommandRun run = render({"-o", "a.exr", "--aovs", "alpha,dpeth"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("hairvk: error: render: --aovs: unknown AOV \"dpeth\"; did you mean \"depth\"?"),
            std::string::npos)
      << run.err;
  json scene = json::parse(test::readText(dir_ / "scene.json"));
  scene["film"] = {{"aovs", {"alpha", "tangnet"}}};
  test::writeText(dir_ / "bad.json", scene.dump());
  run = test::runHairvk({"render", "bad.json", "-o", "a.exr"}, dir_);
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("bad.json: film.aovs[1]: unknown AOV \"tangnet\"; did you mean \"tangent\"?"), std::string::npos)
      << run.err;
  run = render({"-o", "a.png", "--aovs", "normal"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("a.png: PNG holds only the colour, not the AOVs \"normal\""), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir_ / "a.png"));

  ASSERT_EQ(render({"-o", "part.exr", "--aovs", "alpha", "--spp", "2"}).status, 0);
  run = render({"-o", "more.exr", "--aovs", "normal", "--spp", "4", "--resume", "part.exr"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("part.exr holds the AOVs \"alpha\" but this render asks for \"normal\""), std::string::npos)
      << run.err;
}

// A checkpoint resumed makes the image one render would have, AOVs and all.
TEST_F(AovsCommand, ResumeContinuesEveryPass) {
  const std::string all = "alpha,depth,normal,tangent,variance,samples";
  ASSERT_EQ(render({"-o", "whole.exr", "--aovs", all, "--spp", "6"}).status, 0);
  ASSERT_EQ(render({"-o", "part.exr", "--aovs", all, "--spp", "2"}).status, 0);
  const test::CommandRun run = render({"-o", "resumed.exr", "--aovs", all, "--spp", "6", "--resume", "part.exr"});
  ASSERT_EQ(run.status, 0) << run.err;
  const ExrFile whole = read("whole.exr"), resumed = read("resumed.exr");
  EXPECT_EQ(resumed.metadata.aovs, all);
  EXPECT_EQ(resumed.metadata.spp, 6u);
  ASSERT_EQ(resumed.image.channels.size(), 12u);
  EXPECT_TRUE(readExr((dir_ / "resumed.exr").string()).image.channels.empty()) << "the colour alone, unless asked";
  for (const std::string& name : aovChannelNames(kPrimaryAovs)) {
    const auto& a = channel(whole.image, name.c_str());
    const auto& b = channel(resumed.image, name.c_str());
    for (size_t i = 0; i < a.size(); ++i)
      EXPECT_NEAR(a[i], b[i], 1e-5 * std::max(1.0f, std::abs(a[i]))) << name << " pixel " << i;
  }
}

// merge weighs each pass by spp (depth by spp times alpha), takes the
// variance from the pooled sums, refuses parts with other AOVs; info
// lists them; convert reads the colour alone.
TEST_F(AovsCommand, MergeCombinesPassesBySampleWeightAndInfoListsThem) {
  const std::string aovs = "depth,normal,variance,samples";
  ASSERT_EQ(render({"-o", "a.exr", "--aovs", aovs, "--spp", "2", "--seed", "1"}).status, 0);
  ASSERT_EQ(render({"-o", "b.exr", "--aovs", aovs, "--spp", "6", "--seed", "2"}).status, 0);
  ASSERT_EQ(render({"-o", "c.exr", "--spp", "2", "--seed", "3"}).status, 0);
  test::CommandRun run = test::runHairvk({"merge", "a.exr", "c.exr", "-o", "m.exr"}, dir_);
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("c.exr: holds the AOVs \"\", a.exr \"alpha,depth,normal,variance,samples\"; parts to merge "
                         "must hold the same passes"),
            std::string::npos)
      << run.err;
  run = test::runHairvk({"merge", "a.exr", "b.exr", "-o", "m.exr"}, dir_);
  ASSERT_EQ(run.status, 0) << run.err;
  const ExrFile a = read("a.exr"), b = read("b.exr"), m = read("m.exr");
  EXPECT_EQ(m.metadata.aovs, "alpha,depth,normal,variance,samples");
  size_t edges = 0;
  for (size_t i = 0; i < m.image.pixels.size(); ++i) {
    SCOPED_TRACE("pixel " + std::to_string(i));
    const double alphaA = channel(a.image, "A")[i], alphaB = channel(b.image, "A")[i];
    const double alpha = (2 * alphaA + 6 * alphaB) / 8;
    EXPECT_NEAR(channel(m.image, "A")[i], alpha, 1e-6);
    if (alpha > 0) {
      const double depth = (2 * alphaA * channel(a.image, "Z")[i] + 6 * alphaB * channel(b.image, "Z")[i]) / (8 * alpha);
      EXPECT_NEAR(channel(m.image, "Z")[i], depth, 1e-5 * depth);
      edges += alphaA > 0 && alphaB > 0 && channel(a.image, "Z")[i] != channel(b.image, "Z")[i];
    } else {
      EXPECT_EQ(channel(m.image, "Z")[i], kDepthOfNothing);
    }
    EXPECT_NEAR(channel(m.image, "N.Z")[i], (2 * channel(a.image, "N.Z")[i] + 6 * channel(b.image, "N.Z")[i]) / 8, 1e-6);
    EXPECT_EQ(channel(m.image, "samples")[i], 8.0f);
    // Pooled: the sums of squares of both parts, about the merged mean.
    const double meanA = a.image.pixels[i].x, meanB = b.image.pixels[i].x, mean = m.image.pixels[i].x;
    const double squares = channel(a.image, "variance.R")[i] * 2 * 1 + 2 * meanA * meanA +
                           channel(b.image, "variance.R")[i] * 6 * 5 + 6 * meanB * meanB;
    const double pooled = std::max(0.0, (squares - 8 * mean * mean) / (8 * 7));
    EXPECT_NEAR(channel(m.image, "variance.R")[i], pooled, 1e-5 * std::max(1.0, pooled) + 1e-6);
  }
  EXPECT_GT(edges, 0u) << "some pixel should weigh two different depths";

  run = test::runHairvk({"info", "m.exr"}, dir_);
  ASSERT_EQ(run.status, 0) << run.err;
  const std::string info = test::readText(dir_ / "stdout.txt");
  EXPECT_NE(info.find("aovs        alpha,depth,normal,variance,samples\n"), std::string::npos) << info;
  EXPECT_NE(info.find("channels    12"), std::string::npos) << info;  // R G B A Z N.XYZ variance.RGB samples
  EXPECT_NE(info.find("  N.X"), std::string::npos) << info;
  run = test::runHairvk({"convert", "m.exr", "m.png"}, dir_);
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_TRUE(fs::exists(dir_ / "m.png"));
}

}  // namespace
}  // namespace hairvk
