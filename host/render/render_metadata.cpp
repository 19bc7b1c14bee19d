#include "render/render_metadata.h"

#include <algorithm>

#include "math/render_math.h"

namespace hairvk {

namespace {

using Matrix4d = std::array<std::array<double, 4>, 4>;

Matrix4d product(const Matrix4d& a, const Matrix4d& b) {
  Matrix4d out{};
  for (int row = 0; row < 4; ++row)
    for (int column = 0; column < 4; ++column)
      for (int k = 0; k < 4; ++k) out[row][column] += a[row][k] * b[k][column];
  return out;
}

// Adding 0 turns -0 (from negated zero products) into 0, so printed
// matrices read cleanly.
Matrix4 toFloat(const Matrix4d& m) {
  Matrix4 out;
  for (int row = 0; row < 4; ++row)
    for (int column = 0; column < 4; ++column) out[row][column] = float(m[row][column] + 0.0);
  return out;
}

}  // namespace

CameraTransforms cameraTransformsOf(const CameraDesc& camera) {
  const double aspect = double(camera.width) / double(camera.height);
  const f64::PinholeCamera c =
      f64::pinholeCameraLookAt(camera.eye, camera.target, camera.up, glm::radians(camera.vfovDeg), aspect);
  const glm::dvec3 axes[3] = {c.right / glm::length(c.right), c.up / glm::length(c.up), c.forward};
  Matrix4d worldToCamera{};
  for (int row = 0; row < 3; ++row) {
    for (int column = 0; column < 3; ++column) worldToCamera[row][column] = axes[row][column];
    worldToCamera[row][3] = -glm::dot(axes[row], camera.eye);
  }
  worldToCamera[3][3] = 1;

  // Screen x, y = camera x, y / z over the half extent of the shorter side
  // at distance 1 (|c.up| is tan(vfov / 2)); NDC = 0.5 + 0.5 * screen, as
  // one matrix.
  const double screenScale = 1 / (glm::length(c.up) * std::min(1.0, aspect));
  const double depthScale = kNdcFar / (kNdcFar - kNdcNear);
  const double depthOffset = -kNdcFar * kNdcNear / (kNdcFar - kNdcNear);
  const Matrix4d cameraToNdc = {{{0.5 * screenScale, 0, 0.5, 0},
                                 {0, 0.5 * screenScale, 0.5, 0},
                                 {0, 0, 0.5 * depthScale + 0.5, 0.5 * depthOffset},
                                 {0, 0, 1, 0}}};
  return CameraTransforms{toFloat(worldToCamera), toFloat(product(cameraToNdc, worldToCamera))};
}

ImageMetadata renderMetadata(const Scene& scene, uint32_t spp, uint32_t seed, double seconds,
                             const std::string& commandLine) {
  ImageMetadata metadata;
  metadata.spp = spp;
  metadata.seed = seed;
  metadata.renderSeconds = seconds;
  metadata.scene = scene.path;
  metadata.sampler = samplerName(scene.camera.sampling.sampler);
  metadata.pixelFilter = pixelFilterDescription(scene.camera.sampling);
  metadata.commandLine = commandLine;
  metadata.camera = cameraTransformsOf(scene.camera);
  return metadata;
}

}  // namespace hairvk
