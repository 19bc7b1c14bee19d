// hairvk merge: renders of one scene with different seeds averaged by spp
// (render/render_merge.h checks each), read one at a time. The output may
// be none of the inputs, and no input may be given twice.
#include <cstdio>
#include <string>
#include <vector>

#include "cmd/commands.h"
#include "errors.h"
#include "io/input_file.h"
#include "io/output_file.h"
#include "io/image_io.h"
#include "render/render_merge.h"

namespace hairvk {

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

  RenderMerge merge;
  for (const std::string& path : inputs) merge.add(readExr(path, ExrChannels::ColourAndAovs), path);
  ExrFile merged = merge.result();
  // The first input's camera (the scene hash makes it every input's) and
  // merge's own command line.
  merged.metadata.commandLine = args.commandLine;
  writeImage(output, merged.image, merged.metadata);
  std::fprintf(stderr, "merge: wrote %s (%u spp from %zu renders)\n", output.c_str(), merged.metadata.spp, inputs.size());
  return 0;
}

}  // namespace hairvk
