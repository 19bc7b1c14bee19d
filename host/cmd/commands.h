// Subcommands of the `hairvk` binary; each returns the process exit status.
#pragma once

#include <cstdio>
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
int runConvertCommand(const Args& args);     // host/cmd/cmd_convert.cpp
int runInfoCommand(const Args& args);        // host/cmd/cmd_info.cpp

// The work of convert and info once their arguments are parsed.
struct ConvertRequest {
  std::string input;          // an EXR with R, G, B
  std::string output;         // a .png
  double exposureStops = 0;   // finite; pixels are scaled by 2^exposureStops
  bool sixteenBit = false;
};
int convertExrToPng(const ConvertRequest& request);
int printExrInfo(const std::string& path, std::FILE* out);

}  // namespace hairvk
