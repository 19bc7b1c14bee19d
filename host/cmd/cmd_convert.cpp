// hairvk convert: a linear EXR to an sRGB-encoded PNG (8 or 16 bits a
// channel) for viewers and the web. The work (convertExrToPng) is apart
// from the parsing (runConvertCommand).
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

#include "cmd/cli.h"
#include "cmd/commands.h"
#include "errors.h"
#include "io/image_io.h"
#include "io/output_file.h"

namespace hairvk {

namespace {

const char* kConvertHelp =
    "usage: hairvk convert IN.exr OUT.png [--exposure E] [--16bit]\n"
    "\n"
    "Writes IN.exr's R, G, B (linear) as OUT.png: each channel times 2^E (--exposure, in stops,\n"
    "default 0), clamped to [0, 1], sRGB-encoded, 8 bits a channel or 16 with --16bit, with the PNG\n"
    "sRGB chunk. Non-finite values are written as 0 and counted on stderr. OUT.png is replaced only\n"
    "once the new file is complete.\n";

// The largest |E|: 2^100 already takes any float radiance past 1.
constexpr double kMaxExposureStops = 100;

double exposureStops(const std::string& text) {
  double stops = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), stops);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(stops) ||
      std::abs(stops) > kMaxExposureStops)
    throw InputError("convert: --exposure = '" + text + "' is not a finite number of stops in [-100, 100]");
  return stops;
}

}  // namespace

int convertExrToPng(const ConvertRequest& request) {
  if (imageFormatOf(request.output) != ImageFormat::Png)
    throw InputError(request.output + ": convert writes .png; expected an output file name ending in .png");
  checkOutput(request.output, {request.input});
  const ExrFile file = readExr(request.input);
  uint64_t nonFinite = 0;
  for (const glm::vec3& pixel : file.image.pixels)
    for (int k = 0; k < 3; ++k) nonFinite += !std::isfinite(pixel[k]);
  writePng(request.output, file.image, request.sixteenBit ? PngBitDepth::Sixteen : PngBitDepth::Eight,
           std::exp2(request.exposureStops));
  if (nonFinite > 0)
    std::fprintf(stderr, "convert: %s holds %llu non-finite channel values, written as 0\n", request.input.c_str(),
                 (unsigned long long)nonFinite);
  std::fprintf(stderr, "convert: wrote %s\n", request.output.c_str());
  return 0;
}

int runConvertCommand(const Args& args) {
  if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
    std::fputs(kConvertHelp, stdout);
    return 0;
  }
  Args files, flags;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--exposure") {
      flags.push_back(args[i]);
      if (i + 1 < args.size()) flags.push_back(args[++i]);
    } else if (!args[i].empty() && args[i][0] == '-' && args[i] != "-") {
      flags.push_back(args[i]);
    } else {
      files.push_back(args[i]);
    }
  }
  const Options options("convert", flags, {"--exposure"}, {"--16bit"});
  if (files.size() != 2)
    throw InputError("convert: expected an input .exr and an output .png, got " + std::to_string(files.size()) +
                     " file names\n" + kConvertHelp);
  ConvertRequest request;
  request.input = files[0];
  request.output = files[1];
  if (options.has("--exposure")) request.exposureStops = exposureStops(options.get("--exposure", ""));
  request.sixteenBit = options.has("--16bit");
  return convertExrToPng(request);
}

}  // namespace hairvk
