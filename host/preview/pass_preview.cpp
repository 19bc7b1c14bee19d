#include "preview/pass_preview.h"

#include <cstdint>
#include <vector>

namespace hairvk {

namespace {

// Gives each pixel of `line` (indices into `pixels`) that `held` marks 0
// the value of the nearest one it marks 1 (of two as near, the earlier);
// false when the line has none.
bool fillFromNearest(std::vector<glm::vec3>& pixels, const std::vector<size_t>& line,
                     const std::vector<uint8_t>& held) {
  constexpr size_t kNone = SIZE_MAX;
  const size_t n = line.size();
  std::vector<size_t> previous(n);  // per position, the last held position at or before it
  size_t last = kNone;
  for (size_t k = 0; k < n; ++k) {
    if (held[line[k]]) last = k;
    previous[k] = last;
  }
  if (last == kNone) return false;
  size_t next = kNone;
  for (size_t k = n; k-- > 0;) {
    if (held[line[k]]) {
      next = k;
      continue;
    }
    const size_t before = previous[k];
    const size_t from = before == kNone ? next : next == kNone ? before : (k - before <= next - k ? before : next);
    pixels[line[k]] = pixels[line[from]];
  }
  return true;
}

}  // namespace

RgbImage previewImage(const GpuRenderer& renderer) {
  RgbImage image = renderer.meanImage();
  const uint32_t width = image.width, height = image.height;
  std::vector<uint8_t> held(image.pixels.size());
  bool all = true;
  for (size_t i = 0; i < held.size(); ++i) {
    held[i] = renderer.pixelSamples(i) > 0;
    all = all && held[i];
  }
  if (all) return image;
  // Along the rows, then down the columns from the rows that had samples.
  std::vector<size_t> line(width);
  std::vector<uint8_t> rowFilled(image.pixels.size());
  for (uint32_t y = 0; y < height; ++y) {
    for (uint32_t x = 0; x < width; ++x) line[x] = size_t(y) * width + x;
    if (fillFromNearest(image.pixels, line, held))
      for (size_t i : line) rowFilled[i] = 1;
  }
  line.resize(height);
  for (uint32_t x = 0; x < width; ++x) {
    for (uint32_t y = 0; y < height; ++y) line[y] = size_t(y) * width + x;
    fillFromNearest(image.pixels, line, rowFilled);
  }
  return image;
}

}  // namespace hairvk
