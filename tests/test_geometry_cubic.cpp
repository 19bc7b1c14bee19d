// Round cubic curves: conversion of strands (host/geometry/cubic_curves.cpp)
// and ray intersection (shaders/geometry/curve_cubic.glsl), float and double builds.
// Random cases use std::mt19937 with the seed in each test.
#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "curve_test_rays.h"
#include "geometry/cubic_curves.h"
#include "geometry/generators.h"
#include "math/shader_math.h"

namespace hairvk {
namespace {

using test::ray64;
using test::toFloat;

// The flattening the tests use unless they say otherwise: deviation at most
// 1/16 of the radius, at most 64 pieces.
f64::CubicFlattening flattening64(uint32_t maxDepth = 6, double tolerance = 1.0 / 16) {
  f64::CubicFlattening f;
  f.maxDepth = maxDepth;
  f.tolerance = tolerance;
  return f;
}

f32::CubicFlattening toFloat(const f64::CubicFlattening& f) {
  f32::CubicFlattening g;
  g.maxDepth = f.maxDepth;
  g.tolerance = float(f.tolerance);
  return g;
}

f64::CubicCurve curve64(const std::array<glm::dvec4, 4>& control) {
  f64::CubicCurve c;
  for (int i = 0; i < 4; ++i) c.control[i] = control[i];
  return c;
}

f64::CubicCurve toDouble(const f32::CubicCurve& c) {
  f64::CubicCurve d;
  for (int i = 0; i < 4; ++i) d.control[i] = glm::dvec4(c.control[i]);
  return d;
}

f32::CubicCurve toFloat(const f64::CubicCurve& c) {
  f32::CubicCurve f;
  for (int i = 0; i < 4; ++i) f.control[i] = glm::vec4(c.control[i]);
  return f;
}

// Inputs exactly representable in float, so both builds see the same curve.
f64::CubicCurve roundedToFloat(const f64::CubicCurve& c) { return toDouble(toFloat(c)); }

// The float ray's origin; its direction renormalised in double (the
// intersectors take unit directions), which rounds back to the same float.
f64::CurveRay roundedToFloat(const f64::CurveRay& r) {
  const f32::CurveRay f = toFloat(r);
  return ray64(glm::dvec3(f.origin), glm::dvec3(f.dir));
}

glm::dvec3 xyz(glm::dvec4 v) { return glm::dvec3(v.x, v.y, v.z); }
glm::dvec4 at(const f64::CubicCurve& c, double u) { return f64::cubicBlossom(c, u, u, u); }
glm::dvec3 centreAt(const f64::CubicCurve& c, double u) { return xyz(at(c, u)); }

f64::CurveHit hit64(const f64::CubicCurve& c, const f64::CurveRay& r,
                    const f64::CubicFlattening& f = flattening64(), double tMin = 0) {
  return f64::intersectCubicCurve(c, 7u, r, tMin, 1e300, f);
}

f32::CurveHit hit32(const f64::CubicCurve& c, const f64::CurveRay& r,
                    const f64::CubicFlattening& f = flattening64()) {
  return f32::intersectCubicCurve(toFloat(c), 7u, toFloat(r), 0.0f, 3e38f, toFloat(f));
}

// Signed distance from p to the ideal solid, the union of the balls
// (c(u), r(u)), by dense sampling of u (overestimates by ~(step length)^2 / r).
double sweptBallDistance(const f64::CubicCurve& c, glm::dvec3 p, int samples = 20000) {
  double best = 1e300;
  for (int i = 0; i <= samples; ++i) {
    const glm::dvec4 b = at(c, double(i) / samples);
    best = std::min(best, glm::length(p - xyz(b)) - b.w);
  }
  return best;
}

// The curve as `pieces` round linear segments through c(k / pieces), in
// world space: at pieces = 2^depth exactly the solid the intersector
// flattens to; at 256 a fine stand-in for the ideal solid.
std::vector<f64::CurveSegment> polyline(const f64::CubicCurve& c, int pieces) {
  std::vector<f64::CurveSegment> segments;
  for (int k = 0; k < pieces; ++k) {
    const glm::dvec4 a = at(c, double(k) / pieces), b = at(c, double(k + 1) / pieces);
    segments.push_back({xyz(a), a.w, xyz(b), b.w});
  }
  return segments;
}

f64::CurveHit polylineHit(const std::vector<f64::CurveSegment>& segments, const f64::CurveRay& ray) {
  f64::CurveHit best = f64::curveMiss();
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const f64::CurveHit h = f64::intersectCurveSegment(segments[k], uint32_t(k), ray, 0.0, best.t);
    if (h.hit) best = h;
  }
  return best;
}

double flatteningError(const f64::CubicCurve& c, uint32_t depth) {
  return f64::cubicFlatteningBound(c) / std::pow(4.0, depth);
}

// Whether curve parameters a and b lie on either side of a joint between
// pieces of a 2^depth flattening. A ray through a joint ball meets both
// pieces at the same t up to rounding, and the closest hit may name either,
// with u anywhere in the ball's extent (as for linear segments at joints).
bool straddleJoint(double a, double b, uint32_t depth) {
  const double pieces = double(1u << depth);
  return std::ceil(std::min(a, b) * pieces) <= std::floor(std::max(a, b) * pieces);
}

void expectFiniteHit(const f32::CurveHit& h) {
  EXPECT_TRUE(std::isfinite(h.t));
  EXPECT_TRUE(std::isfinite(h.h));
  EXPECT_GE(h.u, 0.0f);
  EXPECT_LE(h.u, 1.0f);
  EXPECT_GE(h.h, -1.0f);
  EXPECT_LE(h.h, 1.0f);
  EXPECT_NEAR(glm::length(h.tangent), 1.0f, 1e-5f);
}

// A gently bent random curve about `base`: control points `size` apart
// with bends up to ~60 degrees, radii in [r, 2 r].
f64::CubicCurve randomCurve(std::mt19937& rng, glm::dvec3 base, double size, double r) {
  std::uniform_real_distribution<double> unit(-1, 1);
  const glm::dvec3 dir = glm::normalize(glm::dvec3(unit(rng), unit(rng), unit(rng)));
  std::array<glm::dvec4, 4> control;
  glm::dvec3 p = base;
  for (int i = 0; i < 4; ++i) {
    control[i] = glm::dvec4(p, r * (1.5 + 0.5 * unit(rng)));
    p += size * glm::normalize(dir + 0.6 * glm::dvec3(unit(rng), unit(rng), unit(rng)));
  }
  return curve64(control);
}

// Rays from about `originCentre` aimed within 1.5 radii of random points of
// the curve.
std::vector<f64::CurveRay> raysAt(const f64::CubicCurve& c, glm::dvec3 originCentre, double originSpread, int count,
                                  unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::vector<f64::CurveRay> rays;
  for (int i = 0; i < count; ++i) {
    const glm::dvec4 b = at(c, 0.5 * (unit(rng) + 1));
    const glm::dvec3 target = xyz(b) + 1.5 * b.w * glm::dvec3(unit(rng), unit(rng), unit(rng));
    const glm::dvec3 origin = originCentre + originSpread * glm::dvec3(unit(rng), unit(rng), unit(rng));
    rays.push_back(roundedToFloat(ray64(origin, target - origin)));
  }
  return rays;
}

// A strand of `points` points on a planar arc (radius 1 about the origin in
// z = 0, `arcDeg` degrees), fibre radius tapering from r to r / 2.
HairModel arcStrand(int points, double arcDeg, double r) {
  HairModel m;
  for (int k = 0; k < points; ++k) {
    const double a = glm::radians(arcDeg) * k / (points - 1);
    m.points.emplace_back(std::cos(a), std::sin(a), 0.0);
    m.radii.push_back(float(r * (1 - 0.5 * k / (points - 1))));
  }
  m.strandFirstPoint = {0, uint32_t(points)};
  return m;
}

std::vector<f64::CubicCurve> curvesOf(const CubicSegmentBuffers& buffers) {
  std::vector<f64::CubicCurve> curves;
  for (std::size_t i = 0; i < buffers.segmentFirstPoint.size(); ++i) {
    curves.push_back(toDouble(cubicCurveAt(buffers, i)));
  }
  return curves;
}

// ---------------------------------------------------------------- conversion

// Catmull-Rom: segment k runs from point k to point k + 1 (exactly), its
// middle is (-P[k-1] + 9 P[k] + 9 P[k+1] - P[k+2]) / 16, consecutive
// segments share the tangent (P[k+1] - P[k-1]) / 2, and the radius is
// linear between the points' radii.
TEST(CubicConversion, CatmullRomInterpolatesThePoints) {
  HairGeneratorParams params;
  params.strandCount = 3;
  params.pointsPerStrand = 9;
  const HairModel model = generateCurlyHair(params);
  const CubicSegmentBuffers buffers = makeCubicSegmentBuffers(model, CurveMode::CatmullRom);
  ASSERT_EQ(buffers.segmentFirstPoint.size(), model.segmentCount());
  ASSERT_EQ(buffers.controlPointRadius.size(), 4 * model.segmentCount());
  const std::vector<f64::CubicCurve> curves = curvesOf(buffers);
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const uint32_t k = buffers.segmentFirstPoint[i];
    EXPECT_EQ(cubicCurveAt(buffers, i).control[0], glm::vec4(model.points[k], model.radii[k]));
    EXPECT_EQ(cubicCurveAt(buffers, i).control[3], glm::vec4(model.points[k + 1], model.radii[k + 1]));
    EXPECT_NEAR(at(curves[i], 0.25).w, 0.75 * model.radii[k] + 0.25 * model.radii[k + 1], 1e-9);
    const bool interior = i + 1 < curves.size() && buffers.segmentFirstPoint[i + 1] == k + 1 &&
                          i > 0 && buffers.segmentFirstPoint[i - 1] + 1 == k;
    if (!interior) continue;
    const glm::dvec3 before(model.points[k - 1]), start(model.points[k]), end(model.points[k + 1]),
        after(model.points[k + 2]);
    const glm::dvec3 middle = (-before + 9.0 * start + 9.0 * end - after) / 16.0;
    EXPECT_LT(glm::length(centreAt(curves[i], 0.5) - middle), 1e-6) << i;
    const glm::dvec3 outgoing = 3.0 * xyz(curves[i].control[3] - curves[i].control[2]);
    const glm::dvec3 incoming = 3.0 * xyz(curves[i + 1].control[1] - curves[i + 1].control[0]);
    EXPECT_LT(glm::length(outgoing - incoming), 1e-6) << i;
    EXPECT_LT(glm::length(incoming - 0.5 * (after - start)), 1e-6) << i;
  }
}

