#include "geometry/cubic_curves.h"

#include <algorithm>
#include <array>

namespace hairvk {
namespace {

// A strand point as the conversion sees it: centre and radius in double.
struct StrandPoint {
  glm::dvec3 p;
  double r;
};

using Bezier = std::array<glm::dvec4, 4>;

// Points before, at the two ends of, and after one polyline segment.
struct Window {
  StrandPoint before, start, end, after;
};

Bezier catmullRomToBezier(const Window& w) {
  const glm::dvec3 c1 = w.start.p + (w.end.p - w.before.p) / 6.0;
  const glm::dvec3 c2 = w.end.p - (w.after.p - w.start.p) / 6.0;
  return {glm::dvec4(w.start.p, w.start.r), glm::dvec4(c1, (2 * w.start.r + w.end.r) / 3),
          glm::dvec4(c2, (w.start.r + 2 * w.end.r) / 3), glm::dvec4(w.end.p, w.end.r)};
}

glm::dvec4 asVec4(const StrandPoint& s) { return glm::dvec4(s.p, s.r); }

Bezier bSplineToBezier(const Window& w) {
  const glm::dvec4 b = asVec4(w.before), s = asVec4(w.start), e = asVec4(w.end), a = asVec4(w.after);
  return {(b + 4.0 * s + e) / 6.0, (2.0 * s + e) / 3.0, (s + 2.0 * e) / 3.0, (s + 4.0 * e + a) / 6.0};
}

Bezier linearToBezier(const Window& w) {
  const glm::dvec4 s = asVec4(w.start), e = asVec4(w.end);
  return {s, (2.0 * s + e) / 3.0, (s + 2.0 * e) / 3.0, e};
}

// The phantom point past `end`: `inner` reflected through it. Its radius is
// clamped at 0 for the B-spline (the other bases ignore phantom radii).
StrandPoint phantom(const StrandPoint& end, const StrandPoint& inner) {
  return {2.0 * end.p - inner.p, std::max(2 * end.r - inner.r, 0.0)};
}

}  // namespace

CubicSegmentBuffers makeCubicSegmentBuffers(const HairModel& model, CurveMode mode) {
  CubicSegmentBuffers buffers;
  buffers.controlPointRadius.reserve(4 * model.segmentCount());
  buffers.segmentFirstPoint.reserve(model.segmentCount());
  const auto pointAt = [&](uint32_t i) { return StrandPoint{glm::dvec3(model.points[i]), double(model.radii[i])}; };
  for (std::size_t strand = 0; strand < model.strandCount(); ++strand) {
    const uint32_t first = model.strandFirstPoint[strand];
    const uint32_t last = model.strandFirstPoint[strand + 1] - 1;
    for (uint32_t k = first; k < last; ++k) {
      Window w;
      w.start = pointAt(k);
      w.end = pointAt(k + 1);
      w.before = k > first ? pointAt(k - 1) : phantom(w.start, w.end);
      w.after = k + 1 < last ? pointAt(k + 2) : phantom(w.end, w.start);
      const Bezier bezier = mode == CurveMode::CatmullRom ? catmullRomToBezier(w)
                            : mode == CurveMode::BSpline  ? bSplineToBezier(w)
                                                          : linearToBezier(w);
      for (const glm::dvec4& c : bezier) buffers.controlPointRadius.emplace_back(c);
      buffers.segmentFirstPoint.push_back(k);
    }
  }
  buffers.bounds.reserve(buffers.segmentFirstPoint.size());
  for (std::size_t i = 0; i < buffers.segmentFirstPoint.size(); ++i) {
    buffers.bounds.push_back(f32::cubicCurveBounds(cubicCurveAt(buffers, i)));
  }
  return buffers;
}

f32::CubicCurve cubicCurveAt(const CubicSegmentBuffers& buffers, std::size_t segment) {
  const BvhView curves{0, uint32_t(buffers.segmentFirstPoint.size()), nullptr, buffers.controlPointRadius.data(),
                       buffers.segmentFirstPoint.data(), f32::BVH_CURVE_CUBIC};
  return f32::bvhCubicCurveAt(curves, uint32_t(segment));
}

HairCurves makeHairCurves(const HairModel& model, CurveMode mode) {
  if (mode == CurveMode::Linear) {
    SegmentBuffers segments = makeSegmentBuffers(model);
    return HairCurves{mode, std::move(segments.pointRadius), std::move(segments.segmentFirstPoint)};
  }
  CubicSegmentBuffers cubic = makeCubicSegmentBuffers(model, mode);
  return HairCurves{mode, std::move(cubic.controlPointRadius), std::move(cubic.segmentFirstPoint)};
}

BvhView curveView(const HairCurves& curves, CurveFlattening flattening) {
  return BvhView{0,
                 uint32_t(curves.segmentCount()),
                 nullptr,
                 curves.pointRadius.data(),
                 curves.segmentFirstPoint.data(),
                 curves.bvhCurveMode(),
                 flattening.maxDepth,
                 flattening.tolerance};
}

const char* curveModeName(CurveMode mode) {
  switch (mode) {
    case CurveMode::Linear: return "linear";
    case CurveMode::CatmullRom: return "catmull-rom";
    case CurveMode::BSpline: return "bspline";
  }
  return "?";
}

}  // namespace hairvk
