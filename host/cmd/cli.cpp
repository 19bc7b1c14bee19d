#include "cmd/cli.h"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "errors.h"
#include "vk/context.h"

namespace hairvk {

Options::Options(const std::string& command, const Args& args, const std::set<std::string>& valued,
                 const std::set<std::string>& flags)
    : command_(command) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& name = args[i];
    if (valued.count(name)) {
      if (i + 1 >= args.size()) throw InputError(command + ": " + name + " needs a value");
      values_[name] = args[++i];
    } else if (flags.count(name)) {
      values_[name] = "";
    } else {
      throw InputError(command + ": unknown option '" + name + "'");
    }
  }
}

bool Options::has(const std::string& name) const { return values_.count(name) > 0; }

std::string Options::required(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw InputError(command_ + ": " + name + " is required");
  return it->second;
}

std::string Options::get(const std::string& name, const std::string& fallback) const {
  auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

uint64_t Options::unsignedValue(const std::string& name, uint64_t fallback, uint64_t lo, uint64_t hi) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  const std::string& text = it->second;
  size_t used = 0;
  uint64_t value = 0;
  bool ok = !text.empty() && text[0] != '-';
  try {
    value = std::stoull(text, &used);
  } catch (const std::exception&) {
    ok = false;
  }
  if (!ok || used != text.size() || value < lo || value > hi)
    throw InputError(command_ + ": " + name + " = '" + text + "' is not an integer in [" + std::to_string(lo) +
                     ", " + std::to_string(hi) + "]");
  return value;
}

double Options::positiveNumber(const std::string& name, double fallback) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  const std::string& text = it->second;
  double value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value) || !(value > 0))
    throw InputError(command_ + ": " + name + " = '" + text + "' is not a number greater than 0");
  return value;
}

Resolution Options::resolution(const std::string& name, Resolution fallback) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  const std::string& text = it->second;
  unsigned w = 0, h = 0;
  char x = 0, extra = 0;
  // sscanf's %u accepts a sign, which a resolution must not have.
  if (std::sscanf(text.c_str(), "%u%c%u%c", &w, &x, &h, &extra) != 3 || x != 'x' || w < 1 || h < 1 || w > 16384 ||
      h > 16384 || text[0] == '-' || text[0] == '+')
    throw InputError(command_ + ": " + name + " = '" + text + "' is not WxH with W and H in [1, 16384]");
  return {w, h};
}

std::string Options::choice(const std::string& name, const std::string& fallback,
                            const std::set<std::string>& choices) const {
  std::string value = get(name, fallback);
  if (!choices.count(value)) {
    std::string list;
    for (const std::string& c : choices) list += (list.empty() ? "" : ", ") + c;
    throw InputError(command_ + ": " + name + " = '" + value + "' is not one of: " + list);
  }
  return value;
}

int exitStatusAfterValidation(const vk::Context& context, int status) {
  if (context.validationMessageCount() == 0) return status;
  std::fprintf(stderr, "hairvk: error: the Vulkan validation layer reported %zu message(s)\n",
               context.validationMessageCount());
  return 5;
}

std::optional<SceneCommandArgs> sceneCommandArgs(const std::string& command, const Args& args, const char* help) {
  if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
    std::fputs(help, stdout);
    return std::nullopt;
  }
  if (args.empty() || args[0].empty() || args[0][0] == '-')
    throw InputError(command + ": expected a scene file first\n" + help);
  return SceneCommandArgs{args[0], Args(args.begin() + 1, args.end())};
}

}  // namespace hairvk
