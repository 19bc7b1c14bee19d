// What hairvk writes for other tools (docs/outputs.md): EXR pixels and
// metadata survive the round trip; the attributes
// (version, commit, command line, chromaticities, worldToCamera and
// worldToNDC as pbrt-v4 writes them) read back and checked against hand
// computations and the renderer's own camera rays; PNG through libpng read
// back by libpng's reader, with its sRGB chunk; `hairvk convert` and
// `hairvk info`, good and bad input.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <gtest/gtest.h>
#include <half.h>
#include <png.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "build_info.h"
#include "io/image_io.h"
#include "io/scene.h"
#include "io/scene_hash.h"
#include "math/render_math.h"
#include "render/render_metadata.h"
#include "render_test_support.h"

namespace hairvk {
namespace {

namespace fs = std::filesystem;
using test::runHairvk;

const std::string kFurnace = HAIRVK_SCENES_DIR "/furnace.json";

CameraDesc cameraOf(glm::dvec3 eye, glm::dvec3 target, glm::dvec3 up, double vfovDeg, uint32_t width,
                    uint32_t height) {
  CameraDesc camera;
  camera.eye = eye;
  camera.target = target;
  camera.up = up;
  camera.vfovDeg = vfovDeg;
  camera.width = width;
  camera.height = height;
  return camera;
}

// m (x, y, z, 1) as pbrt-v4's layout means it: m[row][column] times a column vector.
glm::dvec4 apply(const Matrix4& m, glm::dvec3 p) {
  glm::dvec4 out(0);
  const double v[4] = {p.x, p.y, p.z, 1};
  for (int row = 0; row < 4; ++row)
    for (int column = 0; column < 4; ++column) out[row] += double(m[row][column]) * v[column];
  return out;
}

void expectMatrixNear(const Matrix4& actual, const double (&expected)[4][4], double tolerance) {
  for (int row = 0; row < 4; ++row)
    for (int column = 0; column < 4; ++column)
      EXPECT_NEAR(actual[row][column], expected[row][column], tolerance) << "[" << row << "][" << column << "]";
}

// Two cameras worked out by hand from pinholeCameraLookAt's frame (right =
// forward x up, up' = right x forward): rows right, up', forward, each
// with -dot(row, eye) as the translation.
TEST(CameraTransforms, WorldToCameraOfKnownCameras) {
  // From +z towards the origin, y up: right +x, forward -z.
  const double alongZ[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, -1, 5}, {0, 0, 0, 1}};
  expectMatrixNear(cameraTransformsOf(cameraOf({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 40, 64, 64)).worldToCamera, alongZ,
                   1e-7);
  // From (2, 0, 1) towards (0, 0, 1), z up: forward -x, right +y, up +z.
  const double alongX[4][4] = {{0, 1, 0, 0}, {0, 0, 1, -1}, {-1, 0, 0, 2}, {0, 0, 0, 1}};
  expectMatrixNear(cameraTransformsOf(cameraOf({2, 0, 1}, {0, 0, 1}, {0, 0, 1}, 30, 32, 48)).worldToCamera, alongX,
                   1e-7);
}

// A point by hand: 90 degrees vertical, 64x32 (aspect 2, so the screen is
// [-2, 2] x [-1, 1]); (1, 0.5, 0) is at camera (1, 0.5, 5), screen (0.2,
// 0.1), NDC 0.5 + 0.5 * screen = (0.6, 0.55), and NDC z pbrt's
// 0.5 + 0.5 * (f / (f - n)) (1 - n / z) with n = 0.01, f = 1000.
TEST(CameraTransforms, WorldToNdcOfAKnownPoint) {
  const CameraTransforms t = cameraTransformsOf(cameraOf({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 90, 64, 32));
  const glm::dvec4 h = apply(t.worldToNdc, {1, 0.5, 0});
  EXPECT_NEAR(h.x / h.w, 0.6, 1e-6);
  EXPECT_NEAR(h.y / h.w, 0.55, 1e-6);
  EXPECT_NEAR(h.z / h.w, 0.5 + 0.5 * (1000 / (1000 - 0.01)) * (1 - 0.01 / 5), 1e-6);
  const glm::dvec4 c = apply(t.worldToCamera, {1, 0.5, 0});
  EXPECT_NEAR(c.x, 1, 1e-6);
  EXPECT_NEAR(c.y, 0.5, 1e-6);
  EXPECT_NEAR(c.z, 5, 1e-6);
}

// Against the renderer's own camera: a point on the ray through film
// position (fx, fy) (0, 0 top left) maps to pbrt-v4's NDC of that position,
// 0.5 + 0.5 * ((2 fx - 1) aspect, 1 - 2 fy) / min(1, aspect), on a wide and a
// tall film, whatever the distance along the ray; its camera-space z is
// that distance times the ray's cosine to the view direction.
TEST(CameraTransforms, WorldToNdcPutsCameraRaysAtTheirFilmPositions) {
  for (const CameraDesc& camera : {cameraOf({1, 2, 3}, {-0.5, 0.25, 0.1}, {0.1, 1, 0.2}, 35, 64, 40),
                                   cameraOf({-3, 1, -2}, {0.5, 0, 0.5}, {0, 0, 1}, 60, 24, 48)}) {
    const CameraTransforms t = cameraTransformsOf(camera);
    const double aspect = double(camera.width) / camera.height;
    const f64::PinholeCamera c = f64::pinholeCameraLookAt(camera.eye, camera.target, camera.up,
                                                          glm::radians(camera.vfovDeg), aspect);
    for (const glm::dvec2 film : {glm::dvec2(0.5, 0.5), glm::dvec2(0, 0), glm::dvec2(1, 1), glm::dvec2(0.2, 0.9),
                                  glm::dvec2(0.75, 0.1)})
      for (const double distance : {0.5, 3.7}) {
        const glm::dvec3 direction = f64::pinholeCameraRay(c, film);
        const glm::dvec3 p = camera.eye + distance * direction;
        const glm::dvec4 h = apply(t.worldToNdc, p);
        const double shorter = std::min(1.0, aspect);
        EXPECT_NEAR(h.x / h.w, 0.5 + 0.5 * (2 * film.x - 1) * aspect / shorter, 1e-5) << film.x << " " << film.y;
        EXPECT_NEAR(h.y / h.w, 0.5 + 0.5 * (1 - 2 * film.y) / shorter, 1e-5) << film.x << " " << film.y;
        EXPECT_NEAR(apply(t.worldToCamera, p).z, distance * glm::dot(direction, c.forward), 1e-5);
      }
  }
}

RgbImage gradientImage() {
  RgbImage image;
  image.width = 7;
  image.height = 5;
  for (uint32_t y = 0; y < image.height; ++y)
    for (uint32_t x = 0; x < image.width; ++x) image.pixels.push_back(glm::vec3(x * 0.25f, y * 0.3f, 1e-3f * (x + y)));
  return image;
}

TEST(ImageFiles, ExrRoundTripKeepsPixelsAndMetadata) {
  const fs::path dir = test::freshTestDirectory();
  const RgbImage image = gradientImage();
  ImageMetadata metadata;
  metadata.spp = 17;
  metadata.seed = 42;
  metadata.renderSeconds = 1.25;
  metadata.scene = "scenes/x.json";
  metadata.sceneHash = "fnv1a64:0123456789abcdef";
  metadata.seeds = {42};
  metadata.sampler = "sobol";
  metadata.pixelFilter = "gaussian 2";
  writeImage((dir / "a.exr").string(), image, metadata);
  const ExrFile back = readExr((dir / "a.exr").string());
  EXPECT_EQ(back.image.width, image.width);
  EXPECT_EQ(back.image.height, image.height);
  EXPECT_EQ(back.image.pixels, image.pixels);
  EXPECT_EQ(back.metadata.spp, 17u);
  EXPECT_EQ(back.metadata.seed, 42u);
  EXPECT_EQ(back.metadata.renderSeconds, 1.25);
  EXPECT_EQ(back.metadata.scene, "scenes/x.json");
  EXPECT_EQ(back.metadata.sampler, "sobol");
  EXPECT_EQ(back.metadata.pixelFilter, "gaussian 2");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1) << "no temporary file left";
}

TEST(ExrAttributes, RoundTripWithVersionCommandLineCameraAndChromaticities) {
  const fs::path dir = test::freshTestDirectory();
  ImageMetadata metadata;
  metadata.spp = 3;
  metadata.commandLine = "hairvk render 'a b.json'";
  metadata.camera = cameraTransformsOf(cameraOf({1, 2, 3}, {0, 0, 0}, {0, 1, 0}, 40, 7, 5));
  writeImage((dir / "a.exr").string(), gradientImage(), metadata);
  const ExrFile back = readExr((dir / "a.exr").string());
  EXPECT_EQ(back.metadata.commandLine, metadata.commandLine);
  ASSERT_TRUE(back.metadata.camera.has_value());
  EXPECT_EQ(back.metadata.camera->worldToCamera, metadata.camera->worldToCamera);
  EXPECT_EQ(back.metadata.camera->worldToNdc, metadata.camera->worldToNdc);
  EXPECT_EQ(back.writtenByVersion, kHairvkVersion);
  EXPECT_EQ(back.writtenByCommit, kHairvkGitCommit);
  EXPECT_NE(back.writtenByCommit, "");
  ASSERT_TRUE(back.chromaticities.has_value());
  const Chromaticities& c = *back.chromaticities;
  EXPECT_FLOAT_EQ(c.redX, 0.64f);
  EXPECT_FLOAT_EQ(c.redY, 0.33f);
  EXPECT_FLOAT_EQ(c.greenX, 0.30f);
  EXPECT_FLOAT_EQ(c.greenY, 0.60f);
  EXPECT_FLOAT_EQ(c.blueX, 0.15f);
  EXPECT_FLOAT_EQ(c.blueY, 0.06f);
  EXPECT_FLOAT_EQ(c.whiteX, 0.3127f);
  EXPECT_FLOAT_EQ(c.whiteY, 0.3290f);
}

// `hairvk render` (and merge of two of its renders) write the attributes:
// the command line as given, the camera of the scene at --res, the scene
// hash, spp, seed, time.
TEST(ExrAttributes, RenderAndMergeWriteThemForTheirCamera) {
  const fs::path dir = test::freshTestDirectory();
  for (const char* seed : {"7", "8"}) {
    const test::CommandRun run = runHairvk({"render", kFurnace, "-o", std::string("part ") + seed + ".exr", "--spp",
                                            "2", "--res", "16x8", "--seed", seed},
                                           dir);
    ASSERT_EQ(run.status, 0) << run.err;
  }
  Scene scene = loadScene(kFurnace);
  scene.camera.width = 16;
  scene.camera.height = 8;
  const CameraTransforms expected = cameraTransformsOf(scene.camera);
  const ExrFile part = readExr((dir / "part 7.exr").string());
  EXPECT_EQ(part.metadata.commandLine,
            "hairvk render " + kFurnace + " -o 'part 7.exr' --spp 2 --res 16x8 --seed 7");
  ASSERT_TRUE(part.metadata.camera.has_value());
  EXPECT_EQ(part.metadata.camera->worldToCamera, expected.worldToCamera);
  EXPECT_EQ(part.metadata.camera->worldToNdc, expected.worldToNdc);
  EXPECT_EQ(part.metadata.sceneHash, sceneHash(scene));
  EXPECT_EQ(part.metadata.spp, 2u);
  EXPECT_EQ(part.metadata.seed, 7u);
  EXPECT_GT(part.metadata.renderSeconds, 0);
  EXPECT_EQ(part.writtenByVersion, kHairvkVersion);

  const test::CommandRun merge = runHairvk({"merge", "part 7.exr", "part 8.exr", "-o", "merged.exr"}, dir);
  ASSERT_EQ(merge.status, 0) << merge.err;
  const ExrFile merged = readExr((dir / "merged.exr").string());
  EXPECT_EQ(merged.metadata.commandLine, "hairvk merge 'part 7.exr' 'part 8.exr' -o merged.exr");
  ASSERT_TRUE(merged.metadata.camera.has_value());
  EXPECT_EQ(merged.metadata.camera->worldToCamera, expected.worldToCamera);
  EXPECT_EQ(merged.metadata.sceneHash, part.metadata.sceneHash);
  EXPECT_EQ(merged.metadata.seeds, (std::vector<uint32_t>{7, 8}));
  EXPECT_EQ(merged.metadata.spp, 4u);
}

// A PNG read back by libpng's own reader.
struct DecodedPng {
  uint32_t width = 0, height = 0;
  int bitDepth = 0, colorType = 0;
  bool hasSrgbChunk = false;
  int srgbIntent = -1;
  std::vector<uint32_t> samples;  // row-major RGB
};

DecodedPng decodePng(const fs::path& path) {
  DecodedPng out;
  // Closed by the guard on every return, the one after png's longjmp too.
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) return out;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return DecodedPng{};
  }
  png_init_io(png, file.get());
  png_read_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  out.width = png_get_image_width(png, info);
  out.height = png_get_image_height(png, info);
  out.bitDepth = png_get_bit_depth(png, info);
  out.colorType = png_get_color_type(png, info);
  out.hasSrgbChunk = png_get_valid(png, info, PNG_INFO_sRGB) != 0;
  if (out.hasSrgbChunk) png_get_sRGB(png, info, &out.srgbIntent);
  png_bytepp rows = png_get_rows(png, info);
  const int bytes = out.bitDepth / 8;
  for (uint32_t y = 0; y < out.height; ++y)
    for (uint32_t i = 0; i < 3 * out.width; ++i)
      out.samples.push_back(bytes == 1 ? rows[y][i] : uint32_t(rows[y][2 * i]) << 8 | rows[y][2 * i + 1]);
  png_destroy_read_struct(&png, &info, nullptr);
  return out;
}

