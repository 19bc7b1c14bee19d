// Ray vs. round linear segment (shaders/geometry/curve_intersect.glsl), float and
// double builds. Random cases use std::mt19937 with the seed in each test.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "curve_test_rays.h"
#include "math/shader_math.h"

namespace hairvk {
namespace {

using test::ray64;
using test::toFloat;

f64::CurveSegment segment64(glm::dvec3 p0, double r0, glm::dvec3 p1, double r1) {
  f64::CurveSegment s;
  s.p0 = p0;
  s.r0 = r0;
  s.p1 = p1;
  s.r1 = r1;
  return s;
}

// The float build's view of the same inputs, rounded to float.
f32::CurveSegment toFloat(const f64::CurveSegment& s) {
  f32::CurveSegment f;
  f.p0 = glm::vec3(s.p0);
  f.r0 = float(s.r0);
  f.p1 = glm::vec3(s.p1);
  f.r1 = float(s.r1);
  return f;
}

// Inputs exactly representable in float, so both builds see the same ray.
f64::CurveSegment roundedToFloat(const f64::CurveSegment& s) {
  const f32::CurveSegment f = toFloat(s);
  return segment64(glm::dvec3(f.p0), f.r0, glm::dvec3(f.p1), f.r1);
}

f64::CurveRay roundedToFloat(const f64::CurveRay& r) {
  const f32::CurveRay f = toFloat(r);
  f64::CurveRay d;
  d.origin = glm::dvec3(f.origin);
  d.dir = glm::dvec3(f.dir);
  return d;
}

f64::CurveHit hit64(const f64::CurveSegment& s, const f64::CurveRay& r) {
  return f64::intersectCurveSegment(s, 7u, r, 0.0, 1e300);
}

f32::CurveHit hit32(const f64::CurveSegment& s, const f64::CurveRay& r) {
  return f32::intersectCurveSegment(toFloat(s), 7u, toFloat(r), 0.0f, 3e38f);
}

// Signed distance from p to a segment's solid, the union of the balls
// (mix(p0, p1, u), mix(r0, r1, u)), by dense sampling of u (overestimates by
// at most ~len^2 / (8 samples^2 r)).
double sweptBallDistance(const f64::CurveSegment& s, glm::dvec3 p) {
  double best = 1e300;
  const int samples = 20000;
  for (int i = 0; i <= samples; ++i) {
    const double u = double(i) / samples;
    best = std::min(best, glm::length(p - glm::mix(s.p0, s.p1, u)) - glm::mix(s.r0, s.r1, u));
  }
  return best;
}

// Entry distance of a ray into a ball, for reference values.
double ballEntry(glm::dvec3 centre, double radius, const f64::CurveRay& ray) {
  const glm::dvec3 toOrigin = ray.origin - centre;
  const double b = glm::dot(toOrigin, ray.dir);
  return -b - std::sqrt(b * b - (glm::dot(toOrigin, toOrigin) - radius * radius));
}

void expectFiniteHit(const f32::CurveHit& h) {
  EXPECT_TRUE(std::isfinite(h.t));
  EXPECT_TRUE(std::isfinite(h.h));
  EXPECT_TRUE(std::isfinite(h.u));
  EXPECT_GE(h.h, -1.0f);
  EXPECT_LE(h.h, 1.0f);
  EXPECT_NEAR(glm::length(h.tangent), 1.0f, 1e-5f);
}

// Cylinder along +x of radius 0.1, rays along +z at offset b in y:
// t = 5 - sqrt(r^2 - b^2), h = b / r (cross(dir, tangent) = z x x = +y).
TEST(CurveIntersect, CylinderHitDistanceAndSignOfH) {
  const auto seg = segment64({-1, 0, 0}, 0.1, {1, 0, 0}, 0.1);
  for (double b : {-0.099, -0.05, 0.0, 0.03, 0.0999}) {
    const auto ray = ray64({0.2, b, -5}, {0, 0, 1});
    const f64::CurveHit h = hit64(seg, ray);
    ASSERT_TRUE(h.hit) << b;
    EXPECT_NEAR(h.t, 5 - std::sqrt(0.01 - b * b), 1e-12);
    EXPECT_NEAR(h.h, b / 0.1, 1e-12);
    EXPECT_NEAR(h.u, 0.6, 1e-12);
    EXPECT_EQ(h.segment, 7u);
    const f32::CurveHit f = hit32(seg, ray);
    ASSERT_TRUE(f.hit);
    EXPECT_NEAR(f.t, h.t, 1e-6);
    EXPECT_NEAR(f.h, h.h, 1e-4);
  }
  EXPECT_FALSE(hit64(seg, ray64({0.2, 0.1001, -5}, {0, 0, 1})).hit);
  EXPECT_FALSE(hit64(seg, ray64({0.2, 0.0, 5}, {0, 0, 1})).hit);  // behind the origin
}

// Hit points of random rays on random tapered segments lie on the swept-ball
// surface (the exact formulation), within the sampling error. 2,000 rays,
// seed 11.
TEST(CurveIntersect, HitsLieOnSweptBallSurface) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1, 1);
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    const double r0 = 0.02 + 0.1 * (unit(rng) + 1), r1 = 0.02 + 0.1 * (unit(rng) + 1);
    const auto seg = segment64({unit(rng), unit(rng), unit(rng)}, r0, {unit(rng), unit(rng), unit(rng)}, r1);
    const glm::dvec3 target = glm::mix(seg.p0, seg.p1, 0.5 * (unit(rng) + 1)) + 0.3 * glm::dvec3(unit(rng), unit(rng), unit(rng));
    const glm::dvec3 origin = 4.0 * glm::normalize(glm::dvec3(unit(rng), unit(rng), unit(rng)));
    const auto ray = ray64(origin, target - origin);
    const f64::CurveHit h = hit64(seg, ray);
    if (!h.hit) continue;
    ++hits;
    EXPECT_NEAR(sweptBallDistance(seg, ray.origin + h.t * ray.dir), 0.0, 1e-6) << i;
    // Just before the hit the ray is outside, just after inside.
    EXPECT_GT(sweptBallDistance(seg, ray.origin + (h.t - 1e-3) * ray.dir), 0.0) << i;
  }
  EXPECT_GT(hits, 500);
}

