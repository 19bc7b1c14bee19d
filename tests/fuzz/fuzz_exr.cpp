// libFuzzer target: EXR images, as environment maps are read (parseExr).
// Anything but a clean InputError (a crash, a sanitizer report, another
// exception) is a finding. OpenEXR itself is the system's uninstrumented
// library: the sanitizers see its effects on this project's memory and its
// crashes, not its internal reads.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "errors.h"
#include "io/image_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    hairvk::parseExr(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.exr");
  } catch (const hairvk::InputError&) {
  }
  return 0;
}
