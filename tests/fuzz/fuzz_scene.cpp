// libFuzzer target: scene files (parseScene). The scene is named as if it
// were in scenes/, so the file names the seeds use (floor.obj) resolve.
// Anything but a clean InputError (a crash, a sanitizer report, another
// exception) is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "errors.h"
#include "io/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    hairvk::parseScene(std::string_view(reinterpret_cast<const char*>(data), size), HAIRVK_SCENES_DIR "/fuzz.json");
  } catch (const hairvk::InputError&) {
  }
  return 0;
}
