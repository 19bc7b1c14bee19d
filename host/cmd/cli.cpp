#include "cmd/cli.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <regex>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "build_info.h"
#include "cmd/command_line.h"
#include "errors.h"
#include "math/shader_math.h"

namespace hairvk {

namespace {

// Values are converted here, not by CLI11 2.1, whose strtoull takes what
// these refuse: "-1" (wrapped to 2^64 - 1), "010" (octal), "0x10" and " 5".
// The whole of `text` must be decimal digits of a value that fits 64 bits.
bool parseUnsigned(std::string_view text, uint64_t& value) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return !text.empty() && error == std::errc() && end == text.data() + text.size();
}

// `where` is "COMMAND: --option", the start of each message.
uint64_t unsignedIn(const std::string& where, const std::string& text, uint64_t lo, uint64_t hi) {
  uint64_t value = 0;
  if (!parseUnsigned(text, value) || value < lo || value > hi)
    throw InputError(where + " = '" + text + "' is not an integer in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  return value;
}

// The whole of `text` a finite decimal number ("nan", "inf" and what
// overflows a double are not).
bool parseFinite(std::string_view text, double& value) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && end == text.data() + text.size() && std::isfinite(value);
}

double positiveNumber(const std::string& where, const std::string& text) {
  double value = 0;
  if (!parseFinite(text, value) || !(value > 0))
    throw InputError(where + " = '" + text + "' is not a number greater than 0");
  return value;
}

// A finite number in [lo, hi] of `unit` ("stops").
double numberIn(const std::string& where, const std::string& text, double lo, double hi, const std::string& unit) {
  double value = 0;
  if (!parseFinite(text, value) || value < lo || value > hi) {
    char range[64];
    std::snprintf(range, sizeof range, "[%g, %g]", lo, hi);
    throw InputError(where + " = '" + text + "' is not a finite number of " + unit + " in " + range);
  }
  return value;
}

// GIB gibibytes in bytes, at most 2^30 GiB (beyond any host's memory, and
// the product still fits 64 bits).
uint64_t gibibytesOf(const std::string& where, const std::string& text) {
  return uint64_t(std::min(positiveNumber(where, text), double(1 << 30)) * double(uint64_t(1) << 30));
}

Resolution resolutionOf(const std::string& where, const std::string& text) {
  const size_t x = text.find('x');
  uint64_t w = 0, h = 0;
  if (x == std::string::npos || !parseUnsigned(std::string_view(text).substr(0, x), w) ||
      !parseUnsigned(std::string_view(text).substr(x + 1), h) || w < 1 || h < 1 || w > kMaxImageSide ||
      h > kMaxImageSide)
    throw InputError(where + " = '" + text + "' is not WxH with W and H in [1, " + std::to_string(kMaxImageSide) +
                     "]");
  return {uint32_t(w), uint32_t(h)};
}

std::string oneOf(const std::string& where, const std::string& text, const std::vector<std::string>& choices) {
  if (std::find(choices.begin(), choices.end(), text) != choices.end()) return text;
  std::string list;
  for (const std::string& c : choices) list += (list.empty() ? "" : ", ") + c;
  throw InputError(where + " = '" + text + "' is not one of: " + list);
}

DeviceChoice deviceOf(const std::string& where, const std::string& text) {
  if (text.empty()) throw InputError(where + " = '' is not cpu, gpu or a Vulkan device's index or name");
  if (text == "cpu") return DeviceChoice::referenceCpu();
  return {false, text == "gpu" ? "" : text};
}

// An option's field holds the value, or an optional of it where the
// default comes from elsewhere (the scene, the device).
template <class T>
struct ValueOf {
  using type = T;
};
template <class T>
struct ValueOf<std::optional<T>> {
  using type = T;
};

// Help as pbrt and git print it: the usage line first, then what the
// command does, its options and the notes.
class HelpFormatter : public CLI::Formatter {
 public:
  HelpFormatter() {
    label("Usage", "usage");
    label("SUBCOMMAND", "COMMAND");
    column_width(36);
  }
  std::string make_help(const CLI::App* app, std::string name, CLI::AppFormatMode mode) const override {
    if (mode == CLI::AppFormatMode::Sub) return make_expanded(app);
    return make_usage(app, name) + "\n" + make_description(app) + make_positionals(app) + make_groups(app, mode) +
           make_subcommands(app, mode) + "\n" + make_footer(app);
  }
};

// One command's CLI11 app with the option kinds hairvk uses, each checked
// as the command needs and named in its messages ("render: --spp ...").
class Command {
 public:
  Command(CLI::App& parent, const std::string& name, const std::string& summary, const std::string& notes)
      : app_(*parent.add_subcommand(name, summary)),
        path_(parent.get_parent() ? parent.get_name() + " " + name : name) {
    app_.footer(notes);
  }

