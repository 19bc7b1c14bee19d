// hairvk preview (docs/preview.md): under Xvfb the window's saved image
// agrees with the batch GPU render of the same scene and spp; a change
// through the look-development panel's path restarts the accumulation and
// renders what a fresh renderer of the edited scene renders; without a
// display the command exits naming `hairvk render`.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>

#include "errors.h"
#include "preview/look_dev.h"
#include "preview/pass_preview.h"
#include "render/render_metadata.h"
#include "render/gpu_renderer.h"
#include "io/image_io.h"
#include "render/render_scene.h"
#include "io/scene.h"
#include "io/scene_hash.h"
#include "render_test_support.h"
#include "run_command.h"
#include "vk_test_fixture.h"

namespace hairvk {
namespace {

namespace fs = std::filesystem;

const std::string kFurball = HAIRVK_SCENES_DIR "/furball.json";

// The first `name` on PATH, or "" when there is none.
std::string findOnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const fs::path candidate = fs::path(dir) / name;
    if (!dir.empty() && ::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return "";
}

// A Film with the saved mean and per-pixel sample variance of `spp`
// samples: the sums that give back exactly that mean and variance.
Film filmFromSavedImages(const RgbImage& mean, const RgbImage& variance, uint32_t spp) {
  Film film;
  film.width = mean.width;
  film.height = mean.height;
  film.samplesPerPixel = spp;
  const double n = spp;
  for (size_t i = 0; i < mean.pixels.size(); ++i) {
    const glm::dvec3 m(mean.pixels[i]), v(variance.pixels[i]);
    film.sum.push_back(m * n);
    film.sumSquares.push_back(v * (n - 1) + m * m * n);
  }
  return film;
}

// The preview window under Xvfb on the lavapipe device, validation on (the
// test environment's HAIRVK_VALIDATION=1; a message would exit 5), saves
// after --spp 32 the 64x64 image of 32 samples per pixel, with the scene
// hash and camera of a render of the same scene and size, which agrees with
// renderGpu (what `hairvk render --device gpu` runs, here in process for its
// film's variances) of the same scene and spp with another seed, by
// test::compareImages: a family-wise false-alarm rate of 1e-4 over all
// pixel channels plus 1e-4 for the summed difference. The preview's 2048-path
// pool cuts each pass into chunks; the batch render's holds the whole image.
// At this size a camera 3% closer fails it (summed z about -7.6), a 2 degree
// orbit does not: the fur ball looks the same from there.
TEST(PreviewWindow, SavedImageAgreesWithTheBatchRender) {
  const std::string xvfbRun = findOnPath("xvfb-run");
  if (xvfbRun.empty())
    GTEST_SKIP() << "xvfb-run not found (Debian: xvfb, xauth; tools/install-deps.sh installs them, CI must have them)";
  test::TemporaryDirectory dir;
  const fs::path saved = dir.path() / "preview.exr";
  constexpr uint32_t kSpp = 32;
  const test::RunResult run = test::runCommand(
      xvfbRun,
      {"-a", "-s", "-screen 0 320x240x24", HAIRVK_BINARY, "preview", kFurball, "--res", "64x64", "--spp",
       std::to_string(kSpp), "--seed", "5", "--save", saved.string(), "--save-variance"},
      {{"HAIRVK_VALIDATION", "1"}}, dir);
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.err.find("validation"), std::string::npos) << run.err;
  ASSERT_TRUE(fs::exists(dir.path() / "preview.png"));
  const ExrFile mean = readExr(saved.string());
  const ExrFile variance = readExr((dir.path() / "preview.variance.exr").string());
  ASSERT_EQ(mean.image.width, 64u);
  ASSERT_EQ(mean.image.height, 64u);
  ASSERT_EQ(mean.metadata.spp, kSpp);
  ASSERT_EQ(mean.metadata.seed, 5u);
  const Film preview = filmFromSavedImages(mean.image, variance.image, kSpp);

