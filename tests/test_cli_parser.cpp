// The command-line parser in-process (parseCommandLine, host/cmd/cli.cpp),
// which runs no command: every command's values, the same line in any order
// and with --opt=value, --device's one meaning, every number's range (its
// bounds accepted, one past them, NaN, negative, overflow, hex refused with
// a message naming the option), the rules across options, --help on every
// command and --version.
#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <regex>
#include <string>
#include <vector>

#include "build_info.h"
#include "cmd/cli.h"
#include "errors.h"

namespace hairvk {
namespace {

using Line = std::vector<std::string>;

template <class Args>
Args valuesOf(const Line& line) {
  const CommandLine parsed = parseCommandLine(line);
  if (!parsed.command) throw std::runtime_error("no command; printed: " + parsed.text);
  return std::get<Args>(*parsed.command);
}

// The message the line is refused with, or "(accepted)".
std::string refusal(const Line& line) {
  try {
    parseCommandLine(line);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

Line joined(Line a, const Line& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

std::string shown(const Line& line) {
  std::string text;
  for (const std::string& a : line) text += (text.empty() ? "'" : " '") + a + "'";
  return text;
}

TEST(CliParser, RenderTakesOptionsInAnyOrderAndOptEqualsValue) {
  const RenderArgs spaced = valuesOf<RenderArgs>({"render", "s.json", "-o", "x.exr", "--spp", "4", "--res", "8x6",
                                                  "--seed", "7", "--device", "gpu", "--pool", "64", "--stats",
                                                  "--checkpoint", "2.5", "--time-limit", "60"});
  const RenderArgs equals = valuesOf<RenderArgs>({"render", "--spp=4", "--outfile=x.exr", "--res=8x6", "--seed=7",
                                                  "--device=gpu", "--pool=64", "--stats", "--checkpoint=2.5",
                                                  "--time-limit=60", "s.json"});
  for (const RenderArgs& r : {spaced, equals}) {
    EXPECT_EQ(r.scene, "s.json");
    EXPECT_EQ(r.output, "x.exr");
    EXPECT_EQ(r.spp, 4u);
    ASSERT_TRUE(r.resolution);
    EXPECT_EQ(r.resolution->width, 8u);
    EXPECT_EQ(r.resolution->height, 6u);
    EXPECT_EQ(r.seed, 7u);
    EXPECT_FALSE(r.device.cpu);
    EXPECT_EQ(r.device.vulkanSelector, "");
    EXPECT_EQ(r.pool, 64u);
    EXPECT_TRUE(r.stats);
    EXPECT_EQ(r.checkpointSeconds, 2.5);
    EXPECT_EQ(r.timeLimitSeconds, 60);
    EXPECT_FALSE(r.threads);
    EXPECT_FALSE(r.resume);
  }
  // Unset, the values the scene or the command default to.
  const RenderArgs bare = valuesOf<RenderArgs>({"render", "s.json"});
  EXPECT_TRUE(bare.device.cpu);
  EXPECT_EQ(bare.precision, Precision::Float);
  EXPECT_FALSE(bare.output || bare.spp || bare.resolution || bare.seed || bare.pool || bare.threads || bare.resume ||
               bare.maxHostMemoryBytes);
  EXPECT_EQ(bare.checkpointSeconds, 0);
  EXPECT_FALSE(bare.stats);
  // A repeated option's last value counts, as it did.
  EXPECT_EQ(valuesOf<RenderArgs>({"render", "s.json", "--spp", "2", "--spp", "9"}).spp, 9u);
  // A scene file named like a command is a scene file, and after "--" one
  // named like an option.
  EXPECT_EQ(valuesOf<RenderArgs>({"render", "merge"}).scene, "merge");
  EXPECT_EQ(valuesOf<RenderArgs>({"render", "--spp", "2", "--", "--odd.json"}).scene, "--odd.json");
  EXPECT_EQ(refusal({"render", "--", "a.json", "b.json"}), "render: unexpected argument 'b.json'");
}

TEST(CliParser, EveryCommandsValues) {
  const BsdfArgs bsdf = valuesOf<BsdfArgs>({"bsdf", "--outfile", "r.csv", "--precision", "double", "--in", "q.csv"});
  EXPECT_EQ(bsdf.input, "q.csv");
  EXPECT_EQ(bsdf.output, "r.csv");
  EXPECT_TRUE(bsdf.device.cpu);
  EXPECT_EQ(bsdf.precision, Precision::Double);
  EXPECT_EQ(valuesOf<BsdfArgs>({"bsdf", "--in", "q", "--out", "o"}).output, "o");
  EXPECT_EQ(valuesOf<BsdfArgs>({"bsdf", "--in", "q", "-o", "o"}).output, "o");

  const MergeArgs merge = valuesOf<MergeArgs>({"merge", "-o", "c.exr", "a.exr", "b.exr", "d.exr"});
  EXPECT_EQ(merge.inputs, (std::vector<std::string>{"a.exr", "b.exr", "d.exr"}));
  EXPECT_EQ(merge.output, "c.exr");
  EXPECT_EQ(valuesOf<MergeArgs>({"merge", "a.exr", "--outfile=c.exr", "b.exr"}).inputs.size(), 2u);

  const TradeoffArgs tradeoff = valuesOf<TradeoffArgs>({"tradeoff", "--knobs", "spp,precision", "s.json", "--spp",
                                                        "3", "--reference-spp", "8", "--images", "img", "-o", "t.csv"});
  EXPECT_EQ(tradeoff.scene, "s.json");
  EXPECT_EQ(tradeoff.knobs, "spp,precision");
  EXPECT_EQ(tradeoff.spp, 3u);
  EXPECT_EQ(tradeoff.referenceSpp, 8u);
  EXPECT_EQ(tradeoff.images, "img");
  EXPECT_EQ(tradeoff.output, "t.csv");
  EXPECT_EQ(valuesOf<TradeoffArgs>({"tradeoff", "s.json"}).output, "tradeoff.csv");
  EXPECT_EQ(valuesOf<TradeoffArgs>({"tradeoff", "s.json"}).seeds, 1u);
  EXPECT_EQ(valuesOf<TradeoffArgs>({"tradeoff", "s.json", "--seeds", "4"}).seeds, 4u);

  const PreviewArgs preview = valuesOf<PreviewArgs>(
      {"preview", "--frames", "8", "s.json", "--save", "p.png", "--save-variance", "--res", "64x32", "--pool", "9"});
  EXPECT_EQ(preview.frameLimit, 8u);
  EXPECT_EQ(preview.sppLimit, 0u);
  EXPECT_EQ(preview.save, "p.png");
  EXPECT_TRUE(preview.saveVariance);
  EXPECT_EQ(preview.firstSize.width, 64u);
  EXPECT_EQ(preview.firstSize.height, 32u);
  EXPECT_EQ(preview.pool, 9u);
  EXPECT_EQ(valuesOf<PreviewArgs>({"preview", "s.json"}).firstSize.width, 512u);

  const BenchTraceArgs trace = valuesOf<BenchTraceArgs>({"bench", "trace", "--curve", "all", "curly", "--strands",
                                                         "10", "--cubic-tolerance", "0.25", "--stats"});
  EXPECT_EQ(trace.model, "curly");
  EXPECT_EQ(trace.curve, "all");
  EXPECT_EQ(trace.strands, 10u);
  EXPECT_EQ(trace.cubicTolerance, 0.25);
  EXPECT_FALSE(trace.cubicDepth);
  EXPECT_TRUE(trace.stats);
  EXPECT_FALSE(valuesOf<BenchTraceArgs>({"bench", "trace"}).model);

  const BenchRenderArgs render =
      valuesOf<BenchRenderArgs>({"bench", "render", "--time-to-error", "--scene", "a.json"});
  EXPECT_TRUE(render.timeToError);
  EXPECT_EQ(render.scene, "a.json");
  EXPECT_FALSE(render.referenceSpp);
  EXPECT_EQ(render.referenceDir, "");
  EXPECT_EQ(render.seeds, 4u);
  EXPECT_EQ(render.cycles, "auto");
  EXPECT_FALSE(render.spp || render.resolution);
  const BenchRenderArgs cycles = valuesOf<BenchRenderArgs>(
      {"bench", "render", "--cycles", "off", "--seeds=2", "--time-to-error", "--cycles-script", "c.py"});
  EXPECT_EQ(cycles.cycles, "off");
  EXPECT_EQ(cycles.seeds, 2u);
  EXPECT_EQ(cycles.cyclesScript, "c.py");
  const BenchRenderArgs reference = valuesOf<BenchRenderArgs>(
      {"bench", "render", "--reference-dir", "refs", "--time-to-error", "--reference-spp", "8"});
  EXPECT_EQ(reference.referenceSpp, 8u);
  EXPECT_EQ(reference.referenceDir, "refs");

  const ConvertArgs convert = valuesOf<ConvertArgs>({"convert", "--exposure", "-1.5", "a.exr", "--16bit", "b.png"});
  EXPECT_EQ(convert.input, "a.exr");
  EXPECT_EQ(convert.output, "b.png");
  EXPECT_EQ(convert.exposureStops, -1.5);
  EXPECT_TRUE(convert.sixteenBit);
  const ConvertArgs plain = valuesOf<ConvertArgs>({"convert", "a.exr", "b.png", "--exposure=-2"});
  EXPECT_EQ(plain.exposureStops, -2);
  EXPECT_FALSE(plain.sixteenBit);
  EXPECT_EQ(valuesOf<ConvertArgs>({"convert", "a.exr", "b.png"}).exposureStops, 0);
  EXPECT_EQ(valuesOf<InfoArgs>({"info", "a.exr"}).input, "a.exr");

  const BenchBsdfArgs bsdfBench = valuesOf<BenchBsdfArgs>({"bench", "bsdf", "--count", "5", "--seed", "0"});
  EXPECT_EQ(bsdfBench.count, 5u);
  EXPECT_EQ(bsdfBench.seed, 0u);
  valuesOf<DevicesArgs>({"devices"});
}

// cpu, gpu and NAME mean the same to every command that takes --device;
// the benchmarks and the preview need a Vulkan device and refuse cpu.
TEST(CliParser, DeviceMeansTheSameEverywhere) {
  struct DeviceCommand {
    Line line;  // before --device
    bool takesCpu;
    bool defaultCpu;
    std::function<DeviceChoice(const Line&)> device;
  };
  const std::vector<DeviceCommand> commands = {
      {{"render", "s.json"}, true, true, [](const Line& l) { return valuesOf<RenderArgs>(l).device; }},
      {{"bsdf", "--in", "q", "--out", "r"}, true, true, [](const Line& l) { return valuesOf<BsdfArgs>(l).device; }},
      {{"tradeoff", "s.json"}, true, false, [](const Line& l) { return valuesOf<TradeoffArgs>(l).device; }},
      {{"preview", "s.json"}, false, false, [](const Line& l) { return valuesOf<PreviewArgs>(l).device; }},
      {{"bench", "bsdf"}, false, false, [](const Line& l) { return valuesOf<BenchBsdfArgs>(l).device; }},
      {{"bench", "trace"}, false, false, [](const Line& l) { return valuesOf<BenchTraceArgs>(l).device; }},
      {{"bench", "render"}, false, false, [](const Line& l) { return valuesOf<BenchRenderArgs>(l).device; }},
  };
  for (const DeviceCommand& c : commands) {
    SCOPED_TRACE(shown(c.line));
    EXPECT_EQ(c.device(c.line).cpu, c.defaultCpu);
    EXPECT_EQ(c.device(c.line).vulkanSelector, "");
    const DeviceChoice gpu = c.device(joined(c.line, {"--device", "gpu"}));
    EXPECT_FALSE(gpu.cpu);
    EXPECT_EQ(gpu.vulkanSelector, "");
    const DeviceChoice named = c.device(joined(c.line, {"--device=llvmpipe"}));
    EXPECT_FALSE(named.cpu);
    EXPECT_EQ(named.vulkanSelector, "llvmpipe");
    EXPECT_EQ(c.device(joined(c.line, {"--device", "1"})).vulkanSelector, "1");
    if (c.takesCpu)
      EXPECT_TRUE(c.device(joined(c.line, {"--device", "cpu"})).cpu);
    else
      EXPECT_NE(refusal(joined(c.line, {"--device", "cpu"})).find("--device cpu"), std::string::npos)
          << refusal(joined(c.line, {"--device", "cpu"}));
    EXPECT_NE(refusal(joined(c.line, {"--device", ""})).find("--device = '' is not cpu, gpu or a Vulkan device"),
              std::string::npos);
  }
}

struct IntegerOption {
  Line line;  // the command and what it needs, before the option
  std::string option;
  uint64_t lo, hi;
};

// Every integer option: its bounds are taken, one past them and every
// malformed number refused, naming the command, the option and the range.
TEST(CliParser, IntegersAreRangeChecked) {
  const uint64_t u32 = 0xFFFFFFFFu;
  const std::vector<IntegerOption> options = {
      {{"render", "s.json"}, "--spp", 1, 1u << 24},
      {{"render", "s.json"}, "--seed", 0, u32},
      {{"render", "s.json"}, "--threads", 0, 1024},
      {{"render", "s.json", "--device", "gpu"}, "--pool", 1, 1u << 26},
      {{"tradeoff", "s.json"}, "--spp", 1, 1u << 20},
      {{"tradeoff", "s.json"}, "--reference-spp", 2, 1u << 24},
      {{"tradeoff", "s.json"}, "--seeds", 1, 1024},
      {{"preview", "s.json"}, "--seed", 0, u32},
      {{"preview", "s.json"}, "--pool", 1, 1u << 26},
      {{"preview", "s.json"}, "--spp", 1, 1u << 24},
      {{"preview", "s.json"}, "--frames", 1, uint64_t(1) << 40},
      {{"bench", "bsdf"}, "--count", 1, 100000000},
      {{"bench", "bsdf"}, "--seed", 0, u32},
      {{"bench", "trace"}, "--strands", 1, 10000000},
      {{"bench", "trace"}, "--segments", 1, 10000},
      {{"bench", "trace"}, "--seed", 0, u32},
      {{"bench", "trace"}, "--cubic-depth", 1, 10},
      {{"bench", "render"}, "--spp", 1, 1u << 24},
      {{"bench", "render", "--time-to-error"}, "--reference-spp", 2, 1u << 24},
      {{"bench", "render", "--time-to-error"}, "--seeds", 2, 64},
  };
  for (const IntegerOption& o : options) {
    std::string command;
    for (const std::string& word : o.line) {
      if (word.find('.') != std::string::npos || word[0] == '-') break;
      command += (command.empty() ? "" : " ") + word;
    }
    const std::string range = "[" + std::to_string(o.lo) + ", " + std::to_string(o.hi) + "]";
    for (uint64_t value : {o.lo, o.hi}) {
      const Line line = joined(o.line, {o.option, std::to_string(value)});
      EXPECT_EQ(refusal(line), "(accepted)") << shown(line);
    }
    std::vector<std::string> bad = {std::to_string(o.hi + 1), "-1", "nan", "NaN", "inf", "1e3", "2.5", "0x10", " 5",
                                    "5 ", "+5", "", "18446744073709551616", "99999999999999999999999999"};
    if (o.lo > 0) bad.push_back(std::to_string(o.lo - 1));
    for (const std::string& value : bad) {
      const std::string message = command + ": " + o.option + " = '" + value + "' is not an integer in " + range;
      EXPECT_EQ(refusal(joined(o.line, {o.option, value})), message);
      // "--spp=" gives no value at all.
      EXPECT_EQ(refusal(joined(o.line, {o.option + "=" + value})),
                value.empty() ? command + ": " + o.option + " needs a value" : message);
    }
  }
}

TEST(CliParser, SecondsAndTolerancesArePositiveFiniteNumbers) {
  const std::vector<std::pair<Line, std::string>> options = {
      {{"render", "s.json"}, "--checkpoint"},
      {{"render", "s.json"}, "--time-limit"},
      {{"render", "s.json"}, "--max-host-memory"},
      {{"bench", "trace"}, "--cubic-tolerance"},
  };
  for (const auto& [line, option] : options) {
    const std::string command = line[0] == "bench" ? "bench trace" : "render";
    for (const char* value : {"0.001", "1e3", "86400"})
      EXPECT_EQ(refusal(joined(line, {option, value})), "(accepted)") << option << " " << value;
    for (const std::string value : {"0", "-1", "-0", "nan", "inf", "-inf", "1e999", "1s", " 1", "", "0x1p3x"}) {
      const std::string message = command + ": " + option + " = '" + value + "' is not a number greater than 0";
      EXPECT_EQ(refusal(joined(line, {option, value})), message);
      // "--checkpoint=" gives no value at all.
      EXPECT_EQ(refusal(joined(line, {option + "=" + value})),
                value.empty() ? command + ": " + option + " needs a value" : message);
    }
  }
}

// --max-host-memory GIB in bytes; past 2^30 GiB it is 2^30 GiB (2^60
// bytes, beyond any host, and within 64 bits).
TEST(CliParser, MaxHostMemoryIsGibibytes) {
  auto bytes = [](const std::string& gib) {
    return valuesOf<RenderArgs>({"render", "s.json", "--max-host-memory", gib}).maxHostMemoryBytes;
  };
  EXPECT_EQ(bytes("8"), uint64_t(8) << 30);
  EXPECT_EQ(bytes("0.5"), uint64_t(1) << 29);
  EXPECT_EQ(bytes("1073741824"), uint64_t(1) << 60);
  EXPECT_EQ(bytes("1e300"), uint64_t(1) << 60);
}

// Every command whose host memory is planned from its input takes
// --max-host-memory, parsed and refused as render's.
TEST(CliParser, EveryPlanningCommandTakesMaxHostMemory) {
  const std::vector<std::pair<Line, std::string>> lines = {
      {{"render", "s.json"}, "render"},
      {{"merge", "a.exr", "b.exr", "-o", "m.exr"}, "merge"},
      {{"bsdf", "--in", "q.csv", "--out", "r.csv"}, "bsdf"},
      {{"bench", "bsdf"}, "bench bsdf"},
      {{"bench", "trace", "furball"}, "bench trace"},
      {{"bench", "render"}, "bench render"},
      {{"tradeoff", "s.json"}, "tradeoff"},
      {{"preview", "s.json"}, "preview"},
      {{"convert", "a.exr", "b.png"}, "convert"},
  };
  for (const auto& [line, command] : lines) {
    EXPECT_EQ(refusal(joined(line, {"--max-host-memory", "0.5"})), "(accepted)") << command;
    for (const std::string value : {"0", "-1", "nan", "inf", "1e999", "8G", ""})
      EXPECT_EQ(refusal(joined(line, {"--max-host-memory", value})),
                command + ": --max-host-memory = '" + value + "' is not a number greater than 0");
  }
  EXPECT_EQ(valuesOf<MergeArgs>({"merge", "a.exr", "b.exr", "-o", "m.exr", "--max-host-memory", "0.5"}).maxHostMemoryBytes,
            uint64_t(1) << 29);
  EXPECT_EQ(valuesOf<ConvertArgs>({"convert", "a.exr", "b.png", "--max-host-memory", "2"}).maxHostMemoryBytes,
            uint64_t(2) << 30);
}

// --exposure: any finite number of stops in [-100, 100], negative ones too.
TEST(CliParser, ExposureIsFiniteStops) {
  const Line line = {"convert", "a.exr", "b.png"};
  for (const char* value : {"-100", "100", "0", "-0.25", "1e1"}) {
    EXPECT_EQ(refusal(joined(line, {"--exposure", value})), "(accepted)") << value;
    EXPECT_EQ(refusal(joined(line, {std::string("--exposure=") + value})), "(accepted)") << value;
  }
  for (const std::string value : {"100.5", "-101", "1e999", "nan", "inf", "-inf", "bright", "1s", " 1", ""}) {
    EXPECT_EQ(refusal(joined(line, {"--exposure", value})),
              "convert: --exposure = '" + value + "' is not a finite number of stops in [-100, 100]");
  }
  EXPECT_EQ(refusal(joined(line, {"--exposure"})), "convert: --exposure needs a value");
}

// The line every EXR names as the one that made it (hairvk:commandLine):
// the arguments as given, each a shell would split or expand quoted.
TEST(CliParser, CommandsThatWriteImagesKeepTheirLine) {
  EXPECT_EQ(valuesOf<RenderArgs>({"render", "a b.json", "--spp=2", "-o", "it's.exr"}).commandLine,
            "hairvk render 'a b.json' --spp=2 -o 'it'\\''s.exr'");
  EXPECT_EQ(valuesOf<MergeArgs>({"merge", "a.exr", "b.exr", "-o", "c.exr"}).commandLine,
            "hairvk merge a.exr b.exr -o c.exr");
  EXPECT_EQ(valuesOf<TradeoffArgs>({"tradeoff", "s.json", "--knobs", "spp"}).commandLine,
            "hairvk tradeoff s.json --knobs spp");
  EXPECT_EQ(valuesOf<PreviewArgs>({"preview", "s.json", "--save", "$HOME.exr"}).commandLine,
            "hairvk preview s.json --save '$HOME.exr'");
  EXPECT_EQ(valuesOf<BenchRenderArgs>({"bench", "render", "--time-to-error", "--reference-spp", "8"}).commandLine,
            "hairvk bench render --time-to-error --reference-spp 8");
}

TEST(CliParser, ResolutionsAreWxHWithinTheLargestSide) {
  const std::vector<std::pair<Line, std::string>> commands = {
      {{"render", "s.json"}, "render"},
      {{"tradeoff", "s.json"}, "tradeoff"},
      {{"preview", "s.json"}, "preview"},
      {{"bench", "render"}, "bench render"},
  };
  for (const auto& [line, command] : commands) {
    for (const char* value : {"1x1", "16384x16384", "640x480"})
      EXPECT_EQ(refusal(joined(line, {"--res", value})), "(accepted)") << command << " " << value;
    for (const char* value :
         {"64", "0x8", "8x0", "16385x8", "8x16385", "-8x8", "8x8x8", "nanxnan", "8X8", " 8x8", "", "x",
          "18446744073709551617x8"}) {
      EXPECT_EQ(refusal(joined(line, {"--res", value})),
                command + ": --res = '" + value + "' is not WxH with W and H in [1, 16384]")
          << command << " '" << value << "'";
    }
  }
}

TEST(CliParser, ChoicesNameTheirValues) {
  EXPECT_EQ(refusal({"render", "s.json", "--precision", "half"}),
            "render: --precision = 'half' is not one of: double, float");
  EXPECT_EQ(refusal({"bench", "trace", "--tree", "kd"}), "bench trace: --tree = 'kd' is not one of: lbvh, sah, split");
  EXPECT_EQ(refusal({"bench", "trace", "--curve", "bezier"}),
            "bench trace: --curve = 'bezier' is not one of: linear, catmull-rom, bspline, all");
  EXPECT_EQ(valuesOf<BenchTraceArgs>({"bench", "trace", "--model-reads", "texel"}).modelReads, "texel");
}

TEST(CliParser, RulesAcrossOptions) {
  const std::vector<std::pair<Line, std::string>> cases = {
      {{"render", "s.json", "--device", "gpu", "--precision", "double"},
       "render: --precision double runs on the CPU only (--device cpu); the GPU kernels are float"},
      {{"bsdf", "--in", "q", "--out", "r", "--device", "0", "--precision", "double"},
       "bsdf: --precision double runs on the CPU only (--device cpu); the GPU kernels are float"},
      {{"render", "s.json", "--pool", "64"},
       "render: --pool sizes the GPU renderer's path pool; it has no meaning with --device cpu"},
      {{"render", "s.json", "--threads", "2", "--device", "gpu"},
       "render: --threads sets the CPU renderer's threads; it has no meaning with --device gpu"},
      {{"preview", "s.json", "--save-variance"}, "preview: --save-variance needs --save"},
      {{"bench", "render", "--reference-dir", "d"}, "bench render: --reference-dir goes with --time-to-error"},
      {{"bench", "render", "--cycles=off"}, "bench render: --cycles goes with --time-to-error"},
      {{"bench", "render", "--time-to-error", "--reference-dir", "d"},
       "bench render: --reference-dir goes with --reference-spp"},
      {{"bench", "trace", "--model-reads", "texel", "--model-arrays", "address"},
       "bench trace: --model-reads texel reads bound model arrays; it cannot go with --model-arrays address"},
      {{"merge", "a.exr", "-o", "c.exr"}, "merge: expected at least two input files"},
  };
  for (const auto& [line, message] : cases) EXPECT_EQ(refusal(line), message) << shown(line);
}

// Each command's structure errors name the command and the argument.
TEST(CliParser, UnknownOptionsMissingValuesAndStrayArguments) {
  const std::vector<Line> commands = {{"devices"},
                                      {"bsdf", "--in", "q", "--out", "r"},
                                      {"bench", "bsdf"},
                                      {"bench", "trace", "furball"},
                                      {"bench", "render"},
                                      {"render", "s.json"},
                                      {"merge", "a", "b", "-o", "c"},
                                      {"tradeoff", "s.json"},
                                      {"preview", "s.json"},
                                      {"convert", "a.exr", "b.png"},
                                      {"info", "a.exr"}};
  for (const Line& line : commands) {
    const std::string command = line[0] == "bench" ? "bench " + line[1] : line[0];
    EXPECT_EQ(refusal(joined(line, {"--fast"})), command + ": unknown option '--fast'") << command;
    EXPECT_EQ(refusal(joined(line, {"--fast=1"})).rfind(command + ": unknown option '--fast", 0), 0u) << command;
    EXPECT_EQ(refusal(joined(line, {"-q"})), command + ": unknown option '-q'") << command;
    if (command != "merge") {  // whose inputs are any number of arguments
      EXPECT_EQ(refusal(joined(line, {"stray"})), command + ": unexpected argument 'stray'") << command;
    }
    EXPECT_EQ(refusal(joined(line, {"--version"})), command + ": unknown option '--version'") << command;
  }
  for (const auto& [line, option] : std::vector<std::pair<Line, std::string>>{{{"render", "s.json"}, "--spp"},
                                                                             {{"render", "s.json"}, "-o"},
                                                                             {{"render", "s.json"}, "--outfile"},
                                                                             {{"bench", "trace"}, "--cubic-tolerance"},
                                                                             {{"bench", "render"}, "--scenes"},
                                                                             {{"merge", "a", "b"}, "-o"},
                                                                             {{"bsdf", "--out", "r"}, "--in"}}) {
    const std::string message = refusal(joined(line, {option}));
    EXPECT_NE(message.find(" needs a value"), std::string::npos) << shown(line) << " " << option << ": " << message;
    EXPECT_EQ(message.rfind(line[0], 0), 0u) << message;
  }
  EXPECT_EQ(refusal({"render", "-o", "x.exr"}), "render: SCENE.json is required");
  EXPECT_EQ(refusal({"tradeoff"}), "tradeoff: SCENE.json is required");
  EXPECT_EQ(refusal({"bsdf", "--in", "q"}), "bsdf: --out is required");
  EXPECT_EQ(refusal({"merge", "a", "b"}), "merge: --outfile is required");
  EXPECT_EQ(refusal({"bench", "trace", "a.hair", "b.hair"}), "bench trace: unexpected argument 'b.hair'");
  EXPECT_EQ(refusal({"convert", "a.exr"}), "convert: OUT.png is required");
  EXPECT_EQ(refusal({"info"}), "info: IN.exr is required");
}

TEST(CliParser, NoCommandOrAnUnknownOneShowsTheUsage) {
  for (const auto& [line, message] : std::vector<std::pair<Line, std::string>>{
           {{}, "expected a command\nusage: hairvk"},
           {{"renderr", "s.json"}, "unknown command 'renderr'\nusage: hairvk"},
           {{"--fast"}, "unknown option '--fast'\nusage: hairvk"},
           {{"bench"}, "bench: expected a benchmark name: bsdf, trace, render"},
           {{"bench", "tracee"}, "bench: unknown benchmark 'tracee'; expected bsdf, trace or render"}}) {
    EXPECT_EQ(refusal(line).rfind(message, 0), 0u) << shown(line) << ": " << refusal(line);
  }
  EXPECT_NE(refusal({}).find("render"), std::string::npos) << "the usage lists the commands";
}

// --help (and -h) anywhere on a command's line prints its usage, whatever
// else the line holds or lacks (its scene, a required option).
TEST(CliParser, HelpOnEveryCommand) {
  const std::vector<Line> paths = {{},         {"devices"}, {"bsdf"},  {"bench"},    {"bench", "bsdf"},
                                   {"bench", "trace"},      {"bench", "render"},     {"render"},
                                   {"merge"},  {"tradeoff"}, {"preview"},  {"convert"},  {"info"}};
  for (const Line& path : paths) {
    std::string name = "hairvk";
    for (const std::string& word : path) name += " " + word;
    for (const Line& line : {joined(path, {"--help"}), joined(path, {"-h"}), joined(path, {"--spp=3", "--help"})}) {
      const CommandLine parsed = parseCommandLine(line);
      EXPECT_FALSE(parsed.command) << shown(line);
      EXPECT_EQ(parsed.text.rfind("usage: " + name + " ", 0), 0u) << shown(line) << ":\n" << parsed.text;
    }
  }
  EXPECT_NE(parseCommandLine({"render", "--help"}).text.find("--outfile"), std::string::npos);
  EXPECT_NE(parseCommandLine({"bench", "--help"}).text.find("render"), std::string::npos);
}

TEST(CliParser, VersionIsTheProjectsWithItsCommit) {
  const CommandLine parsed = parseCommandLine({"--version"});
  EXPECT_FALSE(parsed.command);
  EXPECT_EQ(parsed.text, std::string("hairvk " HAIRVK_VERSION " (git commit ") + kHairvkGitCommit + ")\n");
  // The commit as every EXR names it (host/build_info.h): 40 hex digits,
  // "+modified" after them for a changed checkout, or "unknown" outside one.
  EXPECT_TRUE(std::regex_match(std::string(kHairvkGitCommit), std::regex("[0-9a-f]{40}(\\+modified)?|unknown")))
      << kHairvkGitCommit;
}

}  // namespace
}  // namespace hairvk
