// Renders of one scene with different seeds, averaged by spp (hairvk
// merge). Every part is checked before it counts (docs/robustness.md): an
// EXR written by hairvk render (or merge) of the same scene (its
// hairvk:sceneHash), the same size and passes, finite, with a usable spp,
// and none of its seeds already counted. Parts are added one at a time into
// one running film, so a merge holds one part and the sums at a time.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "io/image_io.h"
#include "io/scene.h"
#include "render/film.h"

namespace hairvk {

class RenderMerge {
 public:
  // Adds a part read from `name` (the name its errors give); throws
  // InputError when it cannot count, leaving the merge as it was.
  void add(const ExrFile& part, const std::string& name);

  uint32_t parts() const { return parts_; }
  // The merged image with the passes of its parts, and its metadata: the
  // first part's, with spp, seeds and render time summed over the parts.
  // Throws InputError before any part is added.
  ExrFile result() const;

 private:
  uint32_t parts_ = 0;
  std::string firstName_;
  ImageMetadata metadata_;
  AovSet aovs_;
  Film film_;
  std::map<uint32_t, std::string> seedFrom_;  // every seed counted, and the part it came from
};

}  // namespace hairvk
