// hairvk merge: renders of one scene with different seeds averaged by spp
// (render/render_merge.h checks each), read one at a time. The output may
// be none of the inputs, and no input may be given twice.
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "cmd/commands.h"
#include "errors.h"
#include "io/input_file.h"
#include "io/output_file.h"
#include "io/image_io.h"
#include "render/film.h"
#include "render/host_memory_plan.h"
#include "render/render_merge.h"
#include "vk/context.h"

namespace hairvk {

namespace {

// Host memory a merge of `path`'s size holds, planned from its header
// before it is read (a 16384 x 16384 render is some 20 GB): the running
// film and a part, the result and its encoding, each with every AOV when
// the file has channels besides R, G and B (an upper bound), and the
// file's bytes. 0 when the header shows no size (the reader then names the
// problem).
uint64_t mergePlannedBytes(const std::string& path) {
  const std::optional<DeclaredExr> exr = declaredExr(path);
  if (!exr) return 0;
  AovSet every;
  if (exr->channels > 3)
    for (Aov aov : kAllAovs) every.add(aov);
  const uint64_t image = exr->pixels * (sizeof(glm::vec3) + aovChannelNames(every).size() * sizeof(float));
  return filmHostBytes(exr->pixels, every) + 3 * image + exr->fileBytes;
}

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

  const uint64_t limit = args.maxHostMemoryBytes.value_or(kDefaultHostMemoryLimit);
  RenderMerge merge;
  for (const std::string& path : inputs) {
    if (const uint64_t planned = mergePlannedBytes(path); planned > limit)
      throw InputError(path + ": merging an image of the size its header declares plans " + vk::formatBytes(planned) +
                       " of host memory, more than the limit of " + vk::formatBytes(limit) + " (" +
                       kHostMemoryLimitRemedy + ")");
    merge.add(readExr(path, ExrChannels::ColourAndAovs), path);
  }
  ExrFile merged = merge.result();
  // The first input's camera (the scene hash makes it every input's) and
  // merge's own command line.
  merged.metadata.commandLine = args.commandLine;
  writeImage(output, merged.image, merged.metadata);
  std::fprintf(stderr, "merge: wrote %s (%u spp from %zu renders)\n", output.c_str(), merged.metadata.spp, inputs.size());
  return 0;
}

}  // namespace hairvk
