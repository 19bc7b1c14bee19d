// hairvk convert: a linear EXR to an sRGB-encoded PNG (8 or 16 bits a
// channel) for viewers and the web.
#include <cmath>
#include <cstdio>
#include <string>

#include "cmd/commands.h"
#include "errors.h"
#include "io/image_io.h"
#include "io/output_file.h"

namespace hairvk {

int runCommand(const ConvertArgs& args) {
  if (imageFormatOf(args.output) != ImageFormat::Png)
    throw InputError(args.output + ": convert writes .png; expected an output file name ending in .png");
  checkOutput(args.output, {args.input});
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
