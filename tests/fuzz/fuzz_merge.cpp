// libFuzzer target: hairvk merge's checks and sums (RenderMerge) over two
// parts parsed from one input: its first 4 bytes (little-endian) say how
// many of the rest are the first part's EXR, the remainder is the second's.
// Anything but a clean InputError (a crash, a sanitizer report, another
// exception) is a finding.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "errors.h"
#include "io/image_io.h"
#include "render/render_merge.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 4) return 0;
  const size_t firstSize =
      std::min<size_t>(size - 4, uint32_t(data[0]) | uint32_t(data[1]) << 8 | uint32_t(data[2]) << 16 |
                                     uint32_t(data[3]) << 24);
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 4, size - 4);
  try {
    hairvk::RenderMerge merge;
    merge.add(hairvk::parseExr(bytes.substr(0, firstSize), "a.exr", hairvk::ExrChannels::ColourAndAovs), "a.exr");
    merge.add(hairvk::parseExr(bytes.substr(firstSize), "b.exr", hairvk::ExrChannels::ColourAndAovs), "b.exr");
    merge.result();
  } catch (const hairvk::InputError&) {
  }
  return 0;
}
