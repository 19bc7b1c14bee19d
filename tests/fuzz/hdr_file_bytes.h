// Radiance RGBE files written byte by byte, for the loader's tests and the
// fuzz seeds: flat scanlines or run-length encoded ones (runs where a byte
// repeats, literals elsewhere), from RGBE texels given as they are stored.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace hairvk::test {

using Rgbe = std::array<uint8_t, 4>;

inline std::string hdrHeader(uint32_t width, uint32_t height) {
  return "#?RADIANCE\n# written by the hairvk tests\nFORMAT=32-bit_rle_rgbe\nEXPOSURE=1.0\n\n-Y " +
         std::to_string(height) + " +X " + std::to_string(width) + "\n";
}

// One component's bytes of a scanline, run-length encoded: runs of 3 to 127
// equal bytes, literals of at most 128 bytes between them.
inline void encodeComponent(const std::vector<uint8_t>& values, std::string& out) {
  size_t x = 0;
  while (x < values.size()) {
    size_t run = 1;
    while (x + run < values.size() && run < 127 && values[x + run] == values[x]) ++run;
    if (run >= 3) {
      out += char(128 + run);
      out += char(values[x]);
      x += run;
      continue;
    }
    size_t literal = 0;
    while (x + literal < values.size() && literal < 128) {
      size_t ahead = 1;
      while (x + literal + ahead < values.size() && ahead < 3 &&
             values[x + literal + ahead] == values[x + literal]) ++ahead;
      if (ahead >= 3) break;
      ++literal;
    }
    out += char(literal);
    for (size_t i = 0; i < literal; ++i) out += char(values[x + i]);
    x += literal;
  }
}

// texels: row-major, top row first. runLength needs a width in [8, 32767].
inline std::string hdrFileBytes(uint32_t width, uint32_t height, const std::vector<Rgbe>& texels, bool runLength) {
  std::string out = hdrHeader(width, height);
  for (uint32_t row = 0; row < height; ++row) {
    const Rgbe* line = &texels[size_t(row) * width];
    if (!runLength) {
      for (uint32_t x = 0; x < width; ++x)
        for (uint8_t b : line[x]) out += char(b);
      continue;
    }
    out += char(2);
    out += char(2);
    out += char(width >> 8);
    out += char(width & 0xff);
    for (int c = 0; c < 4; ++c) {
      std::vector<uint8_t> component(width);
      for (uint32_t x = 0; x < width; ++x) component[x] = line[x][c];
      encodeComponent(component, out);
    }
  }
  return out;
}

}  // namespace hairvk::test
