// Rendered images on disk: OpenEXR (linear float RGB, with the render's
// metadata as header attributes, docs/outputs.md) or PNG (sRGB-encoded,
// through libpng), chosen by the file name's extension. Both are written to
// a temporary name and renamed, so a failure never replaces a good file.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

namespace hairvk {

// A float channel of an EXR beside R, G, B: a pass (AOV) such as "A",
// "Z" or "N.X" (docs/outputs.md), one value a pixel in the pixels' order.
struct ImageChannel {
  std::string name;
  std::vector<float> values;
};

struct RgbImage {
  RgbImage() = default;
  RgbImage(uint32_t width, uint32_t height, std::vector<glm::vec3> pixels)
      : width(width), height(height), pixels(std::move(pixels)) {}

  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<glm::vec3> pixels;  // row-major, top row first, linear radiance
  // Written to EXR after R, G, B and read back from one; PNG has none.
  std::vector<ImageChannel> channels;

  // The channel called `name`, or null.
  const ImageChannel* channel(std::string_view name) const;
};

// A 4x4 matrix as pbrt-v4 writes one into an EXR m44f attribute: [row][column]
// of the matrix that maps a column vector (x, y, z, 1) multiplied from the
// left (Imath's row-vector convention reads it transposed).
using Matrix4 = std::array<std::array<float, 4>, 4>;

// Where the image sits in the world, as pbrt-v4's perspective camera
// defines it (docs/outputs.md): camera space has +x right and +y up in the
// image and +z the viewing direction; NDC is 0.5 + 0.5 * the screen
// position, the screen's shorter side spanning [-1, 1] with +y up, and
// NDC z pbrt's depth between planes at 0.01 and 1000.
struct CameraTransforms {
  Matrix4 worldToCamera{};
  Matrix4 worldToNdc{};
};

// Stored as EXR attributes "spp" (int), "seed" (string: the unsigned
// decimal, as an int attribute would store seeds of 2^31 and above
// negative), "renderTimeSeconds" (double), "scene" (string),
// "hairvk:sceneHash" (string, sceneHash()), "hairvk:seeds" (string, the
// seeds averaged into the image, comma-separated), "sampler" and
// "pixelFilter" (strings, e.g. "sobol" and "blackman-harris 1.5": the name
// and width in pixels), "hairvk:commandLine" (string) and the standard
// "worldToCamera" and "worldToNDC" (m44f). Every EXR also gets
// "hairvk:version" and "hairvk:gitCommit" (the build that wrote it) and
// "chromaticities" (Rec. 709 / sRGB primaries, D65 white).
struct ImageMetadata {
  uint32_t spp = 0;
  uint32_t seed = 0;
  double renderSeconds = 0;
  std::string scene;
  std::string sceneHash;        // empty: not written
  std::vector<uint32_t> seeds;  // empty: written as {seed}
  std::string sampler;
  std::string pixelFilter;
  std::string commandLine;                 // empty: not written
  std::optional<CameraTransforms> camera;  // none: not written
  // "hairvk:aovs": the passes the image's channels hold, as aovListText
  // writes them ("alpha,depth"); empty: none (and not written).
  std::string aovs;
};

enum class ImageFormat { Exr, Png };

// Throws InputError unless the path ends in .exr or .png.
ImageFormat imageFormatOf(const std::string& path);

// PNG keeps none of `metadata`.
void writeImage(const std::string& path, const RgbImage& image, const ImageMetadata& metadata);

// A PNG of `image` through libpng: RGB, 8 or 16 bits a channel, each channel
// times `scale` clamped to [0, 1] (non-finite values as 0) and encoded with
// the sRGB transfer curve, with the sRGB chunk (and the gAMA and cHRM the
// PNG specification asks to accompany it). Throws InputError.
enum class PngBitDepth { Eight = 8, Sixteen = 16 };
void writePng(const std::string& path, const RgbImage& image, PngBitDepth depth, double scale = 1);

// The chromaticities every EXR carries: Rec. 709 / sRGB primaries and the
// D65 white point, CIE xy.
struct Chromaticities {
  float redX, redY, greenX, greenY, blueX, blueY, whiteX, whiteY;
};
constexpr Chromaticities kRec709Chromaticities{0.64f, 0.33f, 0.30f, 0.60f, 0.15f, 0.06f, 0.3127f, 0.3290f};

struct ExrFile {
  RgbImage image;
  ImageMetadata metadata;  // fields missing from the file stay at their defaults
  // Why one of the attributes above is present but unusable (an spp of -1,
  // a seed that is not an unsigned 32-bit decimal); empty if none is. An
  // environment map may carry anything; merge refuses such a file.
  std::string metadataProblem;
  // The build that wrote the file (hairvk:version, hairvk:gitCommit), and
  // its chromaticities; empty or none when it has none.
  std::string writtenByVersion;
  std::string writtenByCommit;
  std::optional<Chromaticities> chromaticities;
};

// Reads the R, G, B channels of a scanline or tiled EXR of at most
// kMaxExrSide pixels a side; a file without all three (a luminance-only Y
// image) is refused rather than read with zeros. With ColourAndAovs, also
// the channels of the passes its hairvk:aovs attribute names (those it
// has; a caller that needs them checks), into image.channels. Throws
// InputError.
enum class ExrChannels { Colour, ColourAndAovs };
ExrFile readExr(const std::string& path, ExrChannels channels = ExrChannels::Colour);

// The same for an EXR file's bytes already in memory; `name` is the file
// named in messages.
ExrFile parseExr(std::string_view bytes, const std::string& name, ExrChannels channels = ExrChannels::Colour);

// The size an EXR file's header declares (its first part's data window),
// from the header's bytes alone (the file's start; a header cut short shows
// none): what the host memory plan counts before the image is read. None
// when the bytes show no data window; any size when the window is
// malformed (readExr refuses it).
struct ImageSize {
  int64_t width = 0;
  int64_t height = 0;
  uint32_t channels = 0;  // in the header's channel list (EXR; 3 for .hdr)
};
std::optional<ImageSize> exrImageSize(std::string_view headerBytes);

// What `hairvk info` shows of any single-part EXR (every channel, whatever
// its type): its size, each channel's mean over its finite values and count
// of non-finite ones, and every header attribute as text.
struct ExrChannelSummary {
  std::string name;
  std::string type;  // "half", "float", "uint"
  double finiteMean = 0;
  uint64_t nonFinite = 0;
};
struct ExrAttributeText {
  std::string name;
  std::string type;
  std::string value;
};
struct ExrSummary {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<ExrChannelSummary> channels;  // in the file's (alphabetical) order
  std::vector<ExrAttributeText> attributes;  // in the file's (alphabetical) order
};
// Throws InputError when the file is missing or not a readable EXR.
ExrSummary summarizeExr(const std::string& path);
// The same for an EXR file's bytes already in memory; `name` is the file
// named in messages.
ExrSummary summarizeExr(std::string_view bytes, const std::string& name);

// The largest side of an EXR image read or written, the largest resolution
// a scene or --res may ask for: a bound on what a damaged header can make
// the reader allocate.
constexpr int kMaxExrSide = 16384;


// Linear to the sRGB transfer curve, [0, 1] in and out.
double linearToSrgb(double linear);

}  // namespace hairvk
