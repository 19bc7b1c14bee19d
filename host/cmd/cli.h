// Option parsing shared by the subcommands: `--name value` pairs and bare
// flags; anything unknown or missing is an InputError naming it.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>

#include "cmd/commands.h"

namespace hairvk {

namespace vk {
class Context;
}

struct Resolution {
  uint32_t width = 0;
  uint32_t height = 0;
};

class Options {
 public:
  // `valued` take a value, `flags` do not; anything else is an error.
  Options(const std::string& command, const Args& args, const std::set<std::string>& valued,
          const std::set<std::string>& flags = {});

  bool has(const std::string& name) const;
  std::string required(const std::string& name) const;
  std::string get(const std::string& name, const std::string& fallback) const;
  // Whole-string unsigned integer within [lo, hi].
  uint64_t unsignedValue(const std::string& name, uint64_t fallback, uint64_t lo, uint64_t hi) const;
  // Whole-string finite number greater than 0.
  double positiveNumber(const std::string& name, double fallback) const;
  // One of `choices`.
  std::string choice(const std::string& name, const std::string& fallback, const std::set<std::string>& choices) const;
  // "WxH" with W and H in [1, kMaxSide].
  static constexpr uint64_t kMaxSide = 16384;
  Resolution resolution(const std::string& name, Resolution fallback) const;

 private:
  std::string command_;
  std::map<std::string, std::string> values_;
};

// A command of the form `NAME SCENE.json [options]`: empty when the first
// argument asks for help (-h, --help; `help` is printed), else the scene
// file and the arguments after it. Throws InputError when no scene file
// comes first.
struct SceneCommandArgs {
  std::string scene;
  Args options;
};
std::optional<SceneCommandArgs> sceneCommandArgs(const std::string& command, const Args& args, const char* help);

// The exit status of a command that used a Vulkan context: `status`, or 5
// when the validation layer reported anything (tests run with it on).
int exitStatusAfterValidation(const vk::Context& context, int status);

}  // namespace hairvk