// Evenly spaced collinear points with a linear taper: the B-spline (with the
// reflected end points) is exactly the line, parameterised uniformly, from
// the first point to the last, and its radius is the taper.
TEST(CubicConversion, BSplineReproducesAStraightLine) {
  HairModel m;
  const glm::dvec3 a(0.25, -0.5, 1.0), step(0.125, 0.0625, -0.25);
  for (int k = 0; k < 8; ++k) {
    m.points.emplace_back(a + double(k) * step);
    m.radii.push_back(float(0.01 - 0.001 * k));
  }
  m.strandFirstPoint = {0, 8};
  const std::vector<f64::CubicCurve> curves = curvesOf(makeCubicSegmentBuffers(m, CurveMode::BSpline));
  ASSERT_EQ(curves.size(), 7u);
  for (int k = 0; k < 7; ++k) {
    for (double u : {0.0, 0.2, 0.5, 0.9, 1.0}) {
      EXPECT_LT(glm::length(centreAt(curves[k], u) - (a + (k + u) * step)), 1e-6) << k << " " << u;
      EXPECT_NEAR(at(curves[k], u).w, 0.01 - 0.001 * (k + u), 1e-8) << k << " " << u;
    }
    // Straight: flattening needs no subdivision.
    EXPECT_EQ(f64::cubicCurveDepth(curves[k], flattening64()), 0u);
  }
}

