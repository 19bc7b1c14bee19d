// libFuzzer target: .hair files (parseHairFile). Anything but a clean
// InputError (a crash, a sanitizer report, another exception) is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "errors.h"
#include "io/hair_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    hairvk::parseHairFile(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.hair");
  } catch (const hairvk::InputError&) {
  }
  return 0;
}