  CLI::App& app() { return app_; }

  // `names` as CLI11 takes them ("-o,--outfile"); messages use `names`' last.
  template <class Target>
  CLI::Option* text(const std::string& names, Target& target, const std::string& type, const std::string& help) {
    return withText(names, type, help, [&target](const std::string&, const std::string& value) { target = value; });
  }

  template <class Target>
  CLI::Option* integer(const std::string& names, Target& target, uint64_t lo, uint64_t hi, const std::string& type,
                       const std::string& help) {
    return withText(names, type, help, [&target, lo, hi](const std::string& where, const std::string& value) {
      target = typename ValueOf<Target>::type(unsignedIn(where, value, lo, hi));
    });
  }
  template <class Target>
  CLI::Option* positive(const std::string& names, Target& target, const std::string& type, const std::string& help) {
    return withText(names, type, help, [&target](const std::string& where, const std::string& value) {
      target = positiveNumber(where, value);
    });
  }
  template <class Target>
  CLI::Option* number(const std::string& names, Target& target, double lo, double hi, const std::string& unit,
                      const std::string& type, const std::string& help) {
    return withText(names, type, help, [&target, lo, hi, unit](const std::string& where, const std::string& value) {
      target = numberIn(where, value, lo, hi, unit);
    });
  }
  template <class Target>
  CLI::Option* gibibytes(const std::string& names, Target& target, const std::string& help) {
    return withText(names, "GIB", help, [&target](const std::string& where, const std::string& value) {
      target = gibibytesOf(where, value);
    });
  }
  // The same option in every command whose host memory is planned from its
  // input (docs/robustness.md): `what` is what the plan counts.
  CLI::Option* maxHostMemory(std::optional<uint64_t>& target, const std::string& what) {
    return gibibytes("--max-host-memory", target, "the host memory " + what + " may plan, in GiB (default 8)");
  }
  template <class Target>
  CLI::Option* resolution(const std::string& names, Target& target, const std::string& help) {
    return withText(names, "WxH", help, [&target](const std::string& where, const std::string& value) {
      target = resolutionOf(where, value);
    });
  }
  template <class Target>
  CLI::Option* choice(const std::string& names, Target& target, const std::vector<std::string>& choices,
                      const std::string& help) {
    std::string type;
    for (const std::string& c : choices) type += (type.empty() ? "" : "|") + c;
    return withText(names, type, help, [&target, choices](const std::string& where, const std::string& value) {
      target = oneOf(where, value, choices);
    });
  }
  CLI::Option* precision(Precision& target) {
    return withText("--precision", "float|double",
                    "the CPU reference's precision (default float); the GPU runs float only",
                    [&target](const std::string& where, const std::string& value) {
                      target = oneOf(where, value, {"double", "float"}) == "float" ? Precision::Float
                                                                                   : Precision::Double;
                    });
  }
  CLI::Option* device(DeviceChoice& target, const std::string& type, const std::string& help) {
    return withText("--device", type, help, [&target](const std::string& where, const std::string& value) {
      target = deviceOf(where, value);
    });
  }
  CLI::Option* flag(const std::string& names, bool& target, const std::string& help) {
    return app_.add_flag(names, target, help);
  }

  // A rule over several options (throws InputError), run once the
  // command's whole line is read.
  void check(std::function<void(const std::string& path)> rule) {
    app_.callback([rule, path = path_] { rule(path); });
  }

