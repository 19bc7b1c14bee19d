#include "render/render_merge.h"

#include <cmath>
#include <limits>

#include "errors.h"

namespace hairvk {

namespace {

// An EXR int attribute holds the result's spp.
constexpr uint64_t kMaxMergedSpp = uint64_t(std::numeric_limits<int32_t>::max());

std::string sizeText(uint32_t width, uint32_t height) { return std::to_string(width) + "x" + std::to_string(height); }

}  // namespace

void RenderMerge::add(const ExrFile& part, const std::string& name) {
  if (!part.metadataProblem.empty()) throw InputError(name + ": " + part.metadataProblem);
  const ImageMetadata& metadata = part.metadata;
  if (metadata.spp == 0) throw InputError(name + ": no spp attribute (not written by hairvk render?)");
  if (metadata.seeds.empty()) throw InputError(name + ": no seed attribute (not written by hairvk render?)");
  if (metadata.sceneHash.empty())
    throw InputError(name + ": no hairvk:sceneHash attribute (not written by this version of hairvk render), so "
                     "nothing shows it is a render of the same scene as the others");
  const AovSet aovs = parseAovList(metadata.aovs, name + ": hairvk:aovs");
  if (parts_ > 0) {
    if (metadata.sceneHash != metadata_.sceneHash)
      throw InputError(name + ": a render of another scene: its hairvk:sceneHash " + metadata.sceneHash +
                       " differs from " + firstName_ + "'s " + metadata_.sceneHash);
    if (part.image.width != film_.width || part.image.height != film_.height)
      throw InputError(name + ": " + sizeText(part.image.width, part.image.height) + " differs from " + firstName_ +
                       "'s " + sizeText(film_.width, film_.height));
    if (aovs != aovs_)
      throw InputError(name + ": holds the AOVs \"" + metadata.aovs + "\", " + firstName_ + " \"" + metadata_.aovs +
                       "\"; parts to merge must hold the same passes");
  }
  std::map<uint32_t, std::string> seeds = seedFrom_;
  for (uint32_t seed : metadata.seeds) {
    const auto [at, fresh] = seeds.emplace(seed, name);
    if (!fresh)
      throw InputError(name + ": seed " + std::to_string(seed) + " is also in " + at->second +
                       ": the same samples would count twice");
  }
  const uint64_t spp = uint64_t(metadata_.spp) + metadata.spp;
  if (spp > kMaxMergedSpp)
    throw InputError(name + ": the inputs' spp sum to " + std::to_string(spp) + " with this one, more than " +
                     std::to_string(kMaxMergedSpp) + ", the most an output's spp attribute holds");
  for (size_t i = 0; i < part.image.pixels.size(); ++i) {
    const glm::vec3 pixel = part.image.pixels[i];
    if (!std::isfinite(pixel.x) || !std::isfinite(pixel.y) || !std::isfinite(pixel.z))
      throw InputError(name + ": pixel (" + std::to_string(i % part.image.width) + ", " +
                       std::to_string(i / part.image.width) + ") is not finite");
  }
  // Sums rebuilt from the means, so each part weighs by its spp.
  const Film partFilm = filmFromImage(part.image, metadata.spp, aovs, name);

  if (parts_ == 0) {
    firstName_ = name;
    metadata_ = metadata;
    metadata_.spp = 0;
    metadata_.renderSeconds = 0;
    metadata_.seeds.clear();
    aovs_ = aovs;
    film_ = Film::empty(part.image.width, part.image.height, aovs);
  }
  film_.add(partFilm);
  for (uint32_t seed : metadata.seeds) metadata_.seeds.push_back(seed);
  seedFrom_ = std::move(seeds);
  metadata_.spp = uint32_t(spp);
  metadata_.renderSeconds += metadata.renderSeconds;
  ++parts_;
}

ExrFile RenderMerge::result() const {
  if (parts_ == 0) throw InputError("merge: no renders to merge");
  ExrFile merged;
  merged.image = film_.image();
  merged.metadata = metadata_;
  merged.metadata.seed = metadata_.seeds.front();
  return merged;
}

}  // namespace hairvk
