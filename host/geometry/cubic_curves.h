// Strands as round cubic curves (shaders/geometry/curve_cubic.glsl): a strand's
// polyline becomes one cubic Bezier segment per polyline segment, so cubic
// segment i spans the same strand points as linear segment i and the
// strand-neighbour logic of SegmentBuffers carries over.
//
// Bases (uniform parameter, one segment per pair of consecutive points):
// - CatmullRom interpolates the points (C1). Radius: linear in u between the
//   two points' radii (Catmull-Rom's overshoot could make a quickly
//   tapering radius negative; linear never leaves the points' range).
// - BSpline approximates the points (C2). Radius: the same B-spline basis;
//   a convex combination of the radii, so it never overshoots.
// - Linear: the polyline itself in Bezier form (control points at thirds),
//   which curve_cubic.glsl flattens to one piece: the linear segments.
// Strand ends: a phantom point past each end, reflected through it
// (P[-1] = 2 P[0] - P[1]). Catmull-Rom then leaves the end towards its
// neighbour; the B-spline starts and ends exactly at the strand's end
// points, and evenly spaced collinear points stay an exactly straight,
// uniformly parameterised line. The B-spline's phantom radius is the same
// reflection clamped at 0, so radii stay >= 0 and a linear taper stays
// linear wherever it can.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/hair_model.h"
#include "geometry/lbvh.h"
#include "math/shader_math.h"

namespace hairvk {

enum class CurveMode { Linear, CatmullRom, BSpline };

// The cubic curve data as a kernel binds it.
struct CubicSegmentBuffers {
  // 4 per segment, segment i at [4 i, 4 i + 4): Bezier control points, xyz =
  // centre, w = radius. 64 bytes a segment; std430 reads it as vec4[4].
  std::vector<glm::vec4> controlPointRadius;
  // As SegmentBuffers::segmentFirstPoint: segment i runs between the model's
  // points segmentFirstPoint[i] and segmentFirstPoint[i] + 1; consecutive
  // segments of a strand are consecutive here.
  std::vector<uint32_t> segmentFirstPoint;
  // Per segment, f32::cubicCurveBounds: holds the segment's solid.
  std::vector<f32::Aabb> bounds;
};

// Conversion happens in double; control points are rounded to float once,
// so segments sharing an end point share it bit for bit.
CubicSegmentBuffers makeCubicSegmentBuffers(const HairModel& model, CurveMode mode);

f32::CubicCurve cubicCurveAt(const CubicSegmentBuffers& buffers, std::size_t segment);

// A model's curves in one mode as the BVH is built over and traverses them
// (host/geometry/lbvh.h, gpu_lbvh.h, trace.h): Linear gives round linear
// segments (BVH_CURVE_LINEAR, SegmentBuffers); CatmullRom and BSpline give
// cubic curves (BVH_CURVE_CUBIC, CubicSegmentBuffers' records). Both index
// segments alike, so strand neighbours are found the same way.
struct HairCurves {
  CurveMode mode;
  // Linear: one per strand point; cubic: 4 Bezier control points per
  // segment. xyz = (control) point, w = radius.
  std::vector<glm::vec4> pointRadius;
  std::vector<uint32_t> segmentFirstPoint;

  std::size_t segmentCount() const { return segmentFirstPoint.size(); }
  uint32_t bvhCurveMode() const { return mode == CurveMode::Linear ? f32::BVH_CURVE_LINEAR : f32::BVH_CURVE_CUBIC; }
};

HairCurves makeHairCurves(const HairModel& model, CurveMode mode);

// The curves without a tree (for buildLbvh, checkBvh, brute force);
// makeBvhView adds the tree.
BvhView curveView(const HairCurves& curves, CurveFlattening flattening = {});

// "linear", "catmull-rom", "bspline": the CLI's names.
const char* curveModeName(CurveMode mode);

}  // namespace hairvk
