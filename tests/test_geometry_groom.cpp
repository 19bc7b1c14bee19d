// The groom generator (host/geometry/groom.cpp) and its scene fields.
// Deterministic: every test uses fixed seeds, so each checks one groom.
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "errors.h"
#include "geometry/groom.h"
#include "io/scene.h"
#include "render/host_memory_plan.h"
#include "render/render_scene.h"

namespace hairvk {
namespace {

constexpr double kPi = 3.14159265358979;

// A closed, bumpy mesh, star-shaped about the origin: a UV sphere whose
// radius varies by +-bumps with direction.
ScalpMesh bumpyMesh(double bumps = 0.12) {
  ScalpMesh mesh;
  const int lat = 24, lon = 32;
  auto radius = [&](double theta, double phi) { return 1.0 + bumps * std::sin(3 * theta) * std::cos(2 * phi); };
  mesh.positions.push_back({0, radius(0, 0), 0});
  for (int i = 1; i < lat; ++i)
    for (int j = 0; j < lon; ++j) {
      const double theta = kPi * i / lat, phi = 2 * kPi * j / lon;
      const glm::dvec3 d(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
      mesh.positions.push_back(radius(theta, phi) * d);
    }
  mesh.positions.push_back({0, -radius(kPi, 0), 0});
  auto ring = [&](int i, int j) { return uint32_t(1 + (i - 1) * lon + j % lon); };
  const uint32_t bottom = uint32_t(mesh.positions.size() - 1);
  for (int j = 0; j < lon; ++j) {
    mesh.triangles.push_back({0, ring(1, j + 1), ring(1, j)});
    mesh.triangles.push_back({bottom, ring(lat - 1, j), ring(lat - 1, j + 1)});
  }
  for (int i = 1; i < lat - 1; ++i)
    for (int j = 0; j < lon; ++j) {
      mesh.triangles.push_back({ring(i, j), ring(i, j + 1), ring(i + 1, j + 1)});
      mesh.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i + 1, j)});
    }
  return mesh;
}

GroomParams ellipsoidGroom() {
  GroomParams p;
  p.ellipsoidCenter = {0.5f, 1.0f, -0.25f};
  p.ellipsoidRadii = {0.8f, 1.0f, 0.9f};
  p.strandCount = 600;
  p.pointsPerStrand = 16;
  p.length = 1.5f;
  p.seed = 7;
  return p;
}

float strandLength(const HairModel& m, std::size_t s) {
  float length = 0;
  for (uint32_t k = m.strandFirstPoint[s] + 1; k < m.strandFirstPoint[s + 1]; ++k)
    length += glm::length(m.points[k] - m.points[k - 1]);
  return length;
}

glm::vec3 tip(const HairModel& m, std::size_t s) { return m.points[m.strandFirstPoint[s + 1] - 1]; }

// Distance from p to the triangle abc (Ericson's closest point, by regions).
double distanceToTriangle(glm::dvec3 p, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
  const glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
  const glm::dvec3 q = p - glm::dot(p - a, n) * n;  // in the plane
  auto inside = [&](glm::dvec3 u, glm::dvec3 v) { return glm::dot(glm::cross(v - u, q - u), n) >= 0; };
  if (inside(a, b) && inside(b, c) && inside(c, a)) return glm::length(p - q);
  auto toSegment = [&](glm::dvec3 u, glm::dvec3 v) {
    const double t = std::clamp(glm::dot(p - u, v - u) / glm::dot(v - u, v - u), 0.0, 1.0);
    return glm::length(p - (u + t * (v - u)));
  };
  return std::min({toSegment(a, b), toSegment(b, c), toSegment(c, a)});
}

TEST(Groom, CountsAreTheFieldsAndPointsAreFinite) {
  const HairModel m = generateGroom(ellipsoidGroom());
  ASSERT_EQ(m.strandCount(), 600u);
  EXPECT_EQ(m.points.size(), 600u * 16);
  EXPECT_EQ(m.radii.size(), m.points.size());
  for (const glm::vec3& p : m.points) ASSERT_TRUE(std::isfinite(p.x + p.y + p.z));
}

