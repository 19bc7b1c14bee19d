// Subcommands of the `hairvk` binary; each returns the process exit status.
#pragma once

#include <string>
#include <vector>

namespace hairvk {

using Args = std::vector<std::string>;

int runDevicesCommand(const Args& args);     // host/cmd/cmd_devices.cpp
int runBsdfCommand(const Args& args);        // host/cmd/cmd_bsdf.cpp
int runBenchBsdfCommand(const Args& args);   // host/cmd/bench_bsdf.cpp
int runBenchTraceCommand(const Args& args);  // host/cmd/bench_trace.cpp
int runBenchRenderCommand(const Args& args); // host/cmd/bench_render.cpp
int runRenderCommand(const Args& args);      // host/cmd/cmd_render.cpp
int runMergeCommand(const Args& args);       // host/cmd/cmd_merge.cpp
int runTradeoffCommand(const Args& args);    // host/cmd/cmd_tradeoff.cpp
int runPreviewCommand(const Args& args);     // host/cmd/cmd_preview.cpp

}  // namespace hairvk
