// libFuzzer target: EXR images, as environment maps are read (parseExr)
// and as `hairvk info` reads any EXR (summarizeExr).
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
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    hairvk::parseExr(bytes, "fuzz.exr");
  } catch (const hairvk::InputError&) {
  }
  try {
    hairvk::summarizeExr(bytes, "fuzz.exr");
  } catch (const hairvk::InputError&) {
  }
  return 0;
}
