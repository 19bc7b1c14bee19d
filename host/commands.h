// Subcommands of the `hairvk` binary; each returns the process exit status.
#pragma once

#include <string>
#include <vector>

namespace hairvk {

using Args = std::vector<std::string>;

int runDevicesCommand(const Args& args);     // host/cmd_devices.cpp
int runBsdfCommand(const Args& args);        // host/cmd_bsdf.cpp
int runBenchBsdfCommand(const Args& args);   // host/bench_bsdf.cpp
int runBenchTraceCommand(const Args& args);  // host/geometry/bench_trace.cpp
int runBenchRenderCommand(const Args& args); // host/render/bench_render.cpp
int runRenderCommand(const Args& args);      // host/render/cmd_render.cpp
int runMergeCommand(const Args& args);       // host/render/cmd_merge.cpp
int runTradeoffCommand(const Args& args);    // host/render/cmd_tradeoff.cpp
int runPreviewCommand(const Args& args);     // host/preview/cmd_preview.cpp

}  // namespace hairvk
