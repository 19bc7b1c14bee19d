// Error types that main() turns into a message and an exit status.
#pragma once

#include <stdexcept>
#include <string>

namespace hairvk {

// Bad input: a file, field, flag or parameter. Exit status 2. A NUL byte
// the message quotes from the input (a CSV field, a JSON string) is shown
// as <NUL>: what() is a C string, which would end at it.
struct InputError : std::runtime_error {
  explicit InputError(const std::string& message) : std::runtime_error(withVisibleNul(message)) {}
  explicit InputError(const char* message) : std::runtime_error(message) {}

 private:
  static std::string withVisibleNul(std::string message) {
    for (size_t at = message.find('\0'); at != std::string::npos; at = message.find('\0', at + 5))
      message.replace(at, 1, "<NUL>");
    return message;
  }
};

}  // namespace hairvk