// Uniform cubic B-splines map the samples k^2 and k^3 to x^2 + 1/3 and
// x^3 + x (Schoenberg's operator): points (k, k^2, k^3) give the curve
// (x, x^2 + 1/3, x^3 + x) on every segment away from the strand's ends.
TEST(CubicConversion, BSplineReproducesAKnownCubic) {
  HairModel m;
  const int n = 8;
  for (int k = 0; k < n; ++k) {
    m.points.emplace_back(k, k * k, k * k * k);
    m.radii.push_back(0.1f);
  }
  m.strandFirstPoint = {0, uint32_t(n)};
  const std::vector<f64::CubicCurve> curves = curvesOf(makeCubicSegmentBuffers(m, CurveMode::BSpline));
  for (int k = 1; k + 2 < n; ++k) {
    for (double u : {0.0, 0.3, 0.5, 0.8, 1.0}) {
      const double x = k + u;
      const glm::dvec3 expected(x, x * x + 1.0 / 3, x * x * x + x);
      EXPECT_LT(glm::length(centreAt(curves[k], u) - expected), 1e-6 * glm::length(expected)) << k << " " << u;
    }
  }
  // The reflected end points pin the ends to the strand's end points.
  EXPECT_LT(glm::length(centreAt(curves.front(), 0) - glm::dvec3(m.points.front())), 1e-6);
  EXPECT_LT(glm::length(centreAt(curves.back(), 1) - glm::dvec3(m.points.back())), 1e-4);
}

// Linear mode is the polyline: one piece per curve, and the same hits as the
// linear intersector: t and u to double rounding; the tangent and h to
// float rounding, since the inner control points (at thirds) are stored in
// float and tilt c'(u) off the chord by ~epsilon / (segment length). 2,000
// rays, seed 21.
TEST(CubicConversion, LinearModeMatchesLinearSegments) {
  HairGeneratorParams params;
  params.strandCount = 4;
  params.pointsPerStrand = 6;
  const HairModel model = generateFurBall(params);
  const SegmentBuffers linear = makeSegmentBuffers(model);
  const CubicSegmentBuffers cubic = makeCubicSegmentBuffers(model, CurveMode::Linear);
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> unit(-1, 1);
  int hits = 0;
  for (std::size_t i = 0; i < linear.segmentFirstPoint.size(); ++i) {
    const f64::CubicCurve curve = toDouble(cubicCurveAt(cubic, i));
    EXPECT_EQ(f64::cubicCurveDepth(curve, flattening64(10, 1e-3)), 0u);
    const uint32_t k = linear.segmentFirstPoint[i];
    const f64::CurveSegment seg{glm::dvec3(model.points[k]), model.radii[k], glm::dvec3(model.points[k + 1]),
                                model.radii[k + 1]};
    for (const f64::CurveRay& ray : raysAt(curve, {0, 0, 3}, 1.0, 100, unsigned(rng()))) {
      const f64::CurveHit c = hit64(curve, ray);
      const f64::CurveHit l = f64::intersectCurveSegment(seg, 7u, ray, 0.0, 1e300);
      ASSERT_EQ(c.hit, l.hit);
      if (!c.hit) continue;
      ++hits;
      EXPECT_NEAR(c.t, l.t, 1e-12);
      EXPECT_NEAR(c.u, l.u, 1e-9);
      EXPECT_NEAR(c.h, l.h, 1e-5);
      EXPECT_LT(glm::length(c.tangent - l.tangent), 5e-6);
    }
  }
  EXPECT_GT(hits, 300);
}

// Every ball of the curve (dense u) and so the whole solid lies in the
// segment's box, for both bases on curly and fur-ball strands.
TEST(CubicConversion, CurveLiesInsideItsBounds) {
  HairGeneratorParams params;
  params.strandCount = 20;
  params.pointsPerStrand = 12;
  for (CurveMode mode : {CurveMode::CatmullRom, CurveMode::BSpline}) {
    for (const HairModel& model : {generateCurlyHair(params), generateFurBall(params)}) {
      const CubicSegmentBuffers buffers = makeCubicSegmentBuffers(model, mode);
      ASSERT_EQ(buffers.bounds.size(), model.segmentCount());
      for (std::size_t i = 0; i < buffers.bounds.size(); ++i) {
        const f64::CubicCurve curve = toDouble(cubicCurveAt(buffers, i));
        const glm::dvec3 lo(buffers.bounds[i].lo), hi(buffers.bounds[i].hi);
        for (int s = 0; s <= 1000; ++s) {
          const glm::dvec4 b = at(curve, s / 1000.0);
          ASSERT_GE(b.w, 0.0);
          ASSERT_TRUE(glm::all(glm::lessThanEqual(lo, xyz(b) - b.w)) && glm::all(glm::lessThanEqual(xyz(b) + b.w, hi)))
              << i << " " << s;
        }
      }
    }
  }
}

// -------------------------------------------------------------- intersection

// The solid is exactly the 2^d round linear segments through c(k / 2^d):
// the cubic intersector finds what brute force over those segments finds.
// Closest and any hit agree on whether there is a hit. 200 curves x 100
// rays, seed 31.
TEST(CubicIntersect, MatchesItsFlatteningExactly) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> unit(-1, 1);
  int hits = 0;
  for (int s = 0; s < 200; ++s) {
    const f64::CubicCurve curve = randomCurve(rng, {unit(rng), unit(rng), unit(rng)}, 0.2, 0.02);
    const uint32_t depth = f64::cubicCurveDepth(curve, flattening64());
    ASSERT_GE(depth, 1u);
    const std::vector<f64::CurveSegment> pieces = polyline(curve, 1 << depth);
    for (const f64::CurveRay& ray : raysAt(curve, {0, 0, 4}, 2.0, 100, 100 + s)) {
      const f64::CurveHit c = hit64(curve, ray);
      const f64::CurveHit p = polylineHit(pieces, ray);
      ASSERT_EQ(c.hit, p.hit) << s;
      ASSERT_EQ(f64::cubicCurveAnyHit(curve, ray, 0.0, 1e300, flattening64()), c.hit);
      if (!c.hit) continue;
      ++hits;
      EXPECT_NEAR(c.t, p.t, 1e-12);
      const double pieceU = (p.segment + p.u) / (1 << depth);
      if (!straddleJoint(c.u, pieceU, depth)) {
        EXPECT_NEAR(c.u, pieceU, 1e-9);
      }
      EXPECT_EQ(c.segment, 7u);
      // Nothing in front of the closest hit.
      EXPECT_FALSE(f64::cubicCurveAnyHit(curve, ray, 0.0, c.t * (1 - 1e-9), flattening64()));
    }
  }
  EXPECT_GT(hits, 5000);
}

