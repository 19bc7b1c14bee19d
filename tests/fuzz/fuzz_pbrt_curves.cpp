// libFuzzer target: pbrt curves (parsePbrtCurves). Include is refused, so
// the input alone is read. Anything but a clean InputError (a crash, a
// sanitizer report, another exception) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "errors.h"
#include "io/pbrt_curves.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto noIncludes = [](const std::string& path) -> std::string {
    throw hairvk::InputError(path + ": Include is not read while fuzzing");
  };
  try {
    hairvk::parsePbrtCurves(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.pbrt", noIncludes);
  } catch (const hairvk::InputError&) {
  }
  return 0;
}