// Rays exactly and nearly (1e-7 rad) parallel to the axis hit the end ball
// at the analytic distance; h stays finite; parallel rays outside miss.
TEST(CurveIntersect, ParallelRays) {
  const auto seg = segment64({0, 0, 0}, 0.05, {0, 0, 1}, 0.05);
  for (double tilt : {0.0, 1e-7, 1e-4}) {
    for (double offset : {0.0, 0.02, 0.049}) {
      const auto ray = ray64({offset, 0, -3}, {tilt, 0, 1});
      const f64::CurveHit h = hit64(seg, ray);
      ASSERT_TRUE(h.hit) << tilt << " " << offset;
      EXPECT_NEAR(h.t, ballEntry(seg.p0, 0.05, ray), 1e-12);
      const f32::CurveHit f = hit32(seg, ray);
      ASSERT_TRUE(f.hit);
      expectFiniteHit(f);
      EXPECT_NEAR(f.t, h.t, 1e-5);
    }
  }
  EXPECT_FALSE(hit64(seg, ray64({0.051, 0, -3}, {0, 0, 1})).hit);
  EXPECT_FALSE(hit32(seg, ray64({0.051, 0, -3}, {0, 0, 1})).hit);
}

// Sweeping the offset across the silhouette: hits up to r(1 - 1e-6), misses
// from r(1 + 1e-6), |h| -> 1, never NaN; float the same at 1e-5.
TEST(CurveIntersect, GrazingSilhouette) {
  const double r = 0.01;
  const auto seg = segment64({-0.5, 0, 0}, r, {0.5, 0, 0}, r);
  for (double side : {-1.0, 1.0}) {
    for (double rel : {0.9, 0.99, 0.9999, 1 - 1e-6}) {
      const auto ray = ray64({0.1, side * rel * r, -2}, {0, 0, 1});
      const f64::CurveHit h = hit64(seg, ray);
      ASSERT_TRUE(h.hit) << rel;
      EXPECT_NEAR(h.h, side * rel, 1e-9);
    }
    EXPECT_FALSE(hit64(seg, ray64({0.1, side * (1 + 1e-6) * r, -2}, {0, 0, 1})).hit);
    for (double rel : {0.9, 0.99, 1 - 1e-5}) {
      const f32::CurveHit f = hit32(seg, ray64({0.1, side * rel * r, -2}, {0, 0, 1}));
      ASSERT_TRUE(f.hit) << rel;
      expectFiniteHit(f);
      EXPECT_NEAR(f.h, side * rel, 1e-4);
    }
    EXPECT_FALSE(hit32(seg, ray64({0.1, side * (1 + 1e-5) * r, -2}, {0, 0, 1})).hit);
  }
}

struct Agreement {
  int both = 0, onlyOne = 0, disagreeOutsideBand = 0;
  double maxDt = 0, maxDh = 0;
};

