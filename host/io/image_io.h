// Rendered images on disk: OpenEXR (linear float RGB, with the render's
// metadata as header attributes) or PNG (8-bit sRGB, clamped), chosen by the
// file name's extension. Both are written to a temporary name and renamed,
// so a failure never replaces a good file.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

namespace hairvk {

struct RgbImage {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<glm::vec3> pixels;  // row-major, top row first, linear radiance
};

// Stored as EXR attributes "spp" (int), "seed" (string: the unsigned
// decimal, as an int attribute would store seeds of 2^31 and above
// negative), "renderTimeSeconds" (double), "scene" (string),
// "hairvk:sceneHash" (string, sceneHash()), "hairvk:seeds" (string, the
// seeds averaged into the image, comma-separated), "sampler" and
// "pixelFilter" (strings, e.g. "sobol" and "blackman-harris 1.5": the name
// and width in pixels).
struct ImageMetadata {
  uint32_t spp = 0;
  uint32_t seed = 0;
  double renderSeconds = 0;
  std::string scene;
  std::string sceneHash;        // empty: not written
  std::vector<uint32_t> seeds;  // empty: written as {seed}
  std::string sampler;
  std::string pixelFilter;
};

enum class ImageFormat { Exr, Png };

// Throws InputError unless the path ends in .exr or .png.
ImageFormat imageFormatOf(const std::string& path);

void writeImage(const std::string& path, const RgbImage& image, const ImageMetadata& metadata);

struct ExrFile {
  RgbImage image;
  ImageMetadata metadata;  // fields missing from the file stay at their defaults
  // Why one of the attributes above is present but unusable (an spp of -1,
  // a seed that is not an unsigned 32-bit decimal); empty if none is. An
  // environment map may carry anything; merge refuses such a file.
  std::string metadataProblem;
};

// Reads the R, G, B channels of a scanline or tiled EXR of at most
// kMaxExrSide pixels a side; a file without all three (a luminance-only Y
// image) is refused rather than read with zeros. Throws InputError.
ExrFile readExr(const std::string& path);

// The same for an EXR file's bytes already in memory; `name` is the file
// named in messages.
ExrFile parseExr(std::string_view bytes, const std::string& name);

// The largest side of an EXR image read or written, the largest resolution
// a scene or --res may ask for: a bound on what a damaged header can make
// the reader allocate.
constexpr int kMaxExrSide = 16384;

// Linear to the sRGB transfer curve, [0, 1] in and out.
double linearToSrgb(double linear);

}  // namespace hairvk
