// Helpers of the renderer tests: a fresh temporary directory per test,
// small files written into it, the white-furnace test that the CPU and GPU
// renderers both pass, and the statistical comparison of two images.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "render/cpu_renderer.h"
#include "io/image_io.h"
#include "io/scene.h"

namespace hairvk::test {

namespace fs = std::filesystem;

// A directory named after the running test, emptied first.
inline fs::path freshTestDirectory() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path dir = fs::temp_directory_path() / "hairvk-tests" / (std::string(info->test_suite_name()) + "." + info->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline void writeText(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

inline std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// `hairvk ARGS...` (HAIRVK_BINARY) run in `dir`, its stdout and stderr to
// dir/stdout.txt and dir/stderr.txt; the exit status (-1: killed) and stderr.
struct CommandRun {
  int status;
  std::string err;
};

inline CommandRun runHairvk(const std::vector<std::string>& args, const fs::path& dir) {
  std::string command = std::string("cd '") + dir.string() + "' && '" HAIRVK_BINARY "'";
  for (const std::string& a : args) command += " '" + a + "'";
  command += " > stdout.txt 2> stderr.txt";
  const int raw = std::system(command.c_str());
  return CommandRun{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, readText(dir / "stderr.txt")};
}

// z such that a standard normal exceeds |z| with probability p (two-sided).
inline double twoSidedNormalQuantile(double p) {
  double lo = 0, hi = 40;
  for (int i = 0; i < 200; ++i) {
    double mid = 0.5 * (lo + hi);
    (std::erfc(mid / std::sqrt(2.0)) > p ? lo : hi) = mid;
  }
  return hi;
}

// The sample mean and the variance of one pixel channel's samples. A
// variance under 1e-10 mean^2 is taken as 0: it is the rounding of sums of
// equal samples (the GPU film adds float chunk sums), no path tracer's noise.
struct PixelEstimate {
  double mean;
  double variance;
};

// A sample variance below this times mean^2 is rounding in the sums, not
// noise: the channel counts as constant (variance 0).
constexpr double kConstantRelativeVariance = 1e-10;

inline PixelEstimate pixelEstimate(const Film& film, size_t pixel, int channel) {
  const double n = film.samplesPerPixel;
  const double mean = film.sum[pixel][channel] / n;
  const double variance = (film.sumSquares[pixel][channel] - n * mean * mean) / (n - 1);
  return {mean, variance > kConstantRelativeVariance * mean * mean ? variance : 0.0};
}

// White furnace: sigma_a = 0 hair under a uniform environment of radiance 1
// (furnace.json at 24x24; with `environmentMap` the environment as a white
// 8x4 EXR map written into `mapDirectory`). The constant environment is
// light-sampled too (sampleConstantEnvironment), so the furnace tests
// next-event estimation, MIS and the BSDF's pdf against its sampling; left
// to BSDF sampling alone, as by default, white hair's weights are 1 and the
// furnace has no noise to test with (RenderEngine.WhiteFurnace...Exact...).
inline Scene whiteFurnaceScene(const std::string& furnaceJson, bool environmentMap, const fs::path& mapDirectory) {
  Scene scene = loadScene(furnaceJson);
  scene.camera.width = scene.camera.height = 24;
  scene.integrator.sampleConstantEnvironment = true;
  if (environmentMap) {
    const fs::path map = mapDirectory / "white.exr";
    writeImage(map.string(), RgbImage{8, 4, std::vector<glm::vec3>(32, glm::vec3(1))}, {});
    EXPECT_EQ(scene.lights.size(), 1u);
    scene.lights[0].mapFile = map.string();
  }
  return scene;
}

// Each furnace path's radiance is bounded (the MIS weights keep every NEE
// term <= 1/2 of the throughput, and the throughput stays 1), so per pixel
// the mean of N samples is close to normal with the standard error
// sqrt(s^2 / N) from the pixel's own sample variance s^2.
//  - per pixel: |mean - 1| / se <= z, z for a family-wise false-alarm rate of
//    1e-4 over all pixels (Bonferroni: 1e-4 / pixels per pixel, two-sided);
//    pixels counted as constant (rays that see only the environment) must be
//    1 within float rounding and the standard error a near-constant may have.
//  - over all pixels: the mean of the pixel means against 1, same test with
//    its pooled standard error, which resolves a bias of ~0.2% at 256 spp.
// Seeds are fixed, so the result is deterministic; the rates say how
// unlikely a failure of a correct renderer is over seeds.
inline void expectFurnaceConverges(const Film& film) {
  const size_t pixels = film.sum.size();
  const double n = film.samplesPerPixel;
  const double z = twoSidedNormalQuantile(1e-4 / double(pixels));
  double meanSum = 0, varianceOfMeanSum = 0;
  size_t hairPixels = 0;
  for (size_t i = 0; i < pixels; ++i) {
    for (int c = 0; c < 3; ++c) {
      const PixelEstimate e = pixelEstimate(film, i, c);
      if (e.variance == 0) {
        // Float rounding, plus the largest standard error a channel that
        // counts as constant can have (nearly specular hair has real ones).
        EXPECT_NEAR(e.mean, 1, 1e-6 + z * std::sqrt(kConstantRelativeVariance / n)) << "pixel " << i << " channel " << c;
        continue;
      }
      const double standardError = std::sqrt(e.variance / n);
      EXPECT_LE(std::abs(e.mean - 1), z * standardError)
          << "pixel " << i << " channel " << c << ": mean " << e.mean << ", standard error " << standardError;
      if (c == 1) {
        ++hairPixels;
        meanSum += e.mean;
        varianceOfMeanSum += e.variance / n;
      }
    }
  }
  ASSERT_GT(hairPixels, pixels / 4) << "the fur ball should cover much of the image";
  const double pooledMean = meanSum / double(hairPixels);
  const double pooledError = std::sqrt(varianceOfMeanSum) / double(hairPixels);
  EXPECT_LE(std::abs(pooledMean - 1), twoSidedNormalQuantile(1e-4) * pooledError)
      << "mean over hair pixels " << pooledMean << " +- " << pooledError;
  std::printf("furnace: %zu hair pixels, pooled mean %.5f +- %.5f, per-pixel z limit %.2f\n", hairPixels, pooledMean,
              pooledError, z);
}

// Two films of one scene rendered with different seeds: their pixel means
// are independent estimates of the same value, so per pixel and channel
// (mean_a - mean_b) / sqrt(s_a^2 / N_a + s_b^2 / N_b) is close to standard
// normal and must stay within z for a family-wise false-alarm rate of 1e-4
// over all pixels and channels (Bonferroni). Pixel channels where both
// sample variances are 0 (environment only) must agree to float rounding.
// The summed difference over all pixels is tested the same way (two-sided
// 1e-4), which resolves a bias far smaller than one pixel's noise.
struct ImageComparison {
  size_t noisyChannels = 0;
  size_t constantMismatches = 0;  // zero-variance channels that differ
  double largestZ = 0;
  size_t largestZPixel = 0;
  double zLimit = 0;
  double summedZ = 0;
  double summedZLimit = 0;
  double summedStandardError = 0;  // of the summed difference: sqrt of the summed variances

  bool agrees() const {
    return constantMismatches == 0 && largestZ <= zLimit && std::abs(summedZ) <= summedZLimit;
  }
};

inline std::ostream& operator<<(std::ostream& out, const ImageComparison& c) {
  return out << c.noisyChannels << " noisy pixel channels, largest |z| " << c.largestZ << " at pixel "
             << c.largestZPixel << " (limit " << c.zLimit << "), summed z " << c.summedZ << " (limit +-"
             << c.summedZLimit << "), " << c.constantMismatches << " constant channels differ";
}

inline ImageComparison compareImages(const Film& a, const Film& b) {
  EXPECT_EQ(a.sum.size(), b.sum.size());
  const size_t pixels = a.sum.size();
  ImageComparison c;
  c.zLimit = twoSidedNormalQuantile(1e-4 / double(3 * pixels));
  c.summedZLimit = twoSidedNormalQuantile(1e-4);
  double differenceSum = 0, varianceSum = 0;
  for (size_t i = 0; i < pixels; ++i) {
    for (int ch = 0; ch < 3; ++ch) {
      const PixelEstimate ea = pixelEstimate(a, i, ch), eb = pixelEstimate(b, i, ch);
      const double variance = ea.variance / a.samplesPerPixel + eb.variance / b.samplesPerPixel;
      if (variance == 0) {
        c.constantMismatches += std::abs(ea.mean - eb.mean) > 1e-5 * std::max(1.0, std::abs(eb.mean));
        continue;
      }
      ++c.noisyChannels;
      const double z = std::abs(ea.mean - eb.mean) / std::sqrt(variance);
      if (z > c.largestZ) {
        c.largestZ = z;
        c.largestZPixel = i;
      }
      differenceSum += ea.mean - eb.mean;
      varianceSum += variance;
    }
  }
  c.summedStandardError = std::sqrt(varianceSum);
  c.summedZ = varianceSum > 0 ? differenceSum / c.summedStandardError : 0;
  return c;
}

}  // namespace hairvk::test