// Each channel times scale, clamped, sRGB-encoded to `maxCode` levels.
void expectPngHolds(const DecodedPng& png, const RgbImage& image, double scale, uint32_t maxCode) {
  ASSERT_EQ(png.width, image.width);
  ASSERT_EQ(png.height, image.height);
  EXPECT_EQ(png.colorType, PNG_COLOR_TYPE_RGB);
  EXPECT_TRUE(png.hasSrgbChunk);
  EXPECT_EQ(png.srgbIntent, PNG_sRGB_INTENT_PERCEPTUAL);
  ASSERT_EQ(png.samples.size(), 3 * image.pixels.size());
  for (size_t i = 0; i < image.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double value = double(image.pixels[i][c]) * scale;
      const double linear = std::isfinite(value) ? std::clamp(value, 0.0, 1.0) : 0.0;
      EXPECT_EQ(png.samples[3 * i + c], uint32_t(std::lround(maxCode * linearToSrgb(linear)))) << i << " " << c;
    }
}

TEST(PngFiles, EightAndSixteenBitRoundTripThroughLibpngWithTheSrgbChunk) {
  const fs::path dir = test::freshTestDirectory();
  RgbImage image = gradientImage();
  image.pixels[3] = glm::vec3(NAN, INFINITY, -1);
  writeImage((dir / "a.png").string(), image, {});
  const DecodedPng eight = decodePng(dir / "a.png");
  EXPECT_EQ(eight.bitDepth, 8);
  expectPngHolds(eight, image, 1, 255);
  writePng((dir / "b.png").string(), image, PngBitDepth::Sixteen, 0.5);
  const DecodedPng sixteen = decodePng(dir / "b.png");
  EXPECT_EQ(sixteen.bitDepth, 16);
  expectPngHolds(sixteen, image, 0.5, 65535);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2) << "no temporary file left";
}

