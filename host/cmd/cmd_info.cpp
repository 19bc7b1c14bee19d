// hairvk info: what an EXR holds (size, channels, attributes, each
// channel's mean and non-finite count).
#include <cstdio>
#include <string>

#include "cmd/commands.h"
#include "io/image_io.h"

namespace hairvk {

int runCommand(const InfoArgs& args) {
  const ExrSummary summary = summarizeExr(args.input);
  std::printf("file        %s\n", args.input.c_str());
  std::printf("size        %ux%u\n", summary.width, summary.height);
  uint64_t nonFinite = 0;
  std::printf("channels    %zu\n", summary.channels.size());
  for (const ExrChannelSummary& channel : summary.channels) {
    std::printf("  %-10s %-6s mean %.9g, %llu non-finite\n", channel.name.c_str(), channel.type.c_str(),
                channel.finiteMean, (unsigned long long)channel.nonFinite);
    nonFinite += channel.nonFinite;
  }
  std::printf("non-finite  %llu of %llu values\n", (unsigned long long)nonFinite,
              (unsigned long long)(uint64_t(summary.width) * summary.height * summary.channels.size()));
  // hairvk's passes beside the colour, by name (the channels above hold them).
  for (const ExrAttributeText& attribute : summary.attributes)
    if (attribute.name == "hairvk:aovs" && attribute.type == "string")  // the value without its quotes
      std::printf("aovs        %s\n", attribute.value.substr(1, attribute.value.size() - 2).c_str());
  std::printf("attributes  %zu\n", summary.attributes.size());
  for (const ExrAttributeText& attribute : summary.attributes)
    std::printf("  %-20s %-15s %s\n", attribute.name.c_str(), attribute.type.c_str(), attribute.value.c_str());
  return 0;
}

}  // namespace hairvk
