// The command line a file was made by, as text a shell would run again:
// what every EXR's hairvk:commandLine attribute holds (docs/outputs.md).
#pragma once

#include <string>
#include <vector>

namespace hairvk {

// "hairvk ARGS..." for the arguments after the program's name, each word
// that a shell would split or expand in single quotes.
std::string commandLineText(const std::vector<std::string>& args);

}  // namespace hairvk
