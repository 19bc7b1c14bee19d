#include "preview/orbit_camera.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/constants.hpp>

namespace hairvk {

namespace {

// Short of the poles, where the view direction would meet the up vector.
constexpr double kMaxElevation = 1.55;

}  // namespace

OrbitCamera::OrbitCamera(const CameraDesc& home) : home_(home) { reset(); }

void OrbitCamera::reset() {
  up_ = glm::normalize(home_.up);
  target_ = home_.target;
  const glm::dvec3 offset = home_.eye - home_.target;
  distance_ = glm::length(offset);
  const glm::dvec3 level = offset - glm::dot(offset, up_) * up_;
  // A camera looking straight along up orbits about an arbitrary side axis.
  const glm::dvec3 anySide = std::abs(up_.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  forward0_ = glm::length(level) > 1e-9 * distance_ ? glm::normalize(level) : glm::normalize(glm::cross(up_, anySide));
  side0_ = glm::cross(up_, forward0_);
  azimuth_ = 0;
  elevation_ = std::asin(std::clamp(glm::dot(offset, up_) / distance_, -1.0, 1.0));
}

void OrbitCamera::orbit(double dx, double dy, double viewHeight) {
  azimuth_ -= dx / viewHeight * glm::pi<double>();
  elevation_ = std::clamp(elevation_ + dy / viewHeight * glm::pi<double>(), -kMaxElevation, kMaxElevation);
}

void OrbitCamera::pan(double dx, double dy, double viewHeight) {
  const CameraDesc c = camera(1, 1);
  const glm::dvec3 forward = glm::normalize(c.target - c.eye);
  const glm::dvec3 right = glm::normalize(glm::cross(forward, up_));
  const glm::dvec3 screenUp = glm::cross(right, forward);
  // World units per pixel at the target's distance.
  const double scale = 2 * distance_ * std::tan(glm::radians(home_.vfovDeg) / 2) / viewHeight;
  target_ += (-dx * right + dy * screenUp) * scale;
}

void OrbitCamera::dolly(double steps) { distance_ *= std::pow(0.9, steps); }

CameraDesc OrbitCamera::camera(uint32_t width, uint32_t height) const {
  CameraDesc c = home_;
  const glm::dvec3 level = std::cos(azimuth_) * forward0_ + std::sin(azimuth_) * side0_;
  c.eye = target_ + distance_ * (std::cos(elevation_) * level + std::sin(elevation_) * up_);
  c.target = target_;
  c.width = width;
  c.height = height;
  return c;
}

}  // namespace hairvk
