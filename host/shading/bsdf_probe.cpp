#include "shading/bsdf_probe.h"

#include <algorithm>
#include <thread>

#include "embedded_shaders.h"
#include "math/shader_math.h"
#include "vk/buffer.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/kernel.h"

namespace hairvk {

namespace {

// One query through the shared math of one precision. Params is
// f32::HairParams or f64::HairParams; the calls below find that
// namespace's functions by argument-dependent lookup.
template <class Params>
BsdfResult probeQuery(const BsdfQuery& q, ProbeMode mode) {
  using Real = decltype(Params::h);
  using Real3 = glm::vec<3, Real>;
  using Real4 = glm::vec<4, Real>;
  Params params;
  params.h = Real(q.h);
  params.eta = Real(q.eta);
  params.betaM = Real(q.betaM);
  params.betaN = Real(q.betaN);
  params.betaR = Real(q.betaR.value_or(q.betaM));
  params.alpha = Real(q.alpha);
  params.sigmaA = Real3(q.sigmaA);
  params.explicitLobes = q.explicitLobes;
  auto bsdf = hairBsdfCreate(params);
  Real3 wo(q.wo);

  BsdfResult r;
  if (mode == ProbeMode::Sample) {
    auto s = hairBsdfSample(bsdf, wo, Real4(q.u));
    r.f = s.f;
    r.pdf = s.pdf;
    r.wi = s.wi;
    r.weight = s.weight;
    r.lobe = s.lobe;
  } else {
    Real3 wi(q.wi);
    auto e = hairBsdfEvaluate(bsdf, wo, wi);
    r.f = e.f;
    r.pdf = e.pdf;
    r.wi = wi;
    r.weight = hairEvaluationWeight(e, wi);
  }
  return r;
}

template <class Params>
void probeRange(std::span<const BsdfQuery> queries, ProbeMode mode, std::span<BsdfResult> results) {
  for (size_t i = 0; i < queries.size(); ++i) results[i] = probeQuery<Params>(queries[i], mode);
}

double roundToFloat(double x) { return double(float(x)); }

}  // namespace

std::vector<BsdfResult> probeBsdfCpu(std::span<const BsdfQuery> queries, ProbeMode mode, Precision precision) {
  std::vector<BsdfResult> results(queries.size());
  size_t threads = std::max(1u, std::thread::hardware_concurrency());
  size_t chunk = (queries.size() + threads - 1) / threads;
  std::vector<std::thread> workers;
  for (size_t begin = 0; begin < queries.size(); begin += chunk) {
    size_t count = std::min(chunk, queries.size() - begin);
    auto in = queries.subspan(begin, count);
    auto out = std::span<BsdfResult>(results).subspan(begin, count);
    workers.emplace_back([=] {
      if (precision == Precision::Float)
        probeRange<f32::HairParams>(in, mode, out);
      else
        probeRange<f64::HairParams>(in, mode, out);
    });
  }
  for (std::thread& w : workers) w.join();
  return results;
}

namespace {

// The probe kernel's records (shaders/kernels/bsdf_probe_records.glsl),
// compiled as C++.
namespace probe_kernel {
using namespace ::hairvk::glsl;
#include "kernels/bsdf_probe_records.glsl"
}  // namespace probe_kernel
using namespace probe_kernel;
static_assert(sizeof(BsdfQueryRecord) == 80);
static_assert(BsdfQuery{}.explicitLobes == f32::HAIR_DEFAULT_EXPLICIT_LOBES);
static_assert(sizeof(BsdfResultRecord) == 48);

BsdfQueryRecord toRecord(const BsdfQuery& q) {
  BsdfQueryRecord r;
  r.h = float(q.h);
  r.betaM = float(q.betaM);
  r.betaN = float(q.betaN);
  r.betaR = float(q.betaR.value_or(q.betaM));
  r.alpha = float(q.alpha);
  r.eta = float(q.eta);
  for (int k = 0; k < 3; ++k) {
    r.sigmaA[k] = float(q.sigmaA[k]);
    r.wo[k] = float(q.wo[k]);
    r.wi[k] = float(q.wi[k]);
  }
  for (int k = 0; k < 4; ++k) r.u[k] = float(q.u[k]);
  r.explicitLobes = q.explicitLobes;
  return r;
}

BsdfResult fromRecord(const BsdfResultRecord& r) {
  BsdfResult result;
  result.f = glm::dvec3(r.f[0], r.f[1], r.f[2]);
  result.pdf = r.pdf;
  result.wi = glm::dvec3(r.wi[0], r.wi[1], r.wi[2]);
  result.weight = glm::dvec3(r.weight[0], r.weight[1], r.weight[2]);
  result.lobe = int(r.lobe);
  return result;
}

constexpr uint32_t kProbeLocalSize = 64;

}  // namespace

std::vector<BsdfResult> probeBsdfGpu(vk::Context& context, std::span<const BsdfQuery> queries, ProbeMode mode,
                                     GpuProbeTiming* timing) {
  vk::Kernel kernel(context, "bsdf_probe", embeddedShader("bsdf_probe"), BSDF_PROBE_BINDING_COUNT,
                    sizeof(BsdfProbePushRecord),
                    {{BSDF_PROBE_LOCAL_SIZE_ID, kProbeLocalSize},
                     {BSDF_PROBE_SAMPLE_MODE_ID, mode == ProbeMode::Sample ? 1u : 0u}});
  // Batches fit one storage-buffer range and one dispatch's workgroup count.
  uint64_t byRange = context.limits().maxStorageBufferRange / sizeof(BsdfQueryRecord);
  uint64_t byGroups = uint64_t(context.limits().maxComputeWorkGroupCount[0]) * kProbeLocalSize;
  size_t batch = size_t(std::max<uint64_t>(1, std::min<uint64_t>({byRange, byGroups, queries.size()})));

  std::vector<BsdfResult> results;
  results.reserve(queries.size());
  vk::Buffer in(context, "bsdf queries", batch * sizeof(BsdfQueryRecord));
  vk::Buffer out(context, "bsdf results", batch * sizeof(BsdfResultRecord));
  if (timing) timing->kernelMs = 0;
  for (size_t begin = 0; begin < queries.size(); begin += batch) {
    uint32_t count = uint32_t(std::min(batch, queries.size() - begin));
    std::vector<BsdfQueryRecord> records(count);
    for (uint32_t i = 0; i < count; ++i) records[i] = toRecord(queries[begin + i]);
    in.upload(records);
    vk::StageTimings stages = context.run([&](vk::CommandList& cmd) {
      const auto bindings = vk::buffersAtBindings(
          BSDF_PROBE_BINDING_COUNT, {{BSDF_PROBE_QUERIES_BINDING, &in}, {BSDF_PROBE_RESULTS_BINDING, &out}});
      cmd.dispatch(kernel, bindings, vk::pushConstants(BsdfProbePushRecord{count}),
                   vk::groupCountFor(count, kProbeLocalSize));
      cmd.timestamp("bsdf_probe");
    });
    if (timing)
      for (const auto& stage : stages) timing->kernelMs += stage.second;
    for (const BsdfResultRecord& r : out.download<BsdfResultRecord>(count)) results.push_back(fromRecord(r));
  }
  return results;
}

std::vector<BsdfQuery> randomBsdfQueries(size_t count, uint32_t seed) {
  std::vector<BsdfQuery> queries(count);
  for (size_t i = 0; i < count; ++i) {
    auto draw = [&](uint32_t dimension) {
      return f64::uniform4(glm::uvec4(uint32_t(i), seed, dimension, 0x68616972u));
    };
    glm::dvec4 a = draw(0), b = draw(1), c = draw(2), d = draw(3), e = draw(4);
    // Each parameter takes an edge of its range one time in eight.
    auto edgeOr = [](double pick, double lo, double hi, double value) {
      return pick < 0.0625 ? lo : pick < 0.125 ? hi : value;
    };
    BsdfQuery& q = queries[i];
    q.h = edgeOr(a.x, -1, 1, 2 * a.y - 1);
    q.betaM = edgeOr(a.z, 0.01, 1, 0.01 * std::pow(100.0, a.w));
    q.betaN = edgeOr(b.x, 0.01, 1, 0.01 * std::pow(100.0, b.y));
    q.alpha = edgeOr(b.z, -10, 10, 20 * b.w - 10) * (3.14159265358979323846 / 180);
    q.eta = edgeOr(c.x, 1.0001, 3, 1 + 2 * c.y);
    double sigma = edgeOr(c.z, 0, 1e4, 1e-3 * std::pow(1e7, c.w));
    q.sigmaA = sigma * glm::dvec3(1, 0.3 + 0.7 * d.x, 0.1 + 0.9 * d.y);

    // Directions: uniform on the sphere, or within 1e-6 .. 1e-3 rad of the fibre axis.
    auto direction = [&](double pick, double u1, double u2) {
      double phi = 2 * 3.14159265358979323846 * u2;
      double sinTheta = 2 * u1 - 1;
      if (pick < 0.125) sinTheta = (u1 < 0.5 ? -1 : 1) * std::cos(std::pow(10.0, -6 + 3 * (2 * u1 - std::floor(2 * u1))));
      double cosTheta = std::sqrt(std::max(0.0, 1 - sinTheta * sinTheta));
      return glm::dvec3(sinTheta, cosTheta * std::cos(phi), cosTheta * std::sin(phi));
    };
    q.wo = direction(d.z, d.w, e.x);
    q.wi = direction(e.y, e.z, e.w);
    q.u = draw(5);
    // A quarter have a smoother R lobe of their own, as Cycles' coat makes it.
    const glm::dvec4 coat = draw(6);
    if (coat.x < 0.25) q.betaR = roundToFloat(std::max(0.01, roundToFloat(q.betaM) * coat.y));

    for (double* x : {&q.h, &q.betaM, &q.betaN, &q.alpha, &q.eta}) *x = roundToFloat(*x);
    for (int k = 0; k < 3; ++k) {
      q.sigmaA[k] = roundToFloat(q.sigmaA[k]);
      q.wo[k] = roundToFloat(q.wo[k]);
      q.wi[k] = roundToFloat(q.wi[k]);
    }
  }
  return queries;
}

}  // namespace hairvk
