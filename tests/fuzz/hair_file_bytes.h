// The bytes of a .hair file (www.cemyuksel.com/research/hairmodels): a
// 128-byte header, then the arrays its flags name, in the format's order.
// For the fuzz seeds (make_fuzz_seeds) and the bad-input tests.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hairvk::test {

struct HairFileContents {
  uint32_t strandCount = 0;
  uint32_t pointCount = 0;
  uint32_t arrays = 0;  // bit 0 segments, 1 points, 2 thickness, 3 transparency, 4 colour
  uint32_t defaultSegments = 0;
  float defaultThickness = 0.1f;
  float defaultTransparency = 0;
  float defaultColor[3] = {0.5f, 0.4f, 0.3f};
  std::vector<uint16_t> segments;
  std::vector<float> points, thickness, transparency, colors;
};

template <typename T>
void appendBytes(std::string& bytes, const T* values, size_t count) {
  bytes.append(reinterpret_cast<const char*>(values), count * sizeof(T));
}

inline std::string hairFileBytes(const HairFileContents& c) {
  std::string bytes = "HAIR";
  const uint32_t counts[] = {c.strandCount, c.pointCount, c.arrays, c.defaultSegments};
  appendBytes(bytes, counts, 4);
  const float defaults[] = {c.defaultThickness, c.defaultTransparency, c.defaultColor[0], c.defaultColor[1],
                            c.defaultColor[2]};
  appendBytes(bytes, defaults, 5);
  bytes.resize(128, '\0');  // the info text
  appendBytes(bytes, c.segments.data(), c.segments.size());
  appendBytes(bytes, c.points.data(), c.points.size());
  appendBytes(bytes, c.thickness.data(), c.thickness.size());
  appendBytes(bytes, c.transparency.data(), c.transparency.size());
  appendBytes(bytes, c.colors.data(), c.colors.size());
  return bytes;
}

// Two strands of 3 and 2 points with every array.
inline HairFileContents twoStrandHair() {
  HairFileContents c;
  c.strandCount = 2;
  c.pointCount = 5;
  c.arrays = 0x1F;
  c.segments = {2, 1};
  c.points = {0, 0, 0, 0, 1, 0, 0, 2, 0.5f, 3, 0, 0, 3, 1, 0};
  c.thickness = {0.2f, 0.1f, 0.05f, 0.4f, 0.3f};
  c.transparency = {0, 0.5f, 1, 0.25f, 0};
  c.colors = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0.2f, 0.2f, 0.2f, 0.4f, 0.6f, 0.8f};
  return c;
}

}  // namespace hairvk::test
