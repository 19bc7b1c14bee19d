// hairvk: a physically based hair renderer on Vulkan compute.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <variant>

#include "cmd/cli.h"
#include "cmd/commands.h"
#include "errors.h"
#include "vk/context.h"

namespace hairvk {

int exitStatusAfterValidation(const vk::Context& context, int status) {
  if (context.validationMessageCount() == 0) return status;
  std::fprintf(stderr, "hairvk: error: the Vulkan validation layer reported %zu message(s)\n",
               context.validationMessageCount());
  return 5;
}

}  // namespace hairvk

namespace {

int runCommand(const hairvk::CommandArgs& command) {
  return std::visit([](const auto& args) { return hairvk::runCommand(args); }, command);
}

int run(int argc, char** argv) {
  try {
    const hairvk::CommandLine line = hairvk::parseCommandLine(std::vector<std::string>(argv + 1, argv + argc));
    if (!line.command) {
      std::fputs(line.text.c_str(), stdout);
      return 0;
    }
    return runCommand(*line.command);
  } catch (const hairvk::InputError& e) {
    std::fprintf(stderr, "hairvk: error: %s\n", e.what());
    return 2;
  } catch (const hairvk::vk::VulkanError& e) {
    std::fprintf(stderr, "hairvk: Vulkan error: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hairvk: internal error: %s\n", e.what());
    return 4;
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int status = run(argc, argv);
  // Work a timed-out or lost device was still running when its context went
  // away: leave without exit's static destructors, which it could crash.
  if (hairvk::vk::abandonedWorkMayStillRun()) {
    std::fflush(nullptr);
    std::_Exit(status);
  }
  return status;
}
