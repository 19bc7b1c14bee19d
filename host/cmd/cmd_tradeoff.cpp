// hairvk tradeoff: what each knob buys and costs. Renders an accuracy
// reference on the CPU in double precision, then the scene once per
// setting of each knob and seed (the other knobs at the scene's own
// values), and writes per setting its sampling time, samples per second and
// relative MSE against the reference, each a mean over the seeds with its
// spread, as CSV (tools/plot_tradeoff.py draws error against time with
// error bars and the Pareto front). docs/tradeoff.md reads the results.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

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

// The reference's seed (bench render's too); a setting's renders take the
// seeds kFirstSettingSeed, +1, ... (--seeds of them), the same for every
// setting, so two settings differ by what the knob changes rather than by
// luck, and never the reference's.
constexpr uint32_t kReferenceSeed = 0x5EF0u;
constexpr uint32_t kFirstSettingSeed = 1;
static_assert(kFirstSettingSeed + kMaxTradeoffSeeds <= kReferenceSeed);

struct Setting {
  std::string knob;
  std::string value;
  Engine engine = Engine::Gpu;
  uint32_t spp;
  // The knob at the scene's own value: the same render as every other such
  // setting at the same engine and spp, rendered once and reused.
  bool atSceneValue = false;
  std::function<void(Scene&)> apply = [](Scene&) {};
};

void setCurveMode(Scene& scene, CurveMode mode) {
  for (ObjectDesc& o : scene.objects)
    if (o.type == ObjectType::Hair) o.curveMode = mode;
}

bool everyHair(const Scene& scene, const std::function<bool(const ObjectDesc&)>& test) {
  return std::all_of(scene.objects.begin(), scene.objects.end(),
                     [&](const ObjectDesc& o) { return o.type != ObjectType::Hair || test(o); });
}

// Mean and spread over a setting's seeds; with one seed the spread is
// unknown (NaN, an empty CSV cell).
struct SeedStatistics {
  double mean;
  double standardDeviation;  // n - 1 in the denominator
  double standardError;      // of the mean: standardDeviation / sqrt(n)
};

SeedStatistics statisticsOf(const std::vector<double>& values) {
  const double n = double(values.size());
  double sum = 0;
  for (double v : values) sum += v;
  const double mean = sum / n;
  if (values.size() < 2) return {mean, NAN, NAN};
  double squares = 0;
  for (double v : values) squares += (v - mean) * (v - mean);
  const double deviation = std::sqrt(squares / (n - 1));
  return {mean, deviation, deviation / std::sqrt(n)};
}

