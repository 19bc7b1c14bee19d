// The hair BSDF's GPU kernel (shaders/kernels/bsdf_probe.comp, float, on the Vulkan
// device) against the C++ reference (the same shared math in double):
// finiteness over the whole valid range, and agreement within a bound
// derived from a float error analysis (floatErrorBound below). Every test
// runs with the validation layer on (test::VulkanTest).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bsdf_float_error_bound.h"
#include "shading/bsdf_probe.h"
#include "math/shader_math.h"
#include "vk_test_fixture.h"

namespace hairvk {
namespace {

const double kPi = 3.14159265358979323846;
const int kPrintedOffenders = 5;

using BsdfGpuTest = test::VulkanTest;
using test::ErrorBound;
using test::floatErrorBound;
using test::kUlp;
using test::maxComponent;
// The absolute Ap allowance of the random comparison (tests/bsdf_float_error_bound.h says why).
const double kRandomQueryAttenuationUlps = 8;

void printQuery(const char* label, const BsdfQuery& q) {
  // Inputs are exactly floats, so 9 significant digits reproduce them.
  std::printf(
      "  %s: h=%.9g beta_m=%.9g beta_n=%.9g alpha=%.9g eta=%.9g sigma_a=(%.9g, %.9g, %.9g)\n"
      "    wo=(%.9g, %.9g, %.9g) wi=(%.9g, %.9g, %.9g) u=(%.9g, %.9g, %.9g, %.9g)\n",
      label, q.h, q.betaM, q.betaN, q.alpha, q.eta, q.sigmaA.x, q.sigmaA.y, q.sigmaA.z, q.wo.x, q.wo.y, q.wo.z,
      q.wi.x, q.wi.y, q.wi.z, q.u.x, q.u.y, q.u.z, q.u.w);
}

void printResult(const char* label, const BsdfResult& r) {
  std::printf("    %s: f=(%.9g, %.9g, %.9g) pdf=%.9g wi=(%.9g, %.9g, %.9g) weight=(%.9g, %.9g, %.9g) lobe=%d\n", label,
              r.f.x, r.f.y, r.f.z, r.pdf, r.wi.x, r.wi.y, r.wi.z, r.weight.x, r.weight.y, r.weight.z, r.lobe);
}

bool finiteNonNegative(double x) { return std::isfinite(x) && x >= 0; }
bool finiteNonNegative(glm::dvec3 v) { return finiteNonNegative(v.x) && finiteNonNegative(v.y) && finiteNonNegative(v.z); }

// What is wrong with one result, or "" when nothing is.
std::string resultProblem(const BsdfResult& r, ProbeMode mode) {
  if (!finiteNonNegative(r.f)) return "f is NaN, Inf or negative";
  if (!finiteNonNegative(r.pdf)) return "pdf is NaN, Inf or negative";
  if (mode == ProbeMode::Sample) {
    if (!finiteNonNegative(r.weight)) return "weight is NaN, Inf or negative";
    double length = glm::length(r.wi);
    if (!std::isfinite(length) || std::abs(length - 1) > 1e-4) return "sampled wi is not finite and unit length";
  }
  return "";
}

// Counts the results that resultProblem rejects and prints the first few.
size_t countBadResults(const char* what, std::span<const BsdfQuery> queries, std::span<const BsdfResult> results,
                       ProbeMode mode) {
  size_t bad = 0;
  for (size_t i = 0; i < queries.size(); ++i) {
    std::string problem = resultProblem(results[i], mode);
    if (problem.empty()) continue;
    if (bad++ < kPrintedOffenders) {
      std::printf("%s, query %zu: %s\n", what, i, problem.c_str());
      printQuery("query", queries[i]);
      printResult("result", results[i]);
    }
  }
  std::printf("%s: %zu of %zu results bad\n", what, bad, queries.size());
  return bad;
}

// Method: 1,000,000 queries of randomBsdfQueries (seed 1), which puts one
// value in eight of every parameter on an edge of its range, evaluated and
// sampled on the GPU (float) and on the CPU (double); no f, pdf or weight
// may be NaN, Inf or negative and every sampled wi must be unit length.
TEST_F(BsdfGpuTest, NoNanInfOrNegativeOverTheWholeRange) {
  const std::vector<BsdfQuery> queries = randomBsdfQueries(1000000, 1);
  size_t bad = 0;
  bad += countBadResults("GPU evaluate", queries, probeBsdfGpu(ctx(), queries, ProbeMode::Evaluate), ProbeMode::Evaluate);
  bad += countBadResults("GPU sample", queries, probeBsdfGpu(ctx(), queries, ProbeMode::Sample), ProbeMode::Sample);
  bad += countBadResults("CPU double evaluate", queries, probeBsdfCpu(queries, ProbeMode::Evaluate, Precision::Double),
                         ProbeMode::Evaluate);
  bad += countBadResults("CPU double sample", queries, probeBsdfCpu(queries, ProbeMode::Sample, Precision::Double),
                         ProbeMode::Sample);
  EXPECT_EQ(bad, 0u);
}


// ---------------------------------------------------------------------------
// Worst errors per category of extreme parameters.

bool isFloatOf(double x, double value) { return x == double(float(value)); }
bool grazing(glm::dvec3 w) { return std::abs(w.x) / glm::length(w) >= std::cos(1e-3); }

const std::vector<std::string> kCategories = {
    "beta_m = 0.01",  "beta_n = 0.01",  "beta_m or beta_n = 1", "h = +-1",          "theta within 1e-3 of +-pi/2",
    "eta <= 1.001",   "sigma_a = 0",    "sigma_a >= 1e3",       "alpha = +-10 deg", "all others"};

// The indices in kCategories of the categories a query, with the direction
// wi it was evaluated at, falls in.
std::vector<int> categoriesOf(const BsdfQuery& q, glm::dvec3 wi) {
  bool in[9] = {isFloatOf(q.betaM, 0.01),
                isFloatOf(q.betaN, 0.01),
                q.betaM == 1 || q.betaN == 1,
                std::abs(q.h) == 1,
                grazing(q.wo) || grazing(wi),
                q.eta <= 1.001,
                q.sigmaA == glm::dvec3(0),
                maxComponent(q.sigmaA) >= 1e3,
                isFloatOf(std::abs(q.alpha), 10 * kPi / 180)};
  std::vector<int> categories;
  for (int c = 0; c < 9; ++c)
    if (in[c]) categories.push_back(c);
  if (categories.empty()) categories.push_back(9);
  return categories;
}

// Per category: the worst relative error of two quantities (over values
// above their negligible part) and the worst ratio of error to bound.
class ErrorTable {
 public:
  ErrorTable(std::string first, std::string second) : names_{std::move(first), std::move(second)} {}

