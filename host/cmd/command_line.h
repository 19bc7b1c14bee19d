// The command line a file was made by, as text a shell would run again:
// what every EXR's hairvk:commandLine attribute holds (docs/outputs.md).
#pragma once

#include <string>

#include "cmd/commands.h"

namespace hairvk {

// "hairvk COMMAND ARGS...", each word that a shell would split or expand
// in single quotes.
std::string commandLineText(const std::string& command, const Args& args);

}  // namespace hairvk
