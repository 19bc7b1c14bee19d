#include "cmd/cli.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string_view>

#include "errors.h"
#include "vk/context.h"

namespace hairvk {

namespace {

// The whole of `text` as decimal digits of a value that fits 64 bits: no
// sign, space or other character (which stoull and sscanf's %u would take,
// and %u would wrap).
bool parseUnsigned(std::string_view text, uint64_t& value) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return !text.empty() && error == std::errc() && end == text.data() + text.size();
}

}  // namespace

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
  uint64_t value = 0;
  if (!parseUnsigned(text, value) || value < lo || value > hi)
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
  const size_t x = text.find('x');
  uint64_t w = 0, h = 0;
  if (x == std::string::npos || !parseUnsigned(std::string_view(text).substr(0, x), w) ||
      !parseUnsigned(std::string_view(text).substr(x + 1), h) || w < 1 || h < 1 || w > kMaxSide || h > kMaxSide)
    throw InputError(command_ + ": " + name + " = '" + text + "' is not WxH with W and H in [1, " +
                     std::to_string(kMaxSide) + "]");
  return {uint32_t(w), uint32_t(h)};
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
