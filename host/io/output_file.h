// Outputs are written to a temporary name and renamed into place, so a
// failure never replaces a good file with a broken one.
#pragma once

#include <string>

namespace hairvk {

// Throws InputError if the file cannot be written.
void writeFileAtomically(const std::string& path, const std::string& contents);

}  // namespace hairvk
