// Data from outside the repository (../shared beside the checkout: the real
// hair models) that some tests read. A clone has none; those tests
// GTEST_SKIP with the reason. `.ci/run` runs the suite from a copy
// with no ../shared beside it, then the skipped tests again with it.
#pragma once

#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "io/input_file.h"

namespace hairvk::test {

// The first file the scene file `scenePath` names (objects[].file,
// lights[].map, resolved against its directory) that is not a regular file
// here; empty when all are.
inline std::string missingNamedFile(const std::string& scenePath) {
  std::ifstream in(scenePath);
  std::ostringstream text;
  text << in.rdbuf();
  const nlohmann::json scene = nlohmann::json::parse(text.str());
  const std::string dir = scenePath.substr(0, scenePath.rfind('/') + 1);
  auto check = [&](const nlohmann::json& list, const char* key) -> std::string {
    if (!list.is_array()) return "";
    for (const nlohmann::json& entry : list) {
      if (!entry.contains(key)) continue;
      std::string name = entry[key].get<std::string>();
      if (name.empty() || name[0] != '/') name = dir + name;
      if (!regularFileProblem(name).empty()) return name;
    }
    return "";
  };
  if (std::string missing = check(scene.value("objects", nlohmann::json()), "file"); !missing.empty()) return missing;
  return check(scene.value("lights", nlohmann::json()), "map");
}

}  // namespace hairvk::test