// Against the ideal solid: hit points lie within sqrt(2) times the
// flattening bound of its surface (Wang's bound, shaders/geometry/curve_cubic.glsl),
// for random rays (measured: up to 0.69 of it); and rays along z onto a planar strand hit within
// sqrt(2) (bound + bound of a 256-segment reference) / sqrt(1 - h^2) of the
// reference's t (x2 for the surface's curvature), |h| < 0.8. Seeds 41, 42.
TEST(CubicIntersect, MatchesTheIdealCurveWithinTheFlatteningBound) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> unit(-1, 1);
  int hits = 0;
  double worstRelative = 0;
  for (int s = 0; s < 40; ++s) {
    const f64::CubicCurve curve = randomCurve(rng, {unit(rng), unit(rng), unit(rng)}, 0.2, 0.02);
    const double bound = std::sqrt(2.0) * flatteningError(curve, f64::cubicCurveDepth(curve, flattening64()));
    for (const f64::CurveRay& ray : raysAt(curve, {0, 0, 4}, 2.0, 50, 200 + s)) {
      const f64::CurveHit c = hit64(curve, ray);
      if (!c.hit) continue;
      ++hits;
      const double d = sweptBallDistance(curve, ray.origin + c.t * ray.dir);
      worstRelative = std::max(worstRelative, std::abs(d) / bound);
      EXPECT_LE(std::abs(d), bound + 1e-8) << s;
    }
  }
  EXPECT_GT(hits, 800);
  RecordProperty("worst_distance_over_bound", std::to_string(worstRelative));

  std::mt19937 rng2(42);
  for (CurveMode mode : {CurveMode::CatmullRom, CurveMode::BSpline}) {
    const std::vector<f64::CubicCurve> curves = curvesOf(makeCubicSegmentBuffers(arcStrand(5, 150, 0.03), mode));
    int compared = 0;
    for (const f64::CubicCurve& curve : curves) {
      const double bound =
          std::sqrt(2.0) * (flatteningError(curve, f64::cubicCurveDepth(curve, flattening64())) +
                            flatteningError(curve, 8));
      const std::vector<f64::CurveSegment> fine = polyline(curve, 256);
      for (int i = 0; i < 200; ++i) {
        const glm::dvec4 b = at(curve, std::uniform_real_distribution<double>(0, 1)(rng2));
        const glm::dvec3 target = xyz(b) + 1.2 * b.w * glm::dvec3(unit(rng2), unit(rng2), 0);
        const f64::CurveRay ray = ray64(target - glm::dvec3(0, 0, 2), {0, 0, 1});
        const f64::CurveHit c = hit64(curve, ray);
        const f64::CurveHit ref = polylineHit(fine, ray);
        if (c.hit != ref.hit) {
          // Only within the bound of the silhouette.
          EXPECT_LE(std::abs(sweptBallDistance(curve, glm::dvec3(target.x, target.y, 0))), bound + 1e-8);
          continue;
        }
        if (!c.hit || std::abs(ref.h) > 0.8) continue;
        ++compared;
        EXPECT_LE(std::abs(c.t - ref.t), 2 * bound / std::sqrt(1 - ref.h * ref.h)) << i;
      }
    }
    EXPECT_GT(compared, 300);
  }
}

// The hit's u, tangent and h describe the curve at the hit: c(u) is within
// the radius (plus the bound) of the hit point, the tangent is c'(u), and h
// is the offset from c(u) across the fibre. Straight curves (exact) give the
// linear intersector's h for rays along z: h = b / r. Seed 51.
TEST(CubicIntersect, HitFrameFollowsTheCurve) {
  const f64::CubicCurve straight = curve64({glm::dvec4(-1, 0, 0, 0.1), glm::dvec4(-1.0 / 3, 0, 0, 0.1),
                                            glm::dvec4(1.0 / 3, 0, 0, 0.1), glm::dvec4(1, 0, 0, 0.1)});
  for (double b : {-0.099, -0.05, 0.0, 0.03, 0.0999}) {
    const f64::CurveHit h = hit64(straight, ray64({0.2, b, -5}, {0, 0, 1}));
    ASSERT_TRUE(h.hit) << b;
    EXPECT_NEAR(h.t, 5 - std::sqrt(0.01 - b * b), 1e-12);
    EXPECT_NEAR(h.h, b / 0.1, 1e-12);
    EXPECT_NEAR(h.u, 0.6, 1e-12);
    EXPECT_LT(glm::length(h.tangent - glm::dvec3(1, 0, 0)), 1e-12);
    const f32::CurveHit f = hit32(straight, ray64({0.2, b, -5}, {0, 0, 1}));
    ASSERT_TRUE(f.hit);
    EXPECT_NEAR(f.t, h.t, 1e-6);
    EXPECT_NEAR(f.h, h.h, 1e-4);
  }

  std::mt19937 rng(51);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (int s = 0; s < 50; ++s) {
    const f64::CubicCurve curve = randomCurve(rng, {0, 0, 0}, 0.2, 0.02);
    const double bound = std::sqrt(2.0) * flatteningError(curve, f64::cubicCurveDepth(curve, flattening64()));
    for (const f64::CurveRay& ray : raysAt(curve, {0, 0, 4}, 2.0, 40, 300 + s)) {
      const f64::CurveHit h = hit64(curve, ray);
      if (!h.hit) continue;
      const glm::dvec4 b = at(curve, h.u);
      const glm::dvec3 p = ray.origin + h.t * ray.dir;
      EXPECT_LE(glm::length(p - xyz(b)), b.w + bound + 1e-9);
      const glm::dvec3 derivative = xyz(f64::cubicBlossom(curve, h.u, h.u, 1) - f64::cubicBlossom(curve, h.u, h.u, 0));
      EXPECT_LT(glm::length(h.tangent - glm::normalize(derivative)), 1e-9);
      const glm::dvec3 across = glm::normalize(glm::cross(ray.dir, h.tangent));
      const double expectedH = glm::clamp(glm::dot(ray.origin - xyz(b), across) / b.w, -1.0, 1.0);
      EXPECT_NEAR(h.h, expectedH, 1e-9);
    }
  }
}

