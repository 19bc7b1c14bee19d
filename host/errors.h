// Error types that main() turns into a message and an exit status.
#pragma once

#include <stdexcept>
#include <string>

namespace hairvk {

// Bad input: a file, field, flag or parameter. Exit status 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace hairvk
