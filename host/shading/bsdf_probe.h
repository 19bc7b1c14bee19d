// Batches of hair-BSDF queries evaluated or sampled on the CPU (float or
// double, the shared math compiled as C++) or on the Vulkan device (the
// same math in the bsdf_probe kernel). Used by `hairvk bsdf`, the tests and
// `hairvk bench bsdf`.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "math/precision.h"

namespace hairvk {

namespace vk {
class Context;
}

struct BsdfQuery {
  double h = 0;
  double betaM = 0.3;
  double betaN = 0.3;
  std::optional<double> betaR;  // lobe R's own longitudinal roughness (coat); empty: betaM
  double alpha = 0;  // radians
  double eta = 1.55;
  glm::dvec3 sigmaA{0};
  glm::dvec3 wo{0, 0, 1};
  glm::dvec3 wi{0, 0, 1};  // evaluated direction (Evaluate mode)
  glm::dvec4 u{0};         // random numbers (Sample mode), each in [0, 1)
  int explicitLobes = 3;   // pMax, HAIR_DEFAULT_EXPLICIT_LOBES (shaders/bsdf/hair_bsdf.glsl)
};

struct BsdfResult {
  glm::dvec3 f{0};
  double pdf = 0;
  glm::dvec3 wi{0};      // the evaluated or the sampled direction
  glm::dvec3 weight{0};  // f |wi.z| / pdf
  int lobe = -1;         // sampled lobe, -1 when evaluating
};

enum class ProbeMode { Evaluate, Sample };

std::vector<BsdfResult> probeBsdfCpu(std::span<const BsdfQuery> queries, ProbeMode mode, Precision precision);

// Host bytes a probe holds per query: the query and its result (the GPU's
// records go in batches of at most one storage buffer).
constexpr uint64_t kBsdfProbeHostBytesPerQuery = sizeof(BsdfQuery) + sizeof(BsdfResult);

struct GpuProbeTiming {
  double kernelMs = 0;  // from timestamp queries
};
std::vector<BsdfResult> probeBsdfGpu(vk::Context& context, std::span<const BsdfQuery> queries, ProbeMode mode,
                                     GpuProbeTiming* timing = nullptr);

// Queries spread over the whole valid parameter range, with extra weight on
// its edges (h = +-1, beta = 0.01 and 1, grazing and polar directions,
// sigma_a = 0 and 1e4, eta near 1 and 3). Every value is exactly
// representable in float, so the CPU and the GPU see identical inputs.
std::vector<BsdfQuery> randomBsdfQueries(size_t count, uint32_t seed);

}  // namespace hairvk
