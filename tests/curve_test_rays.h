// Rays for the curve intersection tests: built in double, and the float
// build's view of the same ray.
#pragma once

#include <glm/glm.hpp>

#include "math/shader_math.h"

namespace hairvk::test {

inline f64::CurveRay ray64(glm::dvec3 origin, glm::dvec3 dir) {
  f64::CurveRay r;
  r.origin = origin;
  r.dir = glm::normalize(dir);
  return r;
}

inline f32::CurveRay toFloat(const f64::CurveRay& r) {
  f32::CurveRay f;
  f.origin = glm::vec3(r.origin);
  f.dir = glm::normalize(glm::vec3(r.dir));
  return f;
}

}  // namespace hairvk::test
