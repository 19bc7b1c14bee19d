// The commands of the `hairvk` binary, each run with the values the parser
// (cmd/cli.h) read and checked; each returns the process exit status.
#pragma once

#include "cmd/cli.h"

namespace hairvk {

namespace vk {
class Context;
}

int runCommand(const DevicesArgs& args);      // host/cmd/cmd_devices.cpp
int runCommand(const BsdfArgs& args);         // host/cmd/cmd_bsdf.cpp
int runCommand(const BenchBsdfArgs& args);    // host/cmd/bench_bsdf.cpp
int runCommand(const BenchTraceArgs& args);   // host/cmd/bench_trace.cpp
int runCommand(const BenchRenderArgs& args);  // host/cmd/bench_render.cpp
int runCommand(const RenderArgs& args);       // host/cmd/cmd_render.cpp
int runCommand(const MergeArgs& args);        // host/cmd/cmd_merge.cpp
int runCommand(const TradeoffArgs& args);     // host/cmd/cmd_tradeoff.cpp
int runCommand(const PreviewArgs& args);      // host/cmd/cmd_preview.cpp
int runCommand(const ConvertArgs& args);      // host/cmd/cmd_convert.cpp
int runCommand(const InfoArgs& args);         // host/cmd/cmd_info.cpp

// The exit status of a command that used a Vulkan context: `status`, or 5
// when the validation layer reported anything (tests run with it on).
// host/cmd/main.cpp.
int exitStatusAfterValidation(const vk::Context& context, int status);

}  // namespace hairvk
