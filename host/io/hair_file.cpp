#include "io/hair_file.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <string_view>
#include <vector>

#include "errors.h"
#include "io/input_file.h"
#include "io/output_file.h"

namespace hairvk {
namespace {

static_assert(std::endian::native == std::endian::little, ".hair files are little-endian");

constexpr std::size_t kHeaderBytes = 128;
constexpr float kMaxFloat = std::numeric_limits<float>::max();

enum HairArrayBit : uint32_t {
  kHasSegments = 1u << 0,
  kHasPoints = 1u << 1,
  kHasThickness = 1u << 2,
  kHasTransparency = 1u << 3,
  kHasColor = 1u << 4,
};

// The file's bytes; reads are in bounds once the sizes are checked.
class HairFileBytes {
 public:
  HairFileBytes(const std::string& path, std::string_view bytes) : path_(path), bytes_(bytes) {}

  template <typename T>
  T read(std::size_t offset) const {
    T value;
    std::memcpy(&value, bytes_.data() + offset, sizeof(T));
    return value;
  }

  template <typename T>
  std::vector<T> readArray(std::size_t offset, std::size_t count) const {
    std::vector<T> values(count);
    std::memcpy(values.data(), bytes_.data() + offset, count * sizeof(T));
    return values;
  }

  std::size_t size() const { return bytes_.size(); }

  [[noreturn]] void fail(const std::string& problem) const {
    throw InputError("hair file '" + path_ + "': " + problem);
  }

  // Every value finite and within [lo, hi]; names the first bad one.
  void checkValues(const std::vector<float>& values, const char* what, float lo, float hi,
                   std::size_t componentsPerPoint) const {
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!std::isfinite(values[i]) || values[i] < lo || values[i] > hi) {
        fail(std::string(what) + " of point " + std::to_string(i / componentsPerPoint) + " is " +
             std::to_string(values[i]) + " (must be finite" + (lo > -kMaxFloat ? " and >= " + std::to_string(lo) : "") +
             (hi < kMaxFloat ? " and <= " + std::to_string(hi) : "") + ")");
      }
    }
  }

 private:
  std::string path_;
  std::string_view bytes_;
};

}  // namespace

HairModel loadHairFile(const std::string& path) {
  return parseHairFile(readInputFile(path, "the hair file", kMaxHairFileBytes), path);
}

HairModel parseHairFile(std::string_view bytes, const std::string& name) {
  const HairFileBytes file(name, bytes);
  if (file.size() < kHeaderBytes) {
    file.fail("truncated header: " + std::to_string(file.size()) + " bytes, the header alone is 128");
  }
  if (std::memcmp(file.readArray<char>(0, 4).data(), "HAIR", 4) != 0) {
    file.fail("wrong magic (not a .hair file): expected \"HAIR\"");
  }
  const uint32_t strandCount = file.read<uint32_t>(4);
  const uint32_t pointCount = file.read<uint32_t>(8);
  const uint32_t arrays = file.read<uint32_t>(12);
  const uint32_t defaultSegments = file.read<uint32_t>(16);
  const float defaultThickness = file.read<float>(20);
  if (strandCount == 0) {
    file.fail("zero strands");
  }
  if (!(arrays & kHasPoints)) {
    file.fail("no points array (bit 1 of the array flags is clear)");
  }

  // Sizes in 64 bits: 32-bit counts times element sizes cannot overflow them.
  const uint64_t points64 = pointCount;
  uint64_t expectedBytes = kHeaderBytes;
  const uint64_t segmentsOffset = expectedBytes;
  if (arrays & kHasSegments) expectedBytes += 2 * uint64_t(strandCount);
  const uint64_t pointsOffset = expectedBytes;
  expectedBytes += 12 * points64;
  const uint64_t thicknessOffset = expectedBytes;
  if (arrays & kHasThickness) expectedBytes += 4 * points64;
  const uint64_t transparencyOffset = expectedBytes;
  if (arrays & kHasTransparency) expectedBytes += 4 * points64;
  const uint64_t colorOffset = expectedBytes;
  if (arrays & kHasColor) expectedBytes += 12 * points64;
  if (file.size() < expectedBytes) {
    file.fail("truncated: the header's counts (" + std::to_string(strandCount) + " strands, " +
              std::to_string(pointCount) + " points) need " + std::to_string(expectedBytes) + " bytes, the file has " +
              std::to_string(file.size()));
  }
  if (file.size() > expectedBytes) {
    file.fail("file size " + std::to_string(file.size()) + " bytes disagrees with the header's counts, which need " +
              std::to_string(expectedBytes));
  }

  // Checked before the per-strand table is sized by the header's count.
  if (strandCount > pointCount) {
    file.fail(std::to_string(strandCount) + " strands but " + std::to_string(pointCount) +
              " points: every strand has at least one point");
  }

  HairModel model;
  model.strandFirstPoint.resize(std::size_t(strandCount) + 1);
  const std::vector<uint16_t> segments = (arrays & kHasSegments)
                                             ? file.readArray<uint16_t>(segmentsOffset, strandCount)
                                             : std::vector<uint16_t>();
  uint64_t pointsNeeded = 0;
  for (uint32_t strand = 0; strand < strandCount; ++strand) {
    model.strandFirstPoint[strand] = uint32_t(pointsNeeded);
    pointsNeeded += uint64_t(segments.empty() ? defaultSegments : segments[strand]) + 1;
    if (pointsNeeded > std::numeric_limits<uint32_t>::max()) {
      file.fail("segment counts overflow: the strands need more than 2^32 - 1 points");
    }
  }
  if (pointsNeeded != pointCount) {
    file.fail("point count mismatch: the strands' segment counts need " + std::to_string(pointsNeeded) +
              " points, the header says " + std::to_string(pointCount));
  }
  model.strandFirstPoint[strandCount] = pointCount;

  const std::vector<float> coords = file.readArray<float>(pointsOffset, 3 * points64);
  file.checkValues(coords, "position", -kMaxFloat, kMaxFloat, 3);
  model.points.resize(pointCount);
  std::memcpy(model.points.data(), coords.data(), coords.size() * sizeof(float));

  if (arrays & kHasThickness) {
    model.radii = file.readArray<float>(thicknessOffset, pointCount);
    file.checkValues(model.radii, "thickness", 0.0f, kMaxFloat, 1);
    for (float& r : model.radii) r *= 0.5f;
  } else {
    if (!std::isfinite(defaultThickness) || defaultThickness < 0.0f) {
      file.fail("default thickness is " + std::to_string(defaultThickness) + " (must be finite and >= 0)");
    }
    model.radii.assign(pointCount, 0.5f * defaultThickness);
  }

  if (arrays & kHasTransparency) {
    file.checkValues(file.readArray<float>(transparencyOffset, pointCount), "transparency", 0.0f, 1.0f, 1);
  }

  if (arrays & kHasColor) {
    const std::vector<float> colors = file.readArray<float>(colorOffset, 3 * points64);
    file.checkValues(colors, "colour", 0.0f, kMaxFloat, 3);
    model.strandColor.resize(strandCount);
    for (uint32_t strand = 0; strand < strandCount; ++strand) {
      const uint32_t first = model.strandFirstPoint[strand];
      const uint32_t end = model.strandFirstPoint[strand + 1];
      glm::dvec3 sum(0.0);
      for (uint32_t k = first; k < end; ++k) {
        sum += glm::dvec3(colors[3 * k], colors[3 * k + 1], colors[3 * k + 2]);
      }
      model.strandColor[strand] = glm::vec3(sum / double(end - first));
    }
  }
  return model;
}

