// Importance sampling of the hair BSDF.
//
// Chi-square: for each case, 2^19 directions sampled with seeded
// counter-based random numbers are binned on an equal-area grid (32 bins
// uniform in sin(theta_i) x 64 in phi_i - phi_o); the expected count of
// each bin is N times the pdf integrated over it by adaptive quadrature in
// double, with breakpoints at the lobes. Cells expecting fewer than 5 are
// pooled. Each case runs the double and the float sampler against the
// double pdf; the significance level is 1e-3 overall, Bonferroni-corrected
// over all (case, precision) tests.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "shading/bsdf_probe.h"
#include "bsdf_test_support.h"
#include "chi_square.h"
#include "quadrature.h"

namespace hairvk {
namespace {

using namespace test;

struct SamplingCase {
  const char* name;
  double h, betaM, betaN, alphaDeg, eta, sigmaA, thetaO;
  int explicitLobes = HAIR_DEFAULT_EXPLICIT_LOBES;
  double betaR = -1;  // lobe R's own roughness (Cycles' coat); < 0: betaM
};

// Names the case in test listings instead of dumping its bytes.
void PrintTo(const SamplingCase& c, std::ostream* out) { *out << c.name; }

const double kGrazing = kPi / 2 - 1e-3;

const std::vector<SamplingCase> kCases = {
    {"Base", 0.3, 0.3, 0.3, 2, 1.55, 0.5, 0.4},
    {"SmoothBoth", 0.3, 0.01, 0.01, 2, 1.55, 0.5, 0.4},
    {"SmoothLongitudinal", 0.3, 0.01, 0.3, 2, 1.55, 0.5, 0.4},
    {"SmoothAzimuthal", 0.3, 0.3, 0.01, 2, 1.55, 0.5, 0.4},
    {"Rough", 0.3, 1, 1, 2, 1.55, 0.5, 0.4},
    {"EdgeMinus", -1, 0.3, 0.3, 2, 1.55, 0.5, 0.4},
    {"EdgePlus", 1, 0.3, 0.3, 2, 1.55, 0.5, 0.4},
    {"Centre", 0, 0.3, 0.3, 2, 1.55, 0.5, 0.4},
    {"NormalIncidence", 0.3, 0.3, 0.3, 2, 1.55, 0.5, 0},
    {"GrazingPlus", 0.3, 0.3, 0.3, 2, 1.55, 0.5, kGrazing},
    {"GrazingMinus", 0.3, 0.3, 0.3, 2, 1.55, 0.5, -kGrazing},
    {"EtaNearOne", 0.3, 0.3, 0.3, 2, 1.01, 0.5, 0.4},
    {"EtaHigh", 0.3, 0.3, 0.3, 2, 2.5, 0.5, 0.4},
    {"NoAbsorption", 0.3, 0.3, 0.3, 2, 1.55, 0, 0.4},
    {"Dark", 0.3, 0.3, 0.3, 2, 1.55, 50, 0.4},
    {"NoTilt", 0.3, 0.3, 0.3, 0, 1.55, 0.5, 0.4},
    {"StrongTilt", 0.3, 0.3, 0.3, 10, 1.55, 0.5, 0.4},
    {"SmoothEdgeGrazing", 1, 0.01, 0.01, 2, 1.55, 0, kGrazing},
    {"SmoothTiltedDense", -0.6, 0.01, 0.05, 10, 2.5, 0, -1.2},
    {"SmoothNearOneDark", 0.9, 0.05, 0.01, -10, 1.01, 50, 1.0},
    // pMax: the residual at index 1, 2 and 4 (untilted, isotropic in phi).
    {"OneExplicitLobe", 0.3, 0.3, 0.3, 5, 1.55, 0.2, 0.4, 1},
    {"TwoExplicitLobes", 0.3, 0.3, 0.3, 5, 1.55, 0.2, 0.4, 2},
    {"FourExplicitLobes", 0.3, 0.3, 0.3, 5, 1.55, 0.2, 0.4, 4},
    {"FourExplicitLobesSmooth", -0.5, 0.05, 0.05, 5, 1.55, 0, -0.8, 4},
    // Lobe R smoother than the others, as principled_hair's coat makes it.
    {"CoatHalf", 0.3, 0.4, 0.3, 2, 1.55, 0.5, 0.4, 3, 0.2},
    {"CoatFull", -0.5, 0.6, 0.3, -3, 1.55, 0.1, -0.8, 3, 0.01},
};

const int kThetaBins = 32;
const int kPhiBins = 64;
const size_t kSamples = size_t(1) << 19;
const double kSignificance = 1e-3;

HairBsdf caseBsdf(const SamplingCase& c) {
  return makeBsdf(c.h, c.betaM, c.betaN, c.alphaDeg * kDegree, c.eta, Real3(c.sigmaA, 0.6 * c.sigmaA, 0.2 * c.sigmaA),
                  c.explicitLobes, c.betaR);
}

// wo has phi_o = 0, so a direction's bin is read from its phi directly.
int binOf(glm::dvec3 wi) {
  double x = std::clamp(wi.x / glm::length(wi), -1.0, 1.0);
  double phi = std::atan2(wi.z, wi.y);
  int i = std::min(kThetaBins - 1, int((x + 1) / 2 * kThetaBins));
  int j = std::min(kPhiBins - 1, int((phi + kPi) / (2 * kPi) * kPhiBins));
  return i * kPhiBins + std::max(0, j);
}

// N times the pdf integrated over each bin; d omega = d(sin theta) dphi.
std::vector<double> expectedCounts(const SamplingCase& c) {
  HairBsdf b = caseBsdf(c);
  HairOutgoing o = hairOutgoing(b, directionFrom(c.thetaO, 0));
  std::vector<double> xBreaks, phiBreaks;
  for (int p = 0; p <= b.residual; ++p)
    for (double theta : longitudinalBreakpoints(tiltedThetaO(b, p, o.thetaO), b.v[p]))
      if (std::abs(theta) < kPi / 2) xBreaks.push_back(std::sin(theta));
  for (int p = 0; p < b.residual; ++p)
    for (double phi : azimuthalBreakpoints(b, p, o.gammaT)) phiBreaks.push_back(phi);

  std::vector<double> expected(kThetaBins * kPhiBins);
  for (int i = 0; i < kThetaBins; ++i)
    for (int j = 0; j < kPhiBins; ++j) {
      double x0 = -1 + 2.0 * i / kThetaBins, x1 = -1 + 2.0 * (i + 1) / kThetaBins;
      double phi0 = -kPi + 2 * kPi * j / kPhiBins, phi1 = -kPi + 2 * kPi * (j + 1) / kPhiBins;
      auto inner = [&](double x) {
        double cosTheta = std::sqrt(std::max(0.0, (1 - x) * (1 + x)));
        auto pdf = [&](double phi) {
          return hairScatter(b, o, Real3(x, cosTheta * std::cos(phi), cosTheta * std::sin(phi))).pdf;
        };
        return integrate(pdf, phi0, phi1, 1e-12, phiBreaks, 1, 20).value;
      };
      expected[i * kPhiBins + j] = kSamples * integrate(inner, x0, x1, 1e-11, xBreaks, 1, 20).value;
    }
  return expected;
}

std::vector<BsdfQuery> sampleQueries(const SamplingCase& c, uint32_t seed) {
  std::vector<BsdfQuery> queries(kSamples);
  for (size_t k = 0; k < kSamples; ++k) {
    BsdfQuery& q = queries[k];
    q.h = c.h;
    q.betaM = c.betaM;
    q.betaN = c.betaN;
    q.alpha = c.alphaDeg * kDegree;
    q.eta = c.eta;
    q.sigmaA = glm::dvec3(c.sigmaA, 0.6 * c.sigmaA, 0.2 * c.sigmaA);
    q.wo = directionFrom(c.thetaO, 0);
    q.u = uniform4(glm::uvec4(uint32_t(k), seed, 0x53414d50u, 0));
    q.explicitLobes = c.explicitLobes;
    if (c.betaR >= 0) q.betaR = c.betaR;
  }
  return queries;
}

class BsdfSamplingChiSquare : public ::testing::TestWithParam<SamplingCase> {};

TEST_P(BsdfSamplingChiSquare, SampledDirectionsFollowThePdf) {
  const SamplingCase& c = GetParam();
  std::vector<double> expected = expectedCounts(c);
  double total = 0;
  for (double e : expected) total += e;
  EXPECT_NEAR(total / kSamples, 1, 1e-3) << "the pdf does not integrate to one";

  const double threshold = kSignificance / (2 * kCases.size());
  std::vector<BsdfQuery> queries = sampleQueries(c, 20261214u);
  for (Precision precision : {Precision::Double, Precision::Float}) {
    std::vector<double> observed(expected.size(), 0);
    int invalid = 0;
    for (const BsdfResult& r : probeBsdfCpu(queries, ProbeMode::Sample, precision)) {
      if (!(r.pdf > 0) || !std::isfinite(r.pdf) || !std::isfinite(glm::length(r.wi))) {
        ++invalid;
        continue;
      }
      observed[binOf(r.wi)] += 1;
    }
    test::ChiSquareResult chi = test::chiSquareTest(observed, expected);
    const char* name = precision == Precision::Double ? "double" : "float";
    std::printf("%-20s %-6s chi2 %10.1f dof %4d p %.3g\n", c.name, name, chi.statistic, chi.degreesOfFreedom,
                chi.pValue);
    EXPECT_EQ(invalid, 0) << name;
    EXPECT_GT(chi.degreesOfFreedom, 0) << name;
    EXPECT_GT(chi.pValue, threshold) << name << ": chi2 " << chi.statistic << " dof " << chi.degreesOfFreedom;
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, BsdfSamplingChiSquare, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<SamplingCase>& info) { return info.param.name; });

// The weight a sample returns is f |wi.z| / pdf of the direction it
// returns, as evaluate() gives them; 200,000 random queries over the valid
// range (seed 7), both precisions.
TEST(BsdfSamplingWeight, EqualsEvaluatedBsdfOverPdf) {
  std::vector<BsdfQuery> queries = randomBsdfQueries(200000, 7);
  for (Precision precision : {Precision::Double, Precision::Float}) {
    std::vector<BsdfResult> samples = probeBsdfCpu(queries, ProbeMode::Sample, precision);
    std::vector<BsdfQuery> evaluations = queries;
    for (size_t i = 0; i < queries.size(); ++i) evaluations[i].wi = samples[i].wi;
    std::vector<BsdfResult> evaluated = probeBsdfCpu(evaluations, ProbeMode::Evaluate, precision);
    double tolerance = precision == Precision::Double ? 1e-12 : 1e-5;
    size_t mismatches = 0;
    for (size_t i = 0; i < queries.size(); ++i) {
      if (!(evaluated[i].pdf > 0)) continue;
      for (int k = 0; k < 3; ++k) {
        double expect = evaluated[i].weight[k];
        if (std::abs(samples[i].weight[k] - expect) > tolerance * std::max(1.0, std::abs(expect))) ++mismatches;
      }
    }
    EXPECT_EQ(mismatches, 0u) << (precision == Precision::Double ? "double" : "float");
  }
}

// Without absorption every lobe is grey and the lobes are chosen in
// proportion to Ap, which sums to one: the weight is 1 (up to rounding).
// 200,000 random queries with sigma_a = 0 (seed 8).
TEST(BsdfSamplingWeight, IsOneWithoutAbsorption) {
  std::vector<BsdfQuery> queries = randomBsdfQueries(200000, 8);
  for (BsdfQuery& q : queries) q.sigmaA = glm::dvec3(0);
  for (Precision precision : {Precision::Double, Precision::Float}) {
    double lo = 1, hi = 1;
    size_t outside = 0;
    for (const BsdfResult& r : probeBsdfCpu(queries, ProbeMode::Sample, precision)) {
      if (!(r.pdf > 0)) continue;
      for (int k = 0; k < 3; ++k) {
        lo = std::min(lo, r.weight[k]);
        hi = std::max(hi, r.weight[k]);
        outside += r.weight[k] < 0.999 || r.weight[k] > 1.001;
      }
    }
    std::printf("%s: weight in [%.9f, %.9f]\n", precision == Precision::Double ? "double" : "float", lo, hi);
    EXPECT_EQ(outside, 0u);
  }
}

}  // namespace
}  // namespace hairvk
