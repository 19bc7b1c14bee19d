// hairvk: a physically based hair renderer on Vulkan compute.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include "cmd/commands.h"
#include "errors.h"
#include "vk/context.h"

namespace {

const char* kUsage =
    "usage: hairvk <command> [options]\n"
    "\n"
    "commands:\n"
    "  devices                 list Vulkan devices and the automatic choice\n"
    "  bsdf --in Q.csv --out R.csv [--device cpu|gpu|NAME] [--precision float|double]\n"
    "                          evaluate the hair BSDF for each row of Q.csv\n"
    "  bench bsdf [--count N] [--device NAME]\n"
    "                          BSDF evaluations and samples per second, CPU and GPU\n"
    "  bench trace [MODEL] [--curve linear|catmull-rom|bspline|all] [--device NAME] [--stats]\n"
    "              [--cubic-depth 1..10] [--cubic-tolerance X] [--tree lbvh|sah]\n"
    "              [--model-arrays auto|bound|address]\n"
    "                          BVH build time and memory, rays per second, CPU and GPU\n"
    "  render SCENE.json [-o OUT.exr|OUT.png] [--spp N] [--res WxH] [--seed S] [--device cpu|gpu|NAME]\n"
    "         [--precision float|double] [--threads N] [--pool N] [--stats]\n"
    "                          render a scene on the CPU reference or the GPU wavefront renderer\n"
    "  merge A.exr B.exr -o C.exr\n"
    "                          average renders of one scene by their spp\n"
    "  tradeoff SCENE.json [--res WxH] [--spp N] [--reference-spp N] [--device NAME] [-o OUT.csv]\n"
    "                          error against time for each speed/accuracy knob, as CSV\n"
    "  preview SCENE.json [--device gpu|NAME] [--res WxH] [--spp N] [--frames N] [--save OUT.exr]\n"
    "                          a window rendering progressively, orbit camera, look-development panel\n"
    "  convert IN.exr OUT.png [--exposure E] [--16bit]\n"
    "                          an EXR as an sRGB PNG, 8 or 16 bits a channel\n"
    "  info IN.exr             an EXR's size, channels, attributes, means and non-finite values\n"
    "\n"
    "Run 'hairvk <command> --help' for a command's options.\n";

int dispatch(const std::string& command, const hairvk::Args& args) {
  if (command == "devices") return hairvk::runDevicesCommand(args);
  if (command == "bsdf") return hairvk::runBsdfCommand(args);
  if (command == "render") return hairvk::runRenderCommand(args);
  if (command == "merge") return hairvk::runMergeCommand(args);
  if (command == "tradeoff") return hairvk::runTradeoffCommand(args);
  if (command == "preview") return hairvk::runPreviewCommand(args);
  if (command == "convert") return hairvk::runConvertCommand(args);
  if (command == "info") return hairvk::runInfoCommand(args);
  if (command == "bench") {
    if (!args.empty() && args[0] == "bsdf") return hairvk::runBenchBsdfCommand(hairvk::Args(args.begin() + 1, args.end()));
    if (!args.empty() && args[0] == "trace") return hairvk::runBenchTraceCommand(hairvk::Args(args.begin() + 1, args.end()));
    if (!args.empty() && args[0] == "render") return hairvk::runBenchRenderCommand(hairvk::Args(args.begin() + 1, args.end()));
    throw hairvk::InputError("bench: expected a benchmark name: bsdf, trace, render");
  }
  throw hairvk::InputError("unknown command '" + command + "'\n" + kUsage);
}

int run(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  try {
    return dispatch(argv[1], hairvk::Args(argv + 2, argv + argc));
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