namespace {

template <typename T>
void appendBytes(std::string& bytes, const std::vector<T>& values) {
  bytes.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
}

}  // namespace

std::string hairFileBytes(const HairFileContents& c) {
  std::string bytes = "HAIR";
  appendBytes(bytes, std::vector<uint32_t>{c.strandCount, c.pointCount, c.arrays, c.defaultSegments});
  appendBytes(bytes, std::vector<float>{c.defaultThickness, c.defaultTransparency, c.defaultColor[0],
                                        c.defaultColor[1], c.defaultColor[2]});
  bytes.resize(kHeaderBytes, '\0');  // the info text
  appendBytes(bytes, c.segments);
  appendBytes(bytes, c.points);
  appendBytes(bytes, c.thickness);
  appendBytes(bytes, c.transparency);
  appendBytes(bytes, c.colors);
  return bytes;
}

HairFileContents hairFileContentsOf(const HairModel& model) {
  HairFileContents c;
  c.strandCount = uint32_t(model.strandCount());
  c.pointCount = uint32_t(model.points.size());
  c.arrays = kHasSegments | kHasPoints | kHasThickness | (model.strandColor.empty() ? 0u : kHasColor);
  for (std::size_t strand = 0; strand < model.strandCount(); ++strand) {
    const uint32_t points = model.strandFirstPoint[strand + 1] - model.strandFirstPoint[strand];
    if (points == 0 || points > 65536)
      throw InputError("hair file: strand " + std::to_string(strand) + " has " + std::to_string(points) +
                       " points; the .hair format stores 1 to 65,536 per strand");
    c.segments.push_back(uint16_t(points - 1));
  }
  c.points.resize(3 * model.points.size());
  std::memcpy(c.points.data(), model.points.data(), c.points.size() * sizeof(float));
  for (float radius : model.radii) c.thickness.push_back(2.0f * radius);
  for (std::size_t strand = 0; strand < model.strandColor.size(); ++strand)
    for (uint32_t k = model.strandFirstPoint[strand]; k < model.strandFirstPoint[strand + 1]; ++k)
      for (int channel = 0; channel < 3; ++channel) c.colors.push_back(model.strandColor[strand][channel]);
  return c;
}

void writeHairFile(const std::string& path, const HairModel& model) {
  writeFileAtomically(path, hairFileBytes(hairFileContentsOf(model)));
}

}  // namespace hairvk
