// Environment maps as other tools give them: Radiance .hdr files (flat and
// run-length encoded scanlines, refused when malformed), and a rotation of
// the map (rotation_deg, transform) applied the same way to lookups,
// sampling and pdfs on the CPU and the GPU.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "chi_square.h"
#include "errors.h"
#include "fuzz/hdr_file_bytes.h"
#include "io/hdr_file.h"
#include "io/image_io.h"
#include "io/scene.h"
#include "math/precision.h"
#include "math/render_math.h"
#include "render/cpu_renderer.h"
#include "render/gpu_renderer.h"
#include "render/render_scene.h"
#include "render_test_support.h"
#include "vk/context.h"

namespace hairvk {
namespace {

namespace fs = std::filesystem;
using test::Rgbe;

// 20 x 3 texels with runs (equal bytes) and literals, every exponent once
// 0 (black), and the largest mantissas and exponent.
std::vector<Rgbe> hdrTexels() {
  std::vector<Rgbe> texels;
  for (uint32_t i = 0; i < 60; ++i)
    texels.push_back({uint8_t(i < 12 ? 200 : 37 * i), uint8_t(i < 30 ? 128 : 255), uint8_t(i), uint8_t(i == 5 ? 0 : 130)});
  texels[59] = {255, 255, 255, 255};
  return texels;
}

glm::vec3 decoded(const Rgbe& t) {
  if (t[3] == 0) return glm::vec3(0);
  const double scale = std::pow(2.0, int(t[3]) - 136);
  return glm::vec3(float((t[0] + 0.5) * scale), float((t[1] + 0.5) * scale), float((t[2] + 0.5) * scale));
}

void expectImage(const RgbImage& image, uint32_t width, uint32_t height, const std::vector<Rgbe>& texels) {
  ASSERT_EQ(image.width, width);
  ASSERT_EQ(image.height, height);
  ASSERT_EQ(image.pixels.size(), size_t(width) * height);
  for (size_t i = 0; i < image.pixels.size(); ++i) {
    const glm::vec3 expected = decoded(texels[i]);
    ASSERT_EQ(image.pixels[i], expected) << "texel " << i;
    ASSERT_TRUE(std::isfinite(image.pixels[i].x) && std::isfinite(image.pixels[i].y) && std::isfinite(image.pixels[i].z));
  }
}

TEST(HdrFile, ReadsRunLengthEncodedAndFlatScanlines) {
  const std::vector<Rgbe> texels = hdrTexels();
  const std::string encoded = test::hdrFileBytes(20, 3, texels, true);
  const std::string flat = test::hdrFileBytes(20, 3, texels, false);
  ASSERT_LT(encoded.size(), flat.size()) << "the runs should make the encoded file smaller";
  expectImage(parseHdr(encoded, "rle.hdr"), 20, 3, texels);
  expectImage(parseHdr(flat, "flat.hdr"), 20, 3, texels);
  // Narrower than 8 pixels: always flat, even when the bytes start 2 2.
  std::vector<Rgbe> narrow = {{2, 2, 0, 130}, {1, 2, 3, 4}, {9, 9, 9, 129}};
  expectImage(parseHdr(test::hdrFileBytes(3, 1, narrow, false), "narrow.hdr"), 3, 1, narrow);
}

TEST(HdrFile, BottomUpFilesAreFlipped) {
  const std::vector<Rgbe> texels = hdrTexels();
  std::string bytes = test::hdrFileBytes(20, 3, texels, true);
  bytes.replace(bytes.find("-Y 3"), 4, "+Y 3");
  std::vector<Rgbe> flipped(texels.begin() + 40, texels.end());
  flipped.insert(flipped.end(), texels.begin() + 20, texels.begin() + 40);
  flipped.insert(flipped.end(), texels.begin(), texels.begin() + 20);
  expectImage(parseHdr(bytes, "up.hdr"), 20, 3, flipped);
}

TEST(HdrFile, ReadsAFileFromDisk) {
  const fs::path dir = test::freshTestDirectory();
  test::writeText(dir / "sky.hdr", test::hdrFileBytes(20, 3, hdrTexels(), true));
  expectImage(readHdr((dir / "sky.hdr").string()), 20, 3, hdrTexels());
}

void expectRefused(const std::string& bytes, const std::string& problem) {
  try {
    parseHdr(bytes, "bad.hdr");
    ADD_FAILURE() << "accepted; expected \"" << problem << "\"";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "bad.hdr: " + problem);
  }
}

TEST(HdrFile, RefusesMalformedFilesNamingTheProblem) {
  const std::string good = test::hdrFileBytes(20, 3, hdrTexels(), true);
  const size_t pixels = good.find("+X 20\n") + 6;
  expectRefused("", "not a Radiance HDR file: it does not start with a \"#?\" line (such as #?RADIANCE)");
  expectRefused("P6\n20 3\n255\n", "not a Radiance HDR file: it does not start with a \"#?\" line (such as #?RADIANCE)");
  expectRefused("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n", "truncated: the header ends without the blank line before the resolution");
  expectRefused("#?RADIANCE\n\n", "truncated: no resolution line after the header");
  expectRefused("#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n-Y 3 +X 20\n",
                "format \"32-bit_rle_xyze\" is not read: expected 32-bit_rle_rgbe (RGB)");
  for (const char* resolution : {"+X 20 -Y 3", "-Y 3 -X 20", "-Y three +X 20", "-Y 3 +X 20 extra"})
    expectRefused(std::string("#?RADIANCE\n\n") + resolution + "\n",
                  std::string("resolution line \"") + resolution +
                      "\": expected \"-Y HEIGHT +X WIDTH\" or \"+Y HEIGHT +X WIDTH\" (other orientations are not read)");
  expectRefused("#?RADIANCE\n\n-Y 0 +X 20\n", "the image is 20 x 0, expected 1 to 16384 pixels a side");
  // Huge dimensions, refused before anything is allocated (the limit, or
  // the bytes the pixels need against those the file holds).
  expectRefused("#?RADIANCE\n\n-Y 3 +X 16385\n", "the image is 16385 x 3, expected 1 to 16384 pixels a side");
  expectRefused("#?RADIANCE\n\n-Y 99999999999 +X 99999999999\n",
                "the image is 99999999999 x 99999999999, expected 1 to 16384 pixels a side");
  expectRefused("#?RADIANCE\n\n-Y 16384 +X 16384\nabc",
                "truncated: 16384 x 16384 pixels need at least 17104896 bytes of scanlines, the file has 3");
  // Cut inside the last scanline.
  expectRefused(good.substr(0, good.size() - 3), "truncated: scanline 2 ends after the end of the file");
  // A scanline that declares another width, and runs past the line's end.
  std::string wrongWidth = good;
  wrongWidth[pixels + 3] = 21;
  expectRefused(wrongWidth, "scanline 0 says it is 21 pixels wide, not 20");
  std::string overrun = good;
  overrun[pixels + 4] = char(128 + 21);
  expectRefused(overrun, "scanline 0: a run of 21 at pixel 0 goes past the line's end");
  std::string empty = good;
  empty[pixels + 4] = 0;
  expectRefused(empty, "scanline 0: a run of 0 at pixel 0 is empty");
}

// Every prefix of a good file is refused cleanly (or, for the whole file,
// read), never read out of bounds (the ASan run checks that).
TEST(HdrFile, EveryTruncationIsRefused) {
  const std::string good = test::hdrFileBytes(20, 3, hdrTexels(), true);
  for (size_t size = 0; size < good.size(); ++size)
    EXPECT_THROW(parseHdr(good.substr(0, size), "cut.hdr"), InputError) << size << " bytes";
}

// --- rotations ---------------------------------------------------------------

Scene sceneWithMap(const fs::path& dir, const std::string& lightJson) {
  test::writeText(dir / "scene.json", R"({"camera": {"look_at": {"eye": [0, 0, 4], "target": [0, 0, 0], "up": [0, 1, 0]}},
    "lights": [)" + lightJson + R"(], "materials": {"m": {"type": "diffuse", "reflectance": [0.5, 0.5, 0.5]}},
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}]})");
  return loadScene((dir / "scene.json").string());
}