std::string cell(double value) {
  if (std::isnan(value)) return "";
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

// Every knob's settings, each rendered on `engine` but the precision knob's.
std::vector<Setting> settingsFor(const Scene& scene, uint32_t spp, Engine engine) {
  const IntegratorDesc& integrator = scene.integrator;
  const PixelSampling& sampling = scene.camera.sampling;
  std::vector<Setting> s;
  for (uint32_t n = 1; n <= 4 * spp; n *= 2) s.push_back({"spp", std::to_string(n), engine, n, n == spp});
  for (uint32_t depth : {1u, 2u, 4u, 8u, 16u, 32u, 64u, 128u})
    s.push_back({"max_depth", std::to_string(depth), engine, spp, depth == integrator.maxDepth,
                 [depth](Scene& sc) { sc.integrator.maxDepth = depth; }});
  for (uint32_t start : {1u, 2u, 4u, 8u, 16u, 1024u})
    s.push_back({"rr_start", start == 1024 ? "off" : std::to_string(start), engine, spp,
                 start == integrator.rouletteStartDepth,
                 [start](Scene& sc) { sc.integrator.rouletteStartDepth = start; }});
  for (uint32_t lobes = 1; lobes <= 4; ++lobes)
    s.push_back({"hair_lobes", std::to_string(lobes), engine, spp, lobes == integrator.hairExplicitLobes,
                 [lobes](Scene& sc) { sc.integrator.hairExplicitLobes = lobes; }});
  const std::pair<const char*, LightStrategy> strategies[] = {
      {"mis", LightStrategy::Mis}, {"light", LightStrategy::LightOnly}, {"bsdf", LightStrategy::BsdfOnly}};
  for (const auto& [name, strategy] : strategies)
    s.push_back({"light_sampling", name, engine, spp, strategy == integrator.lightStrategy,
                 [strategy](Scene& sc) { sc.integrator.lightStrategy = strategy; }});
  for (LightSelection selection : {LightSelection::Uniform, LightSelection::Power})
    s.push_back({"light_selection", lightSelectionName(selection), engine, spp,
                 selection == integrator.lightSelection,
                 [selection](Scene& sc) { sc.integrator.lightSelection = selection; }});
  for (bool sampled : {false, true})
    s.push_back({"sample_constant_environment", sampled ? "on" : "off", engine, spp,
                 sampled == integrator.sampleConstantEnvironment,
                 [sampled](Scene& sc) { sc.integrator.sampleConstantEnvironment = sampled; }});
  if (std::any_of(scene.objects.begin(), scene.objects.end(),
                  [](const ObjectDesc& o) { return o.type == ObjectType::Hair; })) {
    for (CurveMode mode : {CurveMode::Linear, CurveMode::CatmullRom, CurveMode::BSpline})
      s.push_back({"curve_mode", curveModeName(mode), engine, spp,
                   everyHair(scene, [mode](const ObjectDesc& o) { return o.curveMode == mode; }),
                   [mode](Scene& sc) { setCurveMode(sc, mode); }});
    for (double radii : {0.0, 8.0, 4.0, 2.0})
      s.push_back({"split_segments", radii == 0 ? "off" : (std::ostringstream() << radii).str(), engine, spp,
                   everyHair(scene,
                             [radii](const ObjectDesc& o) {
                               return o.curveMode == CurveMode::Linear && o.maxSegmentLengthRadii == radii;
                             }),
                   [radii](Scene& sc) {
                     setCurveMode(sc, CurveMode::Linear);
                     for (ObjectDesc& o : sc.objects) o.maxSegmentLengthRadii = radii;
                   }});
    // In the scene's cubic mode, or Catmull-Rom for linear hair.
    const auto hair = std::find_if(scene.objects.begin(), scene.objects.end(),
                                   [](const ObjectDesc& o) { return o.type == ObjectType::Hair; });
    const CurveMode cubic = hair->curveMode == CurveMode::Linear ? CurveMode::CatmullRom : hair->curveMode;
    const bool sceneIsCubic = everyHair(scene, [cubic](const ObjectDesc& o) { return o.curveMode == cubic; });
    for (float tolerance : {1.0f, 0.25f, 0.0625f, 0.015625f})
      s.push_back({"cubic_tolerance", (std::ostringstream() << tolerance).str(), engine, spp,
                   sceneIsCubic && tolerance == integrator.curveFlattening.tolerance,
                   [cubic, tolerance](Scene& sc) {
                     setCurveMode(sc, cubic);
                     sc.integrator.curveFlattening.tolerance = tolerance;
                   }});
    for (uint32_t depth : {1u, 2u, 3u, 4u, 5u, 6u})
      s.push_back({"cubic_max_depth", std::to_string(depth), engine, spp,
                   sceneIsCubic && depth == integrator.curveFlattening.maxDepth, [cubic, depth](Scene& sc) {
                     setCurveMode(sc, cubic);
                     sc.integrator.curveFlattening.maxDepth = depth;
                   }});
  }
  for (SamplerKind sampler : {SamplerKind::Sobol, SamplerKind::Independent})
    s.push_back({"sampler", samplerName(sampler), engine, spp, sampler == sampling.sampler,
                 [sampler](Scene& sc) { sc.camera.sampling.sampler = sampler; }});
  const std::pair<PixelFilterKind, double> filters[] = {{PixelFilterKind::Box, 1.0},
                                                        {PixelFilterKind::Gaussian, 1.5},
                                                        {PixelFilterKind::BlackmanHarris, 1.0},
                                                        {PixelFilterKind::BlackmanHarris, 1.5}};
  for (const auto& [filter, width] : filters)
    s.push_back({"pixel_filter", pixelFilterName(filter) + ("-" + (std::ostringstream() << width).str()), engine,
                 spp, filter == sampling.filter && width == sampling.filterWidth, [filter, width](Scene& sc) {
                   sc.camera.sampling.filter = filter;
                   sc.camera.sampling.filterWidth = width;
                 }});
  s.push_back({"precision", "float", Engine::CpuFloat, spp, engine == Engine::CpuFloat});
  s.push_back({"precision", "double", Engine::CpuDouble, spp, engine == Engine::CpuDouble});
  return s;
}

// One seed's render of a setting, as the CSV needs it.
struct SeedRender {
  double seconds;
  double setupSeconds;
  double relativeMse;
  std::string image;  // "" without --images
};

std::string imageName(const Setting& setting, uint32_t seed) {
  return setting.knob + "_" + setting.value + "_seed" + std::to_string(seed) + ".exr";
}

}  // namespace

