// hairvk convert: a linear EXR to an sRGB-encoded PNG (8 or 16 bits a
// channel) for viewers and the web.
#include <cmath>
#include <cstdio>
#include <string>

#include "cmd/commands.h"
#include "errors.h"
#include "io/image_io.h"
#include "io/output_file.h"
#include "io/scene.h"
#include "render/host_memory_plan.h"
#include "vk/context.h"

namespace hairvk {

namespace {

// Host memory converting `path` holds, planned from its header before it
// is read (a 16384 x 16384 EXR is 3 GiB of pixels): the file's bytes, its
// R, G, B as floats (12 bytes a pixel) and the PNG's samples (3 or 6 bytes
// a pixel) with a row pointer a row. 0 when the header shows no size (the
// reader then names the problem).
uint64_t convertPlannedBytes(const std::string& path, bool sixteenBit) {
  const std::optional<DeclaredExr> exr = declaredExr(path);
  if (!exr) return 0;
  return exr->fileBytes + exr->pixels * (sizeof(glm::vec3) + (sixteenBit ? 6 : 3)) + exr->height * sizeof(void*);
}

}  // namespace

int runCommand(const ConvertArgs& args) {
  if (imageFormatOf(args.output) != ImageFormat::Png)
    throw InputError(args.output + ": convert writes .png; expected an output file name ending in .png");
  checkOutput(args.output, {args.input});
  const uint64_t limit = args.maxHostMemoryBytes.value_or(kDefaultHostMemoryLimit);
  if (const uint64_t planned = convertPlannedBytes(args.input, args.sixteenBit); planned > limit)
    throw InputError(args.input + ": converting an image of the size its header declares plans " +
                     vk::formatBytes(planned) + " of host memory, more than the limit of " + vk::formatBytes(limit) +
                     " (" + kHostMemoryLimitRemedy + ")");
  const ExrFile file = readExr(args.input);
  uint64_t nonFinite = 0;
  for (const glm::vec3& pixel : file.image.pixels)
    for (int k = 0; k < 3; ++k) nonFinite += !std::isfinite(pixel[k]);
  writePng(args.output, file.image, args.sixteenBit ? PngBitDepth::Sixteen : PngBitDepth::Eight,
           std::exp2(args.exposureStops));
  if (nonFinite > 0)
    std::fprintf(stderr, "convert: %s holds %llu non-finite channel values, written as 0\n", args.input.c_str(),
                 (unsigned long long)nonFinite);
  std::fprintf(stderr, "convert: wrote %s\n", args.output.c_str());
  return 0;
}

}  // namespace hairvk