TEST(Groom, RootsLieOnTheEllipsoidAndOnTheMesh) {
  const GroomParams e = ellipsoidGroom();
  const HairModel m = generateGroom(e);
  for (std::size_t s = 0; s < m.strandCount(); ++s) {
    const glm::vec3 q = (m.points[m.strandFirstPoint[s]] - e.ellipsoidCenter) / e.ellipsoidRadii;
    EXPECT_NEAR(glm::length(q), 1.0f, 1e-5f) << "strand " << s;
  }
  GroomParams p = ellipsoidGroom();
  p.mesh = bumpyMesh();
  p.strandCount = 200;
  const HairModel onMesh = generateGroom(p);
  for (std::size_t s = 0; s < onMesh.strandCount(); ++s) {
    const glm::dvec3 root(onMesh.points[onMesh.strandFirstPoint[s]]);
    double nearest = 1e30;
    for (const glm::uvec3& t : p.mesh.triangles)
      nearest = std::min(nearest, distanceToTriangle(root, p.mesh.positions[t.x], p.mesh.positions[t.y],
                                                     p.mesh.positions[t.z]));
    EXPECT_LT(nearest, 1e-5) << "strand " << s;
  }
}

// Strands growing straight out (no gravity, stiff, along the normal) have
// their own length, length (1 +- variation), and the variation is used.
TEST(Groom, LengthsVaryWithinTheirRange) {
  GroomParams p = ellipsoidGroom();
  p.gravity = 0;
  p.lift = 1000;  // along the normal: outside a convex scalp, never pushed
  p.lengthVariation = 0.2f;
  const HairModel m = generateGroom(p);
  float shortest = 1e30f, longest = 0;
  for (std::size_t s = 0; s < m.strandCount(); ++s) {
    const float length = strandLength(m, s);
    EXPECT_GE(length, 0.8f * p.length * 0.9999f);
    EXPECT_LE(length, 1.2f * p.length * 1.0001f);
    shortest = std::min(shortest, length);
    longest = std::max(longest, length);
  }
  EXPECT_LT(shortest, 0.82f * p.length);
  EXPECT_GT(longest, 1.18f * p.length);
}

// Strands fall under gravity and lie on the scalp, but no point other than
// the root is inside it (the exact test, not the generator's own), for the
// ellipsoid and for a closed mesh; some points lie within 3% of its surface,
// so the strands do meet it and the check is not vacuous.
TEST(Groom, NoStrandPointIsInsideTheScalp) {
  for (const bool mesh : {false, true}) {
    GroomParams p = ellipsoidGroom();
    if (mesh) p.mesh = bumpyMesh();
    p.gravity = 8;
    p.stiffness = 0.1f;
    p.lift = 0.05f;
    p.curlRadius = 0.05f;
    p.curlFrequency = 3;
    p.frizz = 0.02f;
    p.clumpCount = 30;
    p.clumpRadius = 0.5f;
    p.clumpStrength = 0.8f;
    const HairModel m = generateGroom(p);
    const glm::vec3 centre = mesh ? glm::vec3(0) : p.ellipsoidCenter;
    std::size_t inside = 0, grazing = 0;
    for (std::size_t s = 0; s < m.strandCount(); ++s)
      for (uint32_t k = m.strandFirstPoint[s] + 1; k < m.strandFirstPoint[s + 1]; ++k) {
        inside += !outsideScalp(p, m.points[k]);
        glm::vec3 nearer = centre + 0.97f * (m.points[k] - centre);
        grazing += !outsideScalp(p, nearer);
      }
    EXPECT_EQ(inside, 0u) << (mesh ? "mesh" : "ellipsoid");
    EXPECT_GT(grazing, m.strandCount()) << (mesh ? "mesh" : "ellipsoid");
  }
}

