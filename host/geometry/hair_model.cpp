#include "geometry/hair_model.h"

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

}  // namespace hairvk