 private:
  CLI::Option* withText(const std::string& names, const std::string& type, const std::string& help,
                        std::function<void(const std::string& where, const std::string& value)> set) {
    const std::string shown = names.substr(names.rfind(',') + 1);
    const std::string where = path_ + ": " + shown;
    return app_
        .add_option_function<std::string>(
            names, [set, where](const std::string& value) { set(where, value); }, help)
        ->type_name(type);
  }

  CLI::App& app_;
  std::string path_;
};

// CLI11's "--spp: 1 required N missing" said as the other messages say it.
std::string plainMessage(const CLI::ParseError& error) {
  static const std::regex missingValue("^(\\S+): [0-9]+ required .* missing$");
  const std::string message = error.what();
  std::smatch match;
  if (std::regex_match(message, match, missingValue)) return match[1].str() + " needs a value";
  return message;
}

// The deepest subcommand the line selected (the root when none).
const CLI::App* selectedCommand(const CLI::App& root) {
  const CLI::App* app = &root;
  while (!app->get_subcommands().empty()) app = app->get_subcommands().front();
  return app;
}

std::string commandPath(const CLI::App* app) {
  std::string path;
  for (; app && app->get_parent(); app = app->get_parent()) path = app->get_name() + (path.empty() ? "" : " ") + path;
  return path;
}

// The arguments no option or positional took. CLI11 leaves "--", which
// ends the options (render -- -odd-name.json), among them.
std::vector<std::string> leftOver(const CLI::App& app) {
  std::vector<std::string> left = app.remaining();
  std::erase(left, "--");
  return left;
}

void refuseLeftOver(const CLI::App& app) {
  const std::vector<std::string> left = leftOver(app);
  if (left.empty()) return;
  const std::string& first = left.front();
  const std::string path = commandPath(&app);
  if (first.size() > 1 && first[0] == '-')
    throw InputError(path + ": unknown option '" + first + "'");
  throw InputError(path + ": unexpected argument '" + first + "'");
}

const char* const kDeviceHelp = "cpu: the C++ reference, gpu: the automatic Vulkan device, NAME: a Vulkan device by "
                                "index or part of its name (hairvk devices)";
const char* const kBenchDeviceHelp = "the Vulkan device measured beside the CPU reference: gpu (the automatic "
                                     "choice, default) or NAME (index or part of a name)";

// convert's largest |E|: 2^100 already takes any float radiance past 1.
constexpr double kMaxExposureStops = 100;

void refuseDoubleOffTheCpu(const std::string& path, const DeviceChoice& device, Precision precision) {
  if (!device.cpu && precision == Precision::Double)
    throw InputError(path + ": --precision double runs on the CPU only (--device cpu); the GPU kernels are float");
}

void refuseCpu(const std::string& path, const DeviceChoice& device) {
  if (device.cpu)
    throw InputError(path + ": --device cpu: the benchmark measures the CPU reference and a Vulkan device; --device "
                            "picks that device (gpu or an index or name)");
}

}  // namespace