TEST(Groom, TheSameSeedGivesTheSameGroom) {
  GroomParams p = ellipsoidGroom();
  p.clumpCount = 10;
  p.clumpRadius = 0.3f;
  p.clumpStrength = 0.5f;
  p.frizz = 0.01f;
  p.waveAmplitude = 0.02f;
  p.waveFrequency = 2;
  const HairModel a = generateGroom(p), b = generateGroom(p);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.radii, b.radii);
  p.seed = 8;
  EXPECT_NE(generateGroom(p).points, a.points);
}

// With strength 1 every strand's tip is its guide's tip; with strength 0.5
// half as far from it as with 0 (the roots and centre lines are the same
// for every strength); so clumps reduce the spread about their guides.
TEST(Groom, ClumpsDrawStrandsToTheirGuides) {
  GroomParams p = ellipsoidGroom();
  p.gravity = 0;
  p.lift = 1000;  // no pushes: the arithmetic is exact
  p.clumpCount = 12;
  p.clumpRadius = 10;  // every strand in a clump
  auto withStrength = [&](float s) {
    p.clumpStrength = s;
    return generateGroom(p);
  };
  const HairModel free = withStrength(0), half = withStrength(0.5f), full = withStrength(1);
  std::vector<glm::vec3> guideTips;
  double freeSpread = 0, halfSpread = 0;
  for (std::size_t s = 0; s < free.strandCount(); ++s) {
    const glm::vec3 guide = tip(full, s);
    if (std::none_of(guideTips.begin(), guideTips.end(), [&](glm::vec3 g) { return glm::length(g - guide) < 1e-5f; }))
      guideTips.push_back(guide);
    const float freeDistance = glm::length(tip(free, s) - guide), halfDistance = glm::length(tip(half, s) - guide);
    EXPECT_NEAR(halfDistance, 0.5f * freeDistance, 1e-4f) << "strand " << s;
    freeSpread += freeDistance;
    halfSpread += halfDistance;
  }
  EXPECT_LE(guideTips.size(), 12u);
  EXPECT_GE(guideTips.size(), 6u);
  EXPECT_GT(freeSpread / free.strandCount(), 0.1);
  EXPECT_LT(halfSpread, 0.51 * freeSpread);
}

// Curl is a helix about the strand: each point within twice its radius of
// the uncurled strand (same seed, same centre line), and reaching it.
TEST(Groom, CurlWindsAboutTheStrand) {
  GroomParams p = ellipsoidGroom();
  p.gravity = 0;
  p.lift = 1000;
  p.pointsPerStrand = 64;
  const HairModel straight = generateGroom(p);
  p.curlRadius = 0.05f;
  p.curlFrequency = 4;
  const HairModel curled = generateGroom(p);
  float farthest = 0;
  for (std::size_t i = 0; i < straight.points.size(); ++i) {
    const float d = glm::length(curled.points[i] - straight.points[i]);
    EXPECT_LE(d, 2 * p.curlRadius * 1.001f);
    farthest = std::max(farthest, d);
  }
  EXPECT_GT(farthest, 1.9f * p.curlRadius);
}

// The parting leaves no roots in its band, and strands are combed away from
// it (their tips on their roots' side); the region keeps roots in its box.
TEST(Groom, PartingAndRegionPlaceTheRoots) {
  GroomParams p = ellipsoidGroom();
  p.hasParting = true;
  p.partingNormal = {1, 0, 0};
  p.partingOffset = 0.1f;
  p.partingWidth = 0.2f;
  p.regionMin = {-10, 1.2f, -10};
  p.gravity = 2;
  const HairModel m = generateGroom(p);
  std::size_t sameSide = 0;
  for (std::size_t s = 0; s < m.strandCount(); ++s) {
    const glm::vec3 root = m.points[m.strandFirstPoint[s]];
    const float side = root.x - p.ellipsoidCenter.x - p.partingOffset;
    EXPECT_GE(std::abs(side), 0.1f) << "strand " << s;
    EXPECT_GE(root.y, 1.2f) << "strand " << s;
    sameSide += (tip(m, s).x - p.ellipsoidCenter.x - p.partingOffset) * side > 0;
  }
  EXPECT_GE(sameSide, m.strandCount() * 99 / 100);
}

