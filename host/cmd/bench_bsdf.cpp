// hairvk bench bsdf: hair BSDF evaluations and samples per second on the
// CPU reference (float, double) and on a Vulkan device.
#include <chrono>
#include <cstdio>
#include <optional>

#include "shading/bsdf_probe.h"
#include "cmd/commands.h"
#include "errors.h"
#include "io/scene.h"
#include "vk/context.h"

namespace hairvk {

namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void printRow(const char* where, const char* precision, const char* mode, size_t count, double seconds,
              const char* note) {
  std::printf("| %-28s | %-9s | %-8s | %12.2f | %s\n", where, precision, mode, count / seconds / 1e6, note);
}

}  // namespace

int runCommand(const BenchBsdfArgs& args) {
  const size_t count = args.count;
  const uint32_t seed = args.seed;
  // The largest --count, 10^8, holds 23.8 GiB of queries and results.
  const uint64_t planned = count * kBsdfProbeHostBytesPerQuery;
  const uint64_t limit = args.maxHostMemoryBytes.value_or(kDefaultHostMemoryLimit);
  if (planned > limit)
    throw InputError("bench bsdf: --count " + std::to_string(count) + " plans " + vk::formatBytes(planned) +
                     " of host memory (queries and results), more than the limit of " + vk::formatBytes(limit) +
                     "; at most " + std::to_string(limit / kBsdfProbeHostBytesPerQuery) + " queries (" +
                     kHostMemoryLimitRemedy + ")");
  std::vector<BsdfQuery> queries = randomBsdfQueries(count, seed);

  std::printf("hair BSDF throughput, %zu random queries over the valid range (seed %u)\n\n", count, seed);
  std::printf("| %-28s | %-9s | %-8s | %12s | %s\n", "device", "precision", "mode", "M queries/s", "timing");
  std::printf("|------------------------------|-----------|----------|--------------|-------\n");
  for (Precision precision : {Precision::Float, Precision::Double})
    for (ProbeMode mode : {ProbeMode::Evaluate, ProbeMode::Sample}) {
      auto start = std::chrono::steady_clock::now();
      probeBsdfCpu(queries, mode, precision);
      printRow("CPU reference (all threads)", precision == Precision::Float ? "float" : "double",
               mode == ProbeMode::Evaluate ? "evaluate" : "sample", count, secondsSince(start), "wall clock");
    }

  vk::ContextOptions contextOptions;
  contextOptions.deviceSelector = args.device.vulkanSelector;
  vk::Context context(contextOptions);
  for (ProbeMode mode : {ProbeMode::Evaluate, ProbeMode::Sample}) {
    GpuProbeTiming timing;
    auto start = std::chrono::steady_clock::now();
    probeBsdfGpu(context, queries, mode, &timing);
    double wall = secondsSince(start);
    const char* modeName = mode == ProbeMode::Evaluate ? "evaluate" : "sample";
    std::string name = context.deviceInfo().name.substr(0, 28);
    if (context.hasTimestamps()) printRow(name.c_str(), "float", modeName, count, timing.kernelMs * 1e-3, "kernel (timestamps)");
    printRow(name.c_str(), "float", modeName, count, wall, "wall clock, with upload, pipeline and download");
  }
  return exitStatusAfterValidation(context, 0);
}

}  // namespace hairvk