// ---------------------------------------------------------------- robustness

// Rays exactly and nearly (1e-7 rad) parallel to a straight curve hit its
// end ball at the analytic distance; along a bent curve's end tangent, the
// end ball too. Parallel rays just outside miss. Float stays finite.
TEST(CubicIntersect, ParallelRays) {
  const f64::CubicCurve straight = curve64({glm::dvec4(0, 0, 0, 0.05), glm::dvec4(0, 0, 1.0 / 3, 0.05),
                                            glm::dvec4(0, 0, 2.0 / 3, 0.05), glm::dvec4(0, 0, 1, 0.05)});
  const f64::CubicFlattening deep = flattening64(8, 0);  // the worst case: 2^9 - 1 nodes
  for (const f64::CubicFlattening& f : {flattening64(), deep}) {
    for (double tilt : {0.0, 1e-7, 1e-4}) {
      for (double offset : {0.0, 0.02, 0.049}) {
        const f64::CurveRay ray = ray64({offset, 0, -3}, {tilt, 0, 1});
        const f64::CurveHit h = hit64(straight, ray, f);
        ASSERT_TRUE(h.hit) << tilt << " " << offset;
        const glm::dvec3 toOrigin = ray.origin;
        const double b = glm::dot(toOrigin, ray.dir);
        EXPECT_NEAR(h.t, -b - std::sqrt(b * b - (glm::dot(toOrigin, toOrigin) - 0.0025)), 1e-12);
        const f32::CurveHit fh = hit32(straight, ray, f);
        ASSERT_TRUE(fh.hit);
        expectFiniteHit(fh);
        EXPECT_NEAR(fh.t, h.t, 1e-5);
      }
    }
    EXPECT_FALSE(hit64(straight, ray64({0.051, 0, -3}, {0, 0, 1}), f).hit);
    EXPECT_FALSE(hit32(straight, ray64({0.051, 0, -3}, {0, 0, 1}), f).hit);
  }

  const f64::CubicCurve bent = curve64({glm::dvec4(0, 0, 0, 0.02), glm::dvec4(0.3, 0, 0, 0.02),
                                        glm::dvec4(0.6, 0.2, 0, 0.02), glm::dvec4(0.8, 0.5, 0, 0.02)});
  const f64::CurveHit h = hit64(bent, ray64({-2, 0, 0}, {1, 0, 0}));
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.t, 2 - 0.02, 1e-12);
  EXPECT_EQ(h.u, 0.0);
  expectFiniteHit(hit32(bent, ray64({-2, 0, 0}, {1, 0, 0})));
  // From the other end, back along the end tangent.
  const glm::dvec3 endTangent = glm::normalize(glm::dvec3(0.2, 0.3, 0));
  const f64::CurveHit back = hit64(bent, ray64(glm::dvec3(0.8, 0.5, 0) + 2.0 * endTangent, -endTangent));
  ASSERT_TRUE(back.hit);
  EXPECT_NEAR(back.t, 2 - 0.02, 1e-12);
  EXPECT_EQ(back.u, 1.0);
}

// Sweeping the offset across a straight curve's silhouette: hits up to
// r (1 - 1e-6), misses from r (1 + 1e-6), |h| -> 1. On a bent planar curve
// the silhouette moves by at most the flattening bound: rays inside
// 1 - bound / r hit with h -> the offset's sign, rays beyond 1 + bound / r
// miss; h never leaves [-1, 1]. Float the same at 1e-5.
TEST(CubicIntersect, GrazingSilhouette) {
  const double r = 0.01;
  const f64::CubicCurve straight = curve64({glm::dvec4(-0.5, 0, 0, r), glm::dvec4(-0.5 / 3, 0, 0, r),
                                            glm::dvec4(0.5 / 3, 0, 0, r), glm::dvec4(0.5, 0, 0, r)});
  for (double side : {-1.0, 1.0}) {
    for (double rel : {0.9, 0.99, 0.9999, 1 - 1e-6}) {
      const f64::CurveHit h = hit64(straight, ray64({0.1, side * rel * r, -2}, {0, 0, 1}));
      ASSERT_TRUE(h.hit) << rel;
      EXPECT_NEAR(h.h, side * rel, 1e-9);
    }
    EXPECT_FALSE(hit64(straight, ray64({0.1, side * (1 + 1e-6) * r, -2}, {0, 0, 1})).hit);
    for (double rel : {0.9, 0.99, 1 - 1e-5}) {
      const f32::CurveHit f = hit32(straight, ray64({0.1, side * rel * r, -2}, {0, 0, 1}));
      ASSERT_TRUE(f.hit) << rel;
      expectFiniteHit(f);
      EXPECT_NEAR(f.h, side * rel, 1e-4);
    }
    EXPECT_FALSE(hit32(straight, ray64({0.1, side * (1 + 1e-5) * r, -2}, {0, 0, 1})).hit);
  }

  // Close to a quarter circle of radius 0.5 in z = 0; rays along +z.
  const f64::CubicCurve bent = curve64({glm::dvec4(0.5, 0, 0, r), glm::dvec4(0.5, 0.276, 0, r),
                                        glm::dvec4(0.276, 0.5, 0, r), glm::dvec4(0, 0.5, 0, r)});
  const double slack = std::sqrt(2.0) * flatteningError(bent, f64::cubicCurveDepth(bent, flattening64())) / r;
  ASSERT_LT(slack, 0.1);
  for (double u : {0.1, 0.37, 0.5, 0.82}) {
    const glm::dvec3 c = centreAt(bent, u);
    const glm::dvec3 d = xyz(f64::cubicBlossom(bent, u, u, 1) - f64::cubicBlossom(bent, u, u, 0));
    const glm::dvec3 left = glm::normalize(glm::dvec3(-d.y, d.x, 0));  // cross(+z, tangent)
    for (double side : {-1.0, 1.0}) {
      for (double rel : {0.5, 0.9, 1 - slack - 1e-6}) {
        const f64::CurveHit h = hit64(bent, ray64(c + side * rel * r * left - glm::dvec3(0, 0, 2), {0, 0, 1}));
        ASSERT_TRUE(h.hit) << u << " " << rel;
        EXPECT_NEAR(h.h, side * rel, slack + 1e-6) << u << " " << rel;
        const f32::CurveHit f = hit32(bent, ray64(c + side * rel * r * left - glm::dvec3(0, 0, 2), {0, 0, 1}));
        ASSERT_TRUE(f.hit);
        expectFiniteHit(f);
      }
      EXPECT_FALSE(hit64(bent, ray64(c + side * (1 + slack + 1e-6) * r * left - glm::dvec3(0, 0, 2), {0, 0, 1})).hit);
    }
  }
}

