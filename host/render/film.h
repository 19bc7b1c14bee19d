// What a render produces, whichever renderer ran it: the film's per-pixel
// sums and the render's counts.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "io/image_io.h"
#include "io/scene.h"

namespace hairvk {

// Per pixel, the sum and sum of squares of its samples' radiance, and when
// `aovs` needs the camera rays' first hits (AovSet::needsPrimaryHit), the
// sums of render/primary_aovs.glsl's values over the samples.
struct Film {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<glm::dvec3> sum;
  std::vector<glm::dvec3> sumSquares;
  uint32_t samplesPerPixel = 0;
  AovSet aovs;
  // Empty unless aovs.needsPrimaryHit(). depthSum sums the camera depth of
  // the samples that hit (coverage 1), so depthSum / coverageSum is their mean.
  std::vector<double> coverageSum;
  std::vector<double> depthSum;
  std::vector<glm::dvec3> normalSum;
  std::vector<glm::dvec3> tangentSum;

  // A film of 0 samples with the sums `aovs` needs.
  static Film empty(uint32_t width, uint32_t height, AovSet aovs);

  // Adds one sample of pixel `pixel`; the primary-hit values are used only
  // when the film has their sums.
  void addSample(size_t pixel, const glm::dvec3& radiance, double coverage, double depth, const glm::dvec3& normal,
                 const glm::dvec3& tangent) {
    sum[pixel] += radiance;
    sumSquares[pixel] += radiance * radiance;
    if (coverageSum.empty()) return;
    coverageSum[pixel] += coverage;
    depthSum[pixel] += coverage * depth;
    normalSum[pixel] += normal;
    tangentSum[pixel] += tangent;
  }

  // Adds another film's samples of the same pixels (a resumed checkpoint's,
  // a merged part's); the AOV sets must match.
  void add(const Film& other);

  // The colour's mean per pixel, without AOV channels.
  RgbImage mean() const;
  // The mean and the AOV channels of docs/outputs.md (A, Z, N.X ..., T.X ...,
  // variance.R ..., samples), as an EXR holds them.
  RgbImage image() const;
};

// The film whose image() `image` is, rebuilt from its means: a checkpoint
// to resume, a part to merge. Throws InputError naming `path` when a channel
// of `aovs` is missing.
Film filmFromImage(const RgbImage& image, uint32_t spp, AovSet aovs, const std::string& path);

// The bytes a film of `pixels` pixels with `aovs` holds on the host while it
// renders and is written: its sums and the image made from them.
uint64_t filmHostBytes(uint64_t pixels, AovSet aovs);

struct RenderStats {
  uint64_t paths = 0;
  uint64_t rays = 0;        // closest-hit rays: camera rays and bounces
  uint64_t shadowRays = 0;
  double seconds = 0;
};

}  // namespace hairvk