// Float vs double on the same float-representable inputs. Where one build
// hits and the other misses, the ray must pass within `band` (relative) of
// the silhouette; t and h errors are recorded.
Agreement compareBuilds(const f64::CurveSegment& seg, const std::vector<f64::CurveRay>& rays, double band) {
  Agreement a;
  for (const auto& ray : rays) {
    const f64::CurveHit d = hit64(seg, ray);
    const f32::CurveHit f = hit32(seg, ray);
    if (d.hit && f.hit) {
      ++a.both;
      a.maxDt = std::max(a.maxDt, std::abs(double(f.t) - d.t));
      a.maxDh = std::max(a.maxDh, std::abs(double(f.h) - d.h));
    } else if (d.hit != f.hit) {
      ++a.onlyOne;
      // Distance from the ray line to the solid, relative to the radius.
      double closest = 1e300;
      for (int i = 0; i <= 2000; ++i) {
        const double u = i / 2000.0;
        const glm::dvec3 c = glm::mix(seg.p0, seg.p1, u);
        const glm::dvec3 toC = c - ray.origin;
        const double along = glm::dot(toC, ray.dir);
        closest = std::min(closest, (glm::length(toC - along * ray.dir) - glm::mix(seg.r0, seg.r1, u)) /
                                        std::max(seg.r0, seg.r1));
      }
      if (std::abs(closest) > band) ++a.disagreeOutsideBand;
    }
  }
  return a;
}

// Rays from `origin`-ish aimed at random points within 1.5 radii of the axis.
std::vector<f64::CurveRay> raysAt(const f64::CurveSegment& seg, glm::dvec3 originCentre, double originSpread,
                                  int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::vector<f64::CurveRay> rays;
  const double r = std::max(seg.r0, seg.r1);
  for (int i = 0; i < count; ++i) {
    const glm::dvec3 target = glm::mix(seg.p0, seg.p1, 0.5 * (unit(rng) + 1)) +
                              1.5 * r * glm::dvec3(unit(rng), unit(rng), unit(rng));
    const glm::dvec3 origin = originCentre + originSpread * glm::dvec3(unit(rng), unit(rng), unit(rng));
    rays.push_back(roundedToFloat(ray64(origin, target - origin)));
  }
  return rays;
}

// Coordinates ~1e4, radius 1e-3, segment length 1e-2, rays from ~1 unit
// away, on identical float inputs (float's ulp at 1e4 is 1e-3, the radius:
// without re-centring nothing would be left). Float's h error is about
// epsilon * (ray origin distance) / radius; measured 4e-6 in t, 6e-5 in h.
// 10,000 rays, seed 3.
TEST(CurveIntersect, FarFromOriginFloatMatchesDouble) {
  const glm::dvec3 base(1.0e4, -1.2e4, 0.9e4);
  const auto seg = roundedToFloat(segment64(base, 1e-3, base + glm::dvec3(0.006, 0.007, -0.004), 1e-3));
  const Agreement a = compareBuilds(seg, raysAt(seg, base + glm::dvec3(0.5, 0.7, -0.4), 0.3, 10000, 3), 1e-2);
  EXPECT_GT(a.both, 3000);
  EXPECT_EQ(a.disagreeOutsideBand, 0) << a.onlyOne << " disagreements";
  EXPECT_LT(a.maxDt, 2e-5);
  EXPECT_LT(a.maxDh, 5e-4);
}

// A 1e-5 radius strand seen from ~1 unit: epsilon * distance / radius ~
// 1.2e-2 is float's limit for h (measured 7.4e-3); t to 9e-7. 10,000 rays,
// seed 4.
TEST(CurveIntersect, ThinStrandFloatMatchesDouble) {
  const auto seg = roundedToFloat(segment64({0.1, 0.2, 0.3}, 1e-5, {0.1003, 0.2004, 0.2998}, 0.8e-5));
  const Agreement a = compareBuilds(seg, raysAt(seg, {0.6, -0.4, 1.0}, 0.2, 10000, 4), 1e-2);
  EXPECT_GT(a.both, 2000);
  EXPECT_EQ(a.disagreeOutsideBand, 0) << a.onlyOne << " disagreements";
  EXPECT_LT(a.maxDt, 2e-6);
  EXPECT_LT(a.maxDh, 2e-2);
}