struct Agreement {
  int both = 0, jointTies = 0, onlyOne = 0, disagreeOutsideBand = 0;
  double maxDt = 0, maxDh = 0, maxDu = 0;

  void add(const Agreement& a) {
    both += a.both;
    jointTies += a.jointTies;
    onlyOne += a.onlyOne;
    disagreeOutsideBand += a.disagreeOutsideBand;
    maxDt = std::max(maxDt, a.maxDt);
    maxDh = std::max(maxDh, a.maxDh);
    maxDu = std::max(maxDu, a.maxDu);
  }
};

// Float vs double on the same float-representable inputs. Where one build
// hits and the other misses, the ray must pass within `band` (relative to
// the radius) of the silhouette of the flattened solid. Hits on either side
// of a joint (straddleJoint) are counted as ties, their u and h not compared.
Agreement compareBuilds(const f64::CubicCurve& curve, const std::vector<f64::CurveRay>& rays, double band) {
  Agreement a;
  const uint32_t depth = f64::cubicCurveDepth(curve, flattening64());
  EXPECT_EQ(f32::cubicCurveDepth(toFloat(curve), toFloat(flattening64())), depth);
  const std::vector<f64::CurveSegment> pieces = polyline(curve, 1 << depth);
  const double r = f64::cubicMaxRadius(curve);
  for (const f64::CurveRay& ray : rays) {
    const f64::CurveHit d = hit64(curve, ray);
    const f32::CurveHit f = hit32(curve, ray);
    if (d.hit && f.hit) {
      ++a.both;
      a.maxDt = std::max(a.maxDt, std::abs(double(f.t) - d.t));
      if (straddleJoint(f.u, d.u, depth) && std::abs(double(f.u) - d.u) > 1e-6) {
        ++a.jointTies;
        continue;
      }
      a.maxDh = std::max(a.maxDh, std::abs(double(f.h) - d.h));
      a.maxDu = std::max(a.maxDu, std::abs(double(f.u) - d.u));
    } else if (d.hit != f.hit) {
      ++a.onlyOne;
      double closest = 1e300;
      for (const f64::CurveSegment& piece : pieces) {
        for (int i = 0; i <= 200; ++i) {
          const double s = i / 200.0;
          const glm::dvec3 toC = glm::mix(piece.p0, piece.p1, s) - ray.origin;
          const double lineDistance = glm::length(toC - glm::dot(toC, ray.dir) * ray.dir);
          closest = std::min(closest, lineDistance - glm::mix(piece.r0, piece.r1, s));
        }
      }
      if (std::abs(closest) / r > band) ++a.disagreeOutsideBand;
    }
  }
  return a;
}

// Moderate scale (r ~ 0.01, curves ~0.3, rays from ~4 units): measured
// 4e-6 in t, 8e-5 in h, 1e-5 in u; 4 joint ties in 7,000 hits. 10,000
// rays over 100 curves, seed 61.
TEST(CubicIntersect, FloatMatchesDouble) {
  std::mt19937 rng(61);
  std::uniform_real_distribution<double> unit(-1, 1);
  Agreement total;
  for (int s = 0; s < 100; ++s) {
    const f64::CubicCurve curve = roundedToFloat(randomCurve(rng, {unit(rng), unit(rng), unit(rng)}, 0.1, 0.01));
    total.add(compareBuilds(curve, raysAt(curve, {0, 0, 4}, 1.0, 100, 400 + s), 1e-3));
  }
  EXPECT_GT(total.both, 3000);
  EXPECT_EQ(total.disagreeOutsideBand, 0);
  EXPECT_LT(total.jointTies, total.both / 100);
  EXPECT_LT(total.maxDt, 1e-5);
  EXPECT_LT(total.maxDh, 3e-4);
  EXPECT_LT(total.maxDu, 5e-5);
}

// Coordinates ~1e4, radius 1e-3, curve ~2e-2 long, rays from ~1 unit away
// (float's ulp at 1e4 is 1e-3, the radius: the ray frame keeps it
// working): measured 3e-6 in t, 1.5e-4 in h, 1.6e-4 in u; no disagreement
// on hit or miss. 10,000 rays over 20 curves, seed 62.
TEST(CubicIntersect, FarFromOriginFloatMatchesDouble) {
  std::mt19937 rng(62);
  const glm::dvec3 base(1.0e4, -1.2e4, 0.9e4);
  Agreement total;
  for (int s = 0; s < 20; ++s) {
    const f64::CubicCurve curve = roundedToFloat(randomCurve(rng, base, 0.007, 1e-3));
    total.add(compareBuilds(curve, raysAt(curve, base + glm::dvec3(0.5, 0.7, -0.4), 0.3, 500, 500 + s), 1e-2));
  }
  EXPECT_GT(total.both, 2000);
  EXPECT_EQ(total.disagreeOutsideBand, 0);
  EXPECT_LT(total.jointTies, total.both / 100);
  EXPECT_LT(total.maxDt, 1e-5);
  EXPECT_LT(total.maxDh, 5e-4);
  EXPECT_LT(total.maxDu, 5e-4);
}