// A tie gathers every strand through the tie's disc.
TEST(Groom, ATieGathersTheStrands) {
  GroomParams p = ellipsoidGroom();
  p.regionMin = {-10, 1.0f, -10};
  p.tiePoint = glm::vec3(0.5f, 1.5f, -1.2f);
  p.tieRadius = 0.05f;
  p.length = 4;
  p.pointsPerStrand = 48;
  const HairModel m = generateGroom(p);
  for (std::size_t s = 0; s < m.strandCount(); ++s) {
    float nearest = 1e30f;
    for (uint32_t k = m.strandFirstPoint[s]; k < m.strandFirstPoint[s + 1]; ++k)
      nearest = std::min(nearest, glm::length(m.points[k] - *p.tiePoint));
    EXPECT_LE(nearest, p.tieRadius * 1.001f) << "strand " << s;
  }
}

void expectRefused(GroomParams p, const std::string& message) {
  try {
    generateGroom(p);
    ADD_FAILURE() << "accepted; expected: " << message;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
  }
}

TEST(Groom, BadParametersGetClearMessages) {
  GroomParams p = ellipsoidGroom();
  p.length = std::nanf("");
  expectRefused(p, "groom generator: length is nan (must be finite and > 0)");
  p = ellipsoidGroom();
  p.gravity = -1;
  expectRefused(p, "groom generator: gravity is -1.000000 (must be finite and >= 0.000000)");
  p = ellipsoidGroom();
  p.stiffness = 2;
  expectRefused(p, "groom generator: stiffness is 2.000000 (must be in [0.000000, 1.000000])");
  p = ellipsoidGroom();
  p.strandCount = 20'000'000;
  expectRefused(p, "groom generator: strandCount is 20000000 (must be in [1, 10000000])");
  p = ellipsoidGroom();
  p.clumpCount = 601;
  expectRefused(p, "groom generator: clumpCount is 601 (must be at most the strand count and 4096)");
  p = ellipsoidGroom();
  p.regionMin = {-10, 5, -10};  // above the ellipsoid
  expectRefused(p, "groom generator: the region and parting leave (almost) no scalp to grow from");
  // Two disjoint tetrahedra: rays from their box's centre miss them.
  p = ellipsoidGroom();
  p.mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {5, 5, 5}, {6, 5, 5}, {5, 6, 5}, {5, 5, 6}};
  p.mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {4, 6, 5}, {4, 5, 7}, {4, 7, 6}, {5, 6, 7}};
  expectRefused(p, "groom generator: the scalp mesh does not enclose its centre");
  // A mesh that folds back on itself: a sphere seen from a centre outside it.
  p.mesh = bumpyMesh();
  p.mesh.centre = glm::dvec3(0, 0, 1.5);
  expectRefused(p, "groom generator: the scalp mesh does not enclose its centre");
  // Deep bumps seen from off the origin: rays cross into a bump and out again.
  p.mesh = bumpyMesh(0.6);
  p.mesh.centre = glm::dvec3(0.3, 0.2, 0.3);
  expectRefused(p, "groom generator: the scalp mesh is not star-shaped about its centre");
}