  vk::Context ctx(vk::ContextOptions{.validation = true});
  Scene scene = loadScene(kFurball);
  scene.camera.width = scene.camera.height = 64;
  // Nothing was edited in the window: the scene hash is `hairvk render
  // --res 64x64`'s, and the camera the scene's (to the orbit camera's rounding).
  EXPECT_EQ(mean.metadata.sceneHash, sceneHash(scene));
  EXPECT_EQ(variance.metadata.sceneHash, sceneHash(scene));
  ASSERT_TRUE(mean.metadata.camera.has_value());
  const CameraTransforms camera = cameraTransformsOf(scene.camera);
  for (int row = 0; row < 4; ++row)
    for (int column = 0; column < 4; ++column) {
      EXPECT_NEAR(mean.metadata.camera->worldToCamera[row][column], camera.worldToCamera[row][column], 1e-5);
      EXPECT_NEAR(mean.metadata.camera->worldToNdc[row][column], camera.worldToNdc[row][column], 1e-5);
    }
  EXPECT_EQ(mean.metadata.commandLine.rfind("hairvk preview " + kFurball + " --res 64x64", 0), 0u)
      << mean.metadata.commandLine;
  GpuRenderOptions options;
  options.spp = kSpp;
  options.settings.seed = 6;
  const Film batch = renderGpu(ctx, buildRenderScene(scene), scene.camera, scene.integrator, options).film;
  EXPECT_EQ(ctx.validationMessageCount(), 0u);