// A 1e-5 radius curve seen from ~1 unit: float's h is good to about
// epsilon * distance / radius ~ 1e-2, as for linear segments (measured
// 1.4e-2; t 2.1e-6, u 1.4e-3). Pieces are about as long as the radius, so
// joint ties are common (2%). 10,000 rays over 20 curves, seed 63.
TEST(CubicIntersect, ThinStrandFloatMatchesDouble) {
  std::mt19937 rng(63);
  Agreement total;
  for (int s = 0; s < 20; ++s) {
    const f64::CubicCurve curve = roundedToFloat(randomCurve(rng, {0.1, 0.2, 0.3}, 2e-4, 1e-5));
    total.add(compareBuilds(curve, raysAt(curve, {0.6, -0.4, 1.0}, 0.2, 500, 600 + s), 2e-2));
  }
  EXPECT_GT(total.both, 2000);
  EXPECT_EQ(total.disagreeOutsideBand, 0);
  EXPECT_LT(total.jointTies, total.both / 20);
  EXPECT_LT(total.maxDt, 5e-6);
  EXPECT_LT(total.maxDh, 3e-2);
  EXPECT_LT(total.maxDu, 5e-3);
}

// Thick curves: radius 0.3 and 10 on a curve ~0.6 long (wider than its
// bend): hit points lie within the flattening bound of the ideal surface,
// and float agrees with double. Seed 64.
TEST(CubicIntersect, ThickStrands) {
  std::mt19937 rng(64);
  for (double r : {0.3, 10.0}) {
    const f64::CubicCurve curve = roundedToFloat(randomCurve(rng, {0, 0, 0}, 0.2, r));
    const double bound = std::sqrt(2.0) * flatteningError(curve, f64::cubicCurveDepth(curve, flattening64()));
    int hits = 0;
    for (const f64::CurveRay& ray : raysAt(curve, {0, 0, 20 * r + 2}, 5.0, 300, 700)) {
      const f64::CurveHit d = hit64(curve, ray);
      if (!d.hit) continue;
      ++hits;
      EXPECT_LE(std::abs(sweptBallDistance(curve, ray.origin + d.t * ray.dir, 4000)), bound + 1e-6 * r) << r;
      const f32::CurveHit f = hit32(curve, ray);
      ASSERT_TRUE(f.hit);
      expectFiniteHit(f);
      EXPECT_NEAR(f.t, d.t, 1e-5 * (20 * r + 2));
    }
    EXPECT_GT(hits, 100) << r;
  }
}

// A zero-length curve is its ball; zero radius is never hit.
TEST(CubicIntersect, DegenerateCurves) {
  const f64::CubicCurve point = curve64({glm::dvec4(1, 2, 3, 0.1), glm::dvec4(1, 2, 3, 0.1), glm::dvec4(1, 2, 3, 0.1),
                                         glm::dvec4(1, 2, 3, 0.1)});
  const f64::CurveRay ray = ray64({1, 2.05, -2}, {0, 0, 1});
  const f64::CurveHit h = hit64(point, ray);
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.t, 5 - std::sqrt(0.01 - 0.0025), 1e-12);
  const f32::CurveHit f = hit32(point, ray);
  ASSERT_TRUE(f.hit);
  expectFiniteHit(f);
  EXPECT_NEAR(glm::dot(f.tangent, glm::vec3(0, 0, 1)), 0.0f, 1e-6f);
  const f64::CubicCurve invisible = curve64(
      {glm::dvec4(0, 0, 0, 0), glm::dvec4(0.3, 0, 0, 0), glm::dvec4(0.6, 0.1, 0, 0), glm::dvec4(1, 0, 0, 0)});
  EXPECT_FALSE(hit32(invisible, ray64({0.5, 0, -1}, {0, 0, 1})).hit);
}

// --------------------------------------------------- joints, continuing rays

// Closest hit over a strand's curves (what a traversal returns).
f64::CurveHit strandHit(const std::vector<f64::CubicCurve>& strand, const f64::CurveRay& ray, double tMin) {
  f64::CurveHit best = f64::curveMiss();
  for (std::size_t i = 0; i < strand.size(); ++i) {
    const f64::CurveHit h = f64::intersectCubicCurve(strand[i], uint32_t(i), ray, tMin, best.t, flattening64());
    if (h.hit) best = h;
  }
  return best;
}

// Where a ray continuing from `hit` leaves the strand: the curve's own run
// of pieces, then on into the neighbouring curves while they extend it
// (bvhCubicStrandExit, the walk curve_cubic.glsl's "Continuing rays"
// describes), over the strand's curves as float records (they are
// float-exact) with the tests' flattening.
double strandExit(const std::vector<f64::CubicCurve>& strand, const f64::CurveRay& ray, const f64::CurveHit& hit) {
  std::vector<glm::vec4> records;
  std::vector<uint32_t> firstPoints;
  for (std::size_t i = 0; i < strand.size(); ++i) {
    for (const glm::dvec4& c : strand[i].control) records.emplace_back(c);
    firstPoints.push_back(uint32_t(i));
  }
  const BvhView view{0,       uint32_t(strand.size()),   nullptr, records.data(), firstPoints.data(), f64::BVH_CURVE_CUBIC,
                     flattening64().maxDepth, float(flattening64().tolerance)};
  return f64::bvhCubicStrandExit(view, ray, 0.0, hit.segment, hit.u);
}

