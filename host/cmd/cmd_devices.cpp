// `hairvk devices`: the Vulkan devices and which one hairvk would pick.
#include <algorithm>
#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include "cmd/commands.h"
#include "vk/context.h"

namespace hairvk {

int runCommand(const DevicesArgs&) {
  // No driver or no device throws VulkanError, which main() reports (exit 3).
  const std::vector<vk::DeviceInfo> devices = vk::listDevices();

  using Row = std::array<std::string, 8>;
  std::vector<Row> rows = {{"", "index", "name", "type", "API", "driver", "subgroup", "float64"}};
  for (const vk::DeviceInfo& device : devices) {
    rows.push_back({device.automaticChoice ? "*" : "", std::to_string(device.index), device.name,
                    vk::deviceTypeName(device.type), vk::versionString(device.apiVersion),
                    device.driver, std::to_string(device.subgroupSize),
                    device.float64 ? "yes" : "no"});
  }
  std::array<size_t, std::tuple_size_v<Row>> widths{};
  for (const Row& row : rows) {
    for (size_t c = 0; c < row.size(); ++c) widths[c] = std::max(widths[c], row[c].size());
  }
  for (const Row& row : rows) {
    std::string line;
    for (size_t c = 0; c < row.size(); ++c) {
      line += row[c] + std::string(widths[c] - row[c].size() + 2, ' ');
    }
    line.erase(line.find_last_not_of(' ') + 1);
    std::printf("%s\n", line.c_str());
  }

  bool anyUsable = false;
  for (const vk::DeviceInfo& device : devices) {
    if (!device.unusableReason.empty()) {
      std::printf("device %u is unusable: %s\n", device.index, device.unusableReason.c_str());
    }
    anyUsable = anyUsable || device.automaticChoice;
  }
  if (!anyUsable) {
    std::fprintf(stderr, "hairvk: error: no usable Vulkan device\n");
    return 3;
  }
  std::printf("* = the device used when none is selected\n");
  return 0;
}

}  // namespace hairvk
