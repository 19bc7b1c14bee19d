// hairvk merge: renders of one scene with different seeds averaged by spp.
// Every input is checked before it counts (docs/robustness.md): an EXR
// written by hairvk render (or merge) of the same scene (its
// hairvk:sceneHash), the same size, RGB, finite, with a usable spp, and
// none of its seeds already counted. The inputs are read one at a time
// into one running sum.
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "cmd/commands.h"
#include "errors.h"
#include "io/input_file.h"
#include "io/output_file.h"
#include "io/image_io.h"
#include "render/film.h"

namespace hairvk {

namespace {

// An EXR int attribute holds OUT's spp.
constexpr uint64_t kMaxMergedSpp = uint64_t(std::numeric_limits<int32_t>::max());

}  // namespace

int runCommand(const MergeArgs& args) {
  const std::vector<std::string>& inputs = args.inputs;
  const std::string& output = args.output;
  if (imageFormatOf(output) != ImageFormat::Exr) throw InputError(output + ": merge writes .exr only");
  checkOutput(output, inputs);
  std::vector<FileIdentity> identities;
  for (size_t i = 0; i < inputs.size(); ++i) {
    if (const std::string problem = regularFileProblem(inputs[i]); !problem.empty())
      throw InputError(inputs[i] + ": cannot open the EXR file: " + problem);
    FileIdentity identity;
    fileIdentity(inputs[i], identity);
    for (size_t j = 0; j < i; ++j)
      if (identities[j] == identity) throw InputError(inputs[i] + ": the same file as " + inputs[j] + ", given twice");
    identities.push_back(identity);
  }

  ImageMetadata metadata;
  AovSet aovs;
  Film merged;
  std::map<uint32_t, std::string> seedFrom;  // every seed counted, and the input it came from
  uint64_t spp = 0;
  for (size_t n = 0; n < inputs.size(); ++n) {
    const std::string& path = inputs[n];
    const ExrFile file = readExr(path, ExrChannels::ColourAndAovs);
    if (!file.metadataProblem.empty()) throw InputError(path + ": " + file.metadataProblem);
    if (file.metadata.spp == 0) throw InputError(path + ": no spp attribute (not written by hairvk render?)");
    if (file.metadata.sceneHash.empty())
      throw InputError(path + ": no hairvk:sceneHash attribute (not written by this version of hairvk render), so "
                       "nothing shows it is a render of the same scene as the others");
    const AovSet fileAovs = parseAovList(file.metadata.aovs, path + ": hairvk:aovs");
    if (n == 0) {
      metadata = file.metadata;
      metadata.spp = 0;
      metadata.renderSeconds = 0;
      metadata.seeds.clear();
      aovs = fileAovs;
      merged = Film::empty(file.image.width, file.image.height, aovs);
    } else {
      if (file.metadata.sceneHash != metadata.sceneHash)
        throw InputError(path + ": a render of another scene: its hairvk:sceneHash " + file.metadata.sceneHash +
                         " differs from " + inputs[0] + "'s " + metadata.sceneHash);
      if (file.image.width != merged.width || file.image.height != merged.height)
        throw InputError(path + ": " + std::to_string(file.image.width) + "x" + std::to_string(file.image.height) +
                         " differs from " + inputs[0] + "'s " + std::to_string(merged.width) + "x" +
                         std::to_string(merged.height));
      if (fileAovs != aovs)
        throw InputError(path + ": holds the AOVs \"" + file.metadata.aovs + "\", " + inputs[0] + " \"" +
                         metadata.aovs + "\"; parts to merge must hold the same passes");
    }
    for (uint32_t seed : file.metadata.seeds) {
      const auto [at, fresh] = seedFrom.emplace(seed, path);
      if (!fresh)
        throw InputError(path + ": seed " + std::to_string(seed) + " is also in " + at->second +
                         ": the same samples would count twice");
      metadata.seeds.push_back(seed);
    }
    spp += file.metadata.spp;
    if (spp > kMaxMergedSpp)
      throw InputError(path + ": the inputs' spp sum to " + std::to_string(spp) + " with this one, more than " +
                       std::to_string(kMaxMergedSpp) + ", the most an output's spp attribute holds");
    for (size_t i = 0; i < file.image.pixels.size(); ++i) {
      const glm::vec3 pixel = file.image.pixels[i];
      if (!std::isfinite(pixel.x) || !std::isfinite(pixel.y) || !std::isfinite(pixel.z))
        throw InputError(path + ": pixel (" + std::to_string(i % merged.width) + ", " +
                         std::to_string(i / merged.width) + ") is not finite");
    }
    // Sums rebuilt from the means, so each part weighs by its spp.
    merged.add(filmFromImage(file.image, file.metadata.spp, aovs, path));
    metadata.renderSeconds += file.metadata.renderSeconds;
  }
  metadata.spp = uint32_t(spp);
  metadata.seed = metadata.seeds.front();
  // The first input's camera (the scene hash makes it every input's) and
  // merge's own command line.
  metadata.commandLine = args.commandLine;
  writeImage(output, merged.image(), metadata);
  std::fprintf(stderr, "merge: wrote %s (%u spp from %zu renders)\n", output.c_str(), metadata.spp, inputs.size());
  return 0;
}

}  // namespace hairvk