  // One query's result; `quantity` 0 or 1.
  void add(const std::vector<int>& categories, int quantity, double gpu, double cpu, double bound,
           double negligible) {
    double error = std::abs(gpu - cpu);
    for (int c : categories) {
      Row& row = rows_[c];
      if (std::abs(cpu) > negligible) row.worstRelative[quantity] = std::max(row.worstRelative[quantity], error / std::abs(cpu));
      row.worstRatio = std::max(row.worstRatio, bound > 0 ? error / bound : error > 0 ? INFINITY : 0);
      if (!(error <= bound)) ++row.failures;  // NaN fails
    }
  }
  void countQuery(const std::vector<int>& categories) {
    for (int c : categories) ++rows_[c].queries;
  }

  void print(const char* title) const {
    std::printf("%s\n%-30s %8s %14s %14s %12s %8s\n", title, "category", "queries", ("rel " + names_[0]).c_str(),
                ("rel " + names_[1]).c_str(), "err/bound", "fails");
    for (size_t c = 0; c < kCategories.size(); ++c) {
      const Row& row = rows_[c];
      std::printf("%-30s %8zu %14.3e %14.3e %12.3e %8zu\n", kCategories[c].c_str(), row.queries, row.worstRelative[0],
                  row.worstRelative[1], row.worstRatio, row.failures);
    }
  }