const char* kSceneHead = R"({"camera": {"look_at": {"eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0]}},
  "materials": {"h": {"type": "hair", "sigma_a": [1, 1, 1]}}, "objects": [{"type": "hair", "material": "h", "generator": )";

Scene groomScene(const std::string& generator) { return parseScene(kSceneHead + generator + "}]}", "groom.json"); }

TEST(Groom, SceneFieldsReachTheGenerator) {
  const Scene scene = groomScene(R"({"type": "groom", "scalp": {"ellipsoid": {"center": [1, 2, 3], "radii": [1, 2, 1]}},
    "strands": 50, "points_per_strand": 5, "length": 0.3, "length_variation": 0.1, "gravity": 2,
    "gravity_direction": [0, 0, -2], "stiffness": 0.4, "lift": 0.3, "parting": {"normal": [0, 0, 1], "width": 0.1},
    "clumps": {"count": 5, "radius": 0.2, "strength": 0.7}, "curl": {"radius": 0.01, "frequency": 3},
    "wave": {"amplitude": 0.02, "frequency": 1}, "frizz": 0.001, "tie": {"point": [1, 2, 5], "radius": 0.1}, "seed": 4})");
  const ObjectDesc& o = scene.objects.at(0);
  ASSERT_EQ(o.generator, HairGenerator::Groom);
  EXPECT_EQ(o.groom.strandCount, 50u);
  EXPECT_EQ(o.groom.ellipsoidRadii, glm::vec3(1, 2, 1));
  EXPECT_EQ(o.groom.gravityDirection, glm::vec3(0, 0, -1));
  EXPECT_TRUE(o.groom.hasParting);
  EXPECT_EQ(o.groom.clumpCount, 5u);
  EXPECT_FLOAT_EQ(o.groom.curlFrequency, 3);
  ASSERT_TRUE(o.groom.tiePoint.has_value());
  EXPECT_EQ(o.groom.seed, 4u);
  const RenderGeometry geometry = buildRenderGeometry(scene);
  EXPECT_EQ(geometry.hairObjects.at(0).strandSegments.size(), 50u);
}

TEST(Groom, BadSceneFieldsNameTheField) {
  auto expectMessage = [](const std::string& generator, const std::string& message) {
    try {
      groomScene(generator);
      ADD_FAILURE() << "accepted: " << generator;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  expectMessage(R"({"type": "groom"})", "groom.json: objects[0].generator: missing field \"scalp\"");
  expectMessage(R"({"type": "groom", "scalp": {}})",
                "objects[0].generator.scalp: expected exactly one of \"mesh\", \"ellipsoid\"");
  expectMessage(R"({"type": "groom", "scalp": {"ellipsoid": {"radii": [1, -1, 1]}}})",
                "objects[0].generator.scalp.ellipsoid.radii[1]: expected a number in (0, 1e6], got -1");
  expectMessage(R"({"type": "groom", "scalp": {"ellipsoid": {"radii": [1, 1, 1]}}, "strands": 0})",
                "objects[0].generator.strands: expected an integer in [1, 10000000], got 0");
  expectMessage(R"({"type": "groom", "scalp": {"ellipsoid": {"radii": [1, 1, 1]}}, "stiffness": 1.5})",
                "objects[0].generator.stiffness: expected a number in [0, 1], got 1.5");
  expectMessage(R"({"type": "groom", "scalp": {"ellipsoid": {"radii": [1, 1, 1]}}, "clumps": {"count": 5, "radius": 1, "strength": 1}, "strands": 4})",
                "objects[0].generator: expected clumps.count (5) <= strands (4)");
  expectMessage(R"({"type": "groom", "scalp": {"ellipsoid": {"radii": [1, 1, 1]}}, "strands": -5})",
                "objects[0].generator.strands: expected an integer in [1, 10000000], got -5");
  expectMessage(R"({"type": "groom", "scalp": {"ellipsoid": {"radii": [1, 1, 1]}}, "length": 1e30})",
                "objects[0].generator.length: expected a number in (0, 1e6], got 1e+30");
  expectMessage(R"({"type": "groom", "scalp": {"ellipsoid": {"radii": [1, 1, 1]}}, "tie": {"point": [0, 1e300, 0]}})",
                "objects[0].generator.tie.point[1]: expected a number in [-1e6, 1e6], got 1e+300");
  expectMessage(R"({"type": "groom", "scalp": {"ellipsoid": {"radii": [1, 1, 1]}}, "curl": 3})",
                "objects[0].generator.curl: expected an object, got 3");
}

// Every problem of a groom at once, each with its path, beside the scene's
// others; a misspelt field gets the nearest one.
TEST(Groom, EveryBadFieldIsReportedAtOnceWithItsPath) {
  try {
    parseScene(R"({"camera": {"look_at": {"eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0]}, "vfov_deg": 200},
      "materials": {"h": {"type": "hair", "sigma_a": [1, 1, 1]}}, "objects": [{"type": "hair", "material": "h",
      "generator": {"type": "groom", "scalp": {"ellipsoid": {"radii": [1, 1, 1]}, "mesh": "head.obj"},
                    "stifness": 0.5, "gravity": -1, "clumps": {"count": 5, "radius": 1}, "curl": {"radius": 0.1, "frequence": 2}}}]})",
               "groom.json");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    for (const char* expected :
         {"groom.json: camera.vfov_deg: expected a number in (0, 180), got 200",
          "groom.json: objects[0].generator.scalp: expected exactly one of \"mesh\", \"ellipsoid\"",
          "groom.json: objects[0].generator.scalp.mesh: no such file: ",
          "groom.json: objects[0].generator.gravity: expected a number in [0, 1e6], got -1",
          "groom.json: objects[0].generator.clumps: missing field \"strength\"",
          "groom.json: objects[0].generator.curl: missing field \"frequency\"",
          "groom.json: objects[0].generator.curl.frequence: unknown field; did you mean \"frequency\"?",
          "groom.json: objects[0].generator.stifness: unknown field; did you mean \"stiffness\"?"})
      EXPECT_NE(m.find(expected), std::string::npos) << "missing '" << expected << "' in:\n" << m;
  }
}