void expectSceneRefused(const fs::path& dir, const std::string& lightJson, const std::string& problem) {
  try {
    sceneWithMap(dir, lightJson);
    ADD_FAILURE() << "accepted " << lightJson;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
  }
}

glm::dmat3 rotationAboutY(double degrees) {
  // Quarter turns exact (cos 90 degrees is 6e-17 in double otherwise).
  const bool quarter = std::fmod(degrees, 90) == 0;
  const double c = quarter ? std::round(std::cos(glm::radians(degrees))) : std::cos(glm::radians(degrees));
  const double s = quarter ? std::round(std::sin(glm::radians(degrees))) : std::sin(glm::radians(degrees));
  return glm::dmat3(c, 0, -s, 0, 1, 0, s, 0, c);
}

void expectNear(const glm::dmat3& a, const glm::dmat3& b) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(a[i][j], b[i][j], 1e-12) << i << " " << j;
}

TEST(EnvironmentMapRotation, SceneFilesGiveRotationsAndRefuseOtherMatrices) {
  const fs::path dir = test::freshTestDirectory();
  writeImage((dir / "sky.exr").string(), RgbImage{4, 2, std::vector<glm::vec3>(8, glm::vec3(1))}, {});
  test::writeText(dir / "sky.hdr", test::hdrFileBytes(20, 3, hdrTexels(), true));
  const std::string map = R"({"type": "environment", "map": "sky.exr", )";
  expectNear(sceneWithMap(dir, R"({"type": "environment", "map": "sky.exr"})").lights[0].mapRotation, glm::dmat3(1));
  expectNear(sceneWithMap(dir, map + R"("rotation_deg": 90})").lights[0].mapRotation, rotationAboutY(90));
  // +x to -z: right-handed about +y.
  EXPECT_NEAR((rotationAboutY(90) * glm::dvec3(1, 0, 0)).z, -1, 1e-12);
  // Row-major, 9 numbers, 3 rows or 16 numbers (translation ignored).
  const glm::dmat3 expected = rotationAboutY(30);
  const std::string rows = "[[0.8660254037844387, 0, 0.5], [0, 1, 0], [-0.5, 0, 0.8660254037844387]]";
  expectNear(sceneWithMap(dir, map + R"("transform": )" + rows + "}").lights[0].mapRotation, expected);
  expectNear(sceneWithMap(dir, map + R"("transform": [0.8660254037844387, 0, 0.5, 0, 1, 0, -0.5, 0, 0.8660254037844387]})")
                 .lights[0]
                 .mapRotation,
             expected);
  expectNear(sceneWithMap(dir, map + R"("transform": [0.8660254037844387, 0, 0.5, 7, 0, 1, 0, 8, -0.5, 0, 0.8660254037844387, 9, 0, 0, 0, 1]})")
                 .lights[0]
                 .mapRotation,
             expected);
  EXPECT_EQ(sceneWithMap(dir, R"({"type": "environment", "map": "sky.hdr", "rotation_deg": -45})").lights[0].mapFile,
            (dir / "sky.hdr").string());

  expectSceneRefused(dir, map + R"("transform": [2, 0, 0, 0, 2, 0, 0, 0, 2]})",
                     "lights[0].transform: expected a rotation: its columns are not orthonormal (off by 3), as a scale or shear makes them");
  expectSceneRefused(dir, map + R"("transform": [1, 0.5, 0, 0, 1, 0, 0, 0, 1]})", "expected a rotation: its columns are not orthonormal");
  expectSceneRefused(dir, map + R"("transform": [-1, 0, 0, 0, 1, 0, 0, 0, 1]})",
                     "lights[0].transform: expected a rotation, got a reflection (determinant -1)");
  expectSceneRefused(dir, map + R"("transform": [1, 0, 0, 0, 1, 0, 0, 0, "1"]})",
                     "lights[0].transform[8]: expected a number in (-inf, inf), got \"1\"");
  expectSceneRefused(dir, map + R"("transform": [1, 0, 0, 0, 1, 0, 0, 0]})",
                     "expected a rotation matrix, row-major: 9 or 16 numbers, or 3 or 4 rows of them, got an array");
  expectSceneRefused(dir, map + R"("transform": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 1, 1]})",
                     "expected a 4x4 matrix whose last row is 0 0 0 1 (no projection)");
  expectSceneRefused(dir, map + R"("transform": [1, 0, 0, 0, 1, 0, 0, 0, 1], "rotation_deg": 3})",
                     "expected either \"rotation_deg\" or \"transform\", not both");
  test::writeText(dir / "sky.png", "not read");
  expectSceneRefused(dir, R"({"type": "environment", "map": "sky.png"})", "lights[0].map: expected an .exr or .hdr file");
}