// The render the convert and info tests read: the furnace at 8x6, 1 spp.
fs::path renderSmallExr(const fs::path& dir) {
  const test::CommandRun run = runHairvk({"render", kFurnace, "-o", "in.exr", "--spp", "1", "--res", "8x6"}, dir);
  EXPECT_EQ(run.status, 0) << run.err;
  return dir / "in.exr";
}

TEST(ConvertCommand, WritesTheExposedSrgbPng) {
  const fs::path dir = test::freshTestDirectory();
  const ExrFile exr = readExr(renderSmallExr(dir).string());
  test::CommandRun run = runHairvk({"convert", "in.exr", "out.png", "--exposure", "-1.5", "--16bit"}, dir);
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.err.find("wrote out.png"), std::string::npos) << run.err;
  const DecodedPng sixteen = decodePng(dir / "out.png");
  EXPECT_EQ(sixteen.bitDepth, 16);
  expectPngHolds(sixteen, exr.image, std::exp2(-1.5), 65535);
  run = runHairvk({"convert", "in.exr", "out.png"}, dir);
  ASSERT_EQ(run.status, 0) << run.err;
  const DecodedPng eight = decodePng(dir / "out.png");
  EXPECT_EQ(eight.bitDepth, 8);
  expectPngHolds(eight, exr.image, 1, 255);
}

