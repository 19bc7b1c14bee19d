#include "io/hdr_file.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "errors.h"
#include "io/input_file.h"

namespace hairvk {

namespace {

// Scanlines of this many pixels may be run-length encoded (the format's
// 15-bit length, and Radiance's lower limit below which it writes flat).
constexpr uint32_t kMinEncodedWidth = 8;
constexpr uint32_t kMaxEncodedWidth = 32767;

class HdrReader {
 public:
  HdrReader(std::string_view bytes, const std::string& name) : bytes_(bytes), name_(name) {}

  [[noreturn]] void fail(const std::string& what) const { throw InputError(name_ + ": " + what); }

  bool atEnd() const { return at_ >= bytes_.size(); }
  size_t left() const { return bytes_.size() - at_; }

  // The next line without its '\n'; false at the end of the file.
  bool line(std::string_view& out) {
    if (atEnd()) return false;
    const size_t end = bytes_.find('\n', at_);
    if (end == std::string_view::npos) return false;
    out = bytes_.substr(at_, end - at_);
    at_ = end + 1;
    return true;
  }

  uint8_t byte(uint32_t row) {
    if (atEnd()) fail("truncated: scanline " + std::to_string(row) + " ends after the end of the file");
    return uint8_t(bytes_[at_++]);
  }

  std::string_view peek(size_t n) const { return bytes_.substr(at_, std::min(n, left())); }

 private:
  std::string_view bytes_;
  const std::string& name_;
  size_t at_ = 0;
};

glm::vec3 decodeRgbe(const uint8_t* rgbe) {
  if (rgbe[3] == 0) return glm::vec3(0);
  const float scale = std::ldexp(1.0f, int(rgbe[3]) - 136);
  return glm::vec3((rgbe[0] + 0.5f) * scale, (rgbe[1] + 0.5f) * scale, (rgbe[2] + 0.5f) * scale);
}

// One scanline's RGBE bytes, interleaved, into `rgbe` (4 * width bytes).
void readScanline(HdrReader& in, uint32_t row, uint32_t width, std::vector<uint8_t>& rgbe) {
  const std::string_view start = in.peek(4);
  const bool encoded = width >= kMinEncodedWidth && width <= kMaxEncodedWidth && start.size() == 4 &&
                       uint8_t(start[0]) == 2 && uint8_t(start[1]) == 2 && (uint8_t(start[2]) & 0x80) == 0;
  if (!encoded) {
    for (uint32_t i = 0; i < 4 * width; ++i) rgbe[i] = in.byte(row);
    return;
  }
  for (int i = 0; i < 4; ++i) in.byte(row);
  const uint32_t declared = uint32_t(uint8_t(start[2])) << 8 | uint8_t(start[3]);
  if (declared != width)
    in.fail("scanline " + std::to_string(row) + " says it is " + std::to_string(declared) + " pixels wide, not " +
            std::to_string(width));
  for (uint32_t component = 0; component < 4; ++component) {
    uint32_t x = 0;
    while (x < width) {
      const uint32_t count = in.byte(row);
      const bool run = count > 128;
      const uint32_t length = run ? count - 128 : count;
      if (length == 0 || x + length > width)
        in.fail("scanline " + std::to_string(row) + ": a run of " + std::to_string(length) + " at pixel " +
                std::to_string(x) + " " + (length == 0 ? "is empty" : "goes past the line's end"));
      const uint8_t repeated = run ? in.byte(row) : 0;
      for (uint32_t i = 0; i < length; ++i, ++x) rgbe[4 * x + component] = run ? repeated : in.byte(row);
    }
  }
}

// The fewest bytes a scanline of `width` pixels can take.
uint64_t smallestScanlineBytes(uint32_t width) {
  if (width < kMinEncodedWidth || width > kMaxEncodedWidth) return 4 * uint64_t(width);
  return 4 + 4 * 2 * ((uint64_t(width) + 126) / 127);  // runs of at most 127, 2 bytes each
}

struct HdrHeader {
  uint32_t width = 0;
  uint32_t height = 0;
  bool bottomUp = false;  // "+Y": the first scanline is the bottom row
};

// The header up to and with the resolution line, which `in` is left after.
HdrHeader readHdrHeader(HdrReader& in) {
  std::string_view text;
  if (!in.line(text) || text.substr(0, 2) != "#?")
    in.fail("not a Radiance HDR file: it does not start with a \"#?\" line (such as #?RADIANCE)");
  for (;;) {
    if (!in.line(text)) in.fail("truncated: the header ends without the blank line before the resolution");
    if (text.empty()) break;
    if (text.substr(0, 7) == "FORMAT=" && text != "FORMAT=32-bit_rle_rgbe")
      in.fail("format \"" + std::string(text.substr(7)) + "\" is not read: expected 32-bit_rle_rgbe (RGB)");
  }
  if (!in.line(text)) in.fail("truncated: no resolution line after the header");
  char yAxis[3] = {}, xAxis[3] = {}, rest = 0;
  long long height = 0, width = 0;
  const std::string resolution(text);
  if (std::sscanf(resolution.c_str(), "%2s %lld %2s %lld %c", yAxis, &height, xAxis, &width, &rest) != 4 ||
      (std::strcmp(yAxis, "-Y") != 0 && std::strcmp(yAxis, "+Y") != 0) || std::strcmp(xAxis, "+X") != 0)
    in.fail("resolution line \"" + resolution.substr(0, 64) +
            "\": expected \"-Y HEIGHT +X WIDTH\" or \"+Y HEIGHT +X WIDTH\" (other orientations are not read)");
  if (width < 1 || height < 1 || width > kMaxExrSide || height > kMaxExrSide)
    in.fail("the image is " + std::to_string(width) + " x " + std::to_string(height) + ", expected 1 to " +
            std::to_string(kMaxExrSide) + " pixels a side");
  return {uint32_t(width), uint32_t(height), yAxis[0] == '+'};
}

}  // namespace

std::optional<ImageSize> hdrImageSize(std::string_view headerBytes) {
  const std::string name;  // the reader keeps a reference; its messages are dropped
  HdrReader in(headerBytes, name);
  try {
    const HdrHeader header = readHdrHeader(in);
    return ImageSize{header.width, header.height, 3};
  } catch (const InputError&) {
    return std::nullopt;
  }
}

RgbImage parseHdr(std::string_view bytes, const std::string& name) {
  HdrReader in(bytes, name);
  const HdrHeader header = readHdrHeader(in);
  const uint32_t w = header.width, h = header.height;
  if (uint64_t(h) * smallestScanlineBytes(w) > in.left())
    in.fail("truncated: " + std::to_string(w) + " x " + std::to_string(h) + " pixels need at least " +
            std::to_string(uint64_t(h) * smallestScanlineBytes(w)) + " bytes of scanlines, the file has " +
            std::to_string(in.left()));
  RgbImage image{w, h, std::vector<glm::vec3>(size_t(w) * h)};
  std::vector<uint8_t> rgbe(4 * size_t(w));
  for (uint32_t row = 0; row < h; ++row) {
    readScanline(in, row, w, rgbe);
    glm::vec3* out = &image.pixels[size_t(header.bottomUp ? h - 1 - row : row) * w];
    for (uint32_t x = 0; x < w; ++x) out[x] = decodeRgbe(&rgbe[4 * size_t(x)]);
  }
  return image;
}

RgbImage readHdr(const std::string& path) {
  return parseHdr(readInputFile(path, "the HDR file", kMaxExrFileBytes), path);
}

}  // namespace hairvk