TEST(EnvironmentMapRotation, IdentityRecordIsExact) {
  EXPECT_EQ(environmentMapRotationRecord(glm::dmat3(1)), glm::vec4(0, 0, 0, 1));
}

// A 16 x 8 map: dim everywhere, one bright 2 x 2 block, coloured so that a
// direction's colour says which texel it came from.
RgbImage brightBlockMap(glm::vec3 block = glm::vec3(40, 30, 20)) {
  RgbImage image{16, 8, {}};
  for (uint32_t y = 0; y < image.height; ++y)
    for (uint32_t x = 0; x < image.width; ++x)
      image.pixels.push_back(x >= 2 && x < 4 && y >= 2 && y < 4 ? block
                                                                : glm::vec3(0.05f + 0.01f * x, 0.05f, 0.02f + 0.01f * y));
  return image;
}

struct MapView {
  EnvironmentMap map;
  RenderSceneView view{};
  explicit MapView(const RgbImage& image) : map(buildEnvironmentMap(image)) {
    view.environmentWidth = map.width;
    view.environmentHeight = map.height;
    view.environmentTexels = map.texels.data();
    view.environmentRowCdf = map.rowCdf.data();
    view.environmentColumnCdf = map.columnCdf.data();
  }
};

f64::Light rotatedMapLight(const glm::dmat3& mapToWorld) {
  f64::Light light{};
  light.type = f64::LIGHT_ENVIRONMENT_MAP;
  light.radiance = glm::dvec3(1);
  light.mapRotation = glm::dvec4(environmentMapRotationRecord(mapToWorld));
  return light;
}

