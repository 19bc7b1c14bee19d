// The command line: one CLI11 parser (host/cmd/cli.cpp) for every command
// and subcommand. It checks every value's syntax and range and the options
// that exclude each other, and hands a command its values in one of the
// structs below; what needs a file (the scene, an EXR) the command checks.
// Parsing runs no command, so tests/fuzz/fuzz_cli.cpp fuzzes it alone.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "math/precision.h"

namespace hairvk {

struct Resolution {
  uint32_t width = 0;
  uint32_t height = 0;
};

// --device means the same in every command: "cpu" the C++ reference,
// "gpu" the automatic Vulkan device, anything else a Vulkan device by
// index or part of its name (as `hairvk devices` lists them).
struct DeviceChoice {
  bool cpu = false;
  std::string vulkanSelector;  // vk::ContextOptions::deviceSelector: "" for "gpu"

  static DeviceChoice gpu() { return {}; }
  static DeviceChoice referenceCpu() { return {true, ""}; }
};

struct DevicesArgs {};

struct BsdfArgs {
  std::string input;
  std::string output;
  DeviceChoice device = DeviceChoice::referenceCpu();
  Precision precision = Precision::Float;
  std::optional<uint64_t> maxHostMemoryBytes;  // --max-host-memory; none: kDefaultHostMemoryLimit
};

struct BenchBsdfArgs {
  uint64_t count = 1000000;
  uint32_t seed = 1;
  DeviceChoice device;  // never cpu: the benchmark runs the CPU reference and this device
  std::optional<uint64_t> maxHostMemoryBytes;  // --max-host-memory; none: kDefaultHostMemoryLimit
};

struct BenchTraceArgs {
  std::optional<std::string> model;  // a .hair file or a generator's name; none: the fur balls
  DeviceChoice device;                // never cpu
  uint32_t strands = 20000;
  uint32_t segments = 7;
  uint32_t seed = 1;
  std::optional<std::string> curve;   // linear, catmull-rom, bspline, all; none: linear and catmull-rom
  std::optional<uint32_t> cubicDepth;
  std::optional<double> cubicTolerance;
  std::string tree = "split";
  std::string modelArrays = "auto";
  std::string modelReads = "auto";
  bool stats = false;
  std::optional<uint64_t> maxHostMemoryBytes;  // --max-host-memory; none: kDefaultHostMemoryLimit
};

struct BenchRenderArgs {
  std::optional<Resolution> resolution;  // defaults differ with --time-to-error
  std::optional<uint32_t> spp;
  DeviceChoice device;  // never cpu
  std::optional<std::string> scene;
  std::string scenes = "scenes";
  bool timeToError = false;
  uint32_t seeds = 4;                   // renders with different seeds, for the noise
  std::string cycles = "auto";          // auto, off or a Blender executable
  std::string cyclesScript = "tools/cycles_render.py";
  std::optional<uint32_t> referenceSpp;  // none: no CPU double reference
  std::string referenceDir;
  std::optional<uint64_t> maxHostMemoryBytes;  // --max-host-memory; none: kDefaultHostMemoryLimit
  std::string commandLine;  // the cached references' hairvk:commandLine
};

struct RenderArgs {
  std::string scene;
  std::optional<std::string> output;  // none: the scene's film.output
  std::optional<uint32_t> spp;
  std::optional<Resolution> resolution;
  std::optional<uint32_t> seed;
  DeviceChoice device = DeviceChoice::referenceCpu();
  Precision precision = Precision::Float;
  std::optional<unsigned> threads;
  std::optional<uint32_t> pool;
  double checkpointSeconds = 0;  // 0: none
  double timeLimitSeconds = 0;   // 0: none
  std::optional<std::string> resume;
  std::optional<uint64_t> maxHostMemoryBytes;  // --max-host-memory; none: kDefaultHostMemoryLimit
  // --aovs LIST as given; the render parses it (parseAovList, with "did you
  // mean"). None: the scene's film.aovs.
  std::optional<std::string> aovs;
  bool stats = false;
  std::string commandLine;  // the image's hairvk:commandLine
};

struct MergeArgs {
  std::vector<std::string> inputs;
  std::string output;
  std::optional<uint64_t> maxHostMemoryBytes;  // --max-host-memory; none: kDefaultHostMemoryLimit
  std::string commandLine;  // the image's hairvk:commandLine
};

// The most seeds hairvk tradeoff renders a setting with (they stay apart
// from the reference's seed).
inline constexpr uint32_t kMaxTradeoffSeeds = 1024;

struct TradeoffArgs {
  std::string scene;
  std::optional<Resolution> resolution;
  uint32_t spp = 16;
  uint32_t referenceSpp = 1024;
  uint32_t seeds = 1;  // renders per setting
  std::optional<std::string> knobs;  // comma-separated; checked against the scene's knobs
  DeviceChoice device;
  std::string images;  // "": no images
  std::string output = "tradeoff.csv";
  std::optional<uint64_t> maxHostMemoryBytes;  // --max-host-memory; none: kDefaultHostMemoryLimit
  std::string commandLine;  // the images' hairvk:commandLine
};

struct PreviewArgs {
  std::string scene;
  DeviceChoice device;  // never cpu
  Resolution firstSize{512, 512};
  std::optional<uint32_t> seed;
  std::optional<uint32_t> pool;  // its default needs the device
  uint32_t sppLimit = 0;         // 0: none
  uint64_t frameLimit = 0;       // 0: none
  std::optional<std::string> save;
  bool saveVariance = false;
  std::optional<uint64_t> maxHostMemoryBytes;  // --max-host-memory; none: kDefaultHostMemoryLimit
  std::string commandLine;  // the saved images' hairvk:commandLine
};

struct ConvertArgs {
  std::string input;         // an EXR with R, G, B
  std::string output;        // a .png
  double exposureStops = 0;  // pixels are scaled by 2^exposureStops
  bool sixteenBit = false;
  std::optional<uint64_t> maxHostMemoryBytes;  // --max-host-memory; none: kDefaultHostMemoryLimit
};

struct InfoArgs {
  std::string input;  // an EXR
};

// What the command line asks for: a command's values, or text to print
// on stdout with exit status 0 (--help, --version).
using CommandArgs = std::variant<DevicesArgs, BsdfArgs, BenchBsdfArgs, BenchTraceArgs, BenchRenderArgs, RenderArgs,
                                 MergeArgs, TradeoffArgs, PreviewArgs, ConvertArgs, InfoArgs>;
struct CommandLine {
  std::optional<CommandArgs> command;
  std::string text;  // without a command: the help or version asked for
};

// The arguments after the program's name. Throws InputError naming the
// first problem (the caller exits 2), with the usage when no command or an
// unknown one is given.
CommandLine parseCommandLine(const std::vector<std::string>& args);

// The largest image side any command takes.
constexpr uint64_t kMaxImageSide = 16384;

}  // namespace hairvk
