#include "geometry/hair_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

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

namespace {

// The pieces splitLongSegments cuts the segment a-b into (inf or NaN for a
// zero radius).
double piecesOf(glm::dvec3 a, glm::dvec3 b, double radiusA, double radiusB, double maxLengthInRadii) {
  return std::max(1.0, std::ceil(glm::length(b - a) / (maxLengthInRadii * std::max(radiusA, radiusB))));
}

}  // namespace

double splitSegmentCount(const HairModel& model, double maxLengthInRadii) {
  double count = 0;
  for (std::size_t strand = 0; strand < model.strandCount(); ++strand)
    for (uint32_t k = model.strandFirstPoint[strand] + 1; k < model.strandFirstPoint[strand + 1]; ++k) {
      const double pieces = piecesOf(glm::dvec3(model.points[k - 1]), glm::dvec3(model.points[k]), model.radii[k - 1],
                                     model.radii[k], maxLengthInRadii);
      if (!std::isfinite(pieces)) return std::numeric_limits<double>::infinity();
      count += pieces;
    }
  return count;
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
        const double pieces = piecesOf(a, b, model.radii[k - 1], model.radii[k], maxLengthInRadii);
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
