#include "render/cycles_peer.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "errors.h"
#include "io/hair_file.h"
#include "io/input_file.h"
#include "io/output_file.h"
#include "render/render_scene.h"

namespace hairvk {
namespace fs = std::filesystem;

namespace {

// A word for /bin/sh: single-quoted, quotes inside escaped.
std::string shellQuoted(const std::string& word) {
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// "MM:SS.ss" or "HH:MM:SS.ss" as seconds.
std::optional<double> clockSeconds(const std::string& text) {
  double seconds = 0;
  std::istringstream fields(text);
  std::string field;
  int count = 0;
  while (std::getline(fields, field, ':')) {
    char* end = nullptr;
    const double value = std::strtod(field.c_str(), &end);
    if (field.empty() || end != field.c_str() + field.size()) return std::nullopt;
    seconds = seconds * 60 + value;
    ++count;
  }
  if (count < 2) return std::nullopt;
  return seconds;
}

// The "Time:..." of a progress line of Blender's log.
std::optional<double> progressTime(const std::string& line) {
  const size_t at = line.find("| Time:");
  if (at == std::string::npos) return std::nullopt;
  const size_t start = at + 7, end = line.find(' ', start);
  return clockSeconds(line.substr(start, end == std::string::npos ? std::string::npos : end - start));
}

// The scene as cycles_render.py reads it: every file it names absolute,
// every generated hair object written to a .hair file in `workDir`.
std::string sceneForCycles(const Scene& scene, const std::string& workDir) {
  nlohmann::json json = nlohmann::json::parse(readInputFile(scene.path, "the scene file", kMaxSceneFileBytes),
                                              nullptr, true, true);
  nlohmann::json& objects = json["objects"];
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    nlohmann::json& object = objects.at(i);
    if (object.contains("generator")) {
      const std::string file = (fs::path(workDir) / ("object" + std::to_string(i) + ".hair")).string();
      writeHairFile(file, loadHairObject(scene.objects[i]));
      object.erase("generator");
      object["file"] = fs::absolute(file).string();
    } else if (object.contains("file")) {
      object["file"] = fs::absolute(scene.objects[i].file).string();
    }
  }
  nlohmann::json& lights = json["lights"];
  for (size_t i = 0; i < scene.lights.size(); ++i)
    if (lights.at(i).contains("map")) lights.at(i)["map"] = fs::absolute(scene.lights[i].mapFile).string();
  const std::string path = (fs::path(workDir) / "cycles_scene.json").string();
  writeFileAtomically(path, json.dump(2));
  return path;
}

// A fresh directory under the system's temporary one, removed with what
// it holds when this goes.
class WorkDirectory {
 public:
  WorkDirectory() {
    std::string name = (fs::temp_directory_path() / "hairvk-cycles-XXXXXX").string();
    if (!mkdtemp(name.data())) throw InputError("bench render: Cycles: cannot make a temporary directory " + name);
    path = name;
  }
  ~WorkDirectory() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  WorkDirectory(const WorkDirectory&) = delete;
  WorkDirectory& operator=(const WorkDirectory&) = delete;
  std::string path;
};

}  // namespace

std::optional<std::string> blenderOnPath() {
  const char* path = std::getenv("PATH");
  if (!path) return std::nullopt;
  std::istringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / "blender";
    std::error_code error;
    if (fs::is_regular_file(candidate, error) && access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return std::nullopt;
}

std::optional<CyclesLogTimes> cyclesLogTimes(const std::string& log) {
  std::optional<double> first, last, total;
  std::istringstream lines(log);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.find("| Sample 0/") != std::string::npos) first = progressTime(line);
    else if (first && (line.find("| Sample ") != std::string::npos || line.find("| Finished") != std::string::npos))
      last = progressTime(line);
    else if (line.rfind(" Time: ", 0) == 0) {
      const size_t end = line.find(' ', 7);
      total = clockSeconds(line.substr(7, end == std::string::npos ? std::string::npos : end - 7));
    }
  }
  if (!first || !last || !total) return std::nullopt;
  return CyclesLogTimes{*last - *first, *total};
}

CyclesRenders renderInCycles(const Scene& scene, uint32_t spp, const std::vector<uint32_t>& seeds,
                             const std::string& blender, const std::string& script) {
  if (const std::string problem = regularFileProblem(script); !problem.empty())
    throw InputError("bench render: Cycles: " + script + ": " + problem + "; run from the repository root");
  const WorkDirectory work;
  const std::string& workDir = work.path;
  const std::string scenePath = sceneForCycles(scene, workDir);
  CyclesRenders renders;
  for (uint32_t seed : seeds) {
    const std::string output = (fs::path(workDir) / ("cycles_seed" + std::to_string(seed) + ".exr")).string();
    const std::string command = shellQuoted(blender) + " -b --factory-startup -P " + shellQuoted(script) + " -- " +
                                shellQuoted(scenePath) + " -o " + shellQuoted(output) + " --spp " +
                                std::to_string(spp) + " --seed " + std::to_string(seed) + " --res " +
                                std::to_string(scene.camera.width) + "x" + std::to_string(scene.camera.height) +
                                " 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) throw InputError("bench render: Cycles: cannot run " + blender);
    std::string log;
    char chunk[4096];
    for (size_t n; (n = std::fread(chunk, 1, sizeof chunk, pipe)) > 0;) log.append(chunk, n);
    const int status = pclose(pipe);
    const std::optional<CyclesLogTimes> times = cyclesLogTimes(log);
    if (status != 0 || !times)
      throw InputError("bench render: Cycles (" + command + ") " +
                       (status != 0 ? "failed" : "printed no sample times") + "; its last output:\n" +
                       log.substr(log.size() > 2000 ? log.size() - 2000 : 0));
    renders.images.push_back(readExr(output).image);
    renders.samplingSeconds += times->samplingSeconds / double(seeds.size());
    renders.renderSeconds += times->renderSeconds / double(seeds.size());
  }
  return renders;
}

}  // namespace hairvk
