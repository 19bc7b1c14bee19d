// What a render produces, whichever renderer ran it: the film's per-pixel
// sums and the render's counts.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "io/image_io.h"

namespace hairvk {

// Per pixel, the sum and sum of squares of its samples' radiance.
struct Film {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<glm::dvec3> sum;
  std::vector<glm::dvec3> sumSquares;
  uint32_t samplesPerPixel = 0;

  RgbImage mean() const;
};

struct RenderStats {
  uint64_t paths = 0;
  uint64_t rays = 0;        // closest-hit rays: camera rays and bounces
  uint64_t shadowRays = 0;
  double seconds = 0;
};

}  // namespace hairvk
