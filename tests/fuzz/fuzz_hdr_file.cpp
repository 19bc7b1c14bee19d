// libFuzzer target: Radiance HDR images, as environment maps are read
// (parseHdr). Anything but a clean InputError (a crash, a sanitizer report,
// another exception, a non-finite texel) is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "errors.h"
#include "io/hdr_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const hairvk::RgbImage image =
        hairvk::parseHdr(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.hdr");
    if (image.pixels.size() != size_t(image.width) * image.height) std::abort();
    for (const glm::vec3& p : image.pixels)
      if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) std::abort();
  } catch (const hairvk::InputError&) {
  }
  return 0;
}
