#include "render/film.h"

#include <algorithm>
#include <array>
#include <stdexcept>

#include "errors.h"

namespace hairvk {

namespace {

// What Z holds where no sample hit anything: Blender's value for the
// background (Cycles' depth pass), finite so that every channel stays
// finite and compositing arithmetic on it stays defined.
constexpr float kDepthOfNothing = 1e10f;

// The channels of one AOV (aovChannelNames).
std::vector<std::string> channelsOf(Aov aov) { return aovChannelNames(AovSet{uint32_t(aov)}); }

// The variance of the mean of n samples of sum s and sum of squares q: the
// samples' unbiased variance over n; 0 for fewer than two samples.
double varianceOfMean(double s, double q, uint32_t n) {
  if (n < 2) return 0;
  return std::max(0.0, (q - s * s / n) / (double(n) * (n - 1)));
}

}  // namespace

Film Film::empty(uint32_t width, uint32_t height, AovSet aovs) {
  Film film;
  film.width = width;
  film.height = height;
  film.aovs = aovs;
  const size_t pixels = size_t(width) * height;
  film.sum.assign(pixels, glm::dvec3(0));
  film.sumSquares = film.sum;
  if (aovs.needsPrimaryHit()) {
    film.coverageSum.assign(pixels, 0);
    film.depthSum.assign(pixels, 0);
    film.normalSum.assign(pixels, glm::dvec3(0));
    film.tangentSum.assign(pixels, glm::dvec3(0));
  }
  return film;
}

void Film::add(const Film& other) {
  if (other.aovs != aovs || other.sum.size() != sum.size())
    throw std::logic_error("Film::add: a film of other pixels or AOVs");
  for (size_t i = 0; i < sum.size(); ++i) {
    sum[i] += other.sum[i];
    sumSquares[i] += other.sumSquares[i];
  }
  for (size_t i = 0; i < coverageSum.size(); ++i) {
    coverageSum[i] += other.coverageSum[i];
    depthSum[i] += other.depthSum[i];
    normalSum[i] += other.normalSum[i];
    tangentSum[i] += other.tangentSum[i];
  }
  samplesPerPixel += other.samplesPerPixel;
}

RgbImage Film::mean() const {
  RgbImage image;
  image.width = width;
  image.height = height;
  image.pixels.resize(sum.size());
  for (size_t i = 0; i < sum.size(); ++i)
    image.pixels[i] = samplesPerPixel > 0 ? glm::vec3(sum[i] / double(samplesPerPixel)) : glm::vec3(0);
  return image;
}

RgbImage Film::image() const {
  RgbImage image = mean();
  const size_t pixels = sum.size();
  const double n = double(samplesPerPixel);
  auto channel = [&](const std::string& name, auto value) {
    ImageChannel c{name, std::vector<float>(pixels)};
    for (size_t i = 0; i < pixels; ++i) c.values[i] = n > 0 ? float(value(i)) : 0.0f;
    image.channels.push_back(std::move(c));
  };
  if (aovs.has(Aov::Alpha)) channel("A", [&](size_t i) { return coverageSum[i] / n; });
  if (aovs.has(Aov::Depth))
    channel("Z", [&](size_t i) { return coverageSum[i] > 0 ? depthSum[i] / coverageSum[i] : kDepthOfNothing; });
  const std::vector<std::string> normal = channelsOf(Aov::Normal), tangent = channelsOf(Aov::Tangent),
                                 variance = channelsOf(Aov::Variance);
  for (int k = 0; k < 3 && aovs.has(Aov::Normal); ++k) channel(normal[k], [&](size_t i) { return normalSum[i][k] / n; });
  for (int k = 0; k < 3 && aovs.has(Aov::Tangent); ++k)
    channel(tangent[k], [&](size_t i) { return tangentSum[i][k] / n; });
  for (int k = 0; k < 3 && aovs.has(Aov::Variance); ++k)
    channel(variance[k], [&](size_t i) { return varianceOfMean(sum[i][k], sumSquares[i][k], samplesPerPixel); });
  if (aovs.has(Aov::Samples)) channel("samples", [&](size_t) { return n; });
  return image;
}

Film filmFromImage(const RgbImage& image, uint32_t spp, AovSet aovs, const std::string& path) {
  Film film = Film::empty(image.width, image.height, aovs);
  film.samplesPerPixel = spp;
  // The channels of `aov`, or none when the film has no such AOV.
  auto values = [&](Aov aov) {
    std::vector<const std::vector<float>*> found;
    if (!aovs.has(aov)) return found;
    for (const std::string& name : channelsOf(aov)) {
      const ImageChannel* c = image.channel(name);
      if (!c || c->values.size() != film.sum.size())
        throw InputError(path + ": has no channel " + name + ", which its AOVs (" + aovListText(aovs) + ") need");
      found.push_back(&c->values);
    }
    return found;
  };
  const double n = spp;
  const auto alpha = values(Aov::Alpha), depth = values(Aov::Depth), normal = values(Aov::Normal),
             tangent = values(Aov::Tangent), variance = values(Aov::Variance);
  for (size_t i = 0; i < film.sum.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const double s = double(image.pixels[i][k]) * n;
      film.sum[i][k] = s;
      // Without the variance, as if every sample had been the mean.
      film.sumSquares[i][k] = s * s / n + (variance.empty() ? 0.0 : double((*variance[k])[i]) * n * (n - 1));
      if (!normal.empty()) film.normalSum[i][k] = double((*normal[k])[i]) * n;
      if (!tangent.empty()) film.tangentSum[i][k] = double((*tangent[k])[i]) * n;
    }
    if (!alpha.empty()) film.coverageSum[i] = double((*alpha[0])[i]) * n;
    if (!depth.empty() && film.coverageSum[i] > 0) film.depthSum[i] = double((*depth[0])[i]) * film.coverageSum[i];
  }
  return film;
}

uint64_t filmHostBytes(uint64_t pixels, AovSet aovs) {
  const uint64_t sums = 2 * sizeof(glm::dvec3) + (aovs.needsPrimaryHit() ? 2 * sizeof(double) + 2 * sizeof(glm::dvec3) : 0);
  const uint64_t image = sizeof(glm::vec3) + aovChannelNames(aovs).size() * sizeof(float);
  return pixels * (sums + image);
}

}  // namespace hairvk
