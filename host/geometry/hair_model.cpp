#include "geometry/hair_model.h"

#include <algorithm>
#include <cmath>

namespace hairvk {

SegmentBuffers makeSegmentBuffers(const HairModel& model) {
  SegmentBuffers buffers;
  buffers.pointRadius.reserve(model.points.size());
  for (std::size_t i = 0; i < model.points.size(); ++i) {
    buffers.pointRadius.emplace_back(model.points[i], model.radii[i]);
  }
  buffers.segmentFirstPoint.reserve(model.segmentCount());
  for (std::size_t strand = 0; strand < model.strandCount(); ++strand) {
    for (uint32_t k = model.strandFirstPoint[strand]; k + 1 < model.strandFirstPoint[strand + 1]; ++k) {
      buffers.segmentFirstPoint.push_back(k);
    }
  }
  return buffers;
}

HairModel splitLongSegments(const HairModel& model, double maxLengthInRadii) {
  HairModel split;
  split.strandColor = model.strandColor;
  split.strandFirstPoint.push_back(0);
  for (std::size_t strand = 0; strand < model.strandCount(); ++strand) {
    const uint32_t first = model.strandFirstPoint[strand], end = model.strandFirstPoint[strand + 1];
    for (uint32_t k = first; k < end; ++k) {
      if (k > first) {
        const glm::dvec3 a(model.points[k - 1]), b(model.points[k]);
        const double radius = std::max(model.radii[k - 1], model.radii[k]);
        const double pieces = std::ceil(glm::length(b - a) / (maxLengthInRadii * radius));
        for (double i = 1; i < pieces; ++i) {
          const double t = i / pieces;
          split.points.push_back(glm::vec3(glm::mix(a, b, t)));
          split.radii.push_back(float(glm::mix(double(model.radii[k - 1]), double(model.radii[k]), t)));
        }
      }
      split.points.push_back(model.points[k]);
      split.radii.push_back(model.radii[k]);
    }
    split.strandFirstPoint.push_back(uint32_t(split.points.size()));
  }
  return split;
}

}  // namespace hairvk