CommandLine parseCommandLine(const std::vector<std::string>& args) {
  CLI::App root("a physically based hair renderer on Vulkan compute", "hairvk");
  root.formatter(std::make_shared<HelpFormatter>());
  root.set_help_flag("-h,--help", "print this help and exit");
  root.group("Commands");  // the heading subcommands are listed under
  // As before: a repeated option's last value counts.
  root.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  // Left-over arguments are named by refuseLeftOver; one command a line, so
  // a scene file called "render" is a scene file.
  root.allow_extras();
  root.require_subcommand(0, 1);
  root.set_version_flag("--version",
                        std::string("hairvk ") + kHairvkVersion + " (git commit " + kHairvkGitCommit + ")",
                        "print the version and the git commit it was built from, and exit");

  // Every command's values; the one the line selects is returned.
  DevicesArgs devices;
  BsdfArgs bsdf;
  BenchBsdfArgs benchBsdf;
  BenchTraceArgs benchTrace;
  BenchRenderArgs benchRender;
  RenderArgs render;
  MergeArgs merge;
  TradeoffArgs tradeoff;
  PreviewArgs preview;
  ConvertArgs convert;
  InfoArgs info;
  // What every EXR names as the line that made it (hairvk:commandLine).
  render.commandLine = merge.commandLine = tradeoff.commandLine = preview.commandLine = benchRender.commandLine =
      commandLineText(args);
  std::vector<std::pair<CLI::App*, std::function<CommandArgs()>>> commands;

  {
    Command c(root, "devices", "list the Vulkan devices and the automatic choice", "");
    commands.emplace_back(&c.app(), [&] { return devices; });
  }
  {
    Command c(root, "bsdf", "evaluate the hair BSDF for each row of a CSV file",
              "Q.csv has a header row; columns in any order:\n"
              "  h, beta_m, beta_n, alpha_deg, eta, wo_x, wo_y, wo_z, wi_x, wi_y, wi_z\n"
              "  and one absorption: sigma_a_r, sigma_a_g, sigma_a_b | eumelanin, pheomelanin | color_r, color_g, "
              "color_b\n"
              "Directions are in the fibre frame (+x along the tangent, z the shading normal); they are normalised.\n"
              "R.csv repeats the input columns and adds f_r, f_g, f_b, pdf (f as pbrt-v3: the integrator multiplies\n"
              "it by |wi.z|). The GPU runs float only.");
    c.text("--in", bsdf.input, "Q.csv", "the queries")->required();
    c.text("--out,-o,--outfile", bsdf.output, "R.csv", "the results")->required();
    c.device(bsdf.device, "cpu|gpu|NAME", std::string(kDeviceHelp) + " (default cpu)");
    c.precision(bsdf.precision);
    c.maxHostMemory(bsdf.maxHostMemoryBytes, "the queries and results");
    c.check([&](const std::string& path) { refuseDoubleOffTheCpu(path, bsdf.device, bsdf.precision); });
    commands.emplace_back(&c.app(), [&] { return bsdf; });
  }
  {
    CLI::App& bench = *root.add_subcommand("bench", "benchmarks: bsdf, trace, render");
    bench.footer("Run 'hairvk bench NAME --help' for a benchmark's options.");
    {
      Command c(bench, "bsdf", "hair BSDF evaluations and samples per second, CPU and GPU", "");
      c.integer("--count", benchBsdf.count, 1, 100000000, "N", "random queries (default 1000000)");
      c.device(benchBsdf.device, "gpu|NAME", kBenchDeviceHelp);
      c.integer("--seed", benchBsdf.seed, 0, 0xFFFFFFFFu, "S", "seed of the random queries (default 1)");
      c.maxHostMemory(benchBsdf.maxHostMemoryBytes, "the queries and results");
      c.check([&](const std::string& path) { refuseCpu(path, benchBsdf.device); });
      commands.emplace_back(&c.app(), [&] { return benchBsdf; });
    }
    {
      Command c(bench, "trace", "BVH build time and memory, rays per second, CPU and GPU (and Embree when built in)",
                "Without MODEL: the fur ball at 20000 x 7 and 62500 x 16 segments. --curve all measures linear,\n"
                "catmull-rom and bspline; without it, linear and catmull-rom.");
      c.text("MODEL", benchTrace.model, "", "a .hair file or a generator: furball, straight, curly");
      c.device(benchTrace.device, "gpu|NAME", kBenchDeviceHelp);
      c.integer("--strands", benchTrace.strands, 1, 10000000, "N", "a generator's strands (default 20000)");
      c.integer("--segments", benchTrace.segments, 1, 10000, "N", "a generator's segments a strand (default 7)");
      c.integer("--seed", benchTrace.seed, 0, 0xFFFFFFFFu, "S", "the generator's and the rays' seed (default 1)");
      c.choice("--curve", benchTrace.curve, {"linear", "catmull-rom", "bspline", "all"}, "the curve modes measured");
      c.integer("--cubic-depth", benchTrace.cubicDepth, 1, uint64_t(f32::CUBIC_MAX_DEPTH), "1..10",
                "cubic curves' most subdivision levels");
      c.positive("--cubic-tolerance", benchTrace.cubicTolerance, "X",
                 "cubic curves' flattening tolerance, in radii");
      c.choice("--tree", benchTrace.tree, {"lbvh", "sah", "split"},
               "the BVH: split (default, the renderer's: the LBVH over split references), lbvh (without them), sah "
               "(an experiment)");
      c.choice("--model-arrays", benchTrace.modelArrays, {"auto", "bound", "address"},
               "how kernels reach the model: auto (as the renderer), bound, address");
      c.choice("--model-reads", benchTrace.modelReads, {"auto", "texel", "storage"},
               "how kernels read BVH nodes: auto (as the renderer), texel, storage");
      c.flag("--stats", benchTrace.stats, "traversal counts and SIMD lane use");
      c.maxHostMemory(benchTrace.maxHostMemoryBytes, "the model");
      c.check([&](const std::string& path) {
        refuseCpu(path, benchTrace.device);
        if (benchTrace.modelReads == "texel" && benchTrace.modelArrays == "address")
          throw InputError(path + ": --model-reads texel reads bound model arrays; it cannot go with --model-arrays "
                                  "address");
      });
      commands.emplace_back(&c.app(), [&] { return benchTrace; });
    }
    {
      Command c(bench, "render",
                "each scene on the GPU wavefront renderer and the CPU reference: paths and rays per second",
                "Renders each scene of --scenes (default scenes in the current directory; --scene for one) at\n"
                "128x128 and 8 spp by default. --time-to-error measures instead, per scene and renderer (hairvk's\n"
                "GPU and CPU, and Blender's Cycles in the same run), one render's noise over the hair pixels, from\n"
                "--seeds renders with different seeds, times sqrt(sampling seconds), at 256x256 and 16 spp by\n"
                "default (docs/performance.md).");
      c.resolution("--res", benchRender.resolution, "image size (default 128x128, 256x256 with --time-to-error)");
      c.integer("--spp", benchRender.spp, 1, 1u << 24, "N", "samples per pixel (default 8, 16 with --time-to-error)");
      c.device(benchRender.device, "gpu|NAME", kBenchDeviceHelp);
      c.text("--scene", benchRender.scene, "PATH", "one scene");
      c.text("--scenes", benchRender.scenes, "DIR", "every .json scene in DIR (default scenes)");
      c.flag("--time-to-error", benchRender.timeToError, "measure noise x sqrt(time) beside Blender's Cycles");
      c.maxHostMemory(benchRender.maxHostMemoryBytes, "each scene");
      std::vector<CLI::Option*> timeToErrorOnly = {
          c.integer("--seeds", benchRender.seeds, 2, 64, "N", "renders with different seeds per renderer (default 4)"),
          c.text("--cycles", benchRender.cycles, "auto|off|BLENDER",
                 "the Blender whose Cycles renders beside hairvk (default auto: blender on PATH, if any)"),
          c.text("--cycles-script", benchRender.cyclesScript, "PATH",
                 "tools/cycles_render.py, for a run outside the repository"),
          c.integer("--reference-spp", benchRender.referenceSpp, 2, 1u << 24, "N",
                    "also hairvk's RMSE against a CPU double reference at N spp"),
          c.text("--reference-dir", benchRender.referenceDir, "DIR", "where references are cached")};
      c.check([&, timeToErrorOnly](const std::string& path) {
        refuseCpu(path, benchRender.device);
        for (const CLI::Option* option : timeToErrorOnly)
          if (!benchRender.timeToError && option->count())
            throw InputError(path + ": " + option->get_name() + " goes with --time-to-error");
        if (!benchRender.referenceDir.empty() && !benchRender.referenceSpp)
          throw InputError(path + ": --reference-dir goes with --reference-spp");
      });
      commands.emplace_back(&c.app(), [&] { return benchRender; });
    }
  }
  {
    Command c(root, "render", "render a scene on the CPU reference or the GPU wavefront renderer",
              "The flags override the scene's film and camera (docs/scene-format.md). .exr is linear float RGB with\n"
              "spp, seed, render time and scene attributes, .png is 8-bit sRGB clamped to [0, 1]. The GPU\n"
              "renderer's memory is set by --pool, not by --res or --spp. Ctrl-C or SIGTERM finishes the current\n"
              "pass, writes the image with the samples done and exits 130 / 143 (128 + the signal); every EXR\n"
              "carries the hairvk:sceneHash merge compares. A Vulkan failure part way (device lost, out of device\n"
              "memory) writes the passes finished before it and exits 3. --checkpoint writes after the pass that\n"
              "crosses each interval, replacing the file atomically. --resume continues an EXR that hairvk render\n"
              "wrote (a checkpoint, a stopped render) up to --spp samples in all: the new samples continue its\n"
              "sample indices with its seed, so they are independent of the ones it holds and the result is the\n"
              "render an uninterrupted run would have made; a checkpoint of another scene (its hairvk:sceneHash)\n"
              "is refused. A scene whose geometry plans more host memory than --max-host-memory is refused\n"
              "before its geometry is built (docs/robustness.md). A film with a non-finite pixel is never\n"
              "written: render exits 2 instead. --aovs adds passes to the EXR as the channels A, Z, N.X.., T.X..,\n"
              "variance.R.., samples (docs/outputs.md), in place of the scene's film.aovs; PNG holds none, so AOVs\n"
              "with a .png output are refused.");
    c.text("SCENE.json", render.scene, "", "the scene (docs/scene-format.md)")->required();
    c.text("-o,--outfile", render.output, "OUT.exr|OUT.png", "the image (default: the scene's film.output)");
    c.integer("--spp", render.spp, 1, 1u << 24, "N", "samples per pixel (default: the scene's)");
    c.resolution("--res", render.resolution, "image size (default: the scene's)");
    c.integer("--seed", render.seed, 0, 0xFFFFFFFFu, "S", "the samples' seed (default: the scene's)");
    c.device(render.device, "cpu|gpu|NAME", std::string(kDeviceHelp) + " (default cpu)");
    c.precision(render.precision);
    c.integer("--threads", render.threads, 0, 1024, "N",
              "CPU worker threads (0, the default: one per hardware thread)");
    c.integer("--pool", render.pool, 1, 1u << 26, "N", "GPU paths in flight (default 262144)");
    c.flag("--stats", render.stats, "print rays, the GPU's time per kernel and its peak memory");
    c.positive("--checkpoint", render.checkpointSeconds, "SECONDS", "write the image so far every SECONDS");
    c.positive("--time-limit", render.timeLimitSeconds, "SECONDS", "stop after the pass that crosses SECONDS");
    c.text("--resume", render.resume, "CHECKPOINT.exr", "continue a checkpoint to --spp samples in all");
    c.maxHostMemory(render.maxHostMemoryBytes, "the scene");
    c.text("--aovs", render.aovs, "LIST",
           "passes for the EXR, comma-separated: alpha, depth, normal, tangent, variance, samples; or none "
           "(default: the scene's film.aovs)");
    c.check([&](const std::string& path) {
      refuseDoubleOffTheCpu(path, render.device, render.precision);
      if (render.device.cpu && render.pool)
        throw InputError(path + ": --pool sizes the GPU renderer's path pool; it has no meaning with --device cpu");
      if (!render.device.cpu && render.threads)
        throw InputError(path + ": --threads sets the CPU renderer's threads; it has no meaning with --device gpu");
    });
    commands.emplace_back(&c.app(), [&] { return render; });
  }
  {
    Command c(root, "merge", "average renders of one scene by their spp",
              "The inputs must be renders by hairvk render or merge of the same scene (the hairvk:sceneHash\n"
              "attribute), of one size, with different seeds, and their spp must sum to at most 2147483647.\n"
              "OUT's spp is the sum.");
    c.app()
        .add_option("INPUT.exr", merge.inputs, "two or more renders")
        ->type_name("")
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    c.text("-o,--outfile", merge.output, "OUT.exr", "the merged render")->required();
    c.maxHostMemory(merge.maxHostMemoryBytes, "each input");
    c.check([&](const std::string& path) {
      if (merge.inputs.size() < 2) throw InputError(path + ": expected at least two input files");
    });
    commands.emplace_back(&c.app(), [&] { return merge; });
  }
  {
    Command c(root, "tradeoff", "error against time for each speed/accuracy knob, as CSV",
              "Renders SCENE.json's accuracy reference on the CPU in double precision at --reference-spp, then\n"
              "--seeds times per setting of each knob at --spp (the spp knob sweeps it) with the other knobs at\n"
              "the scene's values. Knobs: spp, max_depth, rr_start, hair_lobes (pMax), light_sampling, light_selection\n"
              "(uniform, power), sample_constant_environment (off, on), sampler (sobol, independent),\n"
              "pixel_filter (box 1, gaussian 1.5, blackman-harris 1 and 1.5; measured against the reference in\n"
              "the scene's filter, so their error includes the difference between the filters), and where the\n"
              "scene has hair curve_mode, split_segments, cubic_tolerance and cubic_max_depth; precision (CPU\n"
              "float against double). The knobs render on --device: the automatic Vulkan device by default, cpu\n"
              "for the CPU reference in float. One CSV row per setting: over its seeds, the mean seconds of\n"
              "sampling and their standard deviation, of setup (records, BVH, pipelines), samples per second,\n"
              "the mean relative MSE against the reference and its standard error (blank for one seed), and the\n"
              "reference's own noise in the same measure. Every setting takes the same seeds (1, 2, ...), so knobs\n"
              "differ by what they change, not by luck; a knob at the scene's own value reuses the render of the\n"
              "scene as it is. --images DIR also writes each render and the reference as EXR (DIR/reference.exr;\n"
              "the row's files, one per seed, ';' between, in the CSV's image column) for perceptual metrics\n"
              "(tools/flip_tradeoff.py).");
    c.text("SCENE.json", tradeoff.scene, "", "the scene")->required();
    c.resolution("--res", tradeoff.resolution, "image size (default: the scene's)");
    c.integer("--spp", tradeoff.spp, 1, 1u << 20, "N", "samples per pixel of each knob's render (default 16)");
    c.integer("--reference-spp", tradeoff.referenceSpp, 2, 1u << 24, "N", "the reference's spp (default 1024)");
    c.integer("--seeds", tradeoff.seeds, 1, kMaxTradeoffSeeds, "N",
              "renders per setting, each with its own seed, for the mean and its standard error (default 1)");
    c.text("--knobs", tradeoff.knobs, "A,B,...", "only these knobs");
    c.device(tradeoff.device, "cpu|gpu|NAME", std::string(kDeviceHelp) + " (default gpu)");
    c.text("--images", tradeoff.images, "DIR", "also write every render as EXR into DIR");
    c.text("-o,--outfile", tradeoff.output, "OUT.csv", "the table (default tradeoff.csv)");
    c.maxHostMemory(tradeoff.maxHostMemoryBytes, "the scene");
    commands.emplace_back(&c.app(), [&] { return tradeoff; });
  }
  {
    Command c(root, "preview", "a window rendering progressively, orbit camera, look-development panel",
              "Renders with the GPU wavefront renderer of 'hairvk render --device gpu' (docs/preview.md). The image\n"
              "follows the window's size (--res: the first size). Each frame traces about 60 ms of paths, at least\n"
              "one chunk of --pool N paths (default 2048 on a CPU device such as lavapipe, else as hairvk render);\n"
              "the first frames reach pixels spread over the whole image, which stand in for their neighbours\n"
              "until the first pass is done. Left drag orbits, middle or shift drag pans, the wheel dollies, R\n"
              "resets the view; the panel edits the hair material and a light. Any change restarts the\n"
              "accumulation. S saves the image as OUT.exr (with its spp) and OUT.png (OUT: --save, default the\n"
              "scene's film.output); Esc quits. Needs a display (DISPLAY or WAYLAND_DISPLAY); hairvk render works\n"
              "headless.");
    c.text("SCENE.json", preview.scene, "", "the scene")->required();
    c.device(preview.device, "gpu|NAME", "gpu: the automatic Vulkan device (default), NAME: one by index or name");
    c.resolution("--res", preview.firstSize, "the window's first size (default 512x512)");
    c.integer("--seed", preview.seed, 0, 0xFFFFFFFFu, "S", "the samples' seed (default: the scene's)");
    c.integer("--pool", preview.pool, 1, 1u << 26, "N", "GPU paths in flight");
    c.integer("--spp", preview.sppLimit, 1, 1u << 24, "N", "quit once the image has N samples per pixel");
    c.integer("--frames", preview.frameLimit, 1, uint64_t(1) << 40, "N", "quit after N frames");
    c.text("--save", preview.save, "OUT.exr|OUT.png", "where S (and --spp / --frames on quitting) saves");
    c.flag("--save-variance", preview.saveVariance, "also write OUT.variance.exr, each pixel's sample variance");
    c.maxHostMemory(preview.maxHostMemoryBytes, "the scene");
    c.check([&](const std::string& path) {
      if (preview.device.cpu)
        throw InputError(path + ": runs the GPU renderer only; hairvk render --device cpu runs the CPU reference");
      if (preview.saveVariance && !preview.save) throw InputError(path + ": --save-variance needs --save");
    });
    commands.emplace_back(&c.app(), [&] { return preview; });
  }
  {
    Command c(root, "convert", "an EXR as an sRGB PNG, 8 or 16 bits a channel",
              "Writes IN.exr's R, G, B (linear) as OUT.png: each channel times 2^E, clamped to [0, 1], sRGB-encoded,\n"
              "with the PNG sRGB chunk. Non-finite values are written as 0 and counted on stderr. OUT.png is\n"
              "replaced only once the new file is complete.");
    c.text("IN.exr", convert.input, "", "the EXR (linear R, G, B)")->required();
    c.text("OUT.png", convert.output, "", "the PNG to write")->required();
    c.number("--exposure", convert.exposureStops, -kMaxExposureStops, kMaxExposureStops, "stops", "E",
             "scale by 2^E (in stops, default 0)");
    c.flag("--16bit", convert.sixteenBit, "16 bits a channel (default 8)");
    c.maxHostMemory(convert.maxHostMemoryBytes, "the image");
    commands.emplace_back(&c.app(), [&] { return convert; });
  }
  {
    Command c(root, "info", "an EXR's size, channels, attributes, means and non-finite values",
              "Prints IN.exr's size, its channels with their type, mean over the finite values and count of\n"
              "non-finite (NaN, infinite) values, and every header attribute (hairvk's are in docs/outputs.md).");
    c.text("IN.exr", info.input, "", "the EXR")->required();
    commands.emplace_back(&c.app(), [&] { return info; });
  }
  root.footer("Run 'hairvk COMMAND --help' for a command's options.");

  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes a vector last argument first
  try {
    root.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    return {std::nullopt, root.help()};
  } catch (const CLI::CallForVersion& version) {
    return {std::nullopt, std::string(version.what()) + "\n"};
  } catch (const CLI::ParseError& error) {
    const std::string path = commandPath(selectedCommand(root));
    throw InputError((path.empty() ? "" : path + ": ") + plainMessage(error));
  }
  const CLI::App* selected = selectedCommand(root);
  if (selected == &root) {
    const std::vector<std::string> left = leftOver(root);
    if (left.empty()) throw InputError("expected a command\n" + root.help());
    if (left.front().size() > 1 && left.front()[0] == '-')
      throw InputError("unknown option '" + left.front() + "'\n" + root.help());
    throw InputError("unknown command '" + left.front() + "'\n" + root.help());
  }
  if (selected->get_name() == "bench") {
    const std::vector<std::string> left = leftOver(*selected);
    if (!left.empty()) throw InputError("bench: unknown benchmark '" + left.front() + "'; expected bsdf, trace or render");
    throw InputError("bench: expected a benchmark name: bsdf, trace, render");
  }
  refuseLeftOver(*selected);
  for (const auto& [app, args] : commands)
    if (app == selected) return {args(), ""};
  throw std::logic_error("parseCommandLine: no values for the command " + selected->get_name());
}

}  // namespace hairvk
