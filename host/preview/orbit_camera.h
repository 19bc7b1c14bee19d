// The preview's camera: orbits, pans and dollies about a target, starting
// from (and reset to) the scene's camera.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

#include "io/scene.h"

namespace hairvk {

class OrbitCamera {
 public:
  explicit OrbitCamera(const CameraDesc& home);

  // Drags in pixels of a window `viewHeight` pixels tall: orbit turns 180
  // degrees per view height; pan moves the target with the cursor in the
  // target's plane; each dolly step (a scroll notch) moves 10% closer.
  void orbit(double dx, double dy, double viewHeight);
  void pan(double dx, double dy, double viewHeight);
  void dolly(double steps);
  void reset();

  CameraDesc camera(uint32_t width, uint32_t height) const;

 private:
  CameraDesc home_;
  // Orbit frame: up_ the scene camera's up; azimuth 0 looks from along forward0_.
  glm::dvec3 up_, forward0_, side0_;
  glm::dvec3 target_;
  double distance_ = 1, azimuth_ = 0, elevation_ = 0;
};

}  // namespace hairvk