// A rotated map's samples: each one's pdf is the one sceneLightPdf gives
// its (world) direction and its radiance the one seen that way; the pdf
// integrates to 1; and the world directions drawn follow that pdf (Pearson
// chi-square over 32 x 16 cells of the world's (phi, cos theta), expected
// counts by integrating the pdf over each cell on a 16 x 16 grid; seeded, so
// deterministic; significance level 1e-3). The same directions against
// the unrotated map's pdf must fail, so the test sees a rotation left out.
TEST(EnvironmentMapRotation, SamplingFollowsTheRotatedPdf) {
  // A milder block than the renders' keeps the cells that texel edges
  // cross from dominating the statistic.
  const MapView m(brightBlockMap(glm::vec3(4, 3, 2)));
  const double c = std::cos(glm::radians(50.0)), s = std::sin(glm::radians(50.0));
  const glm::dmat3 aboutX(1, 0, 0, 0, c, s, 0, -s, c);
  const glm::dmat3 mapToWorld = aboutX * rotationAboutY(35);
  const f64::Light light = rotatedMapLight(mapToWorld), unrotated = rotatedMapLight(glm::dmat3(1));
  const int columns = 32, rows = 16, n = 200000;
  std::vector<double> observed(columns * rows, 0);
  for (int i = 0; i < n; ++i) {
    const glm::dvec4 u(f64::uniform4(glm::uvec4(i, 11, 12, 13)));
    const f64::LightSample s = f64::sceneSampleLight(m.view, light, glm::dvec3(0), u);
    ASSERT_GT(s.pdf, 0);
    // The record's float quaternion is unit only to ~1e-7, so a turn there
    // and back moves a direction by up to ~1e-7, which changes sin theta
    // (in the pdf's denominator) by that much: 1e-7 / sin theta relative.
    const glm::dvec3 inMap = glm::transpose(mapToWorld) * s.wi;
    const double sinTheta = std::sqrt(inMap.x * inMap.x + inMap.z * inMap.z);
    ASSERT_NEAR(f64::sceneLightPdf(m.view, light, glm::dvec3(0), s.wi) / s.pdf, 1, 1e-6 + 1e-7 / sinTheta) << i;
    ASSERT_EQ(f64::sceneLightRadianceAtInfinity(m.view, light, s.wi), s.radiance) << i;
    // The same draw from the unrotated map, turned by the rotation.
    const f64::LightSample t = f64::sceneSampleLight(m.view, unrotated, glm::dvec3(0), u);
    ASSERT_LT(glm::length(s.wi - mapToWorld * t.wi), 1e-6) << i;
    const double phi = std::atan2(s.wi.z, s.wi.x) + M_PI;
    const int column = std::min(columns - 1, int(phi / (2 * M_PI) * columns));
    const int row = std::min(rows - 1, int((1 - s.wi.y) / 2 * rows));
    observed[row * columns + column] += 1;
  }
  auto expectedCounts = [&](const f64::Light& l) {
    std::vector<double> expected(columns * rows, 0);
    double total = 0;
    const int grid = 16;
    for (int row = 0; row < rows; ++row)
      for (int column = 0; column < columns; ++column)
        for (int a = 0; a < grid; ++a)
          for (int b = 0; b < grid; ++b) {
            const double cosTheta = 1 - 2 * (row + (a + 0.5) / grid) / rows;
            const double phi = 2 * M_PI * (column + (b + 0.5) / grid) / columns - M_PI;
            const double sinTheta = std::sqrt(std::max(0.0, 1 - cosTheta * cosTheta));
            const glm::dvec3 wi(sinTheta * std::cos(phi), cosTheta, sinTheta * std::sin(phi));
            const double cellSolidAngle = 4 * M_PI / (columns * rows * grid * grid);
            const double p = f64::sceneLightPdf(m.view, l, glm::dvec3(0), wi) * cellSolidAngle;
            expected[row * columns + column] += p * n;
            total += p;
          }
    EXPECT_NEAR(total, 1, 0.01) << "the pdf integrates to 1 over the sphere";
    return expected;
  };
  const test::ChiSquareResult fit = test::chiSquareTest(observed, expectedCounts(light));
  std::printf("rotated map sampling: chi-square %.1f, %d degrees of freedom, p = %.3g\n", fit.statistic,
              fit.degreesOfFreedom, fit.pValue);
  EXPECT_GT(fit.pValue, 1e-3);
  EXPECT_LT(test::chiSquareTest(observed, expectedCounts(unrotated)).pValue, 1e-3)
      << "the unrotated pdf should not fit the rotated samples";
}

