// Which build of the shared math runs on the CPU: hairvk::f32 (what the
// GPU kernels compute) or hairvk::f64 (the accuracy reference).
#pragma once

namespace hairvk {

enum class Precision { Float, Double };

}  // namespace hairvk
