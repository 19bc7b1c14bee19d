// libFuzzer target: EXR images, as environment maps are read (parseExr)
// and as `hairvk info` reads any EXR (summarizeExr): an input of even size
// goes to the first, odd to the second, so each costs one OpenEXR open (a
// slow header, 1.7 s under ASan, must not take twice that).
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
    if (size % 2 == 0)
      hairvk::parseExr(bytes, "fuzz.exr");
    else
      hairvk::summarizeExr(bytes, "fuzz.exr");
  } catch (const hairvk::InputError&) {
  }
  return 0;
}
