// Embree (host/geometry/embree_trace.h) and this project's traversal see the
// same solids, so the rays/s that `hairvk bench trace` puts side by side are
// for the same work. Compared on the CPU traversal, which runs the same
// shared GLSL as the device (test_geometry_gpu checks they agree), on a small
// the peers' fur ball (20k strands, radii 0.003 -> 0.0015), camera rays framing it
// and one random bounce from each hit, both curve modes.
//
// Tolerances, from the geometry:
// - Hit or miss may differ only for rays that graze a silhouette, where the
//   two surfaces part by rounding (linear) or by the flattening (cubic): at
//   most 1% of the rays (measured: 0 of 25600 camera rays and 10 of 5772
//   bounces linear; 15 and 38 cubic).
// - t, where both hit: the hit points lie on two surfaces at most d apart
//   along the normal, and t moves by d / sin(a) at incidence a; we bound it
//   for a > 10 degrees. Linear: both are the convex hull of the end balls
//   up to Embree's cone taking the radius linear along the axis (ours, the
//   tangent cone: r (dr / L)^2 / 2 apart, under 1e-8 here), so d is float
//   rounding at distance ~4 (ulp 5e-7): d = 1e-5; 1% of common hits may
//   exceed it (grazing bounces; measured 0.7%). Cubic: d = sqrt(2) x
//   tolerance x r, the flattening bound (curve_cubic.glsl; 0.0625 x 0.003 x
//   1.42 = 2.7e-4, so t within 1.5e-3), with 4% allowed beyond (measured
//   2.4% camera, 2.5% bounces, nearly all by more than 0.02, i.e. another
//   fibre): Embree sweeps a circle normal to the Bezier curve, so its
//   strands end flat and its joints have no ball, where the flattening
//   keeps ours; rays at tips and bends then meet a different fibre.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "geometry/cubic_curves.h"
#include "geometry/embree_trace.h"
#include "geometry/generators.h"
#include "geometry/lbvh.h"
#include "geometry/trace.h"

namespace hairvk {
namespace {

struct Agreement {
  size_t rays = 0;
  size_t hitMissDisagree = 0;
  size_t bothHit = 0;
  size_t tBeyondTolerance = 0;
};

Agreement compare(const std::vector<TraceHit>& ours, const std::vector<TraceHit>& embree, float tTolerance) {
  Agreement a;
  a.rays = ours.size();
  for (size_t i = 0; i < ours.size(); ++i) {
    if (ours[i].hit() != embree[i].hit()) ++a.hitMissDisagree;
    if (!(ours[i].hit() && embree[i].hit())) continue;
    ++a.bothHit;
    if (std::abs(ours[i].t - embree[i].t) > tTolerance) ++a.tBeyondTolerance;
  }
  return a;
}

void expectAgreement(const Agreement& a, double tShareBeyond, const char* what) {
  SCOPED_TRACE(what);
  std::printf("%s: %zu rays, hit/miss differ for %zu, both hit %zu, t beyond tolerance for %zu\n", what, a.rays,
              a.hitMissDisagree, a.bothHit, a.tBeyondTolerance);
  ASSERT_GT(a.bothHit, a.rays / 10) << "too few hits to compare";
  EXPECT_LE(double(a.hitMissDisagree), 0.01 * double(a.rays)) << a.hitMissDisagree << " of " << a.rays;
  EXPECT_LE(double(a.tBeyondTolerance), tShareBeyond * double(a.bothHit)) << a.tBeyondTolerance << " of " << a.bothHit;
}

class EmbreeAgreement : public testing::TestWithParam<CurveMode> {};

TEST_P(EmbreeAgreement, SameHitsAndDistancesAsOurTraversal) {
  const HairGeneratorParams params = peerFurBallParams();
  const HairCurves curves = makeHairCurves(generateFurBall(params), GetParam());
  const CurveFlattening flattening;
  const BvhView shape = curveView(curves, flattening);
  const Bvh bvh = buildLbvh(shape);
  const BvhView view = makeBvhView(bvh, shape);
  const EmbreeCurves embree(curves);

  const bool linear = GetParam() == CurveMode::Linear;
  const float surfaceGap = linear ? 1e-5f : std::sqrt(2.0f) * flattening.tolerance * params.rootRadius;
  const float tTolerance = surfaceGap / std::sin(glm::radians(10.0f));
  const double tShareBeyond = linear ? 0.01 : 0.04;

  const BoundingSphere sphere = boundingSphere(curves);
  const std::vector<TraceRay> camera = cameraRays(sphere.centre, sphere.radius, 160, 160, 30.0f);
  const std::vector<TraceHit> ourCamera = traceOnCpu(view, camera, TraceMode::ClosestHit);
  expectAgreement(compare(ourCamera, embree.trace(camera), tTolerance), tShareBeyond, "camera rays");

  const std::vector<TraceRay> bounces = randomBounceRays(camera, ourCamera, 7);
  expectAgreement(compare(traceOnCpu(view, bounces, TraceMode::ClosestHit), embree.trace(bounces), tTolerance),
                  tShareBeyond, "bounce rays");
}

INSTANTIATE_TEST_SUITE_P(CurveModes, EmbreeAgreement, testing::Values(CurveMode::Linear, CurveMode::CatmullRom),
                         [](const testing::TestParamInfo<CurveMode>& info) {
                           return info.param == CurveMode::Linear ? "Linear" : "CatmullRom";
                         });

}  // namespace
}  // namespace hairvk
