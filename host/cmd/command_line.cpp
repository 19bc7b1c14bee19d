#include "cmd/command_line.h"

namespace hairvk {

namespace {

std::string shellWord(const std::string& word) {
  const bool plain = !word.empty() && word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                                             "0123456789_./:=,+-@%") == std::string::npos;
  if (plain) return word;
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

}  // namespace

std::string commandLineText(const std::vector<std::string>& args) {
  std::string text = "hairvk";
  for (const std::string& arg : args) text += " " + shellWord(arg);
  return text;
}

}  // namespace hairvk
