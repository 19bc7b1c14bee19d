// hairvk_farm_check MERGED.exr REFERENCE_A.exr REFERENCE_B.exr PART_0.exr .. PART_3.exr
//
// Checks a render split over a farm (tools/slurm_*.sh): that the merge of
// four parts agrees with one render of the same total spp, and that the
// parts are independent. Every test is an exact sign test, free of any
// assumption about the distribution of a pixel's samples, on one value per
// pixel (R + G + B; pixels are independent of each other, a pixel's channels
// are not). Under the null hypothesis (a correct farm render) the merged
// image M and the references A and B are means of the same number of
// independent samples of each pixel, so per pixel they are exchangeable, and
// the parts P0..P3 are independent and identically distributed:
//  - location: P(M > A) = 1/2, so #(M > A) ~ Binomial(n, 1/2) (n: pixels
//    where M != A). A biased merge (a wrong weight, another scene) moves it.
//  - spread: P(|M - B| > |A - B|) = 1/2. A merge with more noise than the
//    total spp promises (correlated parts, a part counted twice or alone)
//    makes |M - B| larger.
//  - independence: for each of the 3 ways to split the parts into pairs
//    {a,b} {c,d}, Pa - Pb and Pc - Pd are independent and symmetric about
//    0, so P((Pa - Pb)(Pc - Pd) > 0) = 1/2. Correlated parts (seeds whose
//    sample streams overlap) move one of the three; identical parts leave no
//    pixel to test, which fails too.
// Ties (equal values: pixels that see only a constant environment) are left
// out; given no tie the probabilities stay 1/2 by the same symmetry. Each of
// the 5 tests is two-sided at 2e-5, so the family-wise false-alarm rate is at
// most 1e-4 (Bonferroni); each needs at least 100 untied pixels.
// Exit status: 0 all pass, 1 a test fails, 2 bad input.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "errors.h"
#include "io/image_io.h"

namespace {

using hairvk::ExrFile;
using hairvk::InputError;

constexpr double kFamilyWiseRate = 1e-4;
constexpr int kTests = 5;
constexpr size_t kLeastUntied = 100;

// Two-sided p-value of k successes in n Binomial(n, 1/2) trials.
double twoSidedBinomialP(size_t k, size_t n) {
  auto logTerm = [&](size_t i) {
    return std::lgamma(double(n) + 1) - std::lgamma(double(i) + 1) - std::lgamma(double(n - i) + 1) - double(n) * std::log(2.0);
  };
  const size_t tail = std::min(k, n - k);
  double p = 0;
  for (size_t i = 0; i <= tail; ++i) p += std::exp(logTerm(i));
  return std::min(1.0, 2 * p);
}

std::vector<double> pixelValues(const ExrFile& file) {
  std::vector<double> values;
  for (const glm::vec3& p : file.image.pixels) values.push_back(double(p.r) + p.g + p.b);
  return values;
}

struct SignTest {
  std::string name;
  size_t positive = 0;
  size_t untied = 0;

  // Adds one pixel's statistic: > 0, < 0, or a tie.
  void add(double statistic) {
    if (statistic == 0) return;
    ++untied;
    positive += statistic > 0;
  }
  double p() const { return twoSidedBinomialP(positive, untied); }
  bool passes() const { return untied >= kLeastUntied && p() >= kFamilyWiseRate / kTests; }
};

int check(const std::vector<std::string>& paths) {
  std::vector<ExrFile> files;
  for (const std::string& path : paths) {
    files.push_back(hairvk::readExr(path));
    if (files.back().image.pixels.size() != files[0].image.pixels.size())
      throw InputError(path + ": its size differs from " + paths[0] + "'s");
  }
  std::vector<std::vector<double>> v;
  for (const ExrFile& f : files) v.push_back(pixelValues(f));
  const std::vector<double>&merged = v[0], &a = v[1], &b = v[2];
  const std::vector<double>* part = &v[3];
  SignTest location{"location: M > A"}, spread{"spread: |M - B| > |A - B|"};
  SignTest pairs[3] = {{"independence: (P0 - P1)(P2 - P3) > 0"},
                       {"independence: (P0 - P2)(P1 - P3) > 0"},
                       {"independence: (P0 - P3)(P1 - P2) > 0"}};
  for (size_t i = 0; i < merged.size(); ++i) {
    location.add(merged[i] - a[i]);
    spread.add(std::abs(merged[i] - b[i]) - std::abs(a[i] - b[i]));
    const double p0 = part[0][i], p1 = part[1][i], p2 = part[2][i], p3 = part[3][i];
    pairs[0].add((p0 - p1) * (p2 - p3));
    pairs[1].add((p0 - p2) * (p1 - p3));
    pairs[2].add((p0 - p3) * (p1 - p2));
  }
  std::printf("farm check: %zu pixels; merged %u spp, references %u and %u spp, parts %u %u %u %u spp\n", merged.size(),
              files[0].metadata.spp, files[1].metadata.spp, files[2].metadata.spp, files[3].metadata.spp,
              files[4].metadata.spp, files[5].metadata.spp, files[6].metadata.spp);
  std::printf("each sign test two-sided at %.1e (family-wise %.0e), at least %zu untied pixels\n",
              kFamilyWiseRate / kTests, kFamilyWiseRate, kLeastUntied);
  bool all = true;
  for (const SignTest* t : {&location, &spread, &pairs[0], &pairs[1], &pairs[2]}) {
    std::printf("  %-40s %6zu of %6zu untied, p = %.3g  %s\n", t->name.c_str(), t->positive, t->untied, t->p(),
                t->passes() ? "pass" : "FAIL");
    all = all && t->passes();
  }
  return all ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> paths(argv + 1, argv + argc);
  if (paths.size() != 7) {
    std::fprintf(stderr, "usage: hairvk_farm_check MERGED.exr REFERENCE_A.exr REFERENCE_B.exr P0.exr P1.exr P2.exr P3.exr\n");
    return 2;
  }
  try {
    return check(paths);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hairvk_farm_check: %s\n", e.what());
    return 2;
  }
}
