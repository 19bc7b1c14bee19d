// hairvk info: what an EXR holds (size, channels, attributes, each
// channel's mean and non-finite count). The work (printExrInfo) is apart
// from the parsing (runInfoCommand).
#include <cstdio>
#include <string>

#include "cmd/commands.h"
#include "errors.h"
#include "io/image_io.h"

namespace hairvk {

namespace {

const char* kInfoHelp =
    "usage: hairvk info IN.exr\n"
    "\n"
    "Prints IN.exr's size, its channels with their type, mean over the finite values and count of\n"
    "non-finite (NaN, infinite) values, and every header attribute (hairvk's are in docs/outputs.md).\n";

}  // namespace

int printExrInfo(const std::string& path, std::FILE* out) {
  const ExrSummary summary = summarizeExr(path);
  std::fprintf(out, "file        %s\n", path.c_str());
  std::fprintf(out, "size        %ux%u\n", summary.width, summary.height);
  uint64_t nonFinite = 0;
  std::fprintf(out, "channels    %zu\n", summary.channels.size());
  for (const ExrChannelSummary& channel : summary.channels) {
    std::fprintf(out, "  %-10s %-6s mean %.9g, %llu non-finite\n", channel.name.c_str(), channel.type.c_str(),
                 channel.finiteMean, (unsigned long long)channel.nonFinite);
    nonFinite += channel.nonFinite;
  }
  std::fprintf(out, "non-finite  %llu of %llu values\n", (unsigned long long)nonFinite,
               (unsigned long long)(uint64_t(summary.width) * summary.height * summary.channels.size()));
  std::fprintf(out, "attributes  %zu\n", summary.attributes.size());
  for (const ExrAttributeText& attribute : summary.attributes)
    std::fprintf(out, "  %-20s %-15s %s\n", attribute.name.c_str(), attribute.type.c_str(), attribute.value.c_str());
  return 0;
}

int runInfoCommand(const Args& args) {
  if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
    std::fputs(kInfoHelp, stdout);
    return 0;
  }
  if (args.size() != 1 || (!args[0].empty() && args[0][0] == '-'))
    throw InputError(std::string("info: expected one EXR file\n") + kInfoHelp);
  return printExrInfo(args[0], stdout);
}

}  // namespace hairvk