struct BadConvert {
  const char* name;
  std::vector<std::string> args;  // after "convert"
  const char* expected;
};

class ConvertBadInput : public ::testing::TestWithParam<BadConvert> {};

// Each exits 2 with the message, and the good out.png already there is
// left as it was.
TEST_P(ConvertBadInput, ExitsTwoAndLeavesTheOutputAlone) {
  const fs::path dir = test::freshTestDirectory();
  renderSmallExr(dir);
  ASSERT_EQ(runHairvk({"convert", "in.exr", "out.png"}, dir).status, 0);
  const std::string good = test::readText(dir / "out.png");
  test::writeText(dir / "not.exr", "plain text, not an image");
  std::vector<std::string> args = {"convert"};
  args.insert(args.end(), GetParam().args.begin(), GetParam().args.end());
  const test::CommandRun run = runHairvk(args, dir);
  EXPECT_EQ(run.status, 2) << run.err;
  EXPECT_NE(run.err.find(GetParam().expected), std::string::npos) << run.err;
  EXPECT_EQ(test::readText(dir / "out.png"), good);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 5)
      << "only in.exr, not.exr, out.png, stdout.txt, stderr.txt";
}

const BadConvert kBadConverts[] = {
    {"missing_input", {"missing.exr", "out.png"}, "missing.exr: cannot open the EXR file: no such file"},
    {"not_an_exr", {"not.exr", "out.png"}, "not.exr: cannot read the EXR file"},
    {"png_as_input", {"out.png", "out.png"}, "out.png: the output is the same file as the input out.png"},
    {"exposure_nan", {"in.exr", "out.png", "--exposure", "nan"},
     "convert: --exposure = 'nan' is not a finite number of stops in [-100, 100]"},
    {"exposure_infinite", {"in.exr", "out.png", "--exposure", "inf"}, "convert: --exposure = 'inf' is not a finite"},
    {"exposure_text", {"in.exr", "out.png", "--exposure", "bright"}, "convert: --exposure = 'bright' is not"},
    {"exposure_missing", {"in.exr", "out.png", "--exposure"}, "convert: --exposure needs a value"},
    {"output_directory_missing", {"in.exr", "no/such/dir/out.png"}, "no/such/dir/out.png: the output directory does not exist"},
    {"output_not_png", {"in.exr", "out.exr"}, "out.exr: convert writes .png"},
    {"one_file", {"in.exr"}, "convert: OUT.png is required"},
    {"three_files", {"in.exr", "out.png", "c.png"}, "convert: unexpected argument 'c.png'"},
    {"unknown_flag", {"in.exr", "out.png", "--gamma"}, "convert: unknown option '--gamma'"},
};
INSTANTIATE_TEST_SUITE_P(Cases, ConvertBadInput, ::testing::ValuesIn(kBadConverts),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(InfoCommand, PrintsSizeChannelsAttributesMeansAndNonFiniteCount) {
  const fs::path dir = test::freshTestDirectory();
  RgbImage image = gradientImage();
  image.pixels[0] = glm::vec3(NAN, 0.5f, 0.5f);
  image.pixels[1] = glm::vec3(INFINITY, 0.5f, -INFINITY);
  ImageMetadata metadata;
  metadata.spp = 9;
  metadata.camera = cameraTransformsOf(cameraOf({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 40, 7, 5));
  writeImage((dir / "a.exr").string(), image, metadata);
  const test::CommandRun run = runHairvk({"info", "a.exr"}, dir);
  ASSERT_EQ(run.status, 0) << run.err;
  const std::string out = test::readText(dir / "stdout.txt");
  EXPECT_NE(out.find("size        7x5\n"), std::string::npos) << out;
  EXPECT_NE(out.find("non-finite  3 of 105 values\n"), std::string::npos) << out;
  // Means over the finite values, per channel.
  for (int c = 0; c < 3; ++c) {
    double sum = 0;
    int count = 0, nonFinite = 0;
    for (const glm::vec3& pixel : image.pixels) {
      if (std::isfinite(pixel[c])) {
        sum += pixel[c];
        ++count;
      } else {
        ++nonFinite;
      }
    }
    char line[128];
    std::snprintf(line, sizeof line, "  %-10s %-6s mean %.9g, %d non-finite\n", c == 0 ? "R" : c == 1 ? "G" : "B",
                  "float", sum / count, nonFinite);
    EXPECT_NE(out.find(line), std::string::npos) << line << "in\n" << out;
  }
  EXPECT_NE(out.find("  spp                  int             9\n"), std::string::npos) << out;
  EXPECT_NE(out.find("  worldToCamera        m44f            [1 0 0 0; 0 1 0 0; 0 0 -1 5; 0 0 0 1]\n"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("  hairvk:version       string          \"" + std::string(kHairvkVersion) + "\"\n"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("  chromaticities       chromaticities  red (0.639999986, 0.330000013)"), std::string::npos)
      << out;
}

// summarizeExr on what hairvk never writes: 20 channels of a 16384-pixel
// row (more than one group of channels fits its buffer, so the channels are
// read in groups), float, half and uint, each a known ramp with a NaN in
// the float ones.
TEST(ExrSummary, ManyChannelsOfAWideImageOfEveryType) {
  const fs::path dir = test::freshTestDirectory();
  constexpr int kWidth = 16384, kChannels = 20;
  Imf::Header header(kWidth, 1);
  auto nameOf = [](int c) { return "c" + std::to_string(100 + c); };  // sorted as numbered
  auto typeOf = [](int c) { return c % 3 == 0 ? Imf::FLOAT : c % 3 == 1 ? Imf::HALF : Imf::UINT; };
  for (int c = 0; c < kChannels; ++c) header.channels().insert(nameOf(c), Imf::Channel(typeOf(c)));
  // Channel c holds c + (x mod 4); the float channels a NaN at x = 0.
  std::vector<std::vector<float>> floats(kChannels, std::vector<float>(kWidth));
  std::vector<std::vector<uint16_t>> halves(kChannels, std::vector<uint16_t>(kWidth));
  std::vector<std::vector<uint32_t>> uints(kChannels, std::vector<uint32_t>(kWidth));
  Imf::FrameBuffer frame;
  for (int c = 0; c < kChannels; ++c) {
    for (int x = 0; x < kWidth; ++x) {
      floats[c][x] = x == 0 ? NAN : float(c + x % 4);
      halves[c][x] = half(float(c + x % 4)).bits();
      uints[c][x] = uint32_t(c + x % 4);
    }
    char* base = typeOf(c) == Imf::FLOAT  ? (char*)floats[c].data()
                 : typeOf(c) == Imf::HALF ? (char*)halves[c].data()
                                          : (char*)uints[c].data();
    const size_t size = typeOf(c) == Imf::HALF ? 2 : 4;
    frame.insert(nameOf(c), Imf::Slice(typeOf(c), base, size, size * kWidth));
  }
  {
    Imf::OutputFile file((dir / "wide.exr").c_str(), header);
    file.setFrameBuffer(frame);
    file.writePixels(1);
  }
  const ExrSummary summary = summarizeExr((dir / "wide.exr").string());
  EXPECT_EQ(summary.width, uint32_t(kWidth));
  EXPECT_EQ(summary.height, 1u);
  ASSERT_EQ(summary.channels.size(), size_t(kChannels));
  for (int c = 0; c < kChannels; ++c) {
    const ExrChannelSummary& channel = summary.channels[c];
    EXPECT_EQ(channel.name, nameOf(c));
    EXPECT_EQ(channel.type, c % 3 == 0 ? "float" : c % 3 == 1 ? "half" : "uint");
    // The mean of c + (0, 1, 2, 3), the float channels without the NaN's x = 0 (a 0).
    const double mean = c % 3 == 0 ? c + 6.0 * (kWidth / 4) / (kWidth - 1) : c + 1.5;
    EXPECT_NEAR(channel.finiteMean, mean, 1e-9) << channel.name;
    EXPECT_EQ(channel.nonFinite, c % 3 == 0 ? 1u : 0u) << channel.name;
  }
}

TEST(InfoCommand, BadInputExitsTwo) {
  const fs::path dir = test::freshTestDirectory();
  test::writeText(dir / "not.exr", "plain text");
  const struct {
    std::vector<std::string> args;
    const char* expected;
  } cases[] = {{{"info", "missing.exr"}, "missing.exr: cannot open the EXR file: no such file"},
               {{"info", "not.exr"}, "not.exr: cannot read the EXR file"},
               {{"info"}, "info: IN.exr is required"},
               {{"info", "a.exr", "b.exr"}, "info: unexpected argument 'b.exr'"}};
  for (const auto& c : cases) {
    const test::CommandRun run = runHairvk(c.args, dir);
    EXPECT_EQ(run.status, 2) << run.err;
    EXPECT_NE(run.err.find(c.expected), std::string::npos) << run.err;
  }
}

}  // namespace
}  // namespace hairvk
