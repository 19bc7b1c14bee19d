// What bench render --time-to-error measures: the RMSE over a pixel mask,
// the hair pixels (camera ray through the pixel centre meets hair first),
// and the benchmark scenes' cameras, which must be the framing their
// comments derive (fitted to the bounding sphere, 30 degrees, -y, z up).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/trace.h"
#include "render/cpu_renderer.h"
#include "render/cycles_peer.h"
#include "render/render_measure.h"
#include "render/render_scene.h"
#include "io/scene.h"
#include "shared_data.h"

namespace hairvk {
namespace {

RgbImage image(std::vector<glm::vec3> pixels) {
  return RgbImage{uint32_t(pixels.size()), 1, std::move(pixels)};
}

TEST(RmseOver, AveragesSquaredChannelErrorsOfTheMaskedPixelsOnly) {
  const RgbImage reference = image({glm::vec3(1), glm::vec3(0), glm::vec3(5)});
  const RgbImage rendered = image({glm::vec3(1, 2, 3), glm::vec3(0), glm::vec3(-100)});
  // Pixel 0: errors 0, 1, 2; pixel 1: none; pixel 2 is masked out.
  EXPECT_DOUBLE_EQ(rmseOver(rendered, reference, {true, true, false}), std::sqrt(5.0 / 6.0));
  EXPECT_DOUBLE_EQ(rmseOver(rendered, reference, {false, false, false}), 0.0);
}

TEST(HairPixels, AreThoseWhoseCentreRayMeetsHairBeforeAnythingElse) {
  // A dense fur ball with an opaque sphere in front of its centre.
  const Scene scene = parseScene(R"({
    "camera": {"look_at": {"eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0]}, "vfov_deg": 40,
               "resolution": [33, 33]},
    "materials": {"hair": {"type": "hair", "sigma_a": [0.5, 0.5, 0.5]}, "grey": {"type": "diffuse"}},
    "objects": [
      {"type": "hair", "generator": {"type": "furball", "strands": 20000, "points_per_strand": 4, "length": 0.3},
       "material": "hair"},
      {"type": "sphere", "center": [0, 0, 2], "radius": 0.3, "material": "grey"}
    ]})",
                                 "inline.json");
  const std::vector<bool> hair = pixelsSeeingHairFirst(buildRenderScene(scene), scene.camera);
  ASSERT_EQ(hair.size(), 33u * 33u);
  EXPECT_FALSE(hair[16 * 33 + 16]) << "the sphere hides the centre";
  EXPECT_FALSE(hair[0]) << "the corner sees nothing";
  const size_t count = size_t(std::count(hair.begin(), hair.end(), true));
  EXPECT_GT(count, 33u * 33u / 8) << "the fur ball fills much of the view";
}

// scenes/bench/*.json: eye and target as framingEye puts them for the
// bounding sphere of the hair as linear segments (the numbers `hairvk bench
// trace MODEL --curve linear` prints), 30 degrees, z up.
class BenchScenes : public ::testing::TestWithParam<const char*> {};

TEST(SeedNoise, IsThePerPixelSpreadAcrossSeedsOverTheMaskedPixels) {
  // Pixel 0: renders 1 and 3 (variance 2 in every channel); pixel 1 left
  // out; pixel 2: 5, 5 and 5 in red only (variance 0).
  auto image = [](float a, float b) {
    RgbImage i;
    i.width = 3;
    i.height = 1;
    i.pixels = {glm::vec3(a), glm::vec3(100), glm::vec3(b, 5, 5)};
    return i;
  };
  const std::vector<bool> mask = {true, false, true};
  EXPECT_DOUBLE_EQ(seedNoiseRmse({image(1, 5), image(3, 5)}, mask), std::sqrt((2.0 * 3 + 0) / 6));
  EXPECT_THROW(seedNoiseRmse({image(1, 5)}, mask), std::invalid_argument);
  RgbImage smaller = image(1, 5);
  smaller.pixels.pop_back();
  EXPECT_THROW(seedNoiseRmse({image(1, 5), smaller}, mask), std::invalid_argument);
}

// The times bench render reads from Blender 3.4's log (the lines as it
// prints them, trimmed).
TEST(CyclesLog, SamplingIsFromTheFirstSampleToTheEndAndRenderIsTheTotal) {
  const std::string log =
      "Fra:1 Mem:9.21M (Peak 9.21M) | Time:00:00.20 | Mem:0.01M, Peak:0.01M | Scene, ViewLayer | Updating Scene BVH\n"
      "Fra:1 Mem:9.72M (Peak 9.97M) | Time:00:00.21 | Mem:0.80M, Peak:0.80M | Scene, ViewLayer | Sample 0/8\n"
      "Fra:1 Mem:9.76M (Peak 9.97M) | Time:00:00.22 | Remaining:00:00.06 | Mem:0.83M | Scene, ViewLayer | Sample 1/8\n"
      "Fra:1 Mem:9.80M (Peak 9.97M) | Time:01:02.37 | Mem:0.83M, Peak:0.83M | Scene, ViewLayer | Sample 8/8\n"
      "Fra:1 Mem:9.80M (Peak 9.97M) | Time:01:02.37 | Mem:0.83M, Peak:0.83M | Scene, ViewLayer | Finished\n"
      "Saved: '/tmp/out.exr'\n"
      " Time: 01:02.38 (Saving: 00:00.00)\n";
  const std::optional<CyclesLogTimes> times = cyclesLogTimes(log);
  ASSERT_TRUE(times);
  EXPECT_NEAR(times->samplingSeconds, 62.37 - 0.21, 1e-9);
  EXPECT_NEAR(times->renderSeconds, 62.38, 1e-9);
  EXPECT_FALSE(cyclesLogTimes("Fra:1 | Time:00:00.20 | Synchronizing\n Time: 00:00.38 (Saving: 00:00.00)\n"));
  EXPECT_FALSE(cyclesLogTimes(""));
}

TEST_P(BenchScenes, CamerasFrameTheModelsBoundingSphereFromMinusY) {
  const char* name = GetParam();
  {
    // straight_peer.json reads ../shared/data/straight.hair beside the
    // repository, which a clone does not have.
    const std::string scenePath = std::string(HAIRVK_SCENES_DIR "/bench/") + name;
    if (const std::string missing = test::missingNamedFile(scenePath); !missing.empty())
      GTEST_SKIP() << scenePath << " names " << missing << ", which is not here (outside data, not in the repository)";
    Scene scene = loadScene(scenePath);
    for (ObjectDesc& object : scene.objects) object.curveMode = CurveMode::Linear;
    const BoundingSphere sphere = boundingSphere(buildRenderScene(scene).geometry.hairCurves);
    const glm::dvec3 eye(framingEye(sphere.centre, sphere.radius, 30.0f));
    const double tolerance = 1e-5 * sphere.radius;
    EXPECT_LT(glm::length(scene.camera.eye - eye), tolerance);
    EXPECT_LT(glm::length(scene.camera.target - glm::dvec3(sphere.centre)), tolerance);
    EXPECT_EQ(scene.camera.up, glm::dvec3(0, 0, 1));
    EXPECT_EQ(scene.camera.vfovDeg, 30.0);
    EXPECT_EQ(scene.camera.width, 256u);
    EXPECT_EQ(scene.camera.height, 256u);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, BenchScenes, ::testing::Values("furball_peer.json", "straight_peer.json"),
                         [](const auto& info) { return std::string(info.param).substr(0, std::string(info.param).find('.')); });

}  // namespace
}  // namespace hairvk