// A groom's strands x points are planned before it grows: 10^7 strands of
// 1000 points are refused naming the generator; its scalp mesh is planned
// as a mesh object's file is.
TEST(Groom, HostMemoryPlanRefusesAHugeGroomNamingTheField) {
  Scene scene = groomScene(R"({"type": "groom", "scalp": {"ellipsoid": {"radii": [1, 1, 1]}}, "strands": 10000000,
    "points_per_strand": 1000})");
  try {
    buildRenderGeometry(scene);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("groom.json: objects[0].generator: 10000000 strands of 1000 points plan ", 0), 0u)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("more than the limit of 8.0 GiB"), std::string::npos) << e.what();
  }
  const HostMemoryPlan plan = planHostMemory(scene);
  ASSERT_EQ(plan.items.size(), 2u) << "the groom and the film";
  EXPECT_EQ(plan.items[1].field, "groom.json: camera.resolution");
  EXPECT_GE(plan.items[0].bytes, uint64_t(1e10) * kHostBytesPerHairPoint);
  EXPECT_EQ(plan.items[0].points, 1e10);

  const Scene withMesh = parseScene(std::string(kSceneHead) + R"({"type": "groom", "scalp": {"mesh": "floor.obj"},
    "strands": 10, "points_per_strand": 4}}]})", HAIRVK_SOURCE_DIR "/scenes/groom.json");
  const HostMemoryPlan meshPlan = planHostMemory(withMesh);
  ASSERT_EQ(meshPlan.items.size(), 3u) << "the groom, its scalp and the film";
  EXPECT_EQ(meshPlan.items[1].field, HAIRVK_SOURCE_DIR "/scenes/groom.json: objects[0].generator.scalp.mesh");
  EXPECT_GT(meshPlan.items[1].bytes, 0u);
}

// The generator's own refusals (here: a region off the scalp) name the object.
TEST(Groom, GeneratorRefusalsNameTheObject) {
  const Scene scene = groomScene(
      R"({"type": "groom", "scalp": {"ellipsoid": {"radii": [1, 1, 1]}}, "region": {"min": [5, 5, 5], "max": [6, 6, 6]}})");
  try {
    buildRenderGeometry(scene);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("groom.json: objects[0].generator: groom generator: the region and parting leave"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace hairvk
