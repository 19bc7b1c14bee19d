// Blender Cycles beside hairvk in `bench render --time-to-error`
// (docs/performance.md): a scene rendered by tools/cycles_render.py in the
// same run, with the same seeds, resolution and spp, so that the ratios
// come from one machine at one time rather than from figures measured
// elsewhere.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/image_io.h"
#include "io/scene.h"

namespace hairvk {

// `blender` on PATH, if any.
std::optional<std::string> blenderOnPath();

struct CyclesRenders {
  std::vector<RgbImage> images;  // one per seed
  double samplingSeconds = 0;    // mean over the seeds: Cycles' own time from its first sample to its last
  double renderSeconds = 0;      // mean: Cycles' whole render (scene sync, BVH, sampling), without Blender's start
};

// Renders `scene` (its film and camera as given, resolution included) once
// per seed in Cycles, with `blender` running `script` (tools/cycles_render.py),
// in a temporary directory it removes after: generated hair is written to
// .hair files there first (the script reads files only). Throws InputError
// naming the problem when Blender fails or its log has no sample times.
CyclesRenders renderInCycles(const Scene& scene, uint32_t spp, const std::vector<uint32_t>& seeds,
                             const std::string& blender, const std::string& script);

// Seconds from Blender's log: from "Sample 0/N" to "Finished" (or the last
// sample), and the " Time: MM:SS.ss" of the whole render. nullopt when the
// log lacks them.
struct CyclesLogTimes {
  double samplingSeconds;
  double renderSeconds;
};
std::optional<CyclesLogTimes> cyclesLogTimes(const std::string& log);

}  // namespace hairvk
