// .hair loader (host/io/hair_file.cpp): files written by the test
// byte by byte, and the real model when present.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>

#include "errors.h"
#include "fuzz/hair_file_bytes.h"
#include "math/shader_math.h"
#include "io/hair_file.h"
#include "geometry/generators.h"
#include "geometry/lbvh.h"

namespace hairvk {
namespace {

const std::string kRealModel = std::string(HAIRVK_SHARED_DIR) + "/data/straight.hair";

// A .hair file's contents and how a test damages it: another magic, bytes
// cut from or added at the end.
struct HairFileSpec : test::HairFileContents {
  HairFileSpec() { defaultThickness = 0.2f; }
  char magic[4] = {'H', 'A', 'I', 'R'};
  std::size_t truncateBy = 0;
  std::size_t extraBytes = 0;
};

std::string writeSpecFile(const std::string& name, const HairFileSpec& spec) {
  std::string bytes = test::hairFileBytes(spec);
  std::memcpy(bytes.data(), spec.magic, 4);
  bytes.resize(bytes.size() - spec.truncateBy + spec.extraBytes, '\0');
  const std::string path = (std::filesystem::temp_directory_path() / ("hairvk_test_" + name + ".hair")).string();
  std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
  return path;
}

// Two strands, of 3 and 2 points (segments array 2, 1), with every array.
HairFileSpec fullSpec() {
  HairFileSpec spec;
  static_cast<test::HairFileContents&>(spec) = test::twoStrandHair();
  return spec;
}

void expectLoadError(const std::string& name, const HairFileSpec& spec, const std::string& problem) {
  const std::string path = writeSpecFile(name, spec);
  try {
    loadHairFile(path);
    ADD_FAILURE() << "no error for " << name;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(HairFile, RoundTripEveryArray) {
  const std::string path = writeSpecFile("full", fullSpec());
  const HairModel model = loadHairFile(path);
  std::filesystem::remove(path);
  ASSERT_EQ(model.strandCount(), 2u);
  EXPECT_EQ(model.segmentCount(), 3u);
  EXPECT_EQ(model.strandFirstPoint, (std::vector<uint32_t>{0, 3, 5}));
  ASSERT_EQ(model.points.size(), 5u);
  EXPECT_EQ(model.points[2], glm::vec3(0, 2, 0.5f));
  EXPECT_EQ(model.points[4], glm::vec3(3, 1, 0));
  EXPECT_EQ(model.radii, (std::vector<float>{0.1f, 0.05f, 0.025f, 0.2f, 0.15f}));  // thickness / 2
  ASSERT_EQ(model.strandColor.size(), 2u);                                          // mean of the points'
  EXPECT_NEAR(glm::length(model.strandColor[0] - glm::vec3(1.0f / 3)), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::length(model.strandColor[1] - glm::vec3(0.3f, 0.4f, 0.5f)), 0.0f, 1e-6f);
}

// A model written by writeHairFile reads back as it was: a generated fur
// ball, with strand colours on every other run.
TEST(HairFile, WrittenModelReadsBack) {
  HairGeneratorParams params;
  params.strandCount = 50;
  params.pointsPerStrand = 9;
  HairModel model = generateFurBall(params);
  for (bool colours : {false, true}) {
    if (colours)
      for (size_t strand = 0; strand < model.strandCount(); ++strand)
        model.strandColor.push_back(glm::vec3(0.25f, 0.5f, float(strand) / 64));
    const std::string path = (std::filesystem::temp_directory_path() / "hairvk_test_written.hair").string();
    writeHairFile(path, model);
    const HairModel back = loadHairFile(path);
    std::filesystem::remove(path);
    EXPECT_EQ(back.strandFirstPoint, model.strandFirstPoint);
    EXPECT_EQ(back.points, model.points);
    EXPECT_EQ(back.radii, model.radii);
    EXPECT_EQ(back.strandColor, model.strandColor);
  }
}

TEST(HairFile, StrandTooLongForTheFormatIsRefused) {
  HairModel model;
  model.points.assign(70000, glm::vec3(0));
  model.radii.assign(70000, 0.01f);
  model.strandFirstPoint = {0, 70000};
  try {
    hairFileContentsOf(model);
    ADD_FAILURE() << "a strand of 70,000 points was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("strand 0 has 70000 points"), std::string::npos) << e.what();
  }
}

// Without the optional arrays: default segments and thickness, no colour.
TEST(HairFile, DefaultsWithoutOptionalArrays) {
  HairFileSpec spec;
  spec.strandCount = 2;
  spec.pointCount = 4;
  spec.arrays = 0x2;
  spec.defaultSegments = 1;
  spec.points = {0, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0};
  const std::string path = writeSpecFile("defaults", spec);
  const HairModel model = loadHairFile(path);
  std::filesystem::remove(path);
  EXPECT_EQ(model.strandFirstPoint, (std::vector<uint32_t>{0, 2, 4}));
  EXPECT_EQ(model.radii, std::vector<float>(4, 0.1f));
  EXPECT_TRUE(model.strandColor.empty());
}

// Coincident points (zero-length segments) and zero thickness load, and
// tracing them yields no NaN.
TEST(HairFile, DegenerateButLegalLoadsAndTracesWithoutNaN) {
  HairFileSpec spec = fullSpec();
  spec.points = {0, 0, 0, 0, 0, 0, 0, 0, 0, 3, 0, 0, 3, 0, 0};
  spec.thickness = {0.2f, 0.0f, 0.2f, 0.0f, 0.0f};
  const std::string path = writeSpecFile("degenerate", spec);
  const HairModel model = loadHairFile(path);
  std::filesystem::remove(path);
  const SegmentBuffers buffers = makeSegmentBuffers(model);
  const Bvh bvh = buildLbvh(buffers);
  EXPECT_EQ(checkBvh(bvh, curveView(buffers)).error, "");
  for (float x : {-0.05f, 0.0f, 0.05f, 3.0f}) {
    f32::CurveRay ray;
    ray.origin = glm::vec3(x, 0.01f, -2.0f);
    ray.dir = glm::vec3(0, 0, 1);
    const f32::CurveHit hit = f32::bvhClosestHit(makeBvhView(bvh, buffers), ray, 0.0f, 3e38f, f32::CURVE_NO_SEGMENT);
    EXPECT_EQ(hit.hit, x != 3.0f) << x;
    EXPECT_FALSE(std::isnan(hit.t) || std::isnan(hit.h) || std::isnan(hit.u) || std::isnan(hit.tangent.x));
  }
}

TEST(HairFile, MissingFile) {
  try {
    loadHairFile("/nonexistent/dir/no.hair");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
}

TEST(HairFile, TruncatedHeader) {
  HairFileSpec spec;  // header only, cut to 20 bytes
  spec.strandCount = 1;
  spec.truncateBy = 108;
  expectLoadError("truncated_header", spec, "truncated header");
}

TEST(HairFile, TruncatedArrays) {
  HairFileSpec spec = fullSpec();
  spec.truncateBy = 4;
  expectLoadError("truncated", spec, "truncated");
}

TEST(HairFile, TrailingBytes) {
  HairFileSpec spec = fullSpec();
  spec.extraBytes = 4;
  expectLoadError("trailing", spec, "disagrees with the header");
}

TEST(HairFile, WrongMagic) {
  HairFileSpec spec = fullSpec();
  spec.magic[3] = 'X';
  expectLoadError("magic", spec, "wrong magic");
}

TEST(HairFile, ZeroStrands) {
  HairFileSpec spec;
  spec.arrays = 0x2;
  expectLoadError("zero", spec, "zero strands");
}

TEST(HairFile, NoPointsArray) {
  HairFileSpec spec = fullSpec();
  spec.arrays = 0x1D;
  spec.points.clear();
  expectLoadError("nopoints", spec, "no points array");
}

// Segments say 3 + 2 = 5 points; the header says 6 (and the arrays match
// 6 so the size check passes).
TEST(HairFile, PointCountDisagreesWithSegments) {
  HairFileSpec spec = fullSpec();
  spec.pointCount = 6;
  spec.points.insert(spec.points.end(), {0, 0, 0});
  spec.thickness.push_back(0.1f);
  spec.transparency.push_back(0.0f);
  spec.colors.insert(spec.colors.end(), {0, 0, 0});
  expectLoadError("mismatch", spec, "point count mismatch");
}

// 65,536 strands of 65,535 default segments need 2^32 points: must not wrap
// to the header's 0.
TEST(HairFile, CountsOverflow) {
  HairFileSpec spec;
  spec.strandCount = 65536;
  spec.pointCount = 0;
  spec.arrays = 0x2;
  spec.defaultSegments = 65535;
  expectLoadError("overflow", spec, "overflow");
}

TEST(HairFile, NaNPoint) {
  HairFileSpec spec = fullSpec();
  spec.points[4] = std::numeric_limits<float>::quiet_NaN();
  expectLoadError("nan", spec, "position of point 1");
}

TEST(HairFile, InfinitePoint) {
  HairFileSpec spec = fullSpec();
  spec.points[0] = std::numeric_limits<float>::infinity();
  expectLoadError("inf", spec, "position of point 0");
}

TEST(HairFile, NegativeThickness) {
  HairFileSpec spec = fullSpec();
  spec.thickness[3] = -0.1f;
  expectLoadError("negthick", spec, "thickness of point 3");
}

TEST(HairFile, NaNThickness) {
  HairFileSpec spec = fullSpec();
  spec.thickness[2] = std::numeric_limits<float>::quiet_NaN();
  expectLoadError("nanthick", spec, "thickness of point 2");
}

TEST(HairFile, BadDefaultThickness) {
  HairFileSpec spec = fullSpec();
  spec.arrays = 0x1B;
  spec.thickness.clear();
  spec.defaultThickness = -1.0f;
  expectLoadError("negdefault", spec, "default thickness");
}

TEST(HairFile, TransparencyOutOfRange) {
  HairFileSpec spec = fullSpec();
  spec.transparency[1] = 1.5f;
  expectLoadError("transparency", spec, "transparency of point 1");
}

TEST(HairFile, NaNColour) {
  HairFileSpec spec = fullSpec();
  spec.colors[7] = std::numeric_limits<float>::quiet_NaN();
  expectLoadError("nancolour", spec, "colour of point 2");
}

// Cem Yuksel's "straight": 10,000 strands x 16 points, points + colours.
TEST(HairFile, RealModelLoads) {
  if (!std::filesystem::exists(kRealModel)) GTEST_SKIP() << kRealModel << " not present";
  const HairModel model = loadHairFile(kRealModel);
  EXPECT_EQ(model.strandCount(), 10000u);
  EXPECT_EQ(model.points.size(), 160000u);
  EXPECT_EQ(model.segmentCount(), 150000u);
  EXPECT_EQ(model.strandColor.size(), 10000u);
  EXPECT_EQ(model.radii.front(), 0.05f);  // default thickness 0.1
}

}  // namespace
}  // namespace hairvk