// Rendering: the map rotated by R lights a scene as the unrotated map lights
// the scene and camera turned by R^-1. A diffuse sphere off the centre and a
// fur ball (neither symmetric about the up axis) under the bright block, on
// the CPU and the GPU, compared by test::compareImages (independent seeds,
// family-wise false-alarm rate 1e-4). The comparison must also tell a
// rotation by -R from R (a transposed rotation), or the test could not fail.
class RotatedMapRendering : public ::testing::Test {
 protected:
  static Scene scene(const fs::path& dir, double mapRotationDeg, double worldRotationDeg) {
    writeImage((dir / "block.exr").string(), brightBlockMap(), {});
    Scene s = loadScene(HAIRVK_SCENES_DIR "/furnace.json");
    s.materials[0].sigmaA = glm::dvec3(0.4, 0.8, 1.6);
    MaterialDesc diffuse;
    diffuse.type = MaterialType::Diffuse;
    diffuse.reflectance = glm::dvec3(0.7);
    s.materials.push_back(diffuse);
    s.objects[0].generatorParams.strandCount = 1500;
    ObjectDesc sphere;
    sphere.type = ObjectType::Sphere;
    sphere.center = glm::dvec3(1.1, -0.4, 0.3);
    sphere.radius = 0.5;
    sphere.material = 1;
    s.objects.push_back(sphere);
    s.lights[0].mapFile = (dir / "block.exr").string();
    s.lights[0].radiance = glm::dvec3(1);
    s.lights[0].mapRotation = rotationAboutY(mapRotationDeg);
    const glm::dmat3 world = rotationAboutY(worldRotationDeg);
    s.objects[0].transform = glm::dmat4(world);
    s.objects[1].center = world * s.objects[1].center;
    s.camera.eye = world * s.camera.eye;
    s.camera.width = s.camera.height = 16;
    s.integrator.maxDepth = 6;
    return s;
  }

  static Film cpu(const Scene& s, uint32_t seed) {
    CpuRenderOptions options;
    options.spp = 64;
    options.seed = seed;
    options.precision = Precision::Float;
    return renderCpu(buildRenderScene(s), s.camera, s.integrator, options).film;
  }
};

TEST_F(RotatedMapRendering, RotatingTheMapIsRotatingTheSceneTheOtherWay) {
  const fs::path dir = test::freshTestDirectory();
  const Film rotatedMap = cpu(scene(dir, 90, 0), 1);
  const Film rotatedScene = cpu(scene(dir, 0, -90), 2);
  const test::ImageComparison same = test::compareImages(rotatedMap, rotatedScene);
  EXPECT_TRUE(same.agrees()) << same;
  const test::ImageComparison wrongWay = test::compareImages(cpu(scene(dir, -90, 0), 3), rotatedScene);
  EXPECT_FALSE(wrongWay.agrees()) << "a rotation the other way should show: " << wrongWay;
  const test::ImageComparison unrotated = test::compareImages(cpu(scene(dir, 0, 0), 4), rotatedScene);
  EXPECT_FALSE(unrotated.agrees()) << "no rotation should show: " << unrotated;
}

TEST_F(RotatedMapRendering, GpuAgreesWithCpu) {
  const fs::path dir = test::freshTestDirectory();
  const Scene s = scene(dir, 90, 0);
  vk::Context context(vk::ContextOptions{.validation = true});
  GpuRenderOptions options;
  options.spp = 64;
  options.settings.seed = 5;
  const Film gpu = renderGpu(context, buildRenderScene(s), s.camera, s.integrator, options).film;
  EXPECT_EQ(context.validationMessageCount(), 0u);
  const test::ImageComparison c = test::compareImages(gpu, cpu(s, 6));
  EXPECT_TRUE(c.agrees()) << c;
  const test::ImageComparison wrongWay = test::compareImages(gpu, cpu(scene(dir, -90, 0), 7));
  EXPECT_FALSE(wrongWay.agrees()) << wrongWay;
}

}  // namespace
}  // namespace hairvk
