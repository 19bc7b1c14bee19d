// C++ side of the single-source shader math.
//
// Files under shaders/*.glsl that hold shared math are written in a GLSL
// subset that is also valid C++ once this prelude is in scope (see
// docs/conventions.md). host/math/shader_math.h includes them twice, into
// hairvk::f32 (Real = float, the GPU's precision) and hairvk::f64
// (Real = double, the accuracy reference).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

#include <glm/glm.hpp>

// Shared functions are defined in headers included by several translation
// units; `inline` keeps that legal in C++. GLSL defines SHARED_FN as empty.
#define SHARED_FN inline

namespace hairvk::glsl {
using namespace glm;
using uint = std::uint32_t;
// The test hook of shaders/shared_math.glsl, read by the shared math of
// both precisions. renderCpu sets it from CpuRenderOptions::fault for the
// length of a render and puts 0 back, so renders that inject different
// faults must not run at the same time.
inline uint RENDER_FAULT = 0u;
}  // namespace hairvk::glsl
#define RENDER_FAULT_DECLARED

// Opens the types a shared file sees, for one precision. Used only by
// host/math/shader_math.h, inside the namespace the math goes into.
#define HAIRVK_GLSL_TYPES(RealType)                              \
  using namespace ::hairvk::glsl;                                \
  using Real = RealType;                                         \
  using Real2 = glm::vec<2, RealType>;                           \
  using Real3 = glm::vec<3, RealType>;                           \
  using Real4 = glm::vec<4, RealType>;                           \
  const Real REAL_EPSILON = std::numeric_limits<RealType>::epsilon(); \
  const Real REAL_MAX = std::numeric_limits<RealType>::max();
