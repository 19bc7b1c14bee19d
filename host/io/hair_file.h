// Reader and writer of Cem Yuksel's .hair format
// (www.cemyuksel.com/research/hairmodels).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/hair_model.h"

namespace hairvk {

// Loads a .hair file. Radii are half the thickness (a diameter). When the
// file has a colour array a strand's colour is the mean of its points'
// colours; without one, strandColor is empty. The transparency array is
// checked (finite, in [0, 1]) but not kept. Throws InputError naming the file
// and the problem for a missing or unreadable file, a wrong magic, a
// truncated file or one with trailing bytes, counts that disagree with each
// other or overflow, zero strands, no points array, and NaN, infinite or
// negative values.
HairModel loadHairFile(const std::string& path);

// The same for a .hair file's bytes already in memory; `name` is the file
// named in messages.
HairModel parseHairFile(std::string_view bytes, const std::string& name);

// A .hair file's fields as they are stored: a 128-byte header, then the
// arrays its flags name, in the format's order. Written as given, well
// formed or not (the bad-input tests and fuzz seeds build broken ones).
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

std::string hairFileBytes(const HairFileContents& contents);

// The contents that store `model`: segments, points and thickness (twice
// the radius) arrays, and colours when the model has strand colours.
// Throws InputError for a strand the format cannot hold (more than 65,536
// points, or none).
HairFileContents hairFileContentsOf(const HairModel& model);

// Writes `model` to `path` atomically (io/output_file.h).
void writeHairFile(const std::string& path, const HairModel& model);

}  // namespace hairvk
