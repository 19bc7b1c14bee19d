// libFuzzer target: OBJ meshes (parseObjFile). Anything but a clean
// InputError (a crash, a sanitizer report, another exception) is a finding.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "errors.h"
#include "io/obj_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream text(std::string(reinterpret_cast<const char*>(data), size));
  try {
    hairvk::parseObjFile(text, "fuzz.obj");
  } catch (const hairvk::InputError&) {
  }
  return 0;
}