int runCommand(const TradeoffArgs& args) {
  Scene scene = loadScene(args.scene);
  scene.hostMemoryLimit = args.maxHostMemoryBytes.value_or(kDefaultHostMemoryLimit);
  const Resolution resolution = args.resolution.value_or(Resolution{scene.camera.width, scene.camera.height});
  scene.camera.width = resolution.width;
  scene.camera.height = resolution.height;
  const uint32_t spp = args.spp;
  const uint32_t referenceSpp = args.referenceSpp;
  const std::string& output = args.output;
  std::vector<Setting> settings = settingsFor(scene, spp, args.device.cpu ? Engine::CpuFloat : Engine::Gpu);
  if (args.knobs) {
    std::set<std::string> chosen;
    std::string names;  // settings come grouped by knob
    for (size_t i = 0; i < settings.size(); ++i)
      if (i == 0 || settings[i].knob != settings[i - 1].knob) names += (i == 0 ? "" : ", ") + settings[i].knob;
    std::stringstream list(*args.knobs);
    for (std::string knob; std::getline(list, knob, ',');) {
      if (std::none_of(settings.begin(), settings.end(), [&](const Setting& s) { return s.knob == knob; }))
        throw InputError("tradeoff: --knobs: '" + knob + "' is not a knob of this scene; its knobs: " + names);
      chosen.insert(knob);
    }
    if (chosen.empty()) throw InputError("tradeoff: --knobs: expected one or more knobs of: " + names);
    std::erase_if(settings, [&](const Setting& s) { return !chosen.contains(s.knob); });
  }
  // Checked before hours of rendering go into them.
  const std::vector<std::string> inputs = filesReadBy(scene);
  checkOutput(output, inputs);
  const std::string& imageDir = args.images;
  if (!imageDir.empty()) {
    std::error_code error;
    std::filesystem::create_directories(imageDir, error);
    if (!std::filesystem::is_directory(imageDir, error))
      throw InputError("tradeoff: --images: " + imageDir + " is not a directory that can be made" +
                       (error ? " (" + error.message() + ")" : ""));
    for (const Setting& setting : settings)
      for (uint32_t i = 0; i < args.seeds; ++i)
        checkOutput(imageDir + "/" + imageName(setting, kFirstSettingSeed + i), inputs);
    checkOutput(imageDir + "/reference.exr", inputs);
  }
  // --device cpu: no Vulkan at all, as hairvk render --device cpu.
  std::optional<vk::Context> context;
  if (!args.device.cpu) context.emplace(vk::ContextOptions{.deviceSelector = args.device.vulkanSelector});

  std::fprintf(stderr, "tradeoff: reference, CPU double, %u spp\n", referenceSpp);
  const Measured reference = measureRender(scene, Engine::CpuDouble, referenceSpp, kReferenceSeed, nullptr);
  const double floor = referenceNoise(reference.film);
  if (!imageDir.empty()) {
    ImageMetadata metadata = renderMetadata(scene, referenceSpp, kReferenceSeed, reference.seconds, args.commandLine);
    metadata.sceneHash = sceneHash(scene);
    writeImage(imageDir + "/reference.exr", reference.film.mean(), metadata);
  }

  std::ostringstream csv;
  csv << "scene,knob,value,engine,spp,seeds,seconds,seconds_std,setup_seconds,samples_per_second,rel_mse,"
         "rel_mse_se,reference_rel_mse,image\n";
  const std::string sceneName = std::filesystem::path(args.scene).stem().string();
  const double pixels = double(resolution.width) * resolution.height;
  // The renders of the scene as it is, per engine and spp, one per seed.
  std::map<std::pair<Engine, uint32_t>, std::vector<SeedRender>> atSceneValue;
  for (const Setting& setting : settings) {
    std::vector<SeedRender>* reused = nullptr;
    if (setting.atSceneValue) {
      const auto found = atSceneValue.find({setting.engine, setting.spp});
      if (found != atSceneValue.end()) reused = &found->second;
    }
    std::vector<SeedRender> renders;
    if (reused) {
      renders = *reused;
    } else {
      Scene variant = scene;
      setting.apply(variant);
      for (uint32_t i = 0; i < args.seeds; ++i) {
        const uint32_t seed = kFirstSettingSeed + i;
        const Measured m = measureRender(variant, setting.engine, setting.spp, seed, context ? &*context : nullptr);
        SeedRender render{m.seconds, m.setupSeconds, relativeMse(m.film, reference.film), ""};
        if (!imageDir.empty()) {
          render.image = imageName(setting, seed);
          // The knob is hashed too: this is not a render of the scene as its file says.
          ImageMetadata metadata = renderMetadata(variant, setting.spp, seed, m.seconds, args.commandLine);
          metadata.sceneHash = sceneHash(variant, "tradeoff " + setting.knob + " " + setting.value);
          writeImage(imageDir + "/" + render.image, m.film.mean(), metadata);
        }
        renders.push_back(render);
      }
      if (setting.atSceneValue) atSceneValue[{setting.engine, setting.spp}] = renders;
    }
    std::vector<double> seconds, setupSeconds, errors;
    std::string images;  // the seeds' files, ';' between
    for (const SeedRender& r : renders) {
      seconds.push_back(r.seconds);
      setupSeconds.push_back(r.setupSeconds);
      errors.push_back(r.relativeMse);
      images += (images.empty() ? "" : ";") + r.image;
    }
    const SeedStatistics time = statisticsOf(seconds);
    const SeedStatistics error = statisticsOf(errors);
    std::fprintf(stderr, "tradeoff: %-15s %-12s %-10s %5u spp x %u seeds %8.3f s  relMSE %.3g +- %.2g%s\n",
                 setting.knob.c_str(), setting.value.c_str(), engineName(setting.engine), setting.spp, args.seeds,
                 time.mean, error.mean, error.standardError, reused ? " (the scene's own setting, reused)" : "");
    csv << sceneName << ',' << setting.knob << ',' << setting.value << ',' << engineName(setting.engine) << ','
        << setting.spp << ',' << args.seeds << ',' << cell(time.mean) << ',' << cell(time.standardDeviation) << ','
        << cell(statisticsOf(setupSeconds).mean) << ',' << cell(pixels * setting.spp / time.mean) << ','
        << cell(error.mean) << ',' << cell(error.standardError) << ',' << cell(floor) << ',' << images << '\n';
  }
  writeFileAtomically(output, csv.str());
  std::fprintf(stderr, "tradeoff: wrote %s (%zu %s)%s\n", output.c_str(), settings.size(),
               settings.size() == 1 ? "row" : "rows",
               imageDir.empty() ? "" : (" and its images to " + imageDir).c_str());
  return context ? exitStatusAfterValidation(*context, 0) : 0;
}

}  // namespace hairvk
