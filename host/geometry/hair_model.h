// Hair as strands: polylines with a radius per point.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace hairvk {

// Strand k owns points [strandFirstPoint[k], strandFirstPoint[k + 1]);
// consecutive points of a strand join in a segment.
struct HairModel {
  std::vector<glm::vec3> points;
  std::vector<float> radii;                // one per point
  std::vector<uint32_t> strandFirstPoint;  // strandCount() + 1 entries, last = points.size()
  std::vector<glm::vec3> strandColor;      // one per strand, or empty

  std::size_t strandCount() const { return strandFirstPoint.empty() ? 0 : strandFirstPoint.size() - 1; }
  // Points minus strands: each strand of n points has n - 1 segments.
  std::size_t segmentCount() const { return points.size() - strandCount(); }
};

// The curve data as the kernels bind it. Segment i joins points
// segmentFirstPoint[i] and segmentFirstPoint[i] + 1.
struct SegmentBuffers {
  std::vector<glm::vec4> pointRadius;  // xyz = point, w = radius
  std::vector<uint32_t> segmentFirstPoint;
};

SegmentBuffers makeSegmentBuffers(const HairModel& model);

// Each segment longer than maxLengthInRadii times its larger end radius cut
// into the fewest equal pieces that are not, with points and radii
// interpolated linearly. The round linear segments' solid is unchanged (a
// cone-sphere cut anywhere is the union of its two parts), but the BVH boxes
// of long, oblique segments get tighter: the speed knob "segment splitting".
HairModel splitLongSegments(const HairModel& model, double maxLengthInRadii);

// The segments splitLongSegments would make, counted without making them
// (infinite when a segment's radii round to 0), so a split too large to
// hold is refused before it is allocated.
double splitSegmentCount(const HairModel& model, double maxLengthInRadii);

}  // namespace hairvk
