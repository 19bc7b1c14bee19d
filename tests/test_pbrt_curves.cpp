// The pbrt curves reader: curve bases and degrees, widths, the transform
// directives, Include, what it skips and its messages for malformed files.
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "errors.h"
#include "io/pbrt_curves.h"
#include "render/render_scene.h"
#include "io/scene.h"

namespace hairvk {
namespace {

PbrtCurves parse(const std::string& text, const std::map<std::string, std::string>& files = {}) {
  return parsePbrtCurves(text, "dir/main.pbrt", [&](const std::string& path) {
    auto it = files.find(path);
    if (it == files.end()) throw InputError(path + ": no such file");
    return it->second;
  });
}

std::string errorOf(const std::string& text, const std::map<std::string, std::string>& files = {}) {
  try {
    parse(text, files);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

void expectPoint(glm::vec3 actual, glm::dvec3 expected, const std::string& what) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(actual[i], expected[i], 1e-6) << what << " component " << i;
}

TEST(PbrtCurves, CubicBezierIsSampledWithWidthsAlongIt) {
  // Evenly spaced control points on a line: the curve is y = 3u.
  PbrtCurves c = parse(R"(Shape "curve" "point3 P" [0 0 0 0 1 0 0 2 0 0 3 0] "float width0" 0.2 "float width1" [0.1])");
  ASSERT_EQ(c.model.strandCount(), 1u);
  ASSERT_EQ(c.model.points.size(), size_t(kPbrtPiecesPerSegment + 1));
  for (int j = 0; j <= kPbrtPiecesPerSegment; ++j) {
    const double u = double(j) / kPbrtPiecesPerSegment;
    expectPoint(c.model.points[j], glm::dvec3(0, 3 * u, 0), "point " + std::to_string(j));
    EXPECT_NEAR(c.model.radii[j], 0.5 * (0.2 + (0.1 - 0.2) * u), 1e-7) << "point " << j;
  }
  EXPECT_TRUE(c.skipped.empty());
}

TEST(PbrtCurves, SegmentsOfEachBasisAndDegree) {
  // Two cubic Bezier segments share their joint: 2 x pieces + 1 points, through P0, P3, P6.
  PbrtCurves c = parse(R"(Shape "curve" "point P" [0 0 0 1 1 0 2 1 0 3 0 0 4 -1 0 5 -1 0 6 0 0] "float width" 0.5)");
  ASSERT_EQ(c.model.points.size(), size_t(2 * kPbrtPiecesPerSegment + 1));
  expectPoint(c.model.points[0], {0, 0, 0}, "P0");
  expectPoint(c.model.points[kPbrtPiecesPerSegment], {3, 0, 0}, "P3");
  expectPoint(c.model.points.back(), {6, 0, 0}, "P6");
  EXPECT_FLOAT_EQ(c.model.radii[3], 0.25f);
  // Quadratic Bezier (0,0) (1,1) (2,0) at u = 1/2: (1, 1/2).
  c = parse(R"(Shape "curve" "integer degree" 2 "point3 P" [0 0 0 1 1 0 2 0 0])");
  expectPoint(c.model.points[kPbrtPiecesPerSegment / 2], {1, 0.5, 0}, "quadratic Bezier midpoint");
  EXPECT_FLOAT_EQ(c.model.radii[0], 0.5f);  // width 1 by default
  // Uniform cubic B-spline over x = 0, 1, 2, 3: from (P0 + 4 P1 + P2) / 6 = 1 to 2.
  c = parse(R"(Shape "curve" "string basis" "bspline" "point3 P" [0 0 0 1 0 0 2 0 0 3 0 0])");
  expectPoint(c.model.points.front(), {1, 0, 0}, "B-spline start");
  expectPoint(c.model.points.back(), {2, 0, 0}, "B-spline end");
  // Quadratic B-spline over x = 0, 2, 4: from (P0 + P1) / 2 = 1 to 3; 2 segments for 4 points.
  c = parse(R"(Shape "curve" "string basis" "bspline" "integer degree" 2 "point3 P" [0 0 0 2 0 0 4 0 0 6 0 0])");
  ASSERT_EQ(c.model.points.size(), size_t(2 * kPbrtPiecesPerSegment + 1));
  expectPoint(c.model.points.front(), {1, 0, 0}, "quadratic B-spline start");
  expectPoint(c.model.points.back(), {5, 0, 0}, "quadratic B-spline end");
  // Every type is read as a round fibre.
  for (const char* type : {"cylinder", "ribbon", "flat"})
    EXPECT_EQ(parse(std::string(R"(Shape "curve" "string type" ")") + type + R"(" "point3 P" [0 0 0 0 1 0 0 2 0 0 3 0])")
                  .model.strandCount(),
              1u);
}

TEST(PbrtCurves, TransformsNestAndRestore) {
  PbrtCurves c = parse(R"(
    LookAt 0 0 5  0 0 0  0 1 0
    WorldBegin
    AttributeBegin
      Translate 1 0 0
      Scale 2 2 2
      Shape "curve" "point3 P" [0 0 0 0 1 0 0 2 0 0 3 0] "float width" 0.1
    AttributeEnd
    TransformBegin
      Rotate 90 0 0 1
      Shape "curve" "point3 P" [1 0 0 2 0 0 3 0 0 4 0 0] "float width" 0.1
    TransformEnd
    ConcatTransform [1 0 0 0  0 1 0 0  0 0 1 0  5 0 0 1]
    Shape "curve" "point3 P" [0 0 0 0 1 0 0 2 0 0 3 0] "float width" 0.1
    Transform [1 0 0 0  0 1 0 0  0 0 1 0  0 0 -2 1]
    Shape "curve" "point3 P" [0 0 0 0 1 0 0 2 0 0 3 0] "float width" 0.1
  )");
  ASSERT_EQ(c.model.strandCount(), 4u);
  const uint32_t* first = c.model.strandFirstPoint.data();
  expectPoint(c.model.points[first[0]], {1, 0, 0}, "translated");
  expectPoint(c.model.points[first[1] - 1], {1, 6, 0}, "translated and scaled");
  EXPECT_FLOAT_EQ(c.model.radii[first[0]], 0.1f);  // 0.05 x cbrt(8)
  expectPoint(c.model.points[first[1]], {0, 1, 0}, "rotated");
  expectPoint(c.model.points[first[2]], {5, 0, 0}, "concatenated (the Rotate was undone)");
  expectPoint(c.model.points[first[3]], {0, 0, -2}, "replaced");
  EXPECT_FLOAT_EQ(c.model.radii[first[3]], 0.05f);
  EXPECT_EQ(c.skipped, std::vector<std::string>{"LookAt"});
}

TEST(PbrtCurves, IncludeReadsRelativeToTheIncludingFile) {
  const std::map<std::string, std::string> files = {
      {"dir/sub/part.pbrt", R"(Include "more.pbrt" Shape "curve" "point3 P" [0 0 0 0 1 0 0 2 0 0 3 0])"},
      {"dir/sub/more.pbrt", R"(Shape "curve" "point3 P" [0 0 1 0 1 1 0 2 1 0 3 1])"}};
  PbrtCurves c = parse(R"(Translate 0 0 10 Include "sub/part.pbrt")", files);
  ASSERT_EQ(c.model.strandCount(), 2u);
  expectPoint(c.model.points[0], {0, 0, 11}, "the included file's include, under the includer's transform");
  expectPoint(c.model.points[kPbrtPiecesPerSegment + 1], {0, 0, 10}, "the included file");
}

TEST(PbrtCurves, OtherDirectivesAreSkippedOnceEach) {
  PbrtCurves c = parse(R"(
    Film "rgb" "string filename" "x.exr" "integer xresolution" [640]
    Camera "perspective" "float fov" 40
    WorldBegin
    LightSource "infinite" "rgb L" [1 1 1]
    Material "hair" "float eumelanin" 1.3 "bool flag" true
    Shape "sphere" "float radius" 1
    Shape "curve" "point3 P" [0 0 0 0 1 0 0 2 0 0 3 0]
    Shape "sphere" "float radius" 2
    Material "diffuse"
    WorldEnd
  )");
  EXPECT_EQ(c.model.strandCount(), 1u);
  EXPECT_EQ(c.skipped, (std::vector<std::string>{"Film", "Camera", "LightSource", "Material", "Shape \"sphere\""}));
}

TEST(PbrtCurves, MalformedFilesNameTheLine) {
  const std::string curve = R"(Shape "curve" "point3 P" [0 0 0 0 1 0 0 2 0 0 3 0])";
  EXPECT_EQ(errorOf("WorldBegin\n\nShape \"curve\" \"point3 P [0 0 0]\n"), "dir/main.pbrt:3: unterminated string");
  EXPECT_EQ(errorOf("\nShape \"curve\" \"point3 P\" [0 0 0 0 1 0 0 2 0 0 3 0 1 1 1]"),
            "dir/main.pbrt:2: curve: 5 points do not make Bezier segments of degree 3 (needs 1 + degree x segments)");
  EXPECT_EQ(errorOf("Shape \"curve\" \"point3 P\" [0 0 0 0 1 0 0 2]"),
            "dir/main.pbrt:1: curve: \"P\" must hold triples of numbers");
  EXPECT_EQ(errorOf("Shape \"curve\" \"float width\" 1"), "dir/main.pbrt:1: curve: no \"point3 P\"");
  EXPECT_EQ(errorOf(curve + " \"integer degree\" 4"), "dir/main.pbrt:1: curve: \"degree\" must be 2 or 3");
  EXPECT_EQ(errorOf(curve + " \"string basis\" \"hermite\""),
            "dir/main.pbrt:1: curve: \"basis\" must be one of \"bezier\", \"bspline\"");
  EXPECT_EQ(errorOf(curve + " \"float width\" -1"), "dir/main.pbrt:1: curve: \"width\" must be one finite number >= 0");
  EXPECT_EQ(errorOf(curve + " \"float width\" 0"), "dir/main.pbrt:1: curve: the width is 0 at both ends");
  EXPECT_EQ(errorOf(curve + "\nAttributeEnd"), "dir/main.pbrt:2: AttributeEnd without a matching Begin");
  EXPECT_EQ(errorOf("Translate 1 two 3"), "dir/main.pbrt:1: expected a number for Translate, got two");
  EXPECT_EQ(errorOf("Translate 1 inf 3"), "dir/main.pbrt:1: Translate: inf is not finite");
  EXPECT_EQ(errorOf("Translate 1 1e999 3"), "dir/main.pbrt:1: number out of range '1e999'");
  EXPECT_EQ(errorOf("Rotate 30 0 0 0"), "dir/main.pbrt:1: Rotate: the axis is zero");
  EXPECT_EQ(errorOf("ConcatTransform [1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 1]"),
            "dir/main.pbrt:1: expected ] after the 16 numbers of ConcatTransform, got 1");
  EXPECT_EQ(errorOf("\"curve\""), "dir/main.pbrt:1: expected a directive, got \"curve\"");
  EXPECT_EQ(errorOf("Shape \"curve\" \"point3 P\" [0 0 0"), "dir/main.pbrt:1: unclosed [ in parameter \"P\"");
  EXPECT_EQ(errorOf("Shape \"curve\" \"P\" [0 0 0]"), "dir/main.pbrt:1: expected a parameter \"type name\", got \"P\"");
  EXPECT_EQ(errorOf("Translate 1 2 3.4.5"), "dir/main.pbrt:1: malformed number or name '3.4.5'");
  EXPECT_EQ(errorOf("WorldBegin\nShape \"sphere\""), "dir/main.pbrt: no Shape \"curve\" in the file");
  EXPECT_EQ(errorOf("\nInclude \"gone.pbrt\""), "dir/main.pbrt:2: Include: dir/gone.pbrt: no such file");
  EXPECT_EQ(errorOf("Include \"main.pbrt\"", {{"dir/main.pbrt", "Include \"main.pbrt\""}}),
            "dir/main.pbrt:1: Include \"main.pbrt\": nested more than 16 deep");
}

TEST(PbrtCurves, HairObjectsLoadPbrtFiles) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "hairvk_pbrt_curves_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "groom.pbrt") << R"(Shape "curve" "point3 P" [0 0 0 0 1 0 0 2 0 0 3 0] "float width" 0.02)"
                                    << "\nShape \"curve\" \"point3 P\" [1 0 0 1 1 0 1 2 0 1 3 0] \"float width\" 0.02\n";
  std::ofstream(dir / "scene.json") << R"({"camera": {"look_at": {"eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0]}},
    "materials": {"h": {"type": "principled_hair"}},
    "objects": [{"type": "hair", "file": "groom.pbrt", "material": "h"}]})";
  RenderScene render = buildRenderScene(loadScene((dir / "scene.json").string()));
  EXPECT_EQ(render.shading.hairShading.size(), size_t(2 * kPbrtPiecesPerSegment));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hairvk
