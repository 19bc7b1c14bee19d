// hairvk tradeoff: what each knob buys and costs. Renders an accuracy
// reference on the CPU in double precision, then the scene once per
// setting of each knob (the others at the scene's own values), and writes
// per render its wall time, samples per second and relative MSE against
// the reference as CSV (tools/plot_tradeoff.py draws error against time
// with the Pareto front). docs/tradeoff.md reads the results.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cmd/cli.h"
#include "cmd/command_line.h"
#include "cmd/commands.h"
#include "errors.h"
#include "io/output_file.h"
#include "io/image_io.h"
#include "render/render_measure.h"
#include "render/render_metadata.h"
#include "io/scene.h"
#include "io/scene_hash.h"
#include "vk/context.h"

namespace hairvk {
namespace {

const char* kTradeoffHelp =
    "usage: hairvk tradeoff SCENE.json [--res WxH] [--spp N] [--reference-spp N] [--knobs A,B,...]\n"
    "                       [--device NAME] [--images DIR] [-o OUT.csv]\n"
    "\n"
    "Renders SCENE.json's accuracy reference on the CPU in double precision at --reference-spp (default\n"
    "1024), then once per setting of each knob at --spp (default 16; the spp knob sweeps it) with the\n"
    "other knobs at the scene's values. Knobs (--knobs names a subset): spp, max_depth, rr_start,\n"
    "hair_lobes (pMax), light_sampling, light_selection (uniform, power), sampler (sobol,\n"
    "independent), pixel_filter (box 1, gaussian 1.5, blackman-harris 1.5 and 2; measured against\n"
    "the reference in the scene's filter, so their error includes the difference between the\n"
    "filters), and where the scene has hair\n"
    "curve_mode, split_segments, cubic_tolerance and cubic_max_depth; precision (CPU float against\n"
    "double). GPU renders run on\n"
    "the automatic Vulkan device or --device NAME. Writes one CSV row per render (-o, default\n"
    "tradeoff.csv): seconds of\n"
    "sampling and of setup (records, BVH, pipelines), samples per second, relative MSE against the\n"
    "reference, and the reference's own noise in the same measure. Every render uses the same seed, so\n"
    "knobs differ by what they change, not by luck. --images DIR also writes each render and the\n"
    "reference as EXR (DIR/reference.exr, the row's file in the CSV's image column) for perceptual\n"
    "metrics (tools/flip_tradeoff.py).\n";

// The reference's seed (bench render's too) and every setting's one seed.
constexpr uint32_t kReferenceSeed = 0x5EF0u;
constexpr uint32_t kSettingSeed = 1;

struct Setting {
  std::string knob;
  std::string value;
  Engine engine = Engine::Gpu;
  uint32_t spp;
  std::function<void(Scene&)> apply = [](Scene&) {};
};

void setCurveMode(Scene& scene, CurveMode mode) {
  for (ObjectDesc& o : scene.objects)
    if (o.type == ObjectType::Hair) o.curveMode = mode;
}

std::vector<Setting> settingsFor(const Scene& scene, uint32_t spp) {
  std::vector<Setting> s;
  for (uint32_t n = 1; n <= 4 * spp; n *= 2) s.push_back({"spp", std::to_string(n), Engine::Gpu, n});
  for (uint32_t depth : {1u, 2u, 4u, 8u, 16u, 32u, 64u, 128u})
    s.push_back({"max_depth", std::to_string(depth), Engine::Gpu, spp,
                 [depth](Scene& sc) { sc.integrator.maxDepth = depth; }});
  for (uint32_t start : {1u, 2u, 4u, 8u, 16u, 1024u})
    s.push_back({"rr_start", start == 1024 ? "off" : std::to_string(start), Engine::Gpu, spp,
                 [start](Scene& sc) { sc.integrator.rouletteStartDepth = start; }});
  for (uint32_t lobes = 1; lobes <= 4; ++lobes)
    s.push_back({"hair_lobes", std::to_string(lobes), Engine::Gpu, spp,
                 [lobes](Scene& sc) { sc.integrator.hairExplicitLobes = lobes; }});
  const std::pair<const char*, LightStrategy> strategies[] = {
      {"mis", LightStrategy::Mis}, {"light", LightStrategy::LightOnly}, {"bsdf", LightStrategy::BsdfOnly}};
  for (const auto& [name, strategy] : strategies)
    s.push_back({"light_sampling", name, Engine::Gpu, spp,
                 [strategy](Scene& sc) { sc.integrator.lightStrategy = strategy; }});
  for (LightSelection selection : {LightSelection::Uniform, LightSelection::Power})
    s.push_back({"light_selection", lightSelectionName(selection), Engine::Gpu, spp,
                 [selection](Scene& sc) { sc.integrator.lightSelection = selection; }});
  if (std::any_of(scene.objects.begin(), scene.objects.end(),
                  [](const ObjectDesc& o) { return o.type == ObjectType::Hair; })) {
    for (CurveMode mode : {CurveMode::Linear, CurveMode::CatmullRom, CurveMode::BSpline})
      s.push_back({"curve_mode", curveModeName(mode), Engine::Gpu, spp, [mode](Scene& sc) { setCurveMode(sc, mode); }});
    for (double radii : {0.0, 8.0, 4.0, 2.0})
      s.push_back({"split_segments", radii == 0 ? "off" : (std::ostringstream() << radii).str(), Engine::Gpu, spp,
                   [radii](Scene& sc) {
                     setCurveMode(sc, CurveMode::Linear);
                     for (ObjectDesc& o : sc.objects) o.maxSegmentLengthRadii = radii;
                   }});
    // In the scene's cubic mode, or Catmull-Rom for linear hair.
    const auto hair = std::find_if(scene.objects.begin(), scene.objects.end(),
                                   [](const ObjectDesc& o) { return o.type == ObjectType::Hair; });
    const CurveMode cubic = hair->curveMode == CurveMode::Linear ? CurveMode::CatmullRom : hair->curveMode;
    for (float tolerance : {1.0f, 0.25f, 0.0625f, 0.015625f})
      s.push_back({"cubic_tolerance", (std::ostringstream() << tolerance).str(), Engine::Gpu, spp,
                   [cubic, tolerance](Scene& sc) {
                     setCurveMode(sc, cubic);
                     sc.integrator.curveFlattening.tolerance = tolerance;
                   }});
    for (uint32_t depth : {1u, 2u, 3u, 4u, 5u, 6u})
      s.push_back({"cubic_max_depth", std::to_string(depth), Engine::Gpu, spp, [cubic, depth](Scene& sc) {
                     setCurveMode(sc, cubic);
                     sc.integrator.curveFlattening.maxDepth = depth;
                   }});
  }
  for (SamplerKind sampler : {SamplerKind::Sobol, SamplerKind::Independent})
    s.push_back({"sampler", samplerName(sampler), Engine::Gpu, spp,
                 [sampler](Scene& sc) { sc.camera.sampling.sampler = sampler; }});
  const std::pair<PixelFilterKind, double> filters[] = {{PixelFilterKind::Box, 1.0},
                                                        {PixelFilterKind::Gaussian, 1.5},
                                                        {PixelFilterKind::BlackmanHarris, 1.5},
                                                        {PixelFilterKind::BlackmanHarris, 2.0}};
  for (const auto& [filter, width] : filters)
    s.push_back({"pixel_filter", pixelFilterName(filter) + ("-" + (std::ostringstream() << width).str()), Engine::Gpu,
                 spp, [filter, width](Scene& sc) {
                   sc.camera.sampling.filter = filter;
                   sc.camera.sampling.filterWidth = width;
                 }});
  s.push_back({"precision", "float", Engine::CpuFloat, spp});
  s.push_back({"precision", "double", Engine::CpuDouble, spp});
  return s;
}

}  // namespace

int runTradeoffCommand(const Args& allArgs) {
  const std::optional<SceneCommandArgs> parsed = sceneCommandArgs("tradeoff", allArgs, kTradeoffHelp);
  if (!parsed) return 0;
  const Options options("tradeoff", parsed->options,
                        {"--res", "--spp", "--reference-spp", "--knobs", "--device", "--images", "-o"});
  Scene scene = loadScene(parsed->scene);
  const Resolution resolution = options.resolution("--res", {scene.camera.width, scene.camera.height});
  scene.camera.width = resolution.width;
  scene.camera.height = resolution.height;
  const uint32_t spp = uint32_t(options.unsignedValue("--spp", 16, 1, 1u << 20));
  const uint32_t referenceSpp = uint32_t(options.unsignedValue("--reference-spp", 1024, 2, 1u << 24));
  const std::string output = options.get("-o", "tradeoff.csv");
  std::vector<Setting> settings = settingsFor(scene, spp);
  if (options.has("--knobs")) {
    std::set<std::string> chosen;
    std::stringstream list(options.get("--knobs", ""));
    for (std::string knob; std::getline(list, knob, ',');) {
      if (std::none_of(settings.begin(), settings.end(), [&](const Setting& s) { return s.knob == knob; }))
        throw InputError("tradeoff: --knobs: '" + knob + "' is not a knob of this scene\n" + kTradeoffHelp);
      chosen.insert(knob);
    }
    if (chosen.empty()) throw InputError("tradeoff: --knobs: expected one or more knobs\n" + std::string(kTradeoffHelp));
    std::erase_if(settings, [&](const Setting& s) { return !chosen.contains(s.knob); });
  }
  // Checked before hours of rendering go into them.
  const std::vector<std::string> inputs = filesReadBy(scene);
  checkOutput(output, inputs);
  const std::string imageDir = options.get("--images", "");
  if (!imageDir.empty()) {
    std::error_code error;
    std::filesystem::create_directories(imageDir, error);
    if (!std::filesystem::is_directory(imageDir, error))
      throw InputError("tradeoff: --images: " + imageDir + " is not a directory that can be made" +
                       (error ? " (" + error.message() + ")" : ""));
    for (const Setting& setting : settings) checkOutput(imageDir + "/" + setting.knob + "_" + setting.value + ".exr", inputs);
    checkOutput(imageDir + "/reference.exr", inputs);
  }
  vk::ContextOptions contextOptions;
  contextOptions.deviceSelector = options.get("--device", "");
  vk::Context context(contextOptions);

  std::fprintf(stderr, "tradeoff: reference, CPU double, %u spp\n", referenceSpp);
  const Measured reference = measureRender(scene, Engine::CpuDouble, referenceSpp, kReferenceSeed, nullptr);
  const double floor = referenceNoise(reference.film);
  const std::string commandLine = commandLineText("tradeoff", allArgs);
  if (!imageDir.empty()) {
    ImageMetadata metadata = renderMetadata(scene, referenceSpp, kReferenceSeed, reference.seconds, commandLine);
    metadata.sceneHash = sceneHash(scene);
    writeImage(imageDir + "/reference.exr", reference.film.mean(), metadata);
  }

  std::ostringstream csv;
  csv << "scene,knob,value,engine,spp,seconds,setup_seconds,samples_per_second,rel_mse,reference_rel_mse,image\n";
  const std::string sceneName = std::filesystem::path(parsed->scene).stem().string();
  const double pixels = double(resolution.width) * resolution.height;
  for (const Setting& setting : settings) {
    Scene variant = scene;
    setting.apply(variant);
    const Measured m = measureRender(variant, setting.engine, setting.spp, kSettingSeed, &context);
    const double error = relativeMse(m.film, reference.film);
    std::fprintf(stderr, "tradeoff: %-15s %-12s %-10s %5u spp %8.3f s  relMSE %.3g\n", setting.knob.c_str(),
                 setting.value.c_str(), engineName(setting.engine), setting.spp, m.seconds, error);
    std::string image;
    if (!imageDir.empty()) {
      image = setting.knob + "_" + setting.value + ".exr";
      // The knob is hashed too: this is not a render of the scene as its file says.
      ImageMetadata metadata = renderMetadata(variant, setting.spp, kSettingSeed, m.seconds, commandLine);
      metadata.sceneHash = sceneHash(variant, "tradeoff " + setting.knob + " " + setting.value);
      writeImage(imageDir + "/" + image, m.film.mean(), metadata);
    }
    char row[512];
    std::snprintf(row, sizeof row, "%s,%s,%s,%s,%u,%.6g,%.6g,%.6g,%.6g,%.6g,%s\n", sceneName.c_str(),
                  setting.knob.c_str(), setting.value.c_str(), engineName(setting.engine), setting.spp, m.seconds,
                  m.setupSeconds, pixels * setting.spp / m.seconds, error, floor, image.c_str());
    csv << row;
  }
  writeFileAtomically(output, csv.str());
  return exitStatusAfterValidation(context, 0);
}

}  // namespace hairvk
