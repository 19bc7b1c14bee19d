// libFuzzer target: the command-line parser (parseCommandLine), which reads
// and checks an argument vector and runs no command. The input is the
// arguments after the program's name, one a line ('\n' separates them;
// tests/fuzz/seeds/cli/ has one file per command). Anything but a clean
// InputError (a crash, a sanitizer report, another exception, such as a
// CLI11 error the parser does not turn into a message) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "cmd/cli.h"
#include "errors.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<std::string> args(1);
  for (size_t i = 0; i < size; ++i) {
    if (data[i] == '\n')
      args.emplace_back();
    else
      args.back() += char(data[i]);
  }
  try {
    hairvk::parseCommandLine(args);
  } catch (const hairvk::InputError&) {
  }
  return 0;
}