 private:
  struct Row {
    size_t queries = 0;
    double worstRelative[2] = {0, 0};
    double worstRatio = 0;
    size_t failures = 0;
  };
  std::string names_[2];
  std::array<Row, 10> rows_{};
};

const size_t kComparedQueries = 100000;
const uint32_t kComparisonSeed = 2;

// Method: 100,000 queries of randomBsdfQueries (seed 2) evaluated on the GPU
// (float) and the CPU (double); f (each channel) and pdf must differ by at
// most floatErrorBound. Prints the worst relative error per category of
// extreme parameters and the first few queries outside the bound.
TEST_F(BsdfGpuTest, EvaluateMatchesTheDoubleReferenceWithinTheFloatErrorBound) {
  const std::vector<BsdfQuery> queries = randomBsdfQueries(kComparedQueries, kComparisonSeed);
  const std::vector<BsdfResult> gpu = probeBsdfGpu(ctx(), queries, ProbeMode::Evaluate);
  const std::vector<BsdfResult> cpu = probeBsdfCpu(queries, ProbeMode::Evaluate, Precision::Double);

  ErrorTable table("f", "pdf");
  size_t outside = 0;
  for (size_t i = 0; i < queries.size(); ++i) {
    ErrorBound bound = floatErrorBound(queries[i], kRandomQueryAttenuationUlps);
    std::vector<int> categories = categoriesOf(queries[i], queries[i].wi);
    table.countQuery(categories);
    bool ok = std::abs(gpu[i].pdf - cpu[i].pdf) <= bound.pdf;
    table.add(categories, 1, gpu[i].pdf, cpu[i].pdf, bound.pdf, bound.pdfNegligible);
    for (int k = 0; k < 3; ++k) {
      ok = ok && std::abs(gpu[i].f[k] - cpu[i].f[k]) <= bound.f[k];
      table.add(categories, 0, gpu[i].f[k], cpu[i].f[k], bound.f[k], bound.fNegligible[k]);
    }
    if (!ok && outside++ < kPrintedOffenders) {
      std::printf("query %zu outside the bound:\n", i);
      printQuery("query", queries[i]);
      printResult("gpu", gpu[i]);
      printResult("cpu", cpu[i]);
      std::printf("    bound: f=(%.3g, %.3g, %.3g) pdf=%.3g\n", bound.f.x, bound.f.y, bound.f.z, bound.pdf);
    }
  }
  table.print("GPU (float) vs CPU (double), Evaluate, 100000 queries (seed 2):");
  EXPECT_EQ(outside, 0u) << "queries whose f or pdf is outside the float error bound";
}

// Method: the same 100,000 queries sampled on the GPU (float) and the CPU
// (double). Where both chose the same lobe and their wi agree within 1e-3,
// the GPU's pdf and weight are compared with the double reference
// evaluated at the GPU's own wi (exactly a float), so the bound is
// floatErrorBound at that wi; for weight = P / pdf (P = f |wi.z|) it
// propagates to 2 rtol w + (atol_P + w atol_pdf) / pdf, i.e.
// (bound_P + w bound_pdf) / pdf. A different lobe (u.x on a lobe boundary
// in one precision only) or a different wi (a sample on the edge of a clamp
// or a wrap) is legitimate but must be rare: fewer than 1% of the queries.
TEST_F(BsdfGpuTest, SampleMatchesTheDoubleReferenceWithinTheFloatErrorBound) {
  const std::vector<BsdfQuery> queries = randomBsdfQueries(kComparedQueries, kComparisonSeed);
  const std::vector<BsdfResult> gpu = probeBsdfGpu(ctx(), queries, ProbeMode::Sample);
  const std::vector<BsdfResult> cpu = probeBsdfCpu(queries, ProbeMode::Sample, Precision::Double);
  std::vector<BsdfQuery> atGpuWi = queries;
  for (size_t i = 0; i < queries.size(); ++i) atGpuWi[i].wi = gpu[i].wi;
  const std::vector<BsdfResult> reference = probeBsdfCpu(atGpuWi, ProbeMode::Evaluate, Precision::Double);

  ErrorTable table("weight", "pdf");
  size_t lobeFlips = 0, directionMismatches = 0, outside = 0;
  for (size_t i = 0; i < queries.size(); ++i) {
    if (gpu[i].lobe != cpu[i].lobe) {
      ++lobeFlips;
      continue;
    }
    if (glm::length(gpu[i].wi - cpu[i].wi) > 1e-3) {
      ++directionMismatches;
      continue;
    }
    const BsdfResult& ref = reference[i];
    ErrorBound bound = floatErrorBound(atGpuWi[i], kRandomQueryAttenuationUlps);
    std::vector<int> categories = categoriesOf(queries[i], gpu[i].wi);
    table.countQuery(categories);
    bool ok = std::abs(gpu[i].pdf - ref.pdf) <= bound.pdf;
    table.add(categories, 1, gpu[i].pdf, ref.pdf, bound.pdf, bound.pdfNegligible);
    if (ref.pdf > 0) {
      double cosI = std::max(std::abs(gpu[i].wi.z), 1e-20);
      for (int k = 0; k < 3; ++k) {
        double weightBound = (bound.f[k] * cosI + ref.weight[k] * bound.pdf) / ref.pdf;
        double weightNegligible = (bound.fNegligible[k] * cosI + ref.weight[k] * bound.pdfNegligible) / ref.pdf;
        ok = ok && std::abs(gpu[i].weight[k] - ref.weight[k]) <= weightBound;
        table.add(categories, 0, gpu[i].weight[k], ref.weight[k], weightBound, weightNegligible);
      }
    }
    if (!ok && outside++ < kPrintedOffenders) {
      std::printf("query %zu outside the bound:\n", i);
      printQuery("query", queries[i]);
      printResult("gpu sample", gpu[i]);
      printResult("cpu evaluate at gpu wi", ref);
      std::printf("    bound: f=(%.3g, %.3g, %.3g) pdf=%.3g\n", bound.f.x, bound.f.y, bound.f.z, bound.pdf);
    }
  }
  table.print("GPU (float) vs CPU (double), Sample, same lobe and wi, 100000 queries (seed 2):");
  std::printf("lobe flips: %zu, same lobe but wi apart by more than 1e-3: %zu, of %zu\n", lobeFlips,
              directionMismatches, queries.size());
  EXPECT_EQ(outside, 0u) << "samples whose weight or pdf is outside the float error bound";
  EXPECT_LT(lobeFlips, queries.size() / 100);
  EXPECT_LT(directionMismatches, queries.size() / 100);
}

}  // namespace
}  // namespace hairvk
