#include "io/scene_hash.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <string_view>

#include "io/input_file.h"

namespace hairvk {

namespace {

class Fnv1a64 {
 public:
  // Each part is preceded by its length, so moving bytes from one file to
  // the next changes the hash.
  void add(std::string_view bytes) {
    const uint64_t size = bytes.size();
    addRaw(std::string_view(reinterpret_cast<const char*>(&size), sizeof size));
    addRaw(bytes);
  }
  uint64_t value() const { return hash_; }

 private:
  void addRaw(std::string_view bytes) {
    for (unsigned char byte : bytes) hash_ = (hash_ ^ byte) * 0x100000001b3ull;
  }
  uint64_t hash_ = 0xcbf29ce484222325ull;
};

}  // namespace

std::vector<std::string> filesReadBy(const Scene& scene) {
  std::vector<std::string> files = {scene.path};
  for (const ObjectDesc& object : scene.objects) {
    if (!object.file.empty()) files.push_back(object.file);
    if (!object.scalpMeshFile.empty()) files.push_back(object.scalpMeshFile);
  }
  for (const LightDesc& light : scene.lights)
    if (!light.mapFile.empty()) files.push_back(light.mapFile);
  return files;
}

std::string sceneHash(const Scene& scene, std::string_view edits) {
  Fnv1a64 hash;
  for (const std::string& file : filesReadBy(scene))
    hash.add(readInputFile(file, "a file of the scene", std::max(kMaxHairFileBytes, kMaxExrFileBytes)));
  hash.add(std::to_string(scene.camera.width) + "x" + std::to_string(scene.camera.height));
  if (!edits.empty()) hash.add(edits);
  char text[32];
  std::snprintf(text, sizeof text, "fnv1a64:%016llx", (unsigned long long)hash.value());
  return text;
}

}  // namespace hairvk
