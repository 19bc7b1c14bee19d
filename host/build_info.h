// What build of hairvk this is: written into every EXR it makes
// (docs/outputs.md) so an image names the program that made it.
#pragma once

namespace hairvk {

// CMake's project version, "MAJOR.MINOR.PATCH".
extern const char* const kHairvkVersion;
// The git commit the build was made from (40 hex digits), "+modified" after
// it when tracked files differed from it, or "unknown" outside a checkout.
extern const char* const kHairvkGitCommit;

}  // namespace hairvk
