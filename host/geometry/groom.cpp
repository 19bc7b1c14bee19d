#include "geometry/groom.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <unordered_map>

#include "errors.h"
#include "geometry/generator_support.h"

namespace hairvk {
namespace {

constexpr float kTwoPi = 6.28318530718f;
constexpr float kPi = 3.14159265359f;
// Tries per root before the region and parting count as leaving no scalp.
constexpr uint32_t kRootTries = 10000;
// Streams of the random numbers besides the strands' own (StrandRandom's seed).
constexpr uint32_t kGuideStream = 0x6C1A7B3Du;

std::string show(float x) { return std::to_string(x); }

// The mesh's surface distance from its centre along unit directions, on a
// longitude-latitude table: what keeps strands outside a mesh without a ray
// cast per point.
constexpr int kTableLongitudes = 128;
constexpr int kTableLatitudes = 64;
// The table's pushes go this far beyond the largest neighbouring sample, so
// the flat triangles between samples stay inside what it pushes out of.
constexpr float kMeshMargin = 0.01f;
constexpr float kEllipsoidMargin = 1e-4f;

// Farthest hit of the ray centre + t dir (t > 0) with the mesh, and the
// nearest; both 0 when it misses.
struct RayHits {
  double nearest = 0;
  double farthest = 0;
  uint32_t count = 0;
};

RayHits castFromCentre(const ScalpMesh& mesh, glm::dvec3 centre, glm::dvec3 dir) {
  RayHits hits;
  hits.nearest = std::numeric_limits<double>::infinity();
  for (const glm::uvec3& tri : mesh.triangles) {
    // Moller-Trumbore, in double.
    const glm::dvec3 a = mesh.positions[tri.x], e1 = mesh.positions[tri.y] - a, e2 = mesh.positions[tri.z] - a;
    const glm::dvec3 pv = glm::cross(dir, e2);
    const double det = glm::dot(e1, pv);
    if (std::abs(det) < 1e-300) continue;
    const glm::dvec3 tv = centre - a;
    const double u = glm::dot(tv, pv) / det;
    if (u < 0 || u > 1) continue;
    const glm::dvec3 qv = glm::cross(tv, e1);
    const double v = glm::dot(dir, qv) / det;
    if (v < 0 || u + v > 1) continue;
    const double t = glm::dot(e2, qv) / det;
    if (t <= 0) continue;
    hits.nearest = std::min(hits.nearest, t);
    hits.farthest = std::max(hits.farthest, t);
    ++hits.count;
  }
  if (hits.count == 0) hits.nearest = 0;
  return hits;
}

glm::dvec3 meshCentre(const ScalpMesh& mesh) {
  if (mesh.centre) return *mesh.centre;
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (const glm::dvec3& p : mesh.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  return 0.5 * (lo + hi);
}

glm::dvec3 tableDirection(int longitude, int latitude) {
  const double phi = kTwoPi * double(longitude) / kTableLongitudes;
  const double theta = kPi * double(latitude) / (kTableLatitudes - 1);
  return glm::dvec3(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
}

// The scalp as the growth sees it: roots, normals, and the push outside.
class Scalp {
 public:
  explicit Scalp(const GroomParams& p) : p_(p) {
    if (p.mesh.triangles.empty()) {
      centre_ = p.ellipsoidCenter;
      return;
    }
    centre_ = glm::vec3(meshCentre(p.mesh));
    double total = 0;
    for (const glm::uvec3& tri : p.mesh.triangles) {
      const glm::dvec3 a = p.mesh.positions[tri.x];
      total += 0.5 * glm::length(glm::cross(p.mesh.positions[tri.y] - a, p.mesh.positions[tri.z] - a));
      areaCdf_.push_back(total);
    }
    if (!(total > 0)) throw InputError("groom generator: the scalp mesh has no area");
    surfaceTable_.resize(std::size_t(kTableLongitudes) * kTableLatitudes);
    for (int lat = 0; lat < kTableLatitudes; ++lat) {
      for (int lon = 0; lon < kTableLongitudes; ++lon) {
        const RayHits hits = castFromCentre(p.mesh, glm::dvec3(centre_), tableDirection(lon, lat));
        if (hits.count == 0)
          throw InputError("groom generator: the scalp mesh does not enclose its centre "
                           "(a ray from it leaves without crossing the mesh)");
        if (hits.farthest - hits.nearest > 1e-6 * hits.farthest)
          throw InputError("groom generator: the scalp mesh is not star-shaped about its centre (a ray from it "
                           "crosses the mesh more than once; give the scalp a \"center\" inside it from which "
                           "every ray leaves it once)");
        surfaceTable_[std::size_t(lat) * kTableLongitudes + lon] = float(hits.farthest);
      }
    }
  }

  glm::vec3 centre() const { return centre_; }

  struct Root {
    glm::vec3 position;
    glm::vec3 normal;  // outward, unit
  };

  // A root uniform by area over the whole scalp (region and parting aside).
  Root sampleRoot(StrandRandom& random) const {
    if (p_.mesh.triangles.empty()) return sampleEllipsoid(random);
    const double pick = double(random.uniform()) * areaCdf_.back();
    const std::size_t t = std::min<std::size_t>(
        std::upper_bound(areaCdf_.begin(), areaCdf_.end(), pick) - areaCdf_.begin(), areaCdf_.size() - 1);
    const glm::uvec3 tri = p_.mesh.triangles[t];
    const glm::dvec3 a = p_.mesh.positions[tri.x], b = p_.mesh.positions[tri.y], c = p_.mesh.positions[tri.z];
    double u = random.uniform(), v = random.uniform();
    if (u + v > 1) u = 1 - u, v = 1 - v;
    const glm::dvec3 position = a + u * (b - a) + v * (c - a);
    glm::dvec3 normal = glm::normalize(glm::cross(b - a, c - a));
    if (glm::dot(normal, position - glm::dvec3(centre_)) < 0) normal = -normal;
    return {glm::vec3(position), glm::vec3(normal)};
  }

  // p moved out along the ray from the centre to just outside the scalp, if
  // it is inside; the bool says whether it moved.
  bool pushOutside(glm::vec3& p) const {
    const glm::vec3 offset = p - centre_;
    const float distance = glm::length(offset);
    const glm::vec3 dir = distance > 0 ? offset / distance : glm::vec3(0, 1, 0);
    const float surface = p_.mesh.triangles.empty() ? ellipsoidDistance(dir) * (1.0f + kEllipsoidMargin)
                                                     : tableDistance(dir) * (1.0f + kMeshMargin);
    if (distance >= surface) return false;
    p = centre_ + surface * dir;
    return true;
  }

 private:
  // Uniform by area: a uniform direction u maps to centre + radii u, whose
  // area element is proportional to |(bc u_x, ac u_y, ab u_z)|; rejection
  // against its largest value.
  Root sampleEllipsoid(StrandRandom& random) const {
    const glm::vec3 r = p_.ellipsoidRadii;
    const glm::vec3 scale(r.y * r.z, r.x * r.z, r.x * r.y);
    const float largest = std::max({scale.x, scale.y, scale.z});
    for (;;) {
      const float z = random.symmetric();
      const float phi = kTwoPi * random.uniform();
      const float ring = std::sqrt(std::max(0.0f, 1.0f - z * z));
      const glm::vec3 u(ring * std::cos(phi), z, ring * std::sin(phi));
      if (random.uniform() * largest > glm::length(scale * u)) continue;
      return {centre_ + r * u, glm::normalize(u / r)};
    }
  }

  float ellipsoidDistance(glm::vec3 dir) const {
    const glm::vec3 q = dir / p_.ellipsoidRadii;
    return 1.0f / std::sqrt(glm::dot(q, q));
  }

  // The largest of the four table samples around dir.
  float tableDistance(glm::vec3 dir) const {
    const float theta = std::acos(std::clamp(dir.y, -1.0f, 1.0f));
    float phi = std::atan2(dir.z, dir.x);
    if (phi < 0) phi += kTwoPi;
    const float x = phi / kTwoPi * kTableLongitudes, y = theta / kPi * (kTableLatitudes - 1);
    const int lon = std::min(int(x), kTableLongitudes - 1), lat = std::min(int(y), kTableLatitudes - 2);
    float largest = 0;
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx)
        largest = std::max(largest, surfaceTable_[std::size_t(lat + dy) * kTableLongitudes + (lon + dx) % kTableLongitudes]);
    return largest;
  }

  const GroomParams& p_;
  glm::vec3 centre_{0.0f};
  std::vector<double> areaCdf_;
  std::vector<float> surfaceTable_;  // [latitude][longitude]
};

bool inRegion(const GroomParams& p, const Scalp& scalp, glm::vec3 root) {
  if (glm::any(glm::lessThan(root, p.regionMin)) || glm::any(glm::greaterThan(root, p.regionMax))) return false;
  if (!p.hasParting) return true;
  const float side = glm::dot(root - scalp.centre(), p.partingNormal) - p.partingOffset;
  return std::abs(side) >= 0.5f * p.partingWidth;
}

Scalp::Root sampleRegionRoot(const GroomParams& p, const Scalp& scalp, StrandRandom& random) {
  for (uint32_t attempt = 0; attempt < kRootTries; ++attempt) {
    const Scalp::Root root = scalp.sampleRoot(random);
    if (inRegion(p, scalp, root.position)) return root;
  }
  throw InputError("groom generator: the region and parting leave (almost) no scalp to grow from: no root found in " +
                   std::to_string(kRootTries) + " tries");
}

glm::vec3 tangential(glm::vec3 v, glm::vec3 normal) { return v - glm::dot(v, normal) * normal; }

glm::vec3 safeNormalize(glm::vec3 v, glm::vec3 fallback) {
  const float len = glm::length(v);
  return len > 1e-6f ? v / len : fallback;
}

// The strand's centre line: from the root along the comb, bending under
// gravity by (1 - stiffness), sliding over the scalp where it meets it; with
// a tie, first over the scalp to the tie, then hanging from it.
void growCentreLine(const GroomParams& p, const Scalp& scalp, const Scalp::Root& root, float length,
                    StrandRandom& random, glm::vec3* points) {
  const uint32_t n = p.pointsPerStrand;
  const float step = length / float(n - 1);
  glm::vec3 b1, b2;
  perpendiculars(root.normal, b1, b2);
  // A direction in the tangent plane at the given angle.
  auto around = [&](float angle) { return std::cos(angle) * b1 + std::sin(angle) * b2; };
  const glm::vec3 anyTangent = around(kTwoPi * random.uniform());
  glm::vec3 comb = p.gravityDirection;
  if (p.hasParting) {
    const float side = glm::dot(root.position - scalp.centre(), p.partingNormal) - p.partingOffset;
    comb += 2.0f * std::copysign(1.0f, side) * p.partingNormal;
  }
  if (p.tiePoint) comb = *p.tiePoint - root.position;
  comb = safeNormalize(tangential(comb, root.normal), anyTangent);
  glm::vec3 dir = glm::normalize(p.lift * root.normal + comb);
  const float bend = p.gravity * (1.0f - p.stiffness) * step;
  bool tied = !p.tiePoint;
  const float tieDistance = p.tieRadius * std::sqrt(random.uniform());
  const glm::vec3 tieOffset = p.tiePoint ? tieDistance * around(kTwoPi * random.uniform()) : glm::vec3(0.0f);
  points[0] = root.position;
  for (uint32_t k = 1; k < n; ++k) {
    const glm::vec3 previous = points[k - 1];
    if (!tied) {
      const glm::vec3 toTie = *p.tiePoint + tieOffset - previous;
      if (glm::length(toTie) <= step) {
        tied = true;
        points[k] = *p.tiePoint + tieOffset;
        dir = glm::normalize(safeNormalize(*p.tiePoint - scalp.centre(), p.gravityDirection) + p.gravityDirection);
        continue;
      }
      dir = glm::normalize(toTie);
    } else {
      dir = safeNormalize(dir + bend * p.gravityDirection, dir);
    }
    glm::vec3 point = previous + step * dir;
    if (scalp.pushOutside(point)) dir = safeNormalize(point - previous, dir);
    points[k] = previous + step * dir;
    scalp.pushOutside(points[k]);
  }
}

// Curl, wave and frizz about the centre line, in a frame carried along it
// (rotated minimally from segment to segment).
void addShape(const GroomParams& p, float length, StrandRandom& random, glm::vec3* points) {
  const uint32_t n = p.pointsPerStrand;
  const float curlPhase = kTwoPi * random.uniform(), wavePhase = kTwoPi * random.uniform();
  std::vector<glm::vec3> centre(points, points + n);
  glm::vec3 tangent = safeNormalize(centre[1] - centre[0], glm::vec3(0, -1, 0)), b1, b2;
  perpendiculars(tangent, b1, b2);
  for (uint32_t k = 1; k < n; ++k) {
    const glm::vec3 next = safeNormalize(centre[std::min(k + 1, n - 1)] - centre[k - 1], tangent);
    // Rotate the frame with the tangent (the rotation taking tangent to next).
    b1 = safeNormalize(tangential(b1, next), b1);
    b2 = glm::cross(next, b1);
    tangent = next;
    const float t = float(k) / float(n - 1), s = t * length;
    const float ramp = std::min(1.0f, t / 0.1f);
    const float curlAngle = curlPhase + kTwoPi * p.curlFrequency * s;
    glm::vec3 offset = p.curlRadius * ramp *
                       ((std::cos(curlAngle) - std::cos(curlPhase)) * b1 + (std::sin(curlAngle) - std::sin(curlPhase)) * b2);
    offset += p.waveAmplitude * ramp * std::sin(wavePhase + kTwoPi * p.waveFrequency * s) * b1;
    offset += p.frizz * t * (random.symmetric() * b1 + random.symmetric() * b2);
    points[k] = centre[k] + offset;
  }
}

// The guides' roots hashed into cubes of the clump radius, so each strand
// looks for its nearest guide among the 27 cubes around its root only.
class GuideGrid {
 public:
  GuideGrid(const std::vector<glm::vec3>& guides, uint32_t pointsPerStrand, float radius)
      : guides_(guides), stride_(pointsPerStrand), radius_(radius) {
    if (!(radius_ > 0)) return;
    for (uint32_t g = 0; g * std::size_t(stride_) < guides_.size(); ++g) cells_[key(cell(root(g)))].push_back(g);
  }

  // The nearest guide whose root is within the radius of p (the lowest
  // index among equals), or none.
  const glm::vec3* nearest(glm::vec3 p) const {
    if (!(radius_ > 0)) return nullptr;
    const glm::ivec3 c = cell(p);
    float best = radius_;
    uint32_t found = UINT32_MAX;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = cells_.find(key(c + glm::ivec3(dx, dy, dz)));
          if (it == cells_.end()) continue;
          for (uint32_t g : it->second) {
            const float d = glm::length(root(g) - p);
            if (d < best || (d == best && g < found)) best = d, found = g;
          }
        }
    return found == UINT32_MAX ? nullptr : &guides_[std::size_t(found) * stride_];
  }

 private:
  glm::vec3 root(uint32_t g) const { return guides_[std::size_t(g) * stride_]; }
  glm::ivec3 cell(glm::vec3 p) const {
    // Clamped so that huge coordinates over a tiny radius stay in range.
    return glm::ivec3(glm::clamp(glm::floor(p / radius_), glm::vec3(-1e6f), glm::vec3(1e6f)));
  }
  static uint64_t key(glm::ivec3 c) {
    const uint64_t bias = 1u << 20;
    return (uint64_t(c.x + bias) << 42) | (uint64_t(c.y + bias) << 21) | uint64_t(c.z + bias);
  }

  const std::vector<glm::vec3>& guides_;
  uint32_t stride_;
  float radius_;
  std::unordered_map<uint64_t, std::vector<uint32_t>> cells_;
};

void fail(const std::string& what) { throw InputError("groom generator: " + what); }

void checkFinite(const char* name, glm::vec3 v) {
  if (!std::isfinite(v.x + v.y + v.z)) fail(std::string(name) + " is not finite");
}

void checkAtLeast(const char* name, float x, float lo) {
  if (!(std::isfinite(x) && x >= lo)) fail(std::string(name) + " is " + show(x) + " (must be finite and >= " + show(lo) + ")");
}

void checkIn(const char* name, float x, float lo, float hi) {
  if (!(x >= lo && x <= hi)) fail(std::string(name) + " is " + show(x) + " (must be in [" + show(lo) + ", " + show(hi) + "])");
}

void checkUnit(const char* name, glm::vec3 v) {
  checkFinite(name, v);
  if (std::abs(glm::length(v) - 1.0f) > 1e-3f) fail(std::string(name) + " is not a unit vector");
}

}  // namespace

void checkGroomParams(const GroomParams& p) {
  if (p.strandCount < 1 || p.strandCount > 10'000'000)
    fail("strandCount is " + std::to_string(p.strandCount) + " (must be in [1, 10000000])");
  if (p.pointsPerStrand < 2 || p.pointsPerStrand > 1000)
    fail("pointsPerStrand is " + std::to_string(p.pointsPerStrand) + " (must be in [2, 1000])");
  if (uint64_t(p.strandCount) * p.pointsPerStrand > 0xFFFFFFFFull) fail("strandCount * pointsPerStrand exceeds 2^32 - 1");
  if (!(std::isfinite(p.length) && p.length > 0)) fail("length is " + show(p.length) + " (must be finite and > 0)");
  checkIn("lengthVariation", p.lengthVariation, 0.0f, 0.99f);
  checkAtLeast("rootRadius", p.rootRadius, 0.0f);
  checkAtLeast("tipRadius", p.tipRadius, 0.0f);
  if (!(p.rootRadius > 0 || p.tipRadius > 0)) fail("rootRadius and tipRadius are both 0");
  checkFinite("ellipsoidCenter", p.ellipsoidCenter);
  for (int i = 0; i < 3; ++i)
    if (!(std::isfinite(p.ellipsoidRadii[i]) && p.ellipsoidRadii[i] > 0)) fail("ellipsoidRadii must be finite and > 0");
  if (glm::any(glm::isnan(p.regionMin)) || glm::any(glm::isnan(p.regionMax))) fail("the region is NaN");
  if (glm::any(glm::greaterThan(p.regionMin, p.regionMax))) fail("the region's min exceeds its max");
  checkUnit("gravityDirection", p.gravityDirection);
  checkAtLeast("gravity", p.gravity, 0.0f);
  checkIn("stiffness", p.stiffness, 0.0f, 1.0f);
  checkAtLeast("lift", p.lift, 0.0f);
  if (p.hasParting) {
    checkUnit("partingNormal", p.partingNormal);
    if (!std::isfinite(p.partingOffset)) fail("partingOffset is not finite");
    checkAtLeast("partingWidth", p.partingWidth, 0.0f);
  }
  if (p.clumpCount > std::min<uint32_t>(p.strandCount, 4096))
    fail("clumpCount is " + std::to_string(p.clumpCount) + " (must be at most the strand count and 4096)");
  checkAtLeast("clumpRadius", p.clumpRadius, 0.0f);
  checkIn("clumpStrength", p.clumpStrength, 0.0f, 1.0f);
  checkAtLeast("curlRadius", p.curlRadius, 0.0f);
  checkAtLeast("curlFrequency", p.curlFrequency, 0.0f);
  checkAtLeast("waveAmplitude", p.waveAmplitude, 0.0f);
  checkAtLeast("waveFrequency", p.waveFrequency, 0.0f);
  checkAtLeast("frizz", p.frizz, 0.0f);
  if (p.tiePoint) checkFinite("tiePoint", *p.tiePoint);
  checkAtLeast("tieRadius", p.tieRadius, 0.0f);
  if (p.mesh.centre && !std::isfinite(p.mesh.centre->x + p.mesh.centre->y + p.mesh.centre->z))
    fail("the scalp mesh's centre is not finite");
  for (const glm::dvec3& v : p.mesh.positions)
    if (!std::isfinite(v.x + v.y + v.z)) fail("a scalp mesh vertex is not finite");
  for (const glm::uvec3& t : p.mesh.triangles)
    if (std::max({t.x, t.y, t.z}) >= p.mesh.positions.size()) fail("a scalp mesh triangle indexes past its vertices");
}

bool outsideScalp(const GroomParams& p, glm::vec3 point) {
  if (p.mesh.triangles.empty()) {
    const glm::vec3 q = (point - p.ellipsoidCenter) / p.ellipsoidRadii;
    return glm::dot(q, q) > 1.0f;
  }
  const glm::dvec3 centre = meshCentre(p.mesh);
  const glm::dvec3 offset = glm::dvec3(point) - centre;
  const double distance = glm::length(offset);
  if (distance == 0) return false;
  return distance > castFromCentre(p.mesh, centre, offset / distance).farthest;
}

HairModel generateGroom(const GroomParams& p) {
  checkGroomParams(p);
  const Scalp scalp(p);
  const uint32_t n = p.pointsPerStrand;
  HairModel model;
  model.points.resize(std::size_t(p.strandCount) * n);
  model.radii.resize(model.points.size());
  model.strandFirstPoint.resize(std::size_t(p.strandCount) + 1);

  // One strand from its random stream: root, length, centre line, shape.
  auto grow = [&](StrandRandom& random, glm::vec3* points) {
    const Scalp::Root root = sampleRegionRoot(p, scalp, random);
    const float length = p.length * (1.0f + p.lengthVariation * random.symmetric());
    growCentreLine(p, scalp, root, length, random, points);
    addShape(p, length, random, points);
  };

  std::vector<glm::vec3> guides(std::size_t(p.clumpCount) * n);
  for (uint32_t g = 0; g < p.clumpCount; ++g) {
    StrandRandom random(p.seed ^ kGuideStream, g);
    grow(random, &guides[std::size_t(g) * n]);
  }
  const GuideGrid guideGrid(guides, n, p.clumpRadius);
  for (uint32_t s = 0; s < p.strandCount; ++s) {
    const uint32_t first = s * n;
    model.strandFirstPoint[s] = first;
    glm::vec3* points = &model.points[first];
    StrandRandom random(p.seed, s);
    grow(random, points);
    // Towards the nearest guide (by root), linearly from root to tip.
    const glm::vec3* guide = guideGrid.nearest(points[0]);
    for (uint32_t k = 1; k < n; ++k) {
      const float t = float(k) / float(n - 1);
      if (guide) points[k] += p.clumpStrength * t * (guide[k] - points[k]);
      scalp.pushOutside(points[k]);
      model.radii[first + k] = p.rootRadius + (p.tipRadius - p.rootRadius) * t;
    }
    model.radii[first] = p.rootRadius;
  }
  model.strandFirstPoint[p.strandCount] = uint32_t(model.points.size());
  return model;
}

}  // namespace hairvk