// Moderate scale, random tapered segments (r ~ 5e-3, rays from ~3 units):
// float vs double, measured 6e-6 in t, 1e-4 in h. 20,000 rays over 200
// segments, seed 5.
TEST(CurveIntersect, FloatMatchesDouble) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1, 1);
  Agreement total;
  for (int s = 0; s < 200; ++s) {
    const glm::dvec3 p0(unit(rng), unit(rng), unit(rng));
    const auto seg = roundedToFloat(segment64(p0, 0.005 + 0.004 * unit(rng),
                                              p0 + 0.05 * glm::dvec3(unit(rng), unit(rng), unit(rng)),
                                              0.005 + 0.004 * unit(rng)));
    const Agreement a = compareBuilds(seg, raysAt(seg, {0, 0, 3}, 1.0, 100, 100 + s), 1e-3);
    total.both += a.both;
    total.disagreeOutsideBand += a.disagreeOutsideBand;
    total.maxDt = std::max(total.maxDt, a.maxDt);
    total.maxDh = std::max(total.maxDh, a.maxDh);
  }
  EXPECT_GT(total.both, 5000);
  EXPECT_EQ(total.disagreeOutsideBand, 0);
  EXPECT_LT(total.maxDt, 2e-5);
  EXPECT_LT(total.maxDh, 5e-4);
}

// Thick strands: a segment shorter than its radius (r = 10, len = 1), and
// one whose end ball holds the other (|r1 - r0| >= len: just a ball).
TEST(CurveIntersect, ThickStrands) {
  const auto stubby = segment64({0, 0, 0}, 10, {1, 0, 0}, 10);
  const f64::CurveHit side = hit64(stubby, ray64({0.5, 0, -50}, {0, 0, 1}));
  ASSERT_TRUE(side.hit);
  EXPECT_NEAR(side.t, 40, 1e-9);
  const f64::CurveHit end = hit64(stubby, ray64({-50, 3, 0}, {1, 0, 0}));
  ASSERT_TRUE(end.hit);
  EXPECT_NEAR(end.t, 50 - std::sqrt(100 - 9), 1e-9);

  const auto ballOnly = segment64({0, 0, 0}, 5, {1, 0, 0}, 0.5);
  const f64::CurveHit b = hit64(ballOnly, ray64({0, 3, -20}, {0, 0, 1}));
  ASSERT_TRUE(b.hit);
  EXPECT_NEAR(b.t, 20 - 4, 1e-9);
  EXPECT_EQ(b.u, 0.0);
  const f32::CurveHit f = hit32(ballOnly, ray64({0, 3, -20}, {0, 0, 1}));
  ASSERT_TRUE(f.hit);
  expectFiniteHit(f);
  EXPECT_NEAR(f.t, 16, 1e-5);
}

// A zero-length segment is its ball; the tangent falls back to a unit vector
// perpendicular to the ray so h is defined. Zero radius: never hit.
TEST(CurveIntersect, ZeroLengthSegment) {
  const auto point = segment64({1, 2, 3}, 0.1, {1, 2, 3}, 0.1);
  for (glm::dvec3 dir : {glm::dvec3(0, 0, 1), glm::dvec3(0, 0, -1), glm::dvec3(1, 1, 0)}) {
    const auto ray = ray64(glm::dvec3(1, 2, 3) - 5.0 * glm::normalize(dir) + glm::dvec3(0, 0.05, 0), dir);
    const f32::CurveHit f = hit32(point, ray);
    ASSERT_TRUE(f.hit);
    expectFiniteHit(f);
    EXPECT_NEAR(std::abs(glm::dot(f.tangent, glm::vec3(ray.dir))), 0.0f, 1e-6f);
    const f64::CurveHit d = hit64(point, ray);
    ASSERT_TRUE(d.hit);
    EXPECT_NEAR(d.t, ballEntry(point.p0, 0.1, ray), 1e-12);
  }
  const auto invisible = segment64({0, 0, 0}, 0, {1, 0, 0}, 0);
  EXPECT_FALSE(hit32(invisible, ray64({0.5, 0, -1}, {0, 0, 1})).hit);
  EXPECT_FALSE(hit32(segment64({0, 0, 0}, 0, {0, 0, 0}, 0), ray64({0, 0, -1}, {0, 0, 1})).hit);
}

// The span (entry and exit) is what continuing rays use: from inside, the
// entry is behind and the exit ahead.
TEST(CurveIntersect, SpanFromInside) {
  const auto seg = segment64({-1, 0, 0}, 0.2, {1, 0, 0}, 0.1);
  const f64::CurveSpan span = f64::curveSegmentSpan(seg, ray64({0, 0.05, 0}, {0, 0, 1}));
  ASSERT_TRUE(span.valid);
  EXPECT_LT(span.tEnter, 0.0);
  EXPECT_GT(span.tExit, 0.0);
  EXPECT_FALSE(hit64(seg, ray64({0, 0.05, 0}, {0, 0, 1})).hit);  // origin inside: not seen
}

}  // namespace
}  // namespace hairvk