// Rays from all sides (within 45 degrees of the strand's plane normal)
// through the joints of a bent strand, at up to 0.9 radii from the joint's
// centre: each enters the strand (no cracks), and a ray continuing through
// the fibre from its hit, starting at the strand exit, hits nothing more
// (the strand is entered exactly once). Without the exit, inner surfaces
// where pieces and curves overlap would be hit (acne). Seed 71.
TEST(CubicIntersect, JointsHitExactlyOnce) {
  std::mt19937 rng(71);
  std::uniform_real_distribution<double> unit(-1, 1);
  int naiveAcne = 0;
  for (CurveMode mode : {CurveMode::CatmullRom, CurveMode::BSpline}) {
    const CubicSegmentBuffers buffers = makeCubicSegmentBuffers(arcStrand(7, 120, 0.02), mode);
    const std::vector<f64::CubicCurve> strand = curvesOf(buffers);
    for (std::size_t joint = 0; joint + 1 < strand.size(); ++joint) {
      ASSERT_EQ(buffers.controlPointRadius[4 * joint + 3], buffers.controlPointRadius[4 * joint + 4]);
      const glm::dvec4 centre = strand[joint].control[3];
      for (int i = 0; i < 200; ++i) {
        glm::dvec3 dir;
        do {
          dir = glm::normalize(glm::dvec3(unit(rng), unit(rng), unit(rng)));
        } while (std::abs(dir.z) < std::sqrt(0.5));
        glm::dvec3 offset(unit(rng), unit(rng), unit(rng));
        offset = 0.9 * centre.w * (offset - glm::dot(offset, dir) * dir) /
                 std::max(1.0, glm::length(offset - glm::dot(offset, dir) * dir));
        const f64::CurveRay ray = ray64(xyz(centre) + offset - dir, dir);
        const f64::CurveHit first = strandHit(strand, ray, 0.0);
        ASSERT_TRUE(first.hit) << int(mode) << " joint " << joint << " ray " << i;
        const f64::CurveRay onward = ray64(ray.origin + first.t * ray.dir, ray.dir);
        if (strandHit(strand, onward, 0.0).hit) ++naiveAcne;
        const f64::CurveHit again = strandHit(strand, onward, strandExit(strand, onward, first));
        EXPECT_FALSE(again.hit) << int(mode) << " joint " << joint << " ray " << i << " t " << again.t;
      }
    }
  }
  EXPECT_GT(naiveAcne, 100);
}

// Whether the ray is inside the solid of a piece of the 2^depth flattening
// at t: a hit at t is acne (an inner surface) if the ray is already inside
// just before it.
bool insideFlattening(const f64::CubicCurve& curve, uint32_t depth, const f64::CurveRay& ray, double t) {
  for (const f64::CurveSegment& piece : polyline(curve, 1 << depth)) {
    const f64::CurveSpan span = f64::curveSegmentSpan(piece, ray);
    if (span.valid && span.tEnter < t && t < span.tExit) return true;
  }
  return false;
}

// Rays leaving hits on random bent curves, reflected (random outward
// directions) and transmitted (straight on), from the curve's exit: every
// hit is an entry into the solid, never an inner surface where pieces
// overlap (acne). Hits that are entries remain legitimate: a grazing
// reflected ray near the inside of a bend meets the neighbouring piece.
// Without the exit, continuing rays hit inner surfaces. Float the same from
// its own hit points. Seed 72.
TEST(CubicIntersect, ContinuingRaysHaveNoAcne) {
  std::mt19937 rng(72);
  std::uniform_real_distribution<double> unit(-1, 1);
  const f32::CubicFlattening flattening32 = toFloat(flattening64());
  int continued = 0, naiveAcne = 0;
  for (int s = 0; s < 100; ++s) {
    const f64::CubicCurve curve = roundedToFloat(randomCurve(rng, {0, 0, 0}, 0.2, 0.01));
    const uint32_t depth = f64::cubicCurveDepth(curve, flattening64());
    const std::vector<f64::CubicCurve> strand{curve};
    const double r = f64::cubicMaxRadius(curve);
    for (const f64::CurveRay& ray : raysAt(curve, {0, 0, 3}, 1.0, 30, 800 + s)) {
      const f64::CurveHit first = strandHit(strand, ray, 0.0);
      if (!first.hit) continue;
      const glm::dvec3 p = ray.origin + first.t * ray.dir;
      const glm::dvec3 normal = glm::normalize(p - centreAt(curve, first.u));
      glm::dvec3 reflected(unit(rng), unit(rng), unit(rng));
      if (glm::dot(reflected, normal) < 0) reflected = -reflected;
      for (const glm::dvec3& dir : {ray.dir, reflected}) {
        const f64::CurveRay onward = ray64(p, dir);
        ++continued;
        const f64::CurveHit naive = strandHit(strand, onward, 0.0);
        if (naive.hit && insideFlattening(curve, depth, onward, naive.t - 1e-9 * r)) ++naiveAcne;
        const f64::CurveHit again = strandHit(strand, onward, strandExit(strand, onward, first));
        EXPECT_FALSE(again.hit && insideFlattening(curve, depth, onward, again.t - 1e-9 * r)) << s << " t " << again.t;

        const f32::CubicCurve curve32 = toFloat(curve);
        const f32::CurveRay ray32 = toFloat(ray);
        const f32::CurveHit first32 = f32::intersectCubicCurve(curve32, 0u, ray32, 0.0f, 3e38f, flattening32);
        if (!first32.hit) continue;
        f32::CurveRay onward32 = toFloat(onward);
        onward32.origin = ray32.origin + first32.t * ray32.dir;
        const float exit32 = f32::cubicCurveExit(curve32, onward32, 0.0f, first32.u, true, flattening32);
        const f32::CurveHit again32 = f32::intersectCubicCurve(curve32, 0u, onward32, exit32, 3e38f, flattening32);
        f64::CurveRay onward32AsDouble = ray64(glm::dvec3(onward32.origin), glm::dvec3(onward32.dir));
        EXPECT_FALSE(again32.hit && insideFlattening(curve, depth, onward32AsDouble, again32.t - 1e-3 * r))
            << s << " t " << again32.t;
      }
    }
  }
  EXPECT_GT(continued, 2000);
  EXPECT_GT(naiveAcne, 100);
}

}  // namespace
}  // namespace hairvk