  const test::ImageComparison comparison = test::compareImages(preview, batch);
  ASSERT_GT(comparison.noisyChannels, preview.sum.size()) << "the fur ball should cover much of the image";
  EXPECT_TRUE(comparison.agrees()) << comparison;
  std::printf("preview vs render: %s\n", (std::ostringstream() << comparison).str().c_str());
}

// The first frames: `hairvk preview --frames 2 --save` at 512x512 saves the
// image after two frames, a few thousand paths of a 262144-pixel pass on
// lavapipe, which must nonetheless cover the whole picture: no row of the
// saved image is unrendered (all black; the scene's environment is never
// black), and no more than 1% of its pixels are black.
TEST(PreviewWindow, FirstFramesCoverTheWholeImage) {
  const std::string xvfbRun = findOnPath("xvfb-run");
  if (xvfbRun.empty())
    GTEST_SKIP() << "xvfb-run not found (Debian: xvfb, xauth; tools/install-deps.sh installs them, CI must have them)";
  test::TemporaryDirectory dir;
  const fs::path saved = dir.path() / "first.exr";
  const test::RunResult run = test::runCommand(
      xvfbRun,
      {"-a", "-s", "-screen 0 640x640x24", HAIRVK_BINARY, "preview", kFurball, "--res", "512x512", "--frames", "2",
       "--save", saved.string()},
      {{"HAIRVK_VALIDATION", "1"}}, dir);
  ASSERT_EQ(run.status, 0) << run.err;
  const ExrFile first = readExr(saved.string());
  ASSERT_EQ(first.image.width, 512u);
  ASSERT_EQ(first.image.height, 512u);
  size_t blackPixels = 0, unrenderedRows = 0;
  for (uint32_t y = 0; y < first.image.height; ++y) {
    size_t blackInRow = 0;
    for (uint32_t x = 0; x < first.image.width; ++x)
      blackInRow += first.image.pixels[size_t(y) * first.image.width + x] == glm::vec3(0);
    blackPixels += blackInRow;
    unrenderedRows += blackInRow == first.image.width;
  }
  EXPECT_EQ(unrenderedRows, 0u) << "at " << first.metadata.spp << " spp\n" << run.err;
  EXPECT_LE(blackPixels, first.image.pixels.size() / 100) << run.err;
  std::printf("first frames: %u spp, %zu black pixels, %zu unrendered rows\n", first.metadata.spp, blackPixels,
              unrenderedRows);
}

// previewImage during a pass: the pixels that hold a sample show their mean;
// each other pixel shows the nearest of them in its row (rows where the
// pass has reached a pixel), or a value some reached pixel has.
class PassPreviewTest : public test::VulkanTest {};

TEST_F(PassPreviewTest, PixelsNotReachedShowTheirNearestReachedNeighbour) {
  Scene scene = loadScene(kFurball);
  scene.camera.width = 40;
  scene.camera.height = 24;
  GpuRendererSettings settings;
  settings.poolSize = 70;  // the 8-grid (15 pixels), the 4-grid (60) and 10 of the 2-grid's
  GpuRenderer renderer(ctx(), buildRenderScene(scene), scene.camera, scene.integrator, settings);
  renderer.advance(1);
  ASSERT_EQ(renderer.passPixelsDone(), 70u);
  const RgbImage mean = renderer.meanImage();
  const RgbImage shown = previewImage(renderer);
  const uint32_t w = mean.width;
  size_t reached = 0;
  for (size_t i = 0; i < mean.pixels.size(); ++i) {
    if (renderer.pixelSamples(i) > 0) {
      ++reached;
      EXPECT_EQ(shown.pixels[i], mean.pixels[i]);
      continue;
    }
    const size_t y = i / w, x = i % w;
    size_t nearest = SIZE_MAX, distance = SIZE_MAX;
    for (size_t other = 0; other < w; ++other) {
      const size_t d = other > x ? other - x : x - other;
      if (renderer.pixelSamples(y * w + other) > 0 && d < distance) {
        nearest = y * w + other;
        distance = d;
      }
    }
    if (nearest != SIZE_MAX) {
      EXPECT_EQ(shown.pixels[i], mean.pixels[nearest]) << "pixel " << x << ", " << y;
    } else {
      bool anyReached = false;
      for (size_t other = 0; other < mean.pixels.size(); ++other)
        anyReached = anyReached || (renderer.pixelSamples(other) > 0 && shown.pixels[i] == mean.pixels[other]);
      EXPECT_TRUE(anyReached) << "pixel " << x << ", " << y;
    }
  }
  EXPECT_EQ(reached, 70u);
  for (int i = 0; i < 20 && renderer.film().samplesPerPixel == 0; ++i) renderer.advance(1);
  EXPECT_EQ(previewImage(renderer).pixels, renderer.meanImage().pixels) << "a finished pass shows as it is";
}

// Through applyLookDev, what the panel calls on a change: the film restarts
// at 0 samples, the image then differs from the one before (by the same
// comparison, which must now disagree) and agrees with a new renderer made
// from the edited scene (another seed). A refused value changes nothing.
class LookDevTest : public test::VulkanTest {};

TEST_F(LookDevTest, ChangeRestartsTheAccumulationAndRendersTheEditedScene) {
  Scene scene = loadScene(kFurball);
  scene.camera.width = scene.camera.height = 16;
  constexpr uint32_t kSpp = 64;
  GpuRendererSettings settings;
  settings.seed = 3;
  RenderScene render = buildRenderScene(scene);
  GpuRenderer renderer(ctx(), render, scene.camera, scene.integrator, settings);
  renderer.addSamples(kSpp);
  const Film before = renderer.film();

  LookDev lookDev = lookDevOf(scene);
  ASSERT_EQ(scene.materials[lookDev.material].name, "ginger");
  LookDev refused = lookDev;
  refused.betaM = 5;
  EXPECT_THROW(applyLookDev(scene, render, refused, renderer), InputError);
  EXPECT_EQ(renderer.film().samplesPerPixel, kSpp) << "a refused change must leave the accumulation alone";
  EXPECT_EQ(scene.materials[lookDev.material].betaM, 0.25);

  lookDev.absorption = AbsorptionSource::Color;
  lookDev.absorptionValues = {0.2, 0.3, 0.9};  // ginger to blue
  applyLookDev(scene, render, lookDev, renderer);
  EXPECT_EQ(renderer.film().samplesPerPixel, 0u);
  EXPECT_EQ(renderer.passPixelsDone(), 0u);
  for (const glm::vec3& p : renderer.meanImage().pixels) ASSERT_EQ(p, glm::vec3(0)) << "accumulation restarted";

  renderer.addSamples(kSpp);
  const Film after = renderer.film();
  const test::ImageComparison changed = test::compareImages(after, before);
  EXPECT_FALSE(changed.agrees()) << "the colour change should show: " << changed;

  GpuRendererSettings freshSettings;
  freshSettings.seed = 4;
  GpuRenderer fresh(ctx(), buildRenderScene(scene), scene.camera, scene.integrator, freshSettings);
  fresh.addSamples(kSpp);
  const test::ImageComparison same = test::compareImages(after, fresh.film());
  ASSERT_GT(same.noisyChannels, after.sum.size()) << "the fur ball should cover much of the image";
  EXPECT_TRUE(same.agrees()) << same;
}

// A look-development edit touches the shading only: through applyLookDev no
// geometry is built (no .hair file read, no generator run, no curves), no
// host BVH and no environment map read, and the renderer then renders,
// bit for bit at the same seed, what a renderer made from scratch for the
// edited scene renders. Each of the panel's edits: the fur ball's hair
// colour, BSDF and sphere light (its direction moves the sphere); the white
// furnace's environment map (its intensity).
TEST_F(LookDevTest, EditRebuildsNoGeometryAndRendersAsAFreshRenderer) {
  for (const bool furnace : {false, true}) {
    SCOPED_TRACE(furnace ? "furnace with an environment map" : "fur ball");
    Scene scene = furnace ? test::whiteFurnaceScene(HAIRVK_SCENES_DIR "/furnace.json", true, test::freshTestDirectory())
                          : loadScene(kFurball);
    scene.camera.width = scene.camera.height = 12;
    GpuRendererSettings settings;
    settings.seed = 5;
    RenderScene render = buildRenderScene(scene);
    GpuRenderer renderer(ctx(), render, scene.camera, scene.integrator, settings);
    renderer.addSamples(2);

    LookDev lookDev = lookDevOf(scene);
    lookDev.absorption = AbsorptionSource::Melanin;
    lookDev.absorptionValues = {0.8, 0.2, 0};
    lookDev.betaM = 0.4;
    lookDev.alphaDeg = 3;
    lookDev.lightIntensity *= 0.5;
    lookDev.lightDirection = glm::normalize(glm::dvec3(1, 2, 1));
    ASSERT_EQ(lightHasDirection(scene.lights[lookDev.light]), !furnace);
    const RenderSceneBuildCounts before = renderSceneBuildCounts();
    applyLookDev(scene, render, lookDev, renderer);
    const RenderSceneBuildCounts after = renderSceneBuildCounts();
    EXPECT_EQ(after.geometry, before.geometry) << "the edit rebuilt the geometry";
    EXPECT_EQ(after.hostBvh, before.hostBvh) << "the edit built a host BVH";
    EXPECT_EQ(after.environmentMaps, before.environmentMaps) << "the edit reread the environment map";
    renderer.addSamples(4);

    GpuRenderer fresh(ctx(), buildRenderScene(scene), scene.camera, scene.integrator, settings);
    fresh.addSamples(4);
    EXPECT_EQ(renderer.film().sum, fresh.film().sum);
    EXPECT_EQ(renderer.film().sumSquares, fresh.film().sumSquares);
  }
}

// No display: exit 2 with a message that `hairvk render` works headless,
// before any window or Vulkan work.
TEST(PreviewCli, WithoutADisplayExitsPointingToRender) {
  test::TemporaryDirectory dir;
  const test::RunResult run =
      test::runCommand(HAIRVK_BINARY, {"preview", kFurball}, {{"DISPLAY", ""}, {"WAYLAND_DISPLAY", ""}}, dir);
  EXPECT_EQ(run.status, 2) << run.err;
  EXPECT_NE(run.err.find("no display"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("hairvk render works headless"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace hairvk
