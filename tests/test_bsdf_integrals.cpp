// Integrals of the hair BSDF, by adaptive Gauss-Kronrod quadrature in
// double (tests/quadrature.h). Directions are parametrized by theta_i in
// [-pi/2, pi/2] and phi in [-pi, pi], d omega = cos(theta) dtheta dphi.
// An adaptive rule can step over a lobe much narrower than its first
// pieces, so each lobe's centre and the points at 1, 2, 4, ... of its width
// on either side are breakpoints; every integral also asserts that the
// quadrature converged.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "bsdf_test_support.h"
#include "quadrature.h"

namespace hairvk {
namespace {

using namespace f64;
using namespace test;

const std::vector<double> kBetas = {0.01, 0.05, 0.1, 0.3, 0.6, 1.0};
const std::vector<double> kOffsets = {-1, -0.9, 0, 0.5, 1};
const std::vector<double> kThetaO = {0, 0.5, -0.5, 1.2, -1.2, kPi / 2 - 1e-3, -(kPi / 2 - 1e-3)};
// Integral of Mp(theta_i) cos(theta_i) dtheta_i for an axis and variance.
template <class Mp>
Quadrature integrateLongitudinal(const Mp& mp, SinCos axis, double v, double tolerance = 1e-10) {
  auto integrand = [&](double theta) { return mp(sinCosOf(theta)) * std::cos(theta); };
  return integrate(integrand, -kPi / 2, kPi / 2, tolerance, longitudinalBreakpoints(axis, v), 4, 16);
}

Quadrature integrateMp(const HairBsdf& b, int p, SinCos thetaO) {
  SinCos axis = tiltedThetaO(b, p, thetaO);
  return integrateLongitudinal([&](SinCos t) { return longitudinalScattering(t, axis, b.v[p]); }, axis, b.v[p]);
}

Quadrature integrateNp(const HairBsdf& b, int p, double gammaT) {
  auto np = [&](double phi) { return azimuthalScattering(phi, p, b.s, b.gammaO, gammaT); };
  return integrate(np, -kPi, kPi, 1e-10, azimuthalBreakpoints(b, p, gammaT));
}

// The integral of g(wi) over the sphere for a fixed wo with phi_o = 0:
// outer over theta with breakpoints about each lobe's Mp, inner over phi
// with breakpoints about each lobe's Np. Tolerances (1e-8 inner, 1e-6
// outer, absolute) sit far below the 1e-3 the tests assert.
template <class G>
Quadrature integrateSphere(const HairBsdf& b, const HairOutgoing& o, const G& g) {
  std::vector<double> thetaBreaks, phiBreaks;
  for (int p = 0; p <= b.residual; ++p) {
    std::vector<double> points = longitudinalBreakpoints(tiltedThetaO(b, p, o.thetaO), b.v[p]);
    thetaBreaks.insert(thetaBreaks.end(), points.begin(), points.end());
  }
  for (int p = 0; p < b.residual; ++p) {
    std::vector<double> points = azimuthalBreakpoints(b, p, o.gammaT);
    phiBreaks.insert(phiBreaks.end(), points.begin(), points.end());
  }
  int unconverged = 0;
  auto inner = [&](double theta) {
    Quadrature q =
        integrate([&](double phi) { return g(directionFrom(theta, phi)); }, -kPi, kPi, 1e-8, phiBreaks, 1);
    unconverged += q.unconvergedPieces;
    return q.value * std::cos(theta);
  };
  Quadrature outer = integrate(inner, -kPi / 2, kPi / 2, 1e-6, thetaBreaks, 1);
  outer.unconvergedPieces += unconverged;
  return outer;
}

Real3 outgoingFrom(double thetaO) { return directionFrom(thetaO, 0); }

// 1. White furnace, sigma_a = 0, alpha = 0 -----------------------------------

TEST(BsdfFurnace, LongitudinalLobesIntegrateToOne) {
  double worst = 0;
  for (double betaM : kBetas)
    for (double thetaO : kThetaO) {
      HairBsdf b = makeBsdf(0, betaM, 0.3, 0, 1.55, Real3(0));
      for (int p = 0; p <= b.residual; ++p) {
        Quadrature q = integrateMp(b, p, sinCosOf(thetaO));
        ASSERT_EQ(q.unconvergedPieces, 0);
        EXPECT_NEAR(q.value, 1, 1e-4) << "beta_m " << betaM << " theta_o " << thetaO << " lobe " << p;
        worst = std::max(worst, std::abs(q.value - 1));
      }
    }
  std::printf("worst |integral of Mp cos - 1| over the furnace grid: %.3g\n", worst);
}

// The stronger requirement: every v the roughness range [0.01, 1]
// produces, including pbrt's weak spot v = 0.06 .. 0.1; in both precisions.
TEST(BsdfFurnace, LongitudinalLobeIsNormalisedForEveryVariance) {
  double worst[2] = {0, 0}, worstV[2] = {0, 0};
  for (int i = 0; i <= 60; ++i) {
    double betaM = 0.01 * std::pow(100.0, i / 60.0);
    double v0 = longitudinalVariance(betaM);
    for (double v : {0.25 * v0, v0, 4 * v0})
      for (double thetaO : {0.0, 0.7, -1.4}) {
        SinCos axis = sinCosOf(thetaO);
        Quadrature q = integrateLongitudinal([&](SinCos t) { return longitudinalScattering(t, axis, v); }, axis, v);
        f32::SinCos axis32{float(axis.s), float(axis.c)};
        auto mp32 = [&](SinCos t) {
          return double(f32::longitudinalScattering(f32::SinCos{float(t.s), float(t.c)}, axis32, float(v)));
        };
        // Float values carry ~1e-7 relative noise: a looser quadrature
        // tolerance, still far below the 1e-4 under test.
        Quadrature q32 = integrateLongitudinal(mp32, axis, v, 3e-6);
        ASSERT_EQ(q.unconvergedPieces, 0);
        ASSERT_LT(q32.errorEstimate, 1e-5);
        double error[2] = {std::abs(q.value - 1), std::abs(q32.value - 1)};
        for (int k = 0; k < 2; ++k)
          if (error[k] > worst[k]) worst[k] = error[k], worstV[k] = v;
        EXPECT_LT(error[0], 1e-4) << "double, v " << v << " theta_o " << thetaO;
        EXPECT_LT(error[1], 1e-4) << "float, v " << v << " theta_o " << thetaO;
      }
  }
  std::printf("worst |integral of Mp cos - 1|: double %.3g (v = %.3g), float %.3g (v = %.3g)\n", worst[0], worstV[0],
              worst[1], worstV[1]);
}

TEST(BsdfFurnace, AzimuthalLobesIntegrateToOne) {
  double worst = 0;
  for (double betaN : kBetas)
    for (double h : kOffsets)
      for (double thetaO : kThetaO) {
        HairBsdf b = makeBsdf(h, 0.3, betaN, 0, 1.55, Real3(0));
        HairOutgoing o = hairOutgoing(b, outgoingFrom(thetaO));
        for (int p = 0; p < b.residual; ++p) {
          Quadrature q = integrateNp(b, p, o.gammaT);
          ASSERT_EQ(q.unconvergedPieces, 0);
          EXPECT_NEAR(q.value, 1, 1e-4) << "beta_n " << betaN << " h " << h << " theta_o " << thetaO;
          worst = std::max(worst, std::abs(q.value - 1));
        }
      }
  std::printf("worst |integral of Np - 1| over the furnace grid: %.3g\n", worst);
}

// For every pMax: the explicit lobes and the residual sum to 1, nothing
// sits past the residual, and with absorption the lobes below pMax are the
// same whatever pMax is (the residual only takes over the rest).
TEST(BsdfFurnace, AttenuationSumsToOneWithoutAbsorption) {
  for (int lobes = 1; lobes <= HAIR_MAX_EXPLICIT_LOBES; ++lobes)
    for (double h : {-1.0, -0.9, 0.0, 0.5, 0.999999, 1.0})
      for (double thetaO : kThetaO)
        for (double eta : {1.0001, 1.01, 1.55, 2.5, 3.0}) {
          HairBsdf b = makeBsdf(h, 0.3, 0.3, 0, eta, Real3(0), lobes);
          ASSERT_EQ(b.residual, lobes);
          HairOutgoing o = hairOutgoing(b, outgoingFrom(thetaO));
          double sum = 0;
          for (int p = 0; p <= b.residual; ++p) sum += o.ap[p].x;
          for (int p = b.residual + 1; p < HAIR_MAX_LOBES; ++p) EXPECT_EQ(o.ap[p].x, 0);
          EXPECT_NEAR(sum, 1, 1e-12) << "pMax " << lobes << " h " << h << " theta_o " << thetaO << " eta " << eta;

          HairBsdf absorbing = makeBsdf(h, 0.3, 0.3, 0, eta, Real3(0.4), lobes);
          HairBsdf full = makeBsdf(h, 0.3, 0.3, 0, eta, Real3(0.4), HAIR_MAX_EXPLICIT_LOBES);
          HairOutgoing oa = hairOutgoing(absorbing, outgoingFrom(thetaO));
          HairOutgoing of = hairOutgoing(full, outgoingFrom(thetaO));
          double tail = 0;
          for (int p = lobes; p < HAIR_MAX_LOBES; ++p) tail += of.ap[p].x;
          for (int p = 0; p < lobes; ++p) EXPECT_EQ(oa.ap[p].x, of.ap[p].x) << "pMax " << lobes << " lobe " << p;
          EXPECT_NEAR(oa.ap[lobes].x, tail, 1e-14) << "pMax " << lobes << " h " << h << " eta " << eta;
        }
}

// The whole sphere, f |wi.z| as a black box. beta_m and beta_n are taken
// in pairs (equal, plus the two mixed extremes) rather than all 36
// combinations, to keep the run short; h and theta_o cover the full grid.
class BsdfFurnaceSphere : public ::testing::TestWithParam<std::pair<double, double>> {};

TEST_P(BsdfFurnaceSphere, ProjectedBsdfIntegratesToOne) {
  auto [betaM, betaN] = GetParam();
  double worst = 0;
  for (double h : kOffsets)
    for (double thetaO : kThetaO) {
      HairBsdf b = makeBsdf(h, betaM, betaN, 0, 1.55, Real3(0));
      HairOutgoing o = hairOutgoing(b, outgoingFrom(thetaO));
      Quadrature q = integrateSphere(b, o, [&](Real3 wi) { return hairScatter(b, o, wi).projected.x; });
      ASSERT_EQ(q.unconvergedPieces, 0);
      EXPECT_NEAR(q.value, 1, 1e-3) << "h " << h << " theta_o " << thetaO;
      worst = std::max(worst, std::abs(q.value - 1));
    }
  std::printf("beta_m %.2f beta_n %.2f: worst |integral of f cos - 1| = %.3g\n", betaM, betaN, worst);
}

INSTANTIATE_TEST_SUITE_P(RoughnessPairs, BsdfFurnaceSphere,
                         ::testing::Values(std::pair{0.01, 0.01}, std::pair{0.05, 0.05}, std::pair{0.1, 0.1},
                                           std::pair{0.3, 0.3}, std::pair{0.6, 0.6}, std::pair{1.0, 1.0},
                                           std::pair{0.01, 1.0}, std::pair{1.0, 0.01}));

// Lobe R with a roughness of its own (principled_hair's coat): each Mp stays
// normalised, so the non-absorbing BSDF still conserves energy, and only
// lobe R's variance follows beta_r.
TEST(BsdfFurnaceSphere, ProjectedBsdfIntegratesToOneWithACoat) {
  for (double betaR : {0.01, 0.1})
    for (double h : {-0.9, 0.0, 0.5})
      for (double thetaO : {-1.2, 0.3}) {
        HairBsdf b = makeBsdf(h, 0.5, 0.3, 2 * kDegree, 1.55, Real3(0), HAIR_DEFAULT_EXPLICIT_LOBES, betaR);
        HairBsdf uncoated = makeBsdf(h, 0.5, 0.3, 2 * kDegree, 1.55, Real3(0));
        EXPECT_EQ(b.v[0], longitudinalVariance(betaR));
        for (int p = 1; p < HAIR_MAX_LOBES; ++p) EXPECT_EQ(b.v[p], uncoated.v[p]) << "lobe " << p;
        HairOutgoing o = hairOutgoing(b, outgoingFrom(thetaO));
        Quadrature q = integrateSphere(b, o, [&](Real3 wi) { return hairScatter(b, o, wi).projected.x; });
        ASSERT_EQ(q.unconvergedPieces, 0);
        EXPECT_NEAR(q.value, 1, 1e-3) << "beta_r " << betaR << " h " << h << " theta_o " << thetaO;
      }
}

// 2. The sampling pdf integrates to one -------------------------------------

// Each lobe's pdf is Mp(x) Np(phi), a product in (x, phi): its sphere
// integral is the product of the two 1D integrals, checked on the whole grid
// with tilt.
TEST(BsdfPdf, EachLobeIntegratesToOneWithTilt) {
  double worst = 0;
  for (double beta : kBetas)
    for (double h : kOffsets)
      for (double thetaO : kThetaO)
        for (double alphaDeg : {0.0, 2.0, 10.0}) {
          HairBsdf b = makeBsdf(h, beta, beta, alphaDeg * kDegree, 1.55, Real3(0.2));
          HairOutgoing o = hairOutgoing(b, outgoingFrom(thetaO));
          for (int p = 0; p <= b.residual; ++p) {
            double mp = integrateMp(b, p, o.thetaO).value;
            double np = p == b.residual ? 1 : integrateNp(b, p, o.gammaT).value;
            EXPECT_NEAR(mp * np, 1, 1e-4) << "beta " << beta << " h " << h << " theta_o " << thetaO << " alpha "
                                          << alphaDeg << " lobe " << p;
            worst = std::max(worst, std::abs(mp * np - 1));
          }
        }
  std::printf("worst |per-lobe pdf integral - 1|: %.3g\n", worst);
}

// The mixture, as a black box over the sphere, on a subset of the grid
// that crosses every value of each parameter with the base case.
struct MixtureCase {
  double beta, h, thetaO, sigmaA, alphaDeg;
};

void PrintTo(const MixtureCase& c, std::ostream* out) {
  *out << "beta " << c.beta << " h " << c.h << " theta_o " << c.thetaO << " sigma_a " << c.sigmaA << " alpha "
       << c.alphaDeg;
}

class BsdfPdfMixture : public ::testing::TestWithParam<MixtureCase> {};

TEST_P(BsdfPdfMixture, IntegratesToOne) {
  MixtureCase c = GetParam();
  HairBsdf b = makeBsdf(c.h, c.beta, c.beta, c.alphaDeg * kDegree, 1.55, Real3(c.sigmaA, 0.5 * c.sigmaA, 0.1 * c.sigmaA));
  HairOutgoing o = hairOutgoing(b, outgoingFrom(c.thetaO));
  Quadrature q = integrateSphere(b, o, [&](Real3 wi) { return hairScatter(b, o, wi).pdf; });
  ASSERT_EQ(q.unconvergedPieces, 0);
  EXPECT_NEAR(q.value, 1, 1e-3);
}

std::vector<MixtureCase> mixtureCases() {
  std::vector<MixtureCase> cases;
  const MixtureCase base{0.3, 0.5, 0.5, 0.2, 2};
  for (double beta : kBetas) cases.push_back({beta, base.h, base.thetaO, base.sigmaA, base.alphaDeg});
  for (double h : kOffsets) cases.push_back({base.beta, h, base.thetaO, base.sigmaA, base.alphaDeg});
  for (double thetaO : kThetaO) cases.push_back({base.beta, base.h, thetaO, base.sigmaA, base.alphaDeg});
  for (double sigmaA : {0.0, 0.2, 5.0}) cases.push_back({base.beta, base.h, base.thetaO, sigmaA, base.alphaDeg});
  for (double alphaDeg : {0.0, 2.0, 10.0}) cases.push_back({base.beta, base.h, base.thetaO, base.sigmaA, alphaDeg});
  cases.push_back({0.01, 1, kPi / 2 - 1e-3, 5, 10});
  cases.push_back({0.01, -1, -(kPi / 2 - 1e-3), 0, 10});
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Grid, BsdfPdfMixture, ::testing::ValuesIn(mixtureCases()));

}  // namespace
}  // namespace hairvk
